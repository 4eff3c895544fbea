//! `find_recordings`: the recording folders under a folder (the `dataset` crate's one rule).

use crate::errors::{NoRecordings, Raise};
use pyo3::prelude::*;
use std::path::PathBuf;

/// The recording folders `path` names: `path` itself when it holds laserpoints.csv, else its
/// subfolders that do, sorted by name. Raises `DatasetError` when there is none.
#[pyfunction]
fn find_recordings(path: PathBuf) -> PyResult<Vec<PathBuf>> {
    let found = dataset::find_recordings(&path).map_err(Raise::raise)?;
    if found
        .iter()
        .any(|p| !p.join(dataset::files::LASERPOINTS).is_file())
    {
        return Err(NoRecordings(&path).raise());
    }
    Ok(found)
}

/// Adds the function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(find_recordings, m)?)
}

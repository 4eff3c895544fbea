//! The `ltgad._ltgad` extension module: the project's conventions, LTGAD dataset I/O and the
//! walker simulator for Python training code. A thin layer: every computation is a call into
//! `geom`, `dataset` or `walker`; this crate only converts arrays and errors.
#![deny(missing_docs)]

mod arrays;
mod conventions;
mod errors;
mod frames;
mod recording;
mod simulate;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _ltgad(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    conventions::register(m)?;
    frames::register(m)?;
    recording::register(m)?;
    simulate::register(m)?;
    Ok(())
}

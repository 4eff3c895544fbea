//! Finding the recordings under a folder.

use crate::error::{DatasetError, ErrorKind};
use crate::files::LASERPOINTS;
use std::path::{Path, PathBuf};

/// The recording folders `dir` names: `dir` itself when it holds `laserpoints.csv` (or is not a
/// folder, so that reading it reports what is missing), else its subfolders that hold one, sorted
/// by name; `dir` itself again when it has none (reading it then says what is missing).
pub fn find_recordings(dir: &Path) -> Result<Vec<PathBuf>, DatasetError> {
    if !dir.is_dir() || dir.join(LASERPOINTS).exists() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let listing_error = |e: std::io::Error| DatasetError::new(dir, None, ErrorKind::Io(e));
    let mut subdirs = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(listing_error)? {
        let path = entry.map_err(listing_error)?.path();
        if path.join(LASERPOINTS).is_file() {
            subdirs.push(path);
        }
    }
    subdirs.sort();
    Ok(if subdirs.is_empty() {
        vec![dir.to_path_buf()]
    } else {
        subdirs
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_a_root_and_an_empty_folder() {
        let root = std::env::temp_dir().join(format!("ltgad-discover-{}", std::process::id()));
        for name in ["b_walk", "a_walk"] {
            std::fs::create_dir_all(root.join(name)).unwrap();
            std::fs::write(root.join(name).join(LASERPOINTS), "").unwrap();
        }
        std::fs::create_dir_all(root.join("notes")).unwrap();
        assert_eq!(
            find_recordings(&root).unwrap(),
            [root.join("a_walk"), root.join("b_walk")]
        );
        assert_eq!(
            find_recordings(&root.join("a_walk")).unwrap(),
            [root.join("a_walk")]
        );
        assert_eq!(
            find_recordings(&root.join("notes")).unwrap(),
            [root.join("notes")]
        );
        std::fs::remove_dir_all(&root).unwrap();
    }
}

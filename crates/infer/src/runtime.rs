//! Finding and loading the ONNX Runtime shared library.
//!
//! `ort` is built with `load-dynamic`: nothing is linked at build time and the library is opened
//! at run time. Left alone, `ort` looks for `libonnxruntime.so` once and panics when it is absent;
//! here the library is resolved explicitly.
//!
//! A path the caller names (`ltgad --ort-lib PATH`, or `ORT_DYLIB_PATH` when no path is given) is
//! the only candidate: it is used or refused with the reason, never silently replaced by another
//! library. Otherwise these are tried in order and the first one that loads wins:
//!
//! 1. the bundled library of an installed ltgad: `libonnxruntime.so*` in `../lib/ltgad/` from the
//!    executable (the release tarball's `bin/` and `lib/ltgad/`, the .deb's `/usr/bin` and
//!    `/usr/lib/ltgad`),
//! 2. the `onnxruntime` Python package of a virtual environment: `$VIRTUAL_ENV`, then `.venv` in
//!    the working directory or any of its parents, then `.venv` beside the executable or in any of
//!    its parents (so `target/release/ltgad` finds the project's `.venv`),
//! 3. `libonnxruntime.so*` beside the executable,
//! 4. the directories of `LD_LIBRARY_PATH` and the system library directories.
//!
//! When none loads, the error lists every candidate with the reason and says how to install one.

use crate::Error;
use ort::environment::Environment;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// How to get a suitable ONNX Runtime, shown when none is found.
pub const RUNTIME_INSTALL_HINT: &str = "ltgad needs ONNX Runtime ≥ 1.31 (API 31). Install it with \
`scripts/setup` (the project's .venv), or `pip install 'onnxruntime>=1.31.1,<1.40'` into any \
virtual environment and activate it, or point ORT_DYLIB_PATH (or --ort-lib) at libonnxruntime.so.";

/// Options for loading ONNX Runtime and building sessions.
#[derive(Debug, Clone, Default)]
pub struct RuntimeOptions {
    /// An explicit library path, tried first.
    pub library: Option<PathBuf>,
}

/// The loaded library: where it came from and the process-wide `ort` environment.
struct Loaded {
    path: PathBuf,
    env: Environment,
}

static LOADED: OnceLock<Loaded> = OnceLock::new();

/// Held while a library is being loaded: `ort` allows one environment per process, so two threads
/// that both found [`LOADED`] empty must not both build one (the second would fail).
static LOADING: Mutex<()> = Mutex::new(());

/// The process-wide ONNX Runtime environment, loading the library on first use.
///
/// The library can be loaded once per process: later calls return the first one loaded whatever
/// `options` say. Safe to call from several threads at once: one loads, the others wait for it.
pub fn environment(options: &RuntimeOptions) -> Result<&'static Environment, Error> {
    if let Some(loaded) = LOADED.get() {
        return Ok(&loaded.env);
    }
    // A thread that panicked while loading leaves nothing half-made behind: the guard only orders.
    let _loading = LOADING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(loaded) = LOADED.get() {
        return Ok(&loaded.env);
    }
    let mut tried = Vec::new();
    let named = named_library(options);
    let list = match &named {
        Some(p) => vec![p.clone()],
        None => candidates(),
    };
    for candidate in list {
        if !candidate.is_file() {
            tried.push((candidate, "not there".to_string()));
            continue;
        }
        match load(&candidate) {
            Ok(env) => {
                let loaded = LOADED.get_or_init(|| Loaded {
                    path: candidate.clone(),
                    env,
                });
                log::info!("ONNX Runtime from {}", loaded.path.display());
                return Ok(&loaded.env);
            }
            Err(why) => tried.push((candidate, why)),
        }
    }
    if let Some(path) = named {
        let why = tried.pop().map(|(_, why)| why).unwrap_or_default();
        return Err(Error::RuntimeRefused { path, why });
    }
    Err(Error::RuntimeNotFound {
        tried: tried
            .iter()
            .map(|(p, why)| format!("  {} ({why})", p.display()))
            .collect(),
        hint: RUNTIME_INSTALL_HINT,
    })
}

/// The library the caller names: the explicit option, else `ORT_DYLIB_PATH` (if not empty).
fn named_library(options: &RuntimeOptions) -> Option<PathBuf> {
    options.library.clone().or_else(|| {
        std::env::var_os("ORT_DYLIB_PATH")
            .filter(|p| !p.is_empty())
            .map(PathBuf::from)
    })
}

/// The directory of the running executable.
pub fn executable_dir() -> Option<PathBuf> {
    std::env::current_exe()
        .ok()
        .and_then(|e| std::fs::canonicalize(e).ok())
        .and_then(|e| e.parent().map(Path::to_path_buf))
}

/// The library loaded by [`environment`], if any.
pub fn loaded_library() -> Option<&'static Path> {
    LOADED.get().map(|l| l.path.as_path())
}

fn load(path: &Path) -> Result<Environment, String> {
    let builder = ort::init_from(path).map_err(|e| e.to_string())?;
    builder
        .with_name("ltgad")
        .build()
        .map_err(|e| e.to_string())
}

/// Every place to look when no library is named, in order (existing or not).
fn candidates() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let exe_dir = executable_dir();
    if let Some(bundled) = exe_dir.as_ref().and_then(|d| d.parent()) {
        let dir = bundled.join("lib/ltgad");
        match libraries_in(&dir) {
            found if found.is_empty() => out.push(dir.join("libonnxruntime.so")),
            found => out.extend(found),
        }
    }
    let mut venvs = Vec::new();
    if let Some(v) = std::env::var_os("VIRTUAL_ENV").filter(|p| !p.is_empty()) {
        venvs.push(PathBuf::from(v));
    }
    let starts = [std::env::current_dir().ok(), exe_dir.clone()];
    for start in starts.iter().flatten() {
        for dir in start.ancestors() {
            venvs.push(dir.join(".venv"));
        }
    }
    let mut seen = std::collections::HashSet::new();
    for venv in venvs {
        if seen.insert(venv.clone()) {
            out.extend(venv_libraries(&venv));
        }
    }
    let mut dirs: Vec<PathBuf> = exe_dir.into_iter().collect();
    if let Some(paths) = std::env::var_os("LD_LIBRARY_PATH") {
        dirs.extend(std::env::split_paths(&paths));
    }
    dirs.extend(
        ["/usr/local/lib", "/usr/lib/x86_64-linux-gnu", "/usr/lib"]
            .iter()
            .map(PathBuf::from),
    );
    for dir in dirs {
        match libraries_in(&dir) {
            found if found.is_empty() => out.push(dir.join("libonnxruntime.so")),
            found => out.extend(found),
        }
    }
    out
}

/// `libonnxruntime.so*` of the `onnxruntime` package in a virtual environment.
fn venv_libraries(venv: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(venv.join("lib")) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for entry in entries.flatten() {
        let capi = entry.path().join("site-packages/onnxruntime/capi");
        out.extend(libraries_in(&capi));
    }
    out
}

/// Files named `libonnxruntime.so` or `libonnxruntime.so.<version>` in `dir`, newest version first.
fn libraries_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n == "libonnxruntime.so" || n.starts_with("libonnxruntime.so."))
        })
        .collect();
    found.sort();
    found.reverse();
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explicit_path_comes_first_and_versions_sort_newest_first() {
        let dir = std::env::temp_dir().join(format!("ltgad-ort-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in [
            "libonnxruntime.so.1.31.1",
            "libonnxruntime.so.1.32.0",
            "libother.so",
        ] {
            std::fs::write(dir.join(name), b"").unwrap();
        }
        let found = libraries_in(&dir);
        let names: Vec<_> = found
            .iter()
            .map(|p| p.file_name().unwrap().to_str().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            ["libonnxruntime.so.1.32.0", "libonnxruntime.so.1.31.1"]
        );
        let explicit = dir.join("mine.so");
        let named = named_library(&RuntimeOptions {
            library: Some(explicit.clone()),
        });
        assert_eq!(named, Some(explicit));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_named_library_that_does_not_load_is_refused_not_replaced() {
        let dir = std::env::temp_dir().join(format!("ltgad-ort-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("libonnxruntime.so");
        std::fs::write(&bad, b"not a library").unwrap();
        let Err(err) = environment(&RuntimeOptions {
            library: Some(bad.clone()),
        }) else {
            panic!("a file that is not a library must be refused");
        };
        let text = err.to_string();
        assert!(
            matches!(&err, Error::RuntimeRefused { path, .. } if *path == bad),
            "{text}"
        );
        assert!(text.contains(&bad.display().to_string()), "{text}");
        let missing = dir.join("absent.so");
        let Err(err) = environment(&RuntimeOptions {
            library: Some(missing.clone()),
        }) else {
            panic!("a missing library must be refused");
        };
        assert!(err.to_string().contains("not there"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

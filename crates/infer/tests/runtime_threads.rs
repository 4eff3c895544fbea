//! ONNX Runtime allows one environment per process: threads that load the models at the same
//! moment (parallel tests, a Python user's worker threads) must all get it, not all but one an
//! error.

mod common;

use std::sync::{Arc, Barrier};
use std::time::Duration;

#[test]
fn threads_that_load_the_models_at_once_all_succeed() {
    // Staggered by a millisecond each, so that some threads arrive while another is half-way
    // through loading the library (the window in which a second environment was refused).
    const THREADS: usize = 48;
    let start = Arc::new(Barrier::new(THREADS));
    let workers: Vec<_> = (0..THREADS)
        .map(|k| {
            let start = Arc::clone(&start);
            std::thread::spawn(move || {
                start.wait();
                std::thread::sleep(Duration::from_millis(k as u64));
                infer::Models::load(&common::models_dir(), &infer::RuntimeOptions::default())
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            })
        })
        .collect();
    let failures: Vec<String> = workers
        .into_iter()
        .filter_map(|w| w.join().expect("a loading thread panicked").err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {THREADS} threads failed: {}",
        failures.len(),
        failures.first().cloned().unwrap_or_default()
    );
    let loaded = infer::runtime::loaded_library().expect("a library is loaded");
    assert!(loaded.is_file(), "{}", loaded.display());
}

//! The `ltgad._ltgad` extension module: the project's conventions, LTGAD dataset I/O, the
//! walker simulator and the inference pipeline for Python code. A thin layer: every computation is a call into
//! `geom`, `dataset`, `walker`, `infer` or `record`; this crate only converts arrays and errors.
#![deny(missing_docs)]

mod analyse;
mod arrays;
mod conventions;
mod discover;
mod errors;
mod frames;
mod gait_steps;
mod locate;
mod mcap;
mod recording;
mod rules;
mod simulate;
mod tracker;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _ltgad(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    analyse::register(m)?;
    conventions::register(m)?;
    discover::register(m)?;
    frames::register(m)?;
    gait_steps::register(m)?;
    mcap::register(m)?;
    recording::register(m)?;
    rules::register(m)?;
    simulate::register(m)?;
    tracker::register(m)?;
    Ok(())
}

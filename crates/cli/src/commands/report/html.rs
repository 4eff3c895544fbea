//! The HTML page.

use super::walk::{Settings, Walk};

/// The report page of `walks`.
pub fn page(walks: &[Walk], _settings: &Settings) -> String {
    format!("<!doctype html><title>ltgad report</title><p>{} walks</p>", walks.len())
}

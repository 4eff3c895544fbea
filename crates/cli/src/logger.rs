//! A small stderr logger for the library crates' `log` records (driver warnings such as a wrong
//! VV/II checksum accepted from old firmware, simulator connects and disconnects). The level comes
//! from `LTGAD_LOG` (`error`, `warn` (default), `info`, `debug`, `trace`, `off`).

use log::{Level, LevelFilter, Log, Metadata, Record};

struct Stderr;

impl Log for Stderr {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        metadata.level() <= log::max_level()
    }

    fn log(&self, record: &Record<'_>) {
        if self.enabled(record.metadata()) {
            let level = match record.level() {
                Level::Error => "error",
                Level::Warn => "warning",
                Level::Info => "info",
                Level::Debug => "debug",
                Level::Trace => "trace",
            };
            eprintln!("ltgad: {level}: {} ({})", record.args(), record.target());
        }
    }

    fn flush(&self) {}
}

/// Installs the logger once, at the level `LTGAD_LOG` names (warnings by default; a value that
/// is not a level says so on stderr and falls back to warnings).
pub fn init() {
    let level = match std::env::var("LTGAD_LOG") {
        Ok(v) if !v.is_empty() => v.parse::<LevelFilter>().unwrap_or_else(|_| {
            eprintln!(
                "ltgad: warning: LTGAD_LOG={v:?} is not a level (error, warn, info, debug, trace, off); using warn"
            );
            LevelFilter::Warn
        }),
        _ => LevelFilter::Warn,
    };
    if log::set_logger(&Stderr).is_ok() {
        log::set_max_level(level);
    }
}

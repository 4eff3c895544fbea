//! What to simulate: the model, its boot state and the faults to inject.

use crate::error::SimError;
use crate::timer::TIMER_MODULUS;
use scip::Model;
use std::time::Duration;

/// Faults injected into the byte stream, to exercise a driver's recovery paths.
///
/// Scan counts are of scan blocks sent (`MD`/`MS`/`ME` data), over the simulator's whole life.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Faults {
    /// Probability (0..=1) that a scan block carries one line with a wrong sum. Default 0.
    pub checksum_error_rate: f64,
    /// Seed of the generator that picks the corrupted scans and lines. Default 0.
    pub seed: u64,
    /// Close the connection after this many scans. Default: never.
    pub drop_after_scans: Option<u64>,
    /// Drop again after every further `drop_after_scans` scans instead of once. Default false.
    pub drop_repeatedly: bool,
    /// Once this many scans were sent, stop replying (and discard input) for `stall_for`.
    /// Default: never.
    pub stall_after_scans: Option<u64>,
    /// Length of the stall. Default 0.
    pub stall_for: Duration,
    /// End a stall early when the client closes the connection (a hung link rather than a hung
    /// sensor: the next connection is served at once). Default false.
    pub stall_ends_with_connection: bool,
    /// A drop unplugs a bus-powered sensor: it boots again as configured (boot mode, timer
    /// from `timer_start_ms`, laser off). Default false (the sensor keeps its state).
    pub reboot_on_drop: bool,
    /// Scan blocks of a running stream still sent after `QT` arrives, before its reply (the
    /// blocks in flight a driver must discard). Default 0.
    pub blocks_in_flight_at_quit: u32,
    /// Scans (numbered from 0 like `scans_sent`) whose time-stamp line gets a wrong sum.
    /// Default none.
    pub corrupt_time_stamp_of: Vec<u64>,
    /// Scans whose first data line gets a wrong sum. Default none.
    pub corrupt_data_of: Vec<u64>,
    /// Request lines (without their line end) left unanswered and without effect while a
    /// stream runs, e.g. `"QT"`: the stream goes on. Default none.
    pub ignored_while_streaming: Vec<String>,
}

/// The line end of the sensor's replies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineEnd {
    /// LF, as every Hokuyo sends.
    #[default]
    Lf,
    /// CR alone.
    Cr,
    /// CR LF, as some serial bridges turn LF into.
    CrLf,
}

impl LineEnd {
    /// The bytes of this line end.
    pub fn bytes(self) -> &'static [u8] {
        match self {
            LineEnd::Lf => b"\n",
            LineEnd::Cr => b"\r",
            LineEnd::CrLf => b"\r\n",
        }
    }
}

/// Everything that defines a simulated sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// The model to imitate. Default UBG-04LX-F01.
    pub model: Model,
    /// `SERI` of the `VV` reply. Default: the model's sample serial number.
    pub serial: Option<String>,
    /// Timer value at boot in milliseconds (below 2^24), e.g. just before the wrap. Default 0.
    pub timer_start_ms: u32,
    /// Boot speaking SCIP 1.1 (1-character statuses) until `SCIP2.0`. Default false.
    pub boot_scip11: bool,
    /// Boot in time-adjust mode (only `TM` accepted until `TM2`). Default false.
    pub boot_time_adjust: bool,
    /// Line end of every reply. Default LF.
    pub line_end: LineEnd,
    /// Keep every request line received, for [`crate::SimSensor::requests`]. Default false (a
    /// long-running simulator keeps nothing).
    pub log_requests: bool,
    /// Faults to inject. Default none.
    pub faults: Faults,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            model: Model::Ubg04lxF01,
            serial: None,
            timer_start_ms: 0,
            boot_scip11: false,
            boot_time_adjust: false,
            line_end: LineEnd::Lf,
            log_requests: false,
            faults: Faults::default(),
        }
    }
}

impl SimConfig {
    /// The default configuration for `model`.
    pub fn for_model(model: Model) -> Self {
        SimConfig {
            model,
            ..SimConfig::default()
        }
    }

    /// Checks every value against its domain.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::Config { what });
        let rate = self.faults.checksum_error_rate;
        if !(0.0..=1.0).contains(&rate) {
            return bad(format!("checksum error rate {rate} is not in 0..=1"));
        }
        if self.timer_start_ms >= TIMER_MODULUS {
            return bad(format!(
                "timer start {} ms does not fit the 24-bit timer (max {})",
                self.timer_start_ms,
                TIMER_MODULUS - 1
            ));
        }
        if self.faults.drop_after_scans == Some(0) {
            return bad("drop after 0 scans: give at least 1".to_string());
        }
        if self.boot_scip11 && self.boot_time_adjust {
            return bad(
                "a sensor cannot boot both in SCIP 1.1 and in time-adjust mode".to_string(),
            );
        }
        if let Some(serial) = &self.serial {
            if serial.is_empty() || !serial.bytes().all(|b| (0x20..0x7f).contains(&b)) {
                return bad(format!("serial number {serial:?} must be printable ASCII"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_bad_value() {
        assert!(SimConfig::default().validate().is_ok());
        let mut c = SimConfig::default();
        c.faults.checksum_error_rate = 1.5;
        assert!(c.validate().unwrap_err().to_string().contains("1.5"));
        let c = SimConfig {
            timer_start_ms: 1 << 24,
            ..SimConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("16777216"));
        let c = SimConfig {
            boot_scip11: true,
            boot_time_adjust: true,
            ..SimConfig::default()
        };
        assert!(c.validate().is_err());
        let c = SimConfig {
            serial: Some("H\n1".into()),
            ..SimConfig::default()
        };
        assert!(c.validate().is_err());
    }
}

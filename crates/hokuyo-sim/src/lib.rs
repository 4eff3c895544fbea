//! A simulated Hokuyo laser scanner: the device side of SCIP 2.0.
//!
//! [`SimSensor`] answers every SCIP 2.0 command of the URG-04LX, UBG-04LX-F01, UTM-30LX and
//! UST-10LX the way those sensors do (identity texts, parameters, status codes, streaming with
//! remaining counts, a 24-bit timer that wraps), with ranges from a pluggable [`RangeSource`]
//! and injectable [`Faults`]. It is sans-IO; [`TcpServer`] and [`PtyServer`] serve it in real
//! time over TCP or a pseudo-terminal. Replies use the driver's codec ([`scip::codec`]) and
//! requests its parser ([`scip::Request`]).
//!
//! ```
//! use hokuyo_sim::{SimConfig, SimSensor};
//! use std::time::Duration;
//! let mut sensor = SimSensor::new(SimConfig::default()).unwrap();
//! let mut out = Vec::new();
//! sensor.receive(Duration::ZERO, b"BM\n", &mut out);
//! assert_eq!(out, b"BM\n00P\n\n");
//! out.clear();
//! sensor.receive(Duration::ZERO, b"MD0044072500002\n", &mut out);
//! sensor.poll(Duration::from_millis(60), &mut out); // two 28 ms scans
//! assert_eq!(sensor.stats().scans_sent, 2);
//! ```
#![deny(missing_docs)]

mod config;
mod error;
mod profile;
mod pty;
mod reply;
mod scan;
mod sensor;
mod serve;
mod source;
mod tcp;
mod timer;
mod walker_source;

pub use config::{Faults, LineEnd, SimConfig};
pub use error::SimError;
pub use profile::{Profile, StatusState, TimeFormat, NO_RETURN_12BIT};
pub use pty::{serve_pty, PtyServer};
pub use reply::DATA_LINE_LEN;
pub use sensor::{Mode, SimSensor, SimStats};
pub use serve::{serve_connection, Ended, Shutdown, SimThread, POLL_INTERVAL};
pub use source::{intensity_for_range, RangeSource, StaticRoom};
pub use tcp::{serve_tcp, TcpServer};
pub use timer::{SensorTimer, TIMER_MODULUS};
pub use walker_source::WalkerSource;

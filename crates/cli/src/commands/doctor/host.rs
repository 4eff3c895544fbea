//! The checks of `ltgad doctor` on the walker's computer itself: permission to open the serial
//! device, the recording directory (writable, hours of free space), the live-view port and the
//! host clock.

use super::{bytes_per_scan, check, Check, Outcome};
use crate::reach;
use std::path::Path;
use std::time::SystemTime;

/// Permission to open a serial device, and the group to join when there is none.
pub fn permission_check(path: &str) -> Check {
    match std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
    {
        Ok(_) => check(
            "serial permission",
            Outcome::Pass,
            format!("{path} opens for reading and writing"),
            "",
        ),
        Err(e) => check(
            "serial permission",
            Outcome::Fail,
            reach::serial_hint(Path::new(path), &e),
            "install the udev rule (packaging/99-hokuyo.rules) and join the device's group",
        ),
    }
}

/// The recording directory: writable, and free space in hours at `mb_per_min`.
pub fn recording_check(dir: &Path, mb_per_min: Option<f64>) -> Check {
    let probe = dir.join(".ltgad-doctor");
    let written = std::fs::create_dir_all(dir).and_then(|()| std::fs::write(&probe, b"ok"));
    let _ = std::fs::remove_file(&probe);
    if let Err(e) = written {
        return check(
            "recording directory",
            Outcome::Fail,
            format!("{} is not writable: {e}", dir.display()),
            "create it and give it to the user running ltgad (the service's StateDirectory does)",
        );
    }
    let free = crate::retention::free_bytes(dir).unwrap_or(0);
    let rate = mb_per_min.unwrap_or(40.0 * 60.0 * bytes_per_scan(682) / 1e6);
    let hours = free as f64 / 1e6 / rate / 60.0;
    let detail = format!(
        "{} writable, {:.1} GB free: {hours:.0} h of recording at {rate:.1} MB/min",
        dir.display(),
        free as f64 / 1e9
    );
    if hours < 1.0 {
        check(
            "recording directory",
            Outcome::Warn,
            detail,
            "free space, or set recording.max_gb / min_free_gb",
        )
    } else {
        check("recording directory", Outcome::Pass, detail, "")
    }
}

/// The live-view port: free to listen on.
pub fn port_check(addr: &str) -> Check {
    match std::net::TcpListener::bind(addr) {
        Ok(_) => check(
            "live-view port",
            Outcome::Pass,
            format!("{addr} is free"),
            "",
        ),
        Err(e) => check(
            "live-view port",
            Outcome::Fail,
            format!("cannot listen on {addr}: {e}"),
            "stop what uses the port, or set live_view.foxglove to another address",
        ),
    }
}

/// The host clock: after the release of this build's dependencies (a clock at 1970 means no
/// real-time clock and no network time).
pub fn clock_check(now: SystemTime) -> Check {
    let secs = now
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    // 2025-01-01T00:00:00Z.
    if secs < 1_735_689_600 {
        check(
            "clock",
            Outcome::Fail,
            format!("the host clock says {secs} s since 1970, before 2025"),
            "set the time (timedatectl set-ntp true): recordings are named and stamped by it",
        )
    } else {
        check(
            "clock",
            Outcome::Pass,
            format!("host clock at {secs} s since 1970"),
            "",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clock_before_2025_fails() {
        assert_eq!(clock_check(SystemTime::UNIX_EPOCH).outcome, Outcome::Fail);
        assert_eq!(clock_check(SystemTime::now()).outcome, Outcome::Pass);
    }
}

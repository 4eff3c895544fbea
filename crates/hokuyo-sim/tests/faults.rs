//! Fault injection against the driver's recovery: bad sums, dropped links, stalls, SCIP 1.1
//! boot, time-adjust boot and the 24-bit timer wrap.

mod common;

use common::{pty_sim, serial, tcp, tcp_sim};
use hokuyo_sim::{Faults, Mode, SimConfig, TIMER_MODULUS};
use scip::{ConnectOptions, Device, Error, Event, Model, ScanEncoding, StreamSpec};
use scip::{Supervisor, SupervisorConfig};
use std::time::Duration;

fn with_faults(model: Model, faults: Faults) -> SimConfig {
    SimConfig {
        faults,
        ..SimConfig::for_model(model)
    }
}

#[test]
fn corrupted_checksum_lines_are_rejected_and_counted() {
    let faults = Faults {
        checksum_error_rate: 0.2,
        seed: 11,
        ..Faults::default()
    };
    let (addr, sim) = tcp_sim(with_faults(Model::Utm30lx, faults));
    let options = ConnectOptions {
        reply_timeout: Duration::from_millis(300),
        ..Default::default()
    };
    let mut device = Device::connect_with(tcp(addr).unwrap(), &options).unwrap();
    let spec = StreamSpec {
        count: 99,
        ..StreamSpec::full(device.parameters(), ScanEncoding::Range)
    };
    device.start_stream(spec).unwrap();
    let (mut good, mut bad) = (0u64, 0u64);
    loop {
        match device.next_scan() {
            Ok(scan) => {
                good += 1;
                assert_eq!(scan.ranges.len(), 1081);
                if scan.remaining == 0 {
                    break;
                }
            }
            Err(Error::Reply(_)) => bad += 1,
            // The last scan was the corrupted one: nothing more comes.
            Err(Error::Timeout { .. }) => break,
            Err(e) => panic!("unexpected {e}"),
        }
    }
    let driver = device.counters().snapshot();
    drop(device);
    let sim = sim.stop().unwrap().stats();
    assert_eq!(good + bad, 99);
    assert_eq!(sim.scans_sent, 99);
    assert_eq!(bad, sim.corrupted_scans);
    assert_eq!(driver.checksum_errors, sim.corrupted_scans);
    assert!(bad >= 5, "rate 0.2 over 99 scans gave only {bad} bad ones");
}

/// Runs a supervisor until it delivered `scans` scans; returns the event sequence in short form.
fn supervise<T, F>(supervisor: &mut Supervisor<T, F>, scans: usize) -> Vec<String>
where
    T: std::io::Read + std::io::Write,
    F: FnMut() -> std::io::Result<T>,
{
    let mut events: Vec<String> = Vec::new();
    let mut delivered = 0;
    let mut last_stamp = 0;
    while delivered < scans {
        let short = match supervisor.next_event() {
            Event::Connected { reconnected, .. } => format!("connected(re={reconnected})"),
            Event::Scan(scan) => {
                assert!(scan.sensor_time_ms >= last_stamp || delivered == 0);
                last_stamp = scan.sensor_time_ms;
                delivered += 1;
                "scan".to_string()
            }
            Event::Discontinuity(gap) => format!("gap(lost={})", gap.link_lost),
            Event::Retrying { attempt, .. } => format!("retry{attempt}"),
        };
        if events.last().is_none_or(|l| l != "scan" || short != "scan") {
            events.push(short);
        }
    }
    events
}

/// A supervisor that gives up on a silent link after `reply_timeout` and retries quickly.
fn quick_config(reply_timeout: Duration) -> SupervisorConfig {
    SupervisorConfig {
        reply_timeout,
        initial_backoff: Duration::from_millis(20),
        ..SupervisorConfig::default()
    }
}

#[test]
fn tcp_drop_after_n_scans_is_survived_with_a_discontinuity() {
    let faults = Faults {
        drop_after_scans: Some(5),
        ..Faults::default()
    };
    let (addr, sim) = tcp_sim(with_faults(Model::Ust10lx, faults));
    let mut supervisor = Supervisor::new(move || tcp(addr), quick_config(Duration::from_secs(1)));
    let events = supervise(&mut supervisor, 10);
    let first: Vec<&str> = events.iter().map(String::as_str).take(5).collect();
    assert_eq!(
        first,
        [
            "connected(re=false)",
            "scan",
            "gap(lost=true)",
            "connected(re=true)",
            "scan"
        ]
    );
    let stats = supervisor.stats();
    assert_eq!((stats.disconnects, stats.reconnects), (1, 1));
    drop(supervisor);
    let sim = sim.stop().unwrap().stats();
    assert_eq!(sim.drops, 1);
}

#[test]
fn pty_unplug_after_n_scans_is_survived_by_reopening_the_link() {
    let faults = Faults {
        drop_after_scans: Some(4),
        ..Faults::default()
    };
    let (_dir, link, sim) = pty_sim(with_faults(Model::Ubg04lxF01, faults));
    let path = link.clone();
    let mut supervisor =
        Supervisor::new(move || serial(&path), quick_config(Duration::from_secs(1)));
    let events = supervise(&mut supervisor, 8);
    assert_eq!(
        events[..3],
        ["connected(re=false)", "scan", "gap(lost=true)"]
    );
    assert!(
        events.contains(&"connected(re=true)".to_string()),
        "{events:?}"
    );
    assert_eq!(events.last().unwrap(), "scan");
    drop(supervisor);
    assert_eq!(sim.stop().unwrap().stats().drops, 1);
}

#[test]
fn stall_is_detected_and_streaming_resumes() {
    let faults = Faults {
        stall_after_scans: Some(3),
        stall_for: Duration::from_millis(1500),
        ..Faults::default()
    };
    let (addr, sim) = tcp_sim(with_faults(Model::Utm30lx, faults));
    let config = quick_config(Duration::from_millis(400));
    let mut supervisor = Supervisor::new(move || tcp(addr), config);
    let events = supervise(&mut supervisor, 6);
    assert_eq!(
        events[..3],
        ["connected(re=false)", "scan", "gap(lost=true)"]
    );
    assert_eq!(events.last().unwrap(), "scan");
    assert!(supervisor.stats().timeouts >= 1);
    drop(supervisor);
    assert_eq!(sim.stop().unwrap().stats().stalls, 1);
}

#[test]
fn scip11_boot_is_switched_to_scip20() {
    let config = SimConfig {
        boot_scip11: true,
        ..SimConfig::for_model(Model::Urg04lx)
    };
    let (_dir, link, sim) = pty_sim(config);
    let mut device = Device::connect(serial(&link).unwrap()).unwrap();
    assert_eq!(device.parameters().amax, 725);
    device.laser_on().unwrap();
    drop(device);
    let sensor = sim.stop().unwrap();
    assert_eq!(sensor.mode(), Mode::Scip20);
    assert!(sensor.laser_on());
}

#[test]
fn time_adjust_boot_is_recovered() {
    let config = SimConfig {
        boot_time_adjust: true,
        ..SimConfig::for_model(Model::Ust10lx)
    };
    let (addr, sim) = tcp_sim(config);
    let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
    assert_eq!(device.parameters().amax, 1080);
    let sync = device.sync_time(3).unwrap();
    assert_eq!(sync.samples, 3);
    device.laser_on().unwrap();
    assert!(device
        .single_scan(
            ScanEncoding::Range,
            scip::ScanRange {
                start: 540,
                end: 540,
                cluster: 0
            }
        )
        .is_ok());
    drop(device);
    let sensor = sim.stop().unwrap();
    assert_eq!(sensor.mode(), Mode::Scip20);
}

#[test]
fn timestamps_keep_increasing_across_the_24_bit_wrap() {
    let config = SimConfig {
        timer_start_ms: TIMER_MODULUS - 400,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (addr, sim) = tcp_sim(config);
    let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
    device
        .start_stream(StreamSpec::full(device.parameters(), ScanEncoding::Range))
        .unwrap();
    let mut stamps = Vec::new();
    while stamps
        .last()
        .is_none_or(|&(t, _)| t < u64::from(TIMER_MODULUS) + 200)
    {
        let scan = device.next_scan().unwrap();
        stamps.push((scan.sensor_time_ms, scan.timestamp));
        assert!(stamps.len() < 200, "timer never wrapped: {stamps:?}");
    }
    let times: Vec<u64> = stamps.iter().map(|s| s.0).collect();
    assert!(
        times.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] <= 26),
        "{times:?}"
    );
    assert!(
        stamps.iter().any(|s| s.1 < 1000),
        "raw 24-bit stamps wrapped to small values"
    );
    device.quit().unwrap();
    drop(device);
    sim.stop().unwrap();
}

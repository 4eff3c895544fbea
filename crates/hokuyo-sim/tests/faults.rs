//! Fault injection against one driver connection: bad sums (random and targeted), SCIP 1.1
//! boot, time-adjust boot and the 24-bit timer wrap.

mod common;

use common::{changing_scene, pty_serve, pty_sim, ranges_at, serial, tcp, tcp_sim, UTM_FULL};
use hokuyo_sim::{Faults, Mode, Profile, SimConfig, TIMER_MODULUS};
use scip::{ConnectOptions, Device, Error, Model, ReplyError, ScanEncoding, StreamSpec};
use std::time::Duration;

fn with_faults(model: Model, faults: Faults) -> SimConfig {
    SimConfig {
        faults,
        ..SimConfig::for_model(model)
    }
}

#[test]
fn random_corrupted_lines_are_rejected_and_counted() {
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

#[test]
fn targeted_corrupted_lines_are_reported_by_line_number() {
    let faults = Faults {
        corrupt_data_of: vec![1],
        corrupt_time_stamp_of: vec![3],
        ..Faults::default()
    };
    let sensor = changing_scene(with_faults(Model::Utm30lx, faults));
    let (_dir, link, sim) = pty_serve(sensor);
    let mut dev = Device::connect(serial(&link).unwrap()).unwrap();
    dev.start_stream(StreamSpec {
        encoding: ScanEncoding::Range,
        range: UTM_FULL,
        skip: 0,
        count: 0,
    })
    .unwrap();
    let mut got = Vec::new();
    for _ in 0..5 {
        match dev.next_scan() {
            Ok(scan) => {
                assert_eq!(scan.ranges, ranges_at(scan.sensor_time_ms, UTM_FULL));
                got.push(Ok(scan.sensor_time_ms));
            }
            Err(Error::Reply(ReplyError::Checksum { line, .. })) => got.push(Err(line)),
            Err(e) => panic!("unexpected {e}"),
        }
    }
    // Scan 1's first data line (line 3) and scan 3's time stamp (line 2); 25 ms apart.
    let t0 = got[0].unwrap();
    assert_eq!(
        got,
        [Ok(t0), Err(3), Ok(t0 + 50), Err(2), Ok(t0 + 100)],
        "{got:?}"
    );
    let stats = dev.counters().snapshot();
    assert_eq!((stats.checksum_errors, stats.scans), (2, 3));
    drop(dev);
    assert_eq!(sim.stop().unwrap().stats().corrupted_scans, 2);
}

#[test]
fn scip11_boot_is_switched_to_scip20() {
    let config = SimConfig {
        boot_scip11: true,
        log_requests: true,
        ..SimConfig::for_model(Model::Urg04lx)
    };
    let (_dir, link, sim) = pty_sim(config);
    let mut device = Device::connect(serial(&link).unwrap()).unwrap();
    assert_eq!(device.parameters(), &Profile::of(Model::Urg04lx).parameters);
    // Then it streams: 2-character ranges, 100 ms apart.
    let spec = StreamSpec {
        count: 2,
        ..StreamSpec::full(&device.parameters().clone(), ScanEncoding::Short)
    };
    device.start_stream(spec).unwrap();
    let first = device.next_scan().unwrap().sensor_time_ms;
    let scan = device.next_scan().unwrap();
    assert_eq!(scan.ranges.len(), 682);
    assert!((99..=101).contains(&(scan.sensor_time_ms - first)));
    device.laser_on().unwrap();
    drop(device);
    let sensor = sim.stop().unwrap();
    assert_eq!(sensor.mode(), Mode::Scip20);
    assert!(sensor.laser_on());
    assert_eq!(sensor.requests()[..4], ["", "QT", "SCIP2.0", "QT"]);
}

#[test]
fn time_adjust_boot_is_left_at_connect_and_time_syncs() {
    let config = SimConfig {
        boot_time_adjust: true,
        timer_start_ms: 5_000_000,
        log_requests: true,
        ..SimConfig::for_model(Model::Ust10lx)
    };
    let before = scip::time::unix_now_ns() as i64;
    let (addr, sim) = tcp_sim(config);
    let options = ConnectOptions {
        reply_timeout: Duration::from_millis(500),
        ..ConnectOptions::default()
    };
    let mut device = Device::connect_with(tcp(addr).unwrap(), &options).unwrap();
    let connected = scip::time::unix_now_ns() as i64;
    assert_eq!(device.parameters(), &Profile::of(Model::Ust10lx).parameters);
    let sync = device.sync_time(9).unwrap();
    assert_eq!(sync.samples, 9);
    // The sensor clock is (host time - its boot) + 5e6 ms, its boot lying in
    // [before, connected]; the estimate may err by half a round trip plus the 1 ms resolution.
    let slack = sync.round_trip_ns as i64 + 1_000_000;
    let (lo, hi) = (
        5_000_000_000_000 - connected - slack,
        5_000_000_000_000 - before + slack,
    );
    assert!(
        (lo..=hi).contains(&sync.offset_ns),
        "{lo} <= {} <= {hi}",
        sync.offset_ns
    );
    assert_eq!(device.time_sync(), Some(sync));
    device.laser_on().unwrap();
    let one = scip::ScanRange {
        start: 540,
        end: 540,
        cluster: 0,
    };
    assert!(device.single_scan(ScanEncoding::Range, one).is_ok());
    drop(device);
    let sensor = sim.stop().unwrap();
    assert_eq!(sensor.mode(), Mode::Scip20);
    let requests = sensor.requests();
    assert_eq!(requests[..4], ["", "QT", "TM2", "QT"]);
    let tm = requests.iter().position(|r| r == "TM0").expect("TM0 sent");
    assert_eq!(requests[tm - 2..tm], ["II", "QT"]);
    assert!(
        requests[tm + 1..tm + 10].iter().all(|r| r == "TM1"),
        "{requests:?}"
    );
    assert_eq!(requests[tm + 10], "TM2");
}

#[test]
fn timestamps_unwrap_across_the_24_bit_wrap() {
    let config = SimConfig {
        timer_start_ms: TIMER_MODULUS - 400,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (addr, sim) = tcp_sim(config);
    let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
    device
        .start_stream(StreamSpec::full(device.parameters(), ScanEncoding::Short))
        .unwrap();
    let modulus = u64::from(TIMER_MODULUS);
    let mut stamps = Vec::new();
    while stamps.last().is_none_or(|&(t, _)| t < modulus + 200) {
        let scan = device.next_scan().unwrap();
        assert_eq!(u64::from(scan.timestamp), scan.sensor_time_ms % modulus);
        stamps.push((scan.sensor_time_ms, scan.timestamp));
        assert!(stamps.len() < 200, "timer never wrapped: {stamps:?}");
    }
    let times: Vec<u64> = stamps.iter().map(|s| s.0).collect();
    // 2400 rpm: exactly 25 ms apart on the unwrapped clock, from before the wrap to after it.
    assert!(times.windows(2).all(|w| w[1] - w[0] == 25), "{times:?}");
    assert!(times[0] < modulus, "{times:?}");
    assert!(
        stamps.iter().any(|s| s.1 < 1000),
        "raw 24-bit stamps wrapped to small values"
    );
    device.quit().unwrap();
    drop(device);
    sim.stop().unwrap();
}

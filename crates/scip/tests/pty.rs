//! The device over a real pseudo-terminal against the scripted sensor.

mod common;

use common::{intensity_of, pty_sensor, range_of, Script};
use scip::{ConnectOptions, Device, Error, Model, ReplyError, ScanEncoding, ScanRange, StreamSpec};
use std::time::Duration;

fn ranges(n: usize, count: usize) -> Vec<u32> {
    (0..count).map(|i| range_of(n, i)).collect()
}

#[test]
fn handshake_single_scan_and_finite_stream() {
    let (port, log) = pty_sensor(Script::default());
    let mut dev = Device::connect(port).unwrap();
    let mut want = Model::Ubg04lxF01.parameters();
    want.model = "UBG-04LX-F01".into();
    assert_eq!(dev.parameters(), &want);
    assert_eq!(dev.version().protocol, "SCIP 2.0");
    assert_eq!(
        dev.info().unwrap().get("VEND"),
        Some("Hokuyo Automatic Co.,Ltd.")
    );

    let range = ScanRange {
        start: 44,
        end: 725,
        cluster: 0,
    };
    let scan = dev.single_scan(ScanEncoding::Range, range).unwrap();
    assert_eq!(scan.ranges, ranges(0, 682));
    assert_eq!((scan.timestamp, scan.sensor_time_ms), (1000, 1000));
    assert!(scan.host_time_ns > 1_600_000_000_000_000_000);

    let spec = StreamSpec {
        encoding: ScanEncoding::RangeIntensity,
        range,
        skip: 0,
        count: 3,
    };
    dev.start_stream(spec).unwrap();
    for (k, remaining) in [2u8, 1, 0].into_iter().enumerate() {
        let scan = dev.next_scan().unwrap();
        assert_eq!(scan.remaining, remaining);
        assert_eq!(scan.ranges, ranges(k + 1, 682));
        let want: Vec<u32> = (0..682).map(|i| intensity_of(k + 1, i)).collect();
        assert_eq!(scan.intensities, want);
        assert_eq!(scan.sensor_time_ms, 1000 + 28 * (k as u64 + 1));
    }
    assert!(matches!(dev.next_scan(), Err(Error::NotStreaming)));
    let stats = dev.counters().snapshot();
    assert_eq!(
        (stats.scans, stats.checksum_errors, stats.discarded_blocks),
        (4, 0, 0)
    );
    let requests = log.lock().unwrap().requests.clone();
    assert_eq!(
        requests,
        [
            "",
            "QT",
            "PP",
            "VV",
            "II",
            "BM",
            "GD0044072500",
            "ME0044072500003"
        ]
        .map(String::from)
    );
}

#[test]
fn quit_discards_scans_in_flight() {
    let script = Script {
        in_flight_on_quit: 3,
        ..Script::default()
    };
    let (port, _log) = pty_sensor(script);
    let mut dev = Device::connect(port).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Range);
    dev.start_stream(spec).unwrap();
    let first = dev.next_scan().unwrap().ranges.clone();
    assert_eq!(first, ranges(0, 682));
    dev.quit().unwrap();
    assert!(dev.counters().snapshot().discarded_blocks >= 3);
    assert!(dev.stream().is_none());
}

#[test]
fn corrupted_lines_are_rejected_and_counted() {
    let script = Script {
        corrupt_data: vec![1],
        corrupt_stamp: vec![3],
        ..Script::default()
    };
    let (port, _log) = pty_sensor(script);
    let mut dev = Device::connect(port).unwrap();
    let range = ScanRange {
        start: 0,
        end: 1080,
        cluster: 0,
    };
    dev.start_stream(StreamSpec {
        encoding: ScanEncoding::Range,
        range,
        skip: 0,
        count: 0,
    })
    .unwrap();
    let mut got = Vec::new();
    for _ in 0..5 {
        match dev.next_scan() {
            Ok(scan) => {
                assert_eq!(
                    scan.ranges,
                    ranges(scan.sensor_time_ms as usize / 28 - 35, 1081)
                );
                got.push(Ok(scan.timestamp));
            }
            Err(Error::Reply(ReplyError::Checksum { line, .. })) => got.push(Err(line)),
            Err(e) => panic!("unexpected {e}"),
        }
    }
    assert_eq!(got, [Ok(1000), Err(3), Ok(1056), Err(2), Ok(1112)]);
    let stats = dev.counters().snapshot();
    assert_eq!((stats.checksum_errors, stats.scans), (2, 3));
}

#[test]
fn scip11_boot_is_switched_to_scip2() {
    let (port, log) = pty_sensor(Script {
        scip11: true,
        ..Script::default()
    });
    let dev = Device::connect(port).unwrap();
    assert_eq!(dev.parameters().amax, 725);
    let requests = log.lock().unwrap().requests.clone();
    assert_eq!(requests[..4], ["", "QT", "SCIP2.0", "QT"].map(String::from));
}

#[test]
fn time_adjust_mode_is_left_at_connect_and_time_syncs() {
    let script = Script {
        time_adjust: true,
        tm_offset_ms: 5_000_000,
        ..Script::default()
    };
    let before = scip::time::unix_now_ns() as i64;
    let (port, log) = pty_sensor(script);
    let options = ConnectOptions {
        reply_timeout: Duration::from_millis(500),
        ..ConnectOptions::default()
    };
    let mut dev = Device::connect_with(port, &options).unwrap();
    let connected = scip::time::unix_now_ns() as i64;
    assert_eq!(dev.parameters().ares, 1024);
    let sync = dev.sync_time(9).unwrap();
    assert_eq!(sync.samples, 9);
    // The script's clock is (host time - its start) + 5e6 ms, its start lying in [before, connected];
    // the estimate may err by half a round trip plus the 1 ms resolution.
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
    assert_eq!(dev.time_sync(), Some(sync));
    let requests = log.lock().unwrap().requests.clone();
    assert_eq!(requests[..4], ["", "QT", "TM2", "QT"].map(String::from));
    let tail: Vec<&str> = requests[requests.len() - 13..]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(tail[..3], ["II", "QT", "TM0"]);
    assert!(tail[3..12].iter().all(|r| *r == "TM1"), "{tail:?}");
    assert_eq!(tail[12], "TM2");
}

#[test]
fn time_stamps_unwrap_across_the_24_bit_wrap() {
    let script = Script {
        first_stamp: 16_777_216 - 60,
        stamp_step: 25,
        ..Script::default()
    };
    let (port, _log) = pty_sensor(script);
    let mut dev = Device::connect(port).unwrap();
    let range = ScanRange {
        start: 0,
        end: 10,
        cluster: 1,
    };
    dev.start_stream(StreamSpec {
        encoding: ScanEncoding::Short,
        range,
        skip: 0,
        count: 5,
    })
    .unwrap();
    let mut times = Vec::new();
    for _ in 0..5 {
        let scan = dev.next_scan().unwrap();
        times.push((scan.timestamp, scan.sensor_time_ms));
    }
    let base = 16_777_216 - 60;
    let want: Vec<(u32, u64)> = (0..5)
        .map(|k| (((base + 25 * k) % (1 << 24)) as u32, base + 25 * k))
        .collect();
    assert_eq!(times, want);
}

#[test]
fn a_vanished_peer_is_a_dead_link_not_a_hang() {
    let (port, _log) = pty_sensor(Script {
        hang_up_after: Some(2),
        ..Script::default()
    });
    let mut dev = Device::connect(port).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Range);
    dev.start_stream(spec).unwrap();
    dev.next_scan().unwrap();
    dev.next_scan().unwrap();
    let err = dev.next_scan().unwrap_err();
    assert!(!err.link_is_alive(), "{err}");
    assert!(
        matches!(
            err,
            Error::Io(_) | Error::Disconnected | Error::Timeout { .. }
        ),
        "{err}"
    );
}

#[test]
fn a_stream_that_ignores_quit_times_out_instead_of_holding_the_driver() {
    let script = Script {
        ignore_while_streaming: vec!["QT"],
        ..Script::default()
    };
    let (port, _log) = pty_sensor(script);
    let options = ConnectOptions {
        reply_timeout: Duration::from_millis(200),
        ..ConnectOptions::default()
    };
    let mut dev = Device::connect_with(port, &options).unwrap();
    dev.start_stream(StreamSpec::full(
        &dev.parameters().clone(),
        ScanEncoding::Range,
    ))
    .unwrap();
    // Scans keep coming every few ms, yet the QT exchange ends at its deadline.
    let err = dev.quit().unwrap_err();
    assert!(
        matches!(&err, Error::Timeout { waiting_for, .. } if waiting_for == "QT"),
        "{err}"
    );
    assert!(dev.counters().snapshot().discarded_blocks > 5);
}

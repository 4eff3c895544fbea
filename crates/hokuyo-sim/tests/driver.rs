//! The `scip` driver against the simulator over real loopback TCP and real pseudo-terminals:
//! every model, the handshake's requests, line ends, and ending a stream.

mod common;

use common::{changing_scene, expected_ranges, pty_serve, pty_sim, ranges_at, serial, tcp};
use common::{tcp_serve, tcp_sim, UTM_FULL};
use hokuyo_sim::{intensity_for_range, Faults, LineEnd, Profile, SimConfig};
use scip::{ConnectOptions, Device, Error, Model, ScanEncoding, ScanRange, StreamSpec};
use std::time::Duration;

#[test]
fn every_model_over_tcp_reports_its_identity_the_room_and_syncs() {
    for model in Model::ALL {
        let (addr, sim) = tcp_sim(SimConfig::for_model(model));
        let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
        let profile = Profile::of(model);
        assert_eq!(device.parameters(), &profile.parameters, "{model:?}");
        assert_eq!(device.version().serial, profile.serial);
        assert_eq!(device.version().firmware, profile.firmware);
        assert_eq!(device.version().protocol, "SCIP 2.0");
        let info = device.info().expect("II answered");
        assert_eq!(info.get("MODL"), Some(profile.parameters.model.as_str()));
        assert_eq!(info.get("LASR"), Some("OFF"));

        let p = profile.parameters.clone();
        let full = ScanRange {
            start: p.amin as u16,
            end: p.amax as u16,
            cluster: 0,
        };
        let scan = device.single_scan(ScanEncoding::Range, full).unwrap();
        assert_eq!(scan.ranges, expected_ranges(model), "{model:?}");

        // URG/UBG-class sensors have no intensities (`ME` is an undefined command there).
        let encoding = if profile.intensity {
            ScanEncoding::RangeIntensity
        } else {
            ScanEncoding::Range
        };
        let spec = StreamSpec {
            count: 5,
            ..StreamSpec::full(&p, encoding)
        };
        device.start_stream(spec).unwrap();
        let mut stamps = Vec::new();
        for left in (0..5).rev() {
            let scan = device.next_scan().unwrap();
            assert_eq!(scan.remaining, left);
            assert_eq!(scan.ranges, expected_ranges(model), "{model:?}");
            if profile.intensity {
                let want: Vec<u32> = scan
                    .ranges
                    .iter()
                    .map(|&r| intensity_for_range(r))
                    .collect();
                assert_eq!(scan.intensities, want, "{model:?}");
            } else {
                assert!(scan.intensities.is_empty());
            }
            stamps.push(scan.sensor_time_ms);
        }
        // Consecutive scans are one scan period apart on the sensor clock (±1 ms rounding).
        let period = p.scan_period_ms();
        for pair in stamps.windows(2) {
            let gap = (pair[1] - pair[0]) as f64;
            assert!((gap - period).abs() <= 1.0, "{model:?}: {stamps:?}");
        }
        assert!(device.stream().is_none());
        let sync = device.sync_time(5).unwrap();
        assert_eq!(sync.samples, 5);
        assert_eq!(device.counters().snapshot().checksum_errors, 0);
        drop(device);
        let stats = sim.stop().unwrap().stats();
        assert_eq!(stats.scans_sent, 5);
        assert_eq!(stats.error_replies, 0, "{model:?}");
    }
}

#[test]
fn pseudo_terminal_handshake_single_scan_and_finite_stream() {
    let config = SimConfig {
        log_requests: true,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (_dir, link, sim) = pty_serve(changing_scene(config));
    let mut dev = Device::connect(serial(&link).unwrap()).unwrap();
    let profile = Profile::of(Model::Utm30lx);
    assert_eq!(dev.parameters(), &profile.parameters);
    assert_eq!(dev.version().protocol, "SCIP 2.0");
    assert_eq!(dev.version().vendor, "Hokuyo Automatic Co.,Ltd.");
    assert_eq!(dev.info().unwrap().get("LASR"), Some("OFF"));

    let scan = dev.single_scan(ScanEncoding::Range, UTM_FULL).unwrap();
    assert_eq!(scan.ranges, ranges_at(scan.sensor_time_ms, UTM_FULL));
    assert_eq!(u64::from(scan.timestamp), scan.sensor_time_ms);
    assert!(scan.host_time_ns > 1_600_000_000_000_000_000);
    let single = scan.sensor_time_ms;

    let spec = StreamSpec {
        encoding: ScanEncoding::RangeIntensity,
        range: UTM_FULL,
        skip: 0,
        count: 3,
    };
    dev.start_stream(spec).unwrap();
    let mut stamps = Vec::new();
    for remaining in [2u8, 1, 0] {
        let scan = dev.next_scan().unwrap();
        assert_eq!(scan.remaining, remaining);
        assert_eq!(scan.ranges, ranges_at(scan.sensor_time_ms, UTM_FULL));
        let want: Vec<u32> = scan
            .ranges
            .iter()
            .map(|&r| intensity_for_range(r))
            .collect();
        assert_eq!(scan.intensities, want);
        stamps.push(scan.sensor_time_ms);
    }
    // 2400 rpm: exactly 25 ms apart, after the single scan.
    assert!(stamps[0] > single, "{single} {stamps:?}");
    assert_eq!([stamps[1] - stamps[0], stamps[2] - stamps[1]], [25, 25]);
    assert!(matches!(dev.next_scan(), Err(Error::NotStreaming)));
    let stats = dev.counters().snapshot();
    assert_eq!(
        (stats.scans, stats.checksum_errors, stats.discarded_blocks),
        (4, 0, 0)
    );
    drop(dev);
    let sensor = sim.stop().unwrap();
    assert_eq!(
        sensor.requests(),
        [
            "",
            "QT",
            "PP",
            "VV",
            "II",
            "BM",
            "GD0000108000",
            "ME0000108000003"
        ]
    );
}

#[test]
fn pseudo_terminal_stream_and_time_sync() {
    let (_dir, link, sim) = pty_sim(SimConfig::default());
    let mut device = Device::connect(serial(&link).unwrap()).unwrap();
    assert_eq!(
        device.parameters(),
        &Profile::of(Model::Ubg04lxF01).parameters
    );
    let spec = StreamSpec::full(device.parameters(), ScanEncoding::Range);
    device.start_stream(spec).unwrap();
    let mut last = None;
    for _ in 0..10 {
        let scan = device.next_scan().unwrap();
        assert_eq!(scan.ranges, expected_ranges(Model::Ubg04lxF01));
        if let Some(prev) = last {
            assert!(scan.sensor_time_ms > prev);
        }
        last = Some(scan.sensor_time_ms);
    }
    let sync = device.sync_time(5).unwrap();
    assert_eq!(sync.samples, 5);
    // The sensor clock started with the simulator: mapped to host time, the last scan's stamp
    // must land near when it was received (within a second, whatever the machine's load).
    device.start_stream(spec).unwrap();
    let scan = device.next_scan().unwrap();
    let mapped = sync.host_time_ns(scan.sensor_time_ms);
    assert!(
        mapped.abs_diff(scan.host_time_ns) < 1_000_000_000,
        "{mapped} vs {}",
        scan.host_time_ns
    );
    device.quit().unwrap();
    drop(device);
    let sensor = sim.stop().unwrap();
    assert!(sensor.stats().scans_sent >= 11);
    assert!(!link.exists(), "the link is removed when the server stops");
}

#[test]
fn cr_and_crlf_line_ends_over_tcp() {
    for line_end in [LineEnd::Cr, LineEnd::CrLf] {
        let config = SimConfig {
            line_end,
            ..SimConfig::for_model(Model::Ust10lx)
        };
        let (addr, sim) = tcp_serve(changing_scene(config));
        let mut dev = Device::connect(tcp(addr).unwrap()).unwrap();
        assert_eq!(dev.parameters().dmax, 30_000);
        let scan = dev.single_scan(ScanEncoding::Range, UTM_FULL).unwrap();
        assert_eq!(
            scan.ranges,
            ranges_at(scan.sensor_time_ms, UTM_FULL),
            "{line_end:?}"
        );
        assert_eq!(dev.counters().snapshot().checksum_errors, 0);
        drop(dev);
        sim.stop().unwrap();
    }
}

#[test]
fn quit_discards_scans_in_flight() {
    let config = SimConfig {
        faults: Faults {
            blocks_in_flight_at_quit: 3,
            ..Faults::default()
        },
        ..SimConfig::default()
    };
    let (_dir, link, sim) = pty_serve(changing_scene(config));
    let mut dev = Device::connect(serial(&link).unwrap()).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Range);
    dev.start_stream(spec).unwrap();
    let scan = dev.next_scan().unwrap();
    assert_eq!(scan.ranges, ranges_at(scan.sensor_time_ms, spec.range));
    dev.quit().unwrap();
    assert!(dev.stream().is_none());
    let stats = dev.counters().snapshot();
    drop(dev);
    let sent = sim.stop().unwrap().stats().scans_sent;
    assert!(stats.discarded_blocks >= 3, "{stats:?}");
    // Every block sent was delivered or discarded.
    assert_eq!(stats.scans + stats.discarded_blocks, sent, "{stats:?}");
}

#[test]
fn a_stream_that_ignores_quit_times_out_instead_of_holding_the_driver() {
    let config = SimConfig {
        faults: Faults {
            ignored_while_streaming: vec!["QT".into()],
            ..Faults::default()
        },
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (_dir, link, sim) = pty_sim(config);
    let options = ConnectOptions {
        reply_timeout: Duration::from_millis(300),
        ..ConnectOptions::default()
    };
    let mut dev = Device::connect_with(serial(&link).unwrap(), &options).unwrap();
    dev.start_stream(StreamSpec::full(
        &dev.parameters().clone(),
        ScanEncoding::Range,
    ))
    .unwrap();
    // Scans keep coming every 25 ms, yet the QT exchange ends at its deadline.
    let err = dev.quit().unwrap_err();
    assert!(
        matches!(&err, Error::Timeout { waiting_for, .. } if waiting_for == "QT"),
        "{err}"
    );
    assert!(dev.counters().snapshot().discarded_blocks > 5);
    drop(dev);
    assert_eq!(sim.stop().unwrap().stats().ignored_requests, 1);
}

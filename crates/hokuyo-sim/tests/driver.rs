//! The `scip` driver against the simulator over real loopback TCP and real pseudo-terminals.

mod common;

use common::{pty_sim, serial, tcp, tcp_sim};
use hokuyo_sim::{Profile, RangeSource, SimConfig, StaticRoom};
use scip::{Device, Model, ScanEncoding, ScanRange, StreamSpec};

/// What the simulator should report for every step of `model` looking at the default room.
fn expected_ranges(model: Model) -> Vec<u32> {
    let profile = Profile::of(model);
    let p = &profile.parameters;
    let geometry = geom::ScanGeometry::from(p);
    let mut raw = vec![0; p.amax as usize + 1];
    StaticRoom::default().ranges(0, p, &mut raw);
    raw[p.amin as usize..]
        .iter()
        .map(|&r| {
            if geometry.is_valid_range(r) {
                r
            } else {
                profile.no_return
            }
        })
        .collect()
}

#[test]
fn every_model_over_tcp_reports_its_identity_and_the_room() {
    for model in Model::ALL {
        let (addr, sim) = tcp_sim(SimConfig::for_model(model));
        let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
        let profile = Profile::of(model);
        assert_eq!(device.parameters(), &profile.parameters, "{model:?}");
        assert_eq!(device.version().serial, profile.serial);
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

        let spec = StreamSpec {
            count: 5,
            ..StreamSpec::full(&p, ScanEncoding::Range)
        };
        device.start_stream(spec).unwrap();
        let mut stamps = Vec::new();
        for left in (0..5).rev() {
            let scan = device.next_scan().unwrap();
            assert_eq!(scan.remaining, left);
            assert_eq!(scan.ranges.len(), p.step_count());
            stamps.push(scan.sensor_time_ms);
        }
        // Consecutive scans are one scan period apart on the sensor clock (±1 ms rounding).
        let period = p.scan_period_ms();
        for pair in stamps.windows(2) {
            let gap = (pair[1] - pair[0]) as f64;
            assert!((gap - period).abs() <= 1.0, "{model:?}: {stamps:?}");
        }
        assert!(device.stream().is_none());
        drop(device);
        let stats = sim.stop().unwrap().stats();
        assert_eq!(stats.scans_sent, 5);
        assert_eq!(stats.error_replies, 0, "{model:?}");
    }
}

#[test]
fn intensities_over_tcp() {
    let (addr, sim) = tcp_sim(SimConfig::for_model(Model::Ust10lx));
    let mut device = Device::connect(tcp(addr).unwrap()).unwrap();
    let spec = StreamSpec::full(device.parameters(), ScanEncoding::RangeIntensity);
    device.start_stream(spec).unwrap();
    let scan = device.next_scan().unwrap();
    let want: Vec<u32> = expected_ranges(Model::Ust10lx)
        .iter()
        .map(|&r| hokuyo_sim::intensity_for_range(r))
        .collect();
    assert_eq!(scan.ranges.len(), 1081);
    assert_eq!(scan.intensities, want);
    device.quit().unwrap();
    sim.stop().unwrap();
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

//! The driver against the project's simulated sensor (`ltgad-hokuyo-sim`) over real TCP: every
//! model, boot states, and a supervisor riding through injected faults.

use hokuyo_sim::{Faults, SimConfig, SimSensor, SimThread, TcpServer};
use scip::transport::connect_tcp;
use scip::{
    Device, Event, Model, Parameters, ScanEncoding, ScanRange, StreamSpec, Supervisor,
    SupervisorConfig,
};
use std::time::Duration;

fn serve(config: SimConfig) -> (u16, SimThread) {
    let server = TcpServer::bind("127.0.0.1:0").unwrap();
    let port = server.local_addr().port();
    (port, server.spawn(SimSensor::new(config).unwrap()))
}

fn open(port: u16) -> std::io::Result<std::net::TcpStream> {
    connect_tcp("127.0.0.1", port, Duration::from_millis(200))
}

#[test]
fn every_model_connects_scans_streams_and_syncs() {
    for model in Model::ALL {
        let (port, sim) = serve(SimConfig::for_model(model));
        let mut dev = Device::connect(open(port).unwrap()).unwrap();
        let want = model.parameters();
        let got = dev.parameters().clone();
        assert!(
            got.model.starts_with(model.name()),
            "{model:?}: {}",
            got.model
        );
        assert_eq!(
            Parameters {
                model: want.model.clone(),
                ..got
            },
            want,
            "{model:?}"
        );
        assert!(!dev.version().firmware.is_empty(), "{model:?}");

        let range = ScanRange {
            start: want.amin as u16,
            end: want.amax as u16,
            cluster: 1,
        };
        let scan = dev.single_scan(ScanEncoding::Range, range).unwrap();
        assert_eq!(scan.ranges.len(), want.step_count(), "{model:?}");

        // URG/UBG-class sensors have no intensities (`ME` is an undefined command there).
        let encoding = match model {
            Model::Urg04lx | Model::Ubg04lxF01 => ScanEncoding::Range,
            Model::Utm30lx | Model::Ust10lx => ScanEncoding::RangeIntensity,
        };
        let spec = StreamSpec {
            encoding,
            range,
            skip: 0,
            count: 3,
        };
        dev.start_stream(spec).unwrap();
        let mut last = None;
        for remaining in [2, 1, 0] {
            let scan = dev.next_scan().unwrap();
            let intensities = if encoding.has_intensity() {
                want.step_count()
            } else {
                0
            };
            assert_eq!(
                (scan.remaining, scan.intensities.len()),
                (remaining, intensities)
            );
            if let Some(prev) = last {
                assert!(scan.sensor_time_ms > prev, "{model:?}: time went back");
            }
            last = Some(scan.sensor_time_ms);
        }
        let sync = dev.sync_time(5).unwrap();
        assert_eq!(sync.samples, 5);
        assert_eq!(dev.counters().snapshot().checksum_errors, 0);
        drop(dev);
        sim.stop().unwrap();
    }
}

#[test]
fn boot_states_and_timer_wrap() {
    let config = SimConfig {
        boot_scip11: true,
        // The wrap comes 350 ms after boot, a few scans after the handshake.
        timer_start_ms: (1 << 24) - 350,
        ..SimConfig::for_model(Model::Urg04lx)
    };
    let (port, sim) = serve(config);
    let mut dev = Device::connect(open(port).unwrap()).unwrap();
    let spec = StreamSpec::full(&dev.parameters().clone(), ScanEncoding::Short);
    dev.start_stream(spec).unwrap();
    let mut times = Vec::new();
    for _ in 0..6 {
        times.push(dev.next_scan().unwrap().sensor_time_ms);
    }
    // 100 ms scans from just before the wrap: unwrapped times keep growing by one period.
    assert!(
        times
            .windows(2)
            .all(|w| (95..=105).contains(&(w[1] - w[0]))),
        "{times:?}"
    );
    assert!(times[0] < 1 << 24 && times[5] >= 1 << 24, "{times:?}");
    drop(dev);
    sim.stop().unwrap();

    let (port, sim) = serve(SimConfig {
        boot_time_adjust: true,
        ..SimConfig::default()
    });
    let dev = Device::connect(open(port).unwrap()).unwrap();
    assert_eq!(
        dev.parameters().scan_rpm,
        Model::Ubg04lxF01.parameters().scan_rpm
    );
    drop(dev);
    sim.stop().unwrap();
}

#[test]
fn supervisor_rides_through_corruption_and_drops() {
    let faults = Faults {
        checksum_error_rate: 0.2,
        seed: 7,
        drop_after_scans: Some(15),
        drop_repeatedly: true,
        ..Faults::default()
    };
    let (port, sim) = serve(SimConfig {
        faults,
        ..SimConfig::for_model(Model::Ust10lx)
    });
    let config = SupervisorConfig {
        reply_timeout: Duration::from_millis(500),
        ..SupervisorConfig::default()
    };
    let mut sup = Supervisor::new(|| open(port), config);
    let (mut scans, mut gaps, mut connects) = (0, 0, 0);
    let mut last_time: Option<u64> = None;
    while scans < 60 {
        match sup.next_event() {
            Event::Scan(scan) => {
                assert_eq!(scan.ranges.len(), 1081);
                if let Some(prev) = last_time {
                    assert!(scan.sensor_time_ms > prev);
                }
                last_time = Some(scan.sensor_time_ms);
                scans += 1;
            }
            Event::Discontinuity(gap) => {
                gaps += 1;
                if gap.link_lost {
                    last_time = None;
                }
            }
            Event::Connected { reconnected, .. } => {
                assert_eq!(reconnected, connects > 0);
                connects += 1;
            }
            Event::Retrying { error, .. } => panic!("simulator refused a connection: {error}"),
        }
    }
    let stats = sup.stats();
    drop(sup);
    let sim_stats = sim.stop().unwrap().stats();
    assert!(connects >= 4, "{stats:?}");
    assert_eq!(stats.reconnects, connects - 1);
    assert!(
        stats.checksum_errors > 0 && stats.checksum_errors <= sim_stats.corrupted_scans,
        "{stats:?} {sim_stats:?}"
    );
    assert_eq!(gaps, stats.discontinuities);
    assert_eq!(stats.scans, 60);
}

//! Tests against a real sensor, ignored unless asked for: set `LTGAD_SENSOR` to an endpoint
//! (`/dev/ttyACM0`, `/dev/ttyUSB0@19200`, `tcp://192.168.0.10`) and run
//! `cargo test -p ltgad-scip --test hardware -- --ignored`. See TESTING.md.

use scip::{Device, Endpoint, ScanEncoding, StreamSpec};
use std::time::Duration;

fn sensor() -> Device<scip::Transport> {
    let endpoint: Endpoint = std::env::var("LTGAD_SENSOR")
        .expect(
            "set LTGAD_SENSOR to the sensor's endpoint, e.g. /dev/ttyACM0 or tcp://192.168.0.10",
        )
        .parse()
        .expect("LTGAD_SENSOR is not an endpoint");
    let io = endpoint
        .open(Duration::from_millis(100))
        .expect("open the sensor");
    Device::connect(io).expect("handshake")
}

#[test]
#[ignore = "needs a sensor named by LTGAD_SENSOR"]
fn real_sensor_streams_and_syncs() {
    let mut dev = sensor();
    let params = dev.parameters().clone();
    println!("{params:?}\n{:?}", dev.version());
    let spec = StreamSpec {
        count: 20,
        ..StreamSpec::full(&params, ScanEncoding::Range)
    };
    dev.start_stream(spec).unwrap();
    let mut last = None;
    for _ in 0..20 {
        let scan = dev.next_scan().unwrap();
        assert_eq!(scan.ranges.len(), params.step_count());
        if let Some(prev) = last {
            let period = scan.sensor_time_ms - prev;
            assert!(
                (period as f64 - params.scan_period_ms()).abs() <= 2.0,
                "period {period} ms"
            );
        }
        last = Some(scan.sensor_time_ms);
    }
    let sync = dev.sync_time(10).unwrap();
    println!("{sync:?}");
    assert!(sync.spread_ns < 20_000_000, "{sync:?}");
    assert_eq!(dev.counters().snapshot().checksum_errors, 0);
}

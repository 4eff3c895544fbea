//! The driver's decoding cost of one scan, from reply bytes through its framer and scan decoder:
//! a UBG-04LX `MD` scan (682 steps) and a UTM-30LX `ME` scan (1081 steps with intensities), as
//! the simulator writes them. It lives here, not in `ltgad-scip`, because the driver does not
//! depend on the simulator.
//!
//! Run: `cargo bench -p ltgad-hokuyo-sim --bench decode`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hokuyo_sim::{SimConfig, SimSensor};
use scip::{Framer, Model, Scan};
use std::hint::black_box;
use std::time::Duration;

/// The first scan block of the stream `request` on a simulated `model`.
fn block(model: Model, request: &[u8]) -> Vec<u8> {
    let mut sensor = SimSensor::new(SimConfig::for_model(model)).unwrap();
    let mut bytes = Vec::new();
    sensor.receive(Duration::ZERO, request, &mut bytes);
    bytes.clear(); // the acknowledgement
    sensor.poll(Duration::from_millis(100), &mut bytes);
    let end = bytes
        .windows(2)
        .position(|w| w == b"\n\n")
        .expect("a whole block");
    bytes.truncate(end + 2);
    bytes
}

fn decode(c: &mut Criterion) {
    let mut group = c.benchmark_group("framer+decode");
    for (name, bytes, values) in [
        (
            "UBG-04LX MD 682 steps",
            block(Model::Ubg04lxF01, b"MD0044072500000\n"),
            682,
        ),
        (
            "UTM-30LX ME 1081 steps",
            block(Model::Utm30lx, b"ME0000108000000\n"),
            1081,
        ),
    ] {
        let mut framer = Framer::default();
        let mut scan = Scan::new();
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut input = black_box(&bytes[..]);
                while !input.is_empty() {
                    let n = framer.push(input);
                    input = &input[n..];
                    if let Some(Ok(block)) = framer.next_block() {
                        scan.decode(&block).unwrap();
                    }
                }
                assert_eq!(scan.ranges.len(), values);
                black_box(scan.ranges[values / 2])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, decode);
criterion_main!(benches);

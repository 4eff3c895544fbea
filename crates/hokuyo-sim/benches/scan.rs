//! Cost of producing one scan block (ray cast of the room, encoding, line sums) per model and
//! encoding: the simulator's budget per scan is the model's period (25-100 ms).
//!
//! Run: `cargo bench -p ltgad-hokuyo-sim --bench scan`

use criterion::{criterion_group, criterion_main, Criterion};
use hokuyo_sim::{SimConfig, SimSensor};
use scip::Model;
use std::hint::black_box;
use std::time::Duration;

fn scan_blocks(c: &mut Criterion) {
    for (model, request) in [
        (Model::Ubg04lxF01, &b"MD0044072500000\n"[..]),
        (Model::Utm30lx, b"MD0000108000000\n"),
        (Model::Ust10lx, b"ME0000108000000\n"),
    ] {
        let mut sensor = SimSensor::new(SimConfig::for_model(model)).unwrap();
        let mut out = Vec::with_capacity(16 * 1024);
        sensor.receive(Duration::ZERO, request, &mut out);
        let period = Duration::from_secs_f64(model.parameters().scan_period_ms() / 1000.0);
        let mut now = Duration::ZERO;
        let name = format!(
            "{} {}",
            model.name(),
            String::from_utf8_lossy(&request[..2])
        );
        c.bench_function(&name, |b| {
            b.iter(|| {
                now += period;
                out.clear();
                sensor.poll(now, &mut out);
                black_box(out.len())
            })
        });
    }
}

criterion_group!(benches, scan_blocks);
criterion_main!(benches);

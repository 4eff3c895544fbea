//! Simulator throughput: frames per second of `simulate` (UBG-04LX-F01, default options, the
//! recording built in memory; bare shins, occlusion mode, trousers) and of the bare per-scan API.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use walker::{simulate, Options, Walk};

const FRAMES: usize = 2000;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("walker");
    group.throughput(Throughput::Elements(FRAMES as u64));
    group.sample_size(20);
    for (name, occlusions, trousers) in [
        ("simulate_default", false, 0.0),
        ("simulate_occlusions", true, 0.0),
        ("simulate_trousers", false, 1.0),
    ] {
        let mut options = Options {
            frames: FRAMES,
            seed: 11,
            ..Options::default()
        };
        options.heading.occlusions = occlusions;
        // Irregular outlines (trousers) are the most expensive to ray-cast.
        options.body.trousers_probability = trousers;
        group.bench_function(name, |b| {
            b.iter(|| black_box(simulate(black_box(&options)).unwrap()))
        });
    }
    group.bench_function("next_scan", |b| {
        let mut walk = Walk::new(&Options::default()).unwrap();
        let mut ranges = vec![0u32; walk.beam_count()];
        b.iter(|| {
            for _ in 0..FRAMES {
                black_box(walk.next_scan(&mut ranges).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

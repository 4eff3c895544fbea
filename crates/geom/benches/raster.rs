//! Rasterising one frame and encoding its labels.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use geom::{LabelGrid, LegCentres, Raster};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let raster = Raster::default();
    let grid = LabelGrid::default();
    // 40 points around two shins, like a real frame.
    let points: Vec<(f64, f64)> = (0..40)
        .map(|i| {
            let a = f64::from(i) * 0.15;
            let side = if i % 2 == 0 { -0.12 } else { 0.12 };
            (side + 0.05 * a.cos(), 0.6 + 0.05 * a.sin())
        })
        .collect();
    let centres = LegCentres {
        right: [-0.12, 0.62],
        left: [0.12, 0.58],
    };
    let mut image = vec![0u8; raster.pixels()];
    let mut labels = vec![0f32; grid.values()];
    let mut g = c.benchmark_group("frame");
    g.throughput(Throughput::Elements(1));
    g.bench_function("rasterize_40_points", |b| {
        b.iter(|| raster.rasterize_into(black_box(points.iter().copied()), &mut image))
    });
    g.bench_function("encode_labels", |b| {
        b.iter(|| grid.encode_into(black_box(&centres), &mut labels).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

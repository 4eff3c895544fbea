//! What recording costs: the per-scan time the live loop spends in the recorder (p50/p99/max of
//! `Recorder::scan` + `Recorder::prediction` while the writer thread works), and the file size per
//! minute of 40 Hz UBG-04LX-F01 (682 beams) with every prediction, at several zstd levels.
//!
//! `cargo bench -p ltgad-record --bench record`. Environment: `LTGAD_BENCH_SPEED=N` paces the
//! live run at N× real time (default 2); `LTGAD_BENCH_NOISE_MM=σ` adds Gaussian range noise to
//! the simulator's 2 mm (default 0); `LTGAD_BENCH_HZ` (default 40).

#[path = "../tests/common/mod.rs"]
mod common;

use geom::Mounting;
use record::{Destination, McapSink, Recorder, RecorderOptions, RunInfo, SinkOptions};
use scip::{Model, Version};
use std::time::{Duration, Instant};

/// Seconds of recording measured; `cargo test --all-targets` runs the bench without `--bench`,
/// as a quick smoke test of 2 s.
fn seconds() -> f64 {
    if std::env::args().any(|a| a == "--bench") {
        60.0
    } else {
        2.0
    }
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let seconds = seconds();
    let speed = env("LTGAD_BENCH_SPEED", 2.0);
    let noise = env("LTGAD_BENCH_NOISE_MM", 0.0);
    let hz = env("LTGAD_BENCH_HZ", 40.0);
    let frames = common::walk((hz * seconds) as usize, hz, noise, 11);
    let levels: &[u32] = if seconds < 60.0 {
        &[18]
    } else {
        &[3, 9, 18, 19]
    };
    let valid = frames
        .iter()
        .flat_map(|f| &f.scan.ranges)
        .filter(|&&r| (20..=5600).contains(&r))
        .count() as f64
        / (frames.len() * 682) as f64;
    let params = Model::Ubg04lxF01.parameters();
    let temp = tempfile::tempdir().unwrap();
    let run = RunInfo::new("bench", Mounting::default());
    println!(
        "{} scans of {} beams ({seconds} s at {hz} Hz, {:.0} % returns), extra range noise σ = {noise} mm",
        frames.len(),
        frames[0].scan.ranges.len(),
        100.0 * valid
    );
    let per_minute = |bytes: u64| bytes as f64 / 1e6 * 60.0 / seconds;

    for &level in levels {
        let path = temp.path().join(format!("level{level}.mcap"));
        let options = SinkOptions {
            compression_level: level,
            sync: false,
            ..SinkOptions::default()
        };
        let mut sink = McapSink::create(&path, &run, 0, &options).unwrap();
        sink.sensor(&params, &Version::default(), None).unwrap();
        let start = Instant::now();
        let mut next_flush = common::HOST_START_NS;
        for f in &frames {
            let s = &f.scan;
            sink.scan(&s.into()).unwrap();
            sink.prediction(&f.prediction).unwrap();
            if s.host_time_ns >= next_flush {
                sink.flush().unwrap();
                next_flush += 1_000_000_000;
            }
        }
        let bytes = sink.finish().unwrap();
        let cpu = start.elapsed();
        println!(
            "zstd level {level:>2}: {:.3} MB per minute ({bytes} bytes), writer time {:.1} ms per second of recording",
            per_minute(bytes),
            cpu.as_secs_f64() * 1000.0 / seconds
        );
    }

    let options = SinkOptions::default();
    let mut sink = McapSink::create(temp.path().join("scans.mcap"), &run, 0, &options).unwrap();
    sink.sensor(&params, &Version::default(), None).unwrap();
    for (i, f) in frames.iter().enumerate() {
        sink.scan(&(&f.scan).into()).unwrap();
        if i % hz as usize == 0 {
            sink.flush().unwrap();
        }
    }
    println!(
        "of which /scan alone (default level {}): {:.3} MB per minute",
        options.compression_level,
        per_minute(sink.finish().unwrap())
    );

    let path = temp.path().join("live.mcap");
    let recorder =
        Recorder::start(Destination::File(path), run, RecorderOptions::default()).unwrap();
    recorder.sensor(&params, &Version::default(), None);
    let period = Duration::from_secs_f64(1.0 / hz / speed);
    let mut costs = Vec::with_capacity(frames.len());
    let begin = Instant::now();
    for (i, f) in frames.iter().enumerate() {
        let t = Instant::now();
        recorder.scan(&f.scan);
        recorder.prediction(&f.prediction);
        costs.push(t.elapsed().as_nanos() as u64);
        let due = begin + period * (i as u32 + 1);
        std::thread::sleep(due.saturating_duration_since(Instant::now()));
    }
    let status = recorder.finish().unwrap();
    costs.sort_unstable();
    let at = |q: f64| costs[((costs.len() - 1) as f64 * q) as usize] as f64 / 1000.0;
    println!(
        "per-scan cost in the live loop (scan + prediction queued, {speed}x real time, default options): p50 {:.1} µs, p99 {:.1} µs, max {:.1} µs; {} dropped; file {:.3} MB per minute",
        at(0.5),
        at(0.99),
        at(1.0),
        status.dropped,
        per_minute(status.bytes)
    );
}

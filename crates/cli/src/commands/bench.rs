//! `ltgad bench`: how fast the pipeline runs here. Per-stage latency of the live pipeline on one
//! thread over a simulated walk (so it runs anywhere, sensor or not), and offline throughput of
//! batch tracking on every core.

use crate::models_args::ModelArgs;
use infer::{Pipeline, PipelineConfig, ScanInput, STAGES};
use std::time::Instant;
use walker::{Options, Walk};

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub models: ModelArgs,
    /// Scans timed on the live path (after 200 warm-up scans).
    #[arg(long, default_value_t = 3000)]
    pub scans: usize,
    /// Simulated frames tracked offline.
    #[arg(long, default_value_t = 16_000)]
    pub offline_frames: usize,
    /// Threads for offline tracking (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed of the simulated walk.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.scans >= 1, "--scans must be at least 1");
    let models = args.models.load()?;
    let dir = args.models.dir()?;
    let raster = models.raster;
    let options = Options {
        seed: args.seed,
        crop_to_box: false,
        ..Options::default()
    };
    let mut walk = Walk::new(&options)?;
    let geometry = *walk.geometry();
    let mut pipeline = Pipeline::new(
        models,
        PipelineConfig {
            mounting: *walk.mounting(),
            ..PipelineConfig::default()
        },
    )?;
    let mut ranges = vec![0u32; walk.beam_count()];
    let first = walk.first_step();
    let warmup = 200;
    let mut samples: Vec<Vec<u64>> = vec![Vec::with_capacity(args.scans); STAGES.len()];
    for i in 0..warmup + args.scans {
        let truth = walk.next_scan(&mut ranges)?;
        let scan = ScanInput {
            ranges_mm: &ranges,
            first_step: first,
            last_step: first + ranges.len() as u32 - 1,
            cluster: 1,
            sensor_time_ms: truth.time_ms as u64,
            host_time_ns: 0,
        };
        pipeline.push_scan(&geometry, &scan)?;
        if i >= warmup {
            for (s, d) in samples.iter_mut().zip(pipeline.stage_times().stages) {
                s.push(d.as_nanos() as u64);
            }
        }
    }
    let ms = |v: &mut Vec<u64>, p: f64| {
        v.sort_unstable();
        geom::stats::percentile_u64(v, p) / 1e6
    };
    let mut stages = serde_json::Map::new();
    for (name, v) in STAGES.iter().zip(samples.iter_mut()) {
        stages.insert(
            name.to_string(),
            serde_json::json!({"p50_ms": ms(v, 50.0), "p99_ms": ms(v, 99.0)}),
        );
    }
    let total = stages.remove("total").expect("total is a stage");

    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let sim = walker::simulate(&Options {
        frames: args.offline_frames.max(1),
        seed: args.seed + 1,
        ..Options::default()
    })?;
    let rec = &sim.recording;
    let per = rec.frames().div_ceil(threads * 4).max(1);
    let period_ms = analysis::FramePeriod::of_recording(rec).ms;
    let segments: Vec<infer::SegmentFrames> = (0..rec.frames())
        .step_by(per)
        .map(|s| infer::SegmentFrames {
            frames: (s..(s + per).min(rec.frames()))
                .map(|i| rec.frame_points(i))
                .collect(),
            period_ms,
        })
        .collect();
    let t = Instant::now();
    infer::track_segments(&dir, raster, &args.models.runtime(), &segments, threads)?;
    let offline = rec.frames() as f64 / t.elapsed().as_secs_f64();

    let report = serde_json::json!({
        "total": total,
        "stages": stages,
        "offline_scans_per_s": offline,
        "scans": args.scans,
        "offline_frames": rec.frames(),
        "offline_threads": threads,
        "onnxruntime": infer::runtime::loaded_library().map(|p| p.display().to_string()),
    });
    if args.json {
        println!("{report}");
        return Ok(());
    }
    println!(
        "live pipeline, one thread, {} scans of a simulated walk (UBG-04LX-F01):",
        args.scans
    );
    println!("{:<8} {:>9} {:>9}", "stage", "p50 ms", "p99 ms");
    for name in STAGES {
        let v = if name == "total" {
            &report["total"]
        } else {
            &report["stages"][name]
        };
        println!(
            "{name:<8} {:>9.4} {:>9.4}",
            v["p50_ms"].as_f64().unwrap_or(f64::NAN),
            v["p99_ms"].as_f64().unwrap_or(f64::NAN)
        );
    }
    println!(
        "offline: {offline:.0} scans/s on {threads} threads ({} frames)",
        rec.frames()
    );
    Ok(())
}

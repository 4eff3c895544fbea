//! `ltgad import DIR --out FILE.mcap`: an LTGAD-format recording as an MCAP recording, so the
//! shared recordings replay like live ones.
//!
//! LTGAD recordings store walker-frame points, not ranges. `/scan` gets the scan a nominal sensor
//! (`--sensor`, UBG-04LX-F01 by default, mounted upright and facing the user) would have returned:
//! each point goes to the beam nearest its bearing, with its range rounded to the millimetre
//! ([`geom::ScanGeometry::ranges_from_points`]); beams without a point are no-returns. The points
//! the pipeline recovers from such a scan are the original ones to within the beam spacing and
//! 0.5 mm in range (exactly so for points that came from that layout); the command prints the
//! round-trip error and how many points shared a beam. Frames are `--period-ms` apart (default: the
//! sensor's scan period) from the time of the import; a segment boundary of `valid.txt` is a
//! discontinuity, so the pipeline resets there. The labels stay in the LTGAD folder.

use crate::recording;
use anyhow::Context;
use geom::{Mounting, ScanGeometry};
use record::{DiagnosticEvent, Diagnostics, McapSink, SinkOptions};
use scip::{Model, Version};
use std::path::PathBuf;

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The LTGAD recording folder.
    pub dir: PathBuf,
    /// The MCAP file to write.
    #[arg(long, value_name = "FILE.mcap")]
    pub out: PathBuf,
    /// The nominal sensor whose beams the points are put on.
    #[arg(long, value_name = "NAME", default_value = "UBG-04LX-F01")]
    pub sensor: Model,
    /// Time between frames, ms (default: the sensor's scan period).
    #[arg(long, value_name = "MS")]
    pub period_ms: Option<f64>,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let rec = dataset::read_recording(&args.dir)?;
    let params = args.sensor.parameters();
    let geometry = ScanGeometry::from(&params);
    let mounting = Mounting::default();
    let period_ns = (args.period_ms.unwrap_or_else(|| params.scan_period_ms()) * 1e6) as u64;
    let run = recording::run_info(
        mounting,
        &[
            ("source", format!("import of {}", args.dir.display())),
            ("import.layout", format!("nominal {}", params.model)),
        ],
    );
    let start_ns = scip::time::unix_now_ns();
    let options = SinkOptions::default();
    let mut sink = McapSink::create(&args.out, &run, start_ns, &options)?;
    let version = Version {
        product: format!("nominal {} (imported LTGAD points)", params.model),
        ..Version::default()
    };
    sink.sensor(&params, &version, None)?;
    let first_step = params.amin;
    let mut ranges = vec![0u32; params.step_count()];
    let mut points = Vec::new();
    let (mut lost, mut total) = (0usize, 0usize);
    let mut errors_mm: Vec<f64> = Vec::new();
    let mut next_flush = start_ns;
    for i in 0..rec.frames() {
        let host_ns = start_ns + i as u64 * period_ns;
        let sensor_ms = (i as u64 * period_ns) / 1_000_000;
        if i > 0 && rec.segments().iter().any(|s| s.start == i) {
            sink.diagnostics(&Diagnostics {
                timestamp_ms: sensor_ms,
                host_time_ns: host_ns,
                event: DiagnosticEvent::Discontinuity,
                detail: format!("segment of valid.txt starting at frame {i}"),
                counters: Default::default(),
                latency_us: Default::default(),
                dropped_messages: 0,
            })?;
        }
        let frame = rec.frame_points(i);
        total += frame.len();
        let originals = frame.iter().map(|&[x, y]| [f64::from(x), f64::from(y)]);
        lost += geometry.ranges_from_points(&mounting, first_step, originals, &mut ranges);
        sink.scan(sensor_ms, host_ns, first_step, 1, &ranges, &[])?;
        // Round trip: the points of the scan against the nearest original point.
        points.clear();
        geometry.points_into(&mounting, first_step, 1, &ranges, &mut points);
        for p in &points {
            let nearest = frame
                .iter()
                .map(|&[x, y]| (p[0] - f64::from(x)).hypot(p[1] - f64::from(y)))
                .fold(f64::INFINITY, f64::min);
            errors_mm.push(nearest * 1000.0);
        }
        if host_ns >= next_flush {
            sink.flush()?;
            next_flush = host_ns + 1_000_000_000;
        }
    }
    let bytes = sink
        .finish()
        .with_context(|| format!("finishing {}", args.out.display()))?;
    errors_mm.sort_unstable_by(f64::total_cmp);
    let at = |q: f64| {
        errors_mm
            .get(((errors_mm.len().max(1) - 1) as f64 * q) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    println!(
        "imported {} frames ({} points) from {} into {} ({:.2} MB)",
        rec.frames(),
        total,
        args.dir.display(),
        args.out.display(),
        bytes as f64 / 1e6
    );
    println!(
        "round trip on {} beams: {} points shared a beam or fell outside it ({:.2} %); error p50 {:.2} mm, p99 {:.2} mm, max {:.2} mm",
        params.model,
        lost,
        100.0 * lost as f64 / total.max(1) as f64,
        at(0.5),
        at(0.99),
        at(1.0)
    );
    Ok(())
}

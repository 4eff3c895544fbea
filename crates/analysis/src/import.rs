//! An LTGAD-format recording as an MCAP recording, so the shared recordings replay like live ones.
//!
//! LTGAD recordings store walker-frame points, not ranges. `/scan` gets the scan a nominal sensor
//! (mounted upright and facing the user) would have returned: each point goes to the beam nearest
//! its bearing, with its range rounded to the millimetre
//! ([`geom::ScanGeometry::ranges_from_points`]); beams without a point are no-returns. Frames are
//! the recording's frame period apart ([`FramePeriod`]: its period.txt, else the given one, else
//! 25 ms, said), from the time of the import; a segment boundary of `valid.txt` is a
//! discontinuity, so the pipeline resets there. The labels stay in the LTGAD folder. The file is
//! written under a temporary name and renamed once complete.

use crate::output;
use crate::period::FramePeriod;
use anyhow::{Context, Result};
use dataset::Recording;
use geom::{Mounting, ScanGeometry};
use record::{DiagnosticEvent, Diagnostics, McapSink, RunInfo, SinkOptions};
use scip::{Parameters, Version};
use std::path::Path;

/// What an import wrote.
#[derive(Debug, Clone)]
pub struct Imported {
    /// Frames written as scans.
    pub frames: usize,
    /// Points of the recording.
    pub points: usize,
    /// Points that shared a beam with another or fell outside the field of view.
    pub lost: usize,
    /// The frame period used.
    pub period: FramePeriod,
    /// Bytes written.
    pub bytes: u64,
    /// Round-trip error of the recovered points, mm: median, 99th percentile, largest.
    pub error_mm: [f64; 3],
}

/// Writes `rec` as the MCAP file `out` on the beams of `params`, frames `period` apart.
pub fn import(
    rec: &Recording,
    params: &Parameters,
    period: FramePeriod,
    run: &RunInfo,
    out: &Path,
) -> Result<Imported> {
    let temp = output::temporary(out);
    let result = write(rec, params, period, run, &temp);
    match result {
        Ok(imported) => {
            output::commit_file(&temp, out)?;
            Ok(imported)
        }
        Err(e) => {
            output::discard(&temp);
            Err(e)
        }
    }
}

fn write(
    rec: &Recording,
    params: &Parameters,
    period: FramePeriod,
    run: &RunInfo,
    path: &Path,
) -> Result<Imported> {
    let geometry = ScanGeometry::from(params);
    let mounting = Mounting::default();
    let period_ns = period.ms * 1e6;
    let start_ns = scip::time::unix_now_ns();
    let options = SinkOptions::default();
    let mut sink = McapSink::create(path, run, start_ns, &options)?;
    let version = Version {
        product: format!("nominal {} (imported LTGAD points)", params.model),
        ..Version::default()
    };
    sink.sensor(params, &version, None)?;
    let first_step = params.amin;
    let mut ranges = vec![0u32; params.step_count()];
    let mut points = Vec::new();
    let (mut lost, mut total) = (0usize, 0usize);
    let mut errors_mm: Vec<f64> = Vec::new();
    let mut next_flush = start_ns;
    for i in 0..rec.frames() {
        let offset_ns = (i as f64 * period_ns).round() as u64;
        let host_ns = start_ns + offset_ns;
        let sensor_ms = offset_ns / 1_000_000;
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
        sink.scan(&record::ScanValues {
            sensor_time_ms: sensor_ms,
            host_time_ns: host_ns,
            first_step,
            cluster: 1,
            ranges_mm: &ranges,
            intensities: &[],
        })?;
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
        .with_context(|| format!("finishing {}", path.display()))?;
    errors_mm.sort_unstable_by(f64::total_cmp);
    let at = |p: f64| match errors_mm.is_empty() {
        true => 0.0,
        false => geom::stats::percentile(&errors_mm, p),
    };
    Ok(Imported {
        frames: rec.frames(),
        points: total,
        lost,
        period,
        bytes,
        error_mm: [at(50.0), at(99.0), at(100.0)],
    })
}

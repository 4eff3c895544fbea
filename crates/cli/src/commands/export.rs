//! `ltgad export FILE.mcap --ltgad DIR`: the scans of a recording as an LTGAD-format recording,
//! with the predicted centres and gait phases as a starting point for annotation, so users can
//! label and train on their own walks.
//!
//! Points are the scans' walker-frame points inside the raster box (as in the shared LTGAD
//! recordings); `centers.csv` holds the predicted centres (0 where there is no prediction or no
//! estimate), `gait_states.csv` the predicted phases, and `valid.txt`/`gait_valid.txt` one segment
//! per run of scans between discontinuities. Without predictions, `centers.csv` is all zeros
//! (unlabelled) and there are no gait files.

use anyhow::Context;
use dataset::{Recording, Segment};
use geom::{BoundingBox, ScanGeometry};
use record::{metadata, DiagnosticEvent, Entry, Reader, RecordError};
use std::path::PathBuf;

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The MCAP recording.
    pub file: PathBuf,
    /// The LTGAD recording folder to write (created; files in it replaced).
    #[arg(long = "ltgad", value_name = "DIR")]
    pub dir: PathBuf,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let name = args
        .dir
        .file_name()
        .map_or_else(|| "export".into(), |n| n.to_string_lossy().into_owned());
    let mut rec = Recording::new(name);
    let bbox = BoundingBox::default();
    let mut mounting = None;
    let mut geometry: Option<ScanGeometry> = None;
    let mut codes: Vec<u8> = Vec::new();
    let mut predictions = 0usize;
    // Frame index where each segment starts: at 0 and after every discontinuity.
    let mut starts = vec![0usize];
    let mut points = Vec::new();
    let mut ended = None;
    for entry in Reader::open(&args.file)? {
        match entry {
            Ok(Entry::Metadata { name, fields }) if name == metadata::RUN => {
                let text = fields.get("mounting").map_or("", String::as_str);
                mounting = Some(metadata::parse_mounting(text).map_err(|e| {
                    anyhow::anyhow!("{}: the ltgad record's mounting: {e}", args.file.display())
                })?);
            }
            Ok(Entry::Metadata { name, fields }) if name == metadata::SENSOR => {
                let params = metadata::parse_parameters(&fields)
                    .map_err(|e| anyhow::anyhow!("{}: sensor record: {e}", args.file.display()))?;
                geometry = Some(ScanGeometry::from(&params));
            }
            Ok(Entry::Scan(scan)) => {
                let (Some(g), Some(m)) = (geometry.as_ref(), mounting.as_ref()) else {
                    anyhow::bail!(
                        "{}: a scan before the ltgad and sensor records",
                        args.file.display()
                    );
                };
                points.clear();
                g.points_into(
                    m,
                    scan.first_step,
                    scan.cluster,
                    &scan.ranges_mm,
                    &mut points,
                );
                let inside = points
                    .iter()
                    .filter(|p| bbox.contains_with_margin(p[0], p[1], 0.0))
                    .map(|p| [p[0] as f32, p[1] as f32]);
                rec.push_frame(inside, [0.0; 4])?;
                codes.push(0);
            }
            Ok(Entry::Prediction(p)) => {
                let (Some(last), Some(code)) = (rec.frames().checked_sub(1), codes.last_mut())
                else {
                    continue;
                };
                let finite = |v: f64| if v.is_finite() { v as f32 } else { 0.0 };
                let (r, l) = (p.legs.right, p.legs.left);
                rec.set_frame_centers(last, [finite(r.x), finite(r.y), finite(l.x), finite(l.y)])?;
                *code = p.gait.phase.code();
                predictions += 1;
            }
            Ok(Entry::Diagnostics(d))
                if matches!(
                    d.event,
                    DiagnosticEvent::Discontinuity | DiagnosticEvent::Reconnected
                ) =>
            {
                if starts.last() != Some(&rec.frames()) {
                    starts.push(rec.frames());
                }
            }
            Ok(_) => {}
            Err(e) => {
                ended = Some(e);
                break;
            }
        }
    }
    let frames = rec.frames();
    starts.push(frames);
    let segments: Vec<Segment> = starts
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| Segment {
            start: w[0],
            end: w[1] - 1,
        })
        .collect();
    if predictions > 0 {
        rec.set_gait(codes, segments.clone())?;
    }
    rec.set_segments(segments)?;
    dataset::write_recording(&args.dir, &rec)
        .with_context(|| format!("writing {}", args.dir.display()))?;
    println!(
        "exported {frames} scans ({} points in the box, {predictions} predictions, {} segments) to {}",
        rec.points().len(),
        rec.segments().len(),
        args.dir.display()
    );
    match ended {
        None => Ok(()),
        Some(e @ RecordError::Truncated { .. }) => {
            eprintln!("ltgad: warning: {e}; exported what came before");
            Ok(())
        }
        Some(e) => Err(e).context("the recording is damaged; exported what came before"),
    }
}

//! The scans of an MCAP recording as an LTGAD-format recording, with the predicted centres and
//! gait phases as a starting point for annotation, so users can label and train on their own
//! walks.
//!
//! Points are the scans' walker-frame points inside the raster box (as in the shared LTGAD
//! recordings); `centers.csv` holds the predicted centres, each prediction on the frame of its
//! scan (0 where there is no prediction or no estimate), `gait_states.csv` the predicted phases,
//! `period.txt` the sensor's scan period, and `valid.txt`/`gait_valid.txt` one segment per run of
//! scans between discontinuities (a recorded discontinuity or reconnect, or a sensor clock that
//! does not advance). Without predictions, `centers.csv` is all zeros (unlabelled) and there are
//! no gait files. The folder is written beside its final place and its files moved in once all
//! are complete; other files in the folder stay.

use crate::output;
use anyhow::{Context, Result};
use dataset::{Recording, Segment};
use geom::{BoundingBox, ScanGeometry};
use record::{metadata, DiagnosticEvent, Entry, Reader, RecordError};
use std::collections::VecDeque;
use std::path::Path;

/// Scans a prediction is looked up among (the newest): far more than a prediction's lag.
const RECENT: usize = 1024;

/// What an export wrote.
#[derive(Debug, Clone)]
pub struct Exported {
    /// The recording as written.
    pub recording: Recording,
    /// Predictions found.
    pub predictions: usize,
    /// The reading error that ended the export early, if any (a truncated file: what came
    /// before was exported).
    pub ended: Option<String>,
}

/// Reads `file` and writes it as the LTGAD recording folder `dir`. A file damaged before its end
/// is an error and writes nothing; a truncated one is exported up to the cut (said in
/// [`Exported::ended`]).
pub fn export(file: &Path, dir: &Path) -> Result<Exported> {
    let name = dir
        .file_name()
        .map_or_else(|| "export".into(), |n| n.to_string_lossy().into_owned());
    let exported = read(file, name)?;
    let temp = output::temporary(dir);
    let written = dataset::write_recording(&temp, &exported.recording)
        .with_context(|| format!("writing {}", dir.display()))
        .and_then(|()| {
            output::commit_folder(
                &temp,
                dir,
                &[
                    dataset::files::GAIT_STATES,
                    dataset::files::GAIT_VALID,
                    dataset::files::PERIOD,
                ],
            )
        });
    if written.is_err() {
        output::discard(&temp);
    }
    written?;
    Ok(exported)
}

fn read(file: &Path, name: String) -> Result<Exported> {
    let mut rec = Recording::new(name);
    let bbox = BoundingBox::default();
    let mut mounting = None;
    let mut geometry: Option<ScanGeometry> = None;
    let mut period_ms = None;
    let mut codes: Vec<u8> = Vec::new();
    let mut predictions = 0usize;
    // Frame index where each segment starts: at 0 and after every discontinuity.
    let mut starts = vec![0usize];
    let mut points = Vec::new();
    let mut last_ms: Option<u64> = None;
    // The recent scans' frames by (receive time, sensor time): a prediction is final a fixed time
    // after its scan (`infer::lag`), so it is written after the scans that follow its own.
    let mut recent: VecDeque<((u64, u64), usize)> = VecDeque::with_capacity(RECENT);
    let mut ended = None;
    let new_segment = |starts: &mut Vec<usize>, at: usize| {
        if starts.last() != Some(&at) {
            starts.push(at);
        }
    };
    for entry in Reader::open(file)? {
        match entry {
            Ok(Entry::Metadata { name, fields }) if name == metadata::RUN => {
                let text = fields.get("mounting").map_or("", String::as_str);
                mounting = Some(metadata::parse_mounting(text).map_err(|e| {
                    anyhow::anyhow!("{}: the ltgad record's mounting: {e}", file.display())
                })?);
            }
            Ok(Entry::Metadata { name, fields }) if name == metadata::SENSOR => {
                let params = metadata::parse_parameters(&fields)
                    .map_err(|e| anyhow::anyhow!("{}: sensor record: {e}", file.display()))?;
                geometry = Some(ScanGeometry::from(&params));
                period_ms.get_or_insert(params.scan_period_ms());
            }
            Ok(Entry::Scan(scan)) => {
                let (Some(g), Some(m)) = (geometry.as_ref(), mounting.as_ref()) else {
                    anyhow::bail!(
                        "{}: a scan before the ltgad and sensor records",
                        file.display()
                    );
                };
                if last_ms.is_some_and(|t| scan.sensor_time_ms <= t) {
                    new_segment(&mut starts, rec.frames());
                }
                last_ms = Some(scan.sensor_time_ms);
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
                if recent.len() == RECENT {
                    recent.pop_front();
                }
                recent.push_back(((scan.host_time_ns, scan.sensor_time_ms), rec.frames()));
                rec.push_frame(inside, [0.0; 4])?;
                codes.push(0);
            }
            Ok(Entry::Prediction(p)) => {
                let key = (p.host_time_ns, p.timestamp_ms);
                let Some(&(_, frame)) = recent.iter().rev().find(|(k, _)| *k == key) else {
                    continue;
                };
                let code = &mut codes[frame];
                let finite = |v: f64| if v.is_finite() { v as f32 } else { 0.0 };
                let (r, l) = (p.legs.right, p.legs.left);
                rec.set_frame_centers(frame, [finite(r.x), finite(r.y), finite(l.x), finite(l.y)])?;
                *code = p.gait.phase.code();
                predictions += 1;
            }
            Ok(Entry::Diagnostics(d))
                if matches!(
                    d.event,
                    DiagnosticEvent::Discontinuity | DiagnosticEvent::Reconnected
                ) =>
            {
                new_segment(&mut starts, rec.frames());
            }
            Ok(_) => {}
            Err(e @ RecordError::Truncated { .. }) => {
                ended = Some(e.to_string());
                break;
            }
            Err(e) => {
                return Err(e).context("the recording is damaged; nothing was written");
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
    rec.set_period_ms(period_ms)?;
    Ok(Exported {
        recording: rec,
        predictions,
        ended,
    })
}

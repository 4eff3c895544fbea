//! `ltgad dataset info DIR... [--json]`: frames, segments, labels and gait-class shares of LTGAD
//! recordings, one line (or JSON object) per recording and a total.

use anyhow::Result;
use dataset::{read_recording, Summary};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recording folders, each holding laserpoints.csv, centers.csv and valid.txt (gait_states.csv
    /// and gait_valid.txt optional). A folder without laserpoints.csv whose subfolders are
    /// recordings (a database root) stands for those subfolders, in name order.
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// Print JSON (`{"recordings": [...], "total": {...}}`) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let mut dirs = Vec::new();
    for dir in &args.dirs {
        dirs.extend(dataset::find_recordings(dir)?);
    }
    let mut rows = Vec::with_capacity(dirs.len());
    for dir in dirs {
        let recording = read_recording(&dir)?;
        rows.push((
            recording.name().to_string(),
            dir,
            recording.gait().is_some(),
            Summary::of(&recording),
        ));
    }
    let total = Summary::total(rows.iter().map(|(_, _, _, s)| s));
    if args.json {
        let recordings: Vec<Value> = rows
            .iter()
            .map(|(name, dir, has_gait, s)| {
                let mut v = summary_json(s);
                v["name"] = json!(name);
                v["path"] = json!(dir.display().to_string());
                v["has_gait"] = json!(has_gait);
                v
            })
            .collect();
        let out = json!({ "recordings": recordings, "total": summary_json(&total) });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print!(
            "{}",
            table(
                rows.iter().map(|(name, _, _, s)| (name.as_str(), s)),
                &total
            )
        );
    }
    Ok(())
}

/// The counts of one summary as a JSON object; shares are fractions (0-1), `null` without labels.
fn summary_json(s: &Summary) -> Value {
    let classes: serde_json::Map<String, Value> = s
        .classes()
        .iter()
        .map(|(state, frames, share)| {
            (
                state.name().to_string(),
                json!({ "frames": frames, "share": share }),
            )
        })
        .collect();
    json!({
        "recordings": s.recordings,
        "frames": s.frames,
        "frames_with_points": s.frames_with_points,
        "segments": s.segments,
        "tracking_frames": s.tracking_frames,
        "gait_segments": s.gait_segments,
        "gait_labelled_frames": s.gait_labelled_frames,
        "gait_labelled_with_points": s.gait_labelled_with_points,
        "classes": classes,
    })
}

/// A fixed-width table: one row per recording, then the total.
fn table<'a>(rows: impl Iterator<Item = (&'a str, &'a Summary)>, total: &'a Summary) -> String {
    let rows: Vec<(&str, &Summary)> = rows.chain([("total", total)]).collect();
    let width = rows
        .iter()
        .map(|(name, _)| name.len())
        .max()
        .unwrap_or(0)
        .max("recording".len());
    let mut out = format!(
        "{:<width$} {:>7} {:>8} {:>8} {:>9} {:>13} {:>11} {:>7} {:>7} {:>7} {:>7}\n",
        "recording",
        "frames",
        "segments",
        "tracking",
        "gait segs",
        "gait-labelled",
        "with points",
        "LDS",
        "LS/RW",
        "RDS",
        "RS/LW"
    );
    for (name, s) in rows {
        let _ = write!(
            out,
            "{name:<width$} {:>7} {:>8} {:>8} {:>9} {:>13} {:>11}",
            s.frames,
            s.segments,
            s.tracking_frames,
            s.gait_segments,
            s.gait_labelled_frames,
            s.gait_labelled_with_points
        );
        for (_, _, share) in s.classes() {
            let cell = share.map_or_else(|| "-".to_string(), |f| format!("{:.1} %", 100.0 * f));
            let _ = write!(out, " {cell:>7}");
        }
        out.push('\n');
    }
    out
}

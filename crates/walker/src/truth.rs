//! `walker_truth.csv`: what a simulated recording knows and the LTGAD format has no column for.
//!
//! One row per frame, no header: `x_right,y_right,x_left,y_left,points_right,points_left`, the
//! shins' true centres in metres (before the label offset) and the laser points on each leg
//! (0 = hidden). Numbers are printed in the shortest form that reads back as the same `f32`.

use crate::Simulated;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The file's name inside a recording folder.
pub const TRUTH_FILE: &str = "walker_truth.csv";

/// One row of the truth file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthRow {
    /// True shin centres `x_right, y_right, x_left, y_left`, metres.
    pub centres: [f32; 4],
    /// Laser points on the right and the left leg (0 = hidden).
    pub leg_points: [u16; 2],
}

/// The truth file could not be written or read; names the file and, for a bad row, the line.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {problem}", path.display(), line.map(|l| format!(" line {l}")).unwrap_or_default())]
pub struct TruthError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line of a bad row.
    pub line: Option<usize>,
    /// What is wrong.
    pub problem: String,
}

/// The rows of a simulated recording.
pub fn truth_rows(sim: &Simulated) -> Vec<TruthRow> {
    sim.true_centres
        .iter()
        .zip(&sim.leg_points)
        .map(|(&centres, &leg_points)| TruthRow {
            centres,
            leg_points,
        })
        .collect()
}

/// Writes the truth file of `sim` at `path` (replacing it).
pub fn write_truth(path: &Path, sim: &Simulated) -> Result<(), TruthError> {
    let rows = truth_rows(sim);
    let mut text = String::with_capacity(rows.len() * 48);
    for TruthRow {
        centres: c,
        leg_points: n,
    } in rows
    {
        // Writing to a String cannot fail.
        let _ = writeln!(
            text,
            "{},{},{},{},{},{}",
            c[0], c[1], c[2], c[3], n[0], n[1]
        );
    }
    std::fs::write(path, text).map_err(|e| TruthError {
        path: path.to_path_buf(),
        line: None,
        problem: format!("cannot write: {e}"),
    })
}

/// Reads a truth file written by [`write_truth`].
pub fn read_truth(path: &Path) -> Result<Vec<TruthRow>, TruthError> {
    let error = |line, problem| TruthError {
        path: path.to_path_buf(),
        line,
        problem,
    };
    let text =
        std::fs::read_to_string(path).map_err(|e| error(None, format!("cannot read: {e}")))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let bad = |what: String| error(Some(i + 1), what);
        if fields.len() != 6 {
            return Err(bad(format!(
                "{} fields, expected 6 (x_right,y_right,x_left,y_left,points_right,points_left)",
                fields.len()
            )));
        }
        let mut centres = [0f32; 4];
        for (k, (out, text)) in centres.iter_mut().zip(&fields[..4]).enumerate() {
            *out = text
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("field {} is {text:?}, expected metres", k + 1)))?;
        }
        let mut leg_points = [0u16; 2];
        for (k, (out, text)) in leg_points.iter_mut().zip(&fields[4..]).enumerate() {
            *out = text.parse().map_err(|_| {
                bad(format!(
                    "field {} is {text:?}, expected a point count",
                    k + 5
                ))
            })?;
        }
        rows.push(TruthRow {
            centres,
            leg_points,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{simulate, Options};

    #[test]
    fn written_truth_reads_back_unchanged() {
        let mut options = Options {
            frames: 120,
            seed: 5,
            ..Options::default()
        };
        options.heading.occlusions = true;
        let sim = simulate(&options).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(TRUTH_FILE);
        write_truth(&path, &sim).unwrap();
        let back = read_truth(&path).unwrap();
        assert_eq!(back.len(), 120);
        let centres: Vec<[f32; 4]> = back.iter().map(|r| r.centres).collect();
        let points: Vec<[u16; 2]> = back.iter().map(|r| r.leg_points).collect();
        assert_eq!(centres, sim.true_centres, "bit for bit");
        assert_eq!(points, sim.leg_points);
        assert!(
            points.iter().any(|p| p.contains(&0)),
            "an occluded walk hides a leg"
        );
    }

    #[test]
    fn bad_rows_name_the_file_line_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(TRUTH_FILE);
        std::fs::write(&path, "0.1,0.5,-0.1,0.5,3,4\n0.1,0.5,-0.1,x,3,4\n").unwrap();
        let err = read_truth(&path).unwrap_err().to_string();
        assert!(
            err.ends_with("walker_truth.csv line 2: field 4 is \"x\", expected metres"),
            "{err}"
        );
        std::fs::write(&path, "0.1,0.5,-0.1,0.5,3\n").unwrap();
        let err = read_truth(&path).unwrap_err().to_string();
        assert!(err.contains("line 1: 5 fields, expected 6"), "{err}");
        std::fs::write(&path, "0.1,0.5,-0.1,0.5,3,-1\n").unwrap();
        let err = read_truth(&path).unwrap_err().to_string();
        assert!(
            err.contains("line 1: field 6 is \"-1\", expected a point count"),
            "{err}"
        );
        assert!(read_truth(&dir.path().join("missing.csv")).is_err());
    }
}

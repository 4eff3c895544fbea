//! Reading a recording folder. Each file is streamed line by line through one reused buffer, numbers
//! are parsed straight from the line, and only real laser points (no padding) are kept, so memory
//! stays near the size of the data.

use crate::error::{DatasetError, ErrorKind};
use crate::files::{CENTERS, GAIT_STATES, GAIT_VALID, LASERPOINTS, PERIOD, VALID};
use crate::lines::{field_text, fields, Lines};
use crate::segments::read_segments;
use crate::{Recording, RecordingParts};
use geom::{is_no_point, GaitState};
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// Why the required files are required.
const REQUIRED: &str = "a recording folder needs laserpoints.csv, centers.csv and valid.txt";
/// Why the two gait files go together.
const GAIT_PAIR: &str =
    "gait_states.csv and gait_valid.txt come together, and the other one exists";

/// Reads the recording in folder `dir` (see [`crate::files`]); its name is the folder's name.
///
/// `gait_states.csv` and `gait_valid.txt` are optional but come together; without them
/// [`Recording::gait`] is `None`. Every file may start with a header line, use CRLF line ends and end
/// with empty lines.
pub fn read_recording(dir: impl AsRef<Path>) -> Result<Recording, DatasetError> {
    let dir = dir.as_ref();
    if !dir.is_dir() {
        return Err(DatasetError::new(dir, None, ErrorKind::NotAFolder));
    }
    let path = dir.join(LASERPOINTS);
    let file = open(&path)?.ok_or_else(|| missing(&path, REQUIRED))?;
    let size = file
        .get_ref()
        .metadata()
        .map_err(|e| DatasetError::new(&path, None, e.into()))?
        .len();
    let (points, frame_starts) = read_points(file, &path, size)?;
    let frames = frame_starts.len() - 1;

    let path = dir.join(CENTERS);
    let centers = read_centers(
        open(&path)?.ok_or_else(|| missing(&path, REQUIRED))?,
        &path,
        frames,
    )?;

    let (gait_path, gait_valid_path) = (dir.join(GAIT_STATES), dir.join(GAIT_VALID));
    let (gait, gait_segments) = match (open(&gait_path)?, open(&gait_valid_path)?) {
        (Some(codes), Some(ranges)) => (
            Some(read_gait(codes, &gait_path, frames)?),
            read_segments(ranges, &gait_valid_path, frames)?,
        ),
        (None, None) => (None, Vec::new()),
        (None, Some(_)) => return Err(missing(&gait_path, GAIT_PAIR)),
        (Some(_), None) => return Err(missing(&gait_valid_path, GAIT_PAIR)),
    };

    let path = dir.join(VALID);
    let segments = read_segments(
        open(&path)?.ok_or_else(|| missing(&path, REQUIRED))?,
        &path,
        frames,
    )?;

    let period_ms = read_period(&dir.join(PERIOD))?;

    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .or_else(|| {
            dir.canonicalize()
                .ok()?
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
        })
        .unwrap_or_default();
    Recording::from_parts(RecordingParts {
        name,
        points,
        frame_starts,
        centers,
        gait,
        segments,
        gait_segments,
        period_ms,
    })
    .map_err(|kind| DatasetError::new(dir, None, kind))
}

/// Reads period.txt (optional): one number of milliseconds in `PERIOD_RANGE_MS`, after an optional
/// header line; `None` when the file does not exist.
fn read_period(path: &Path) -> Result<Option<f64>, DatasetError> {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(DatasetError::new(path, None, e.into())),
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let parse = |l: &str| {
        l.parse::<f64>()
            .ok()
            .filter(|&v| crate::files::is_plausible_period(v))
    };
    let (line, value) = match lines.as_slice() {
        [(n, l)] => (*n, parse(l)),
        // A header line, then the number.
        [(_, h), (n, l)] if parse(h).is_none() => (*n, parse(l)),
        [.., (n, _)] => (*n, None),
        [] => (1, None),
    };
    let expected = "the time between frames in milliseconds, one number from 1 to 10000";
    match value {
        Some(ms) => Ok(Some(ms)),
        None => Err(DatasetError::at(
            path,
            line,
            ErrorKind::NotANumber {
                field: 1,
                text: lines
                    .iter()
                    .find(|(n, _)| *n == line)
                    .map_or("", |(_, l)| l)
                    .chars()
                    .take(32)
                    .collect(),
                expected,
            },
        )),
    }
}

/// Opens a file; `None` if it does not exist.
fn open(path: &Path) -> Result<Option<BufReader<File>>, DatasetError> {
    match File::open(path) {
        Ok(file) => Ok(Some(BufReader::with_capacity(1 << 16, file))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(DatasetError::new(path, None, e.into())),
    }
}

fn missing(path: &Path, why: &'static str) -> DatasetError {
    DatasetError::new(path, None, ErrorKind::Missing { why })
}

/// Reads laserpoints.csv (`size` bytes long) into back-to-back points and `frames + 1` offsets.
pub(crate) fn read_points(
    reader: impl BufRead,
    path: &Path,
    size: u64,
) -> Result<(Vec<[f32; 2]>, Vec<usize>), DatasetError> {
    let mut lines = Lines::new(reader, path);
    let mut points: Vec<[f32; 2]> = Vec::new();
    let mut frame_starts = vec![0];
    let mut before = 0;
    while let Some((line, text)) = lines.next_line()? {
        // A pair takes at least 4 bytes ("x,y,"), which bounds the points this row can add.
        reserve_points(&mut points, text.len() / 4 + 1, before, size);
        parse_points(text, &mut points).map_err(|kind| DatasetError::at(path, line, kind))?;
        frame_starts.push(points.len());
        before = lines.consumed();
    }
    if points.capacity() - points.len() > points.len() / 16 + 64 {
        points.shrink_to_fit();
    }
    frame_starts.shrink_to_fit();
    Ok((points, frame_starts))
}

/// Makes room for `row` more points. Capacity doubles while the first 1/32 of the file is read; from
/// then on it follows the density seen so far (points per byte × the file's size, plus 5 %), so a
/// homogeneous file is allocated about once instead of doubling up to twice its size.
fn reserve_points(points: &mut Vec<[f32; 2]>, row: usize, consumed: u64, size: u64) {
    if points.capacity() - points.len() >= row {
        return;
    }
    let len = points.len();
    let want = if consumed > 0 && consumed >= size / 32 {
        let estimate = (len as f64 / consumed as f64 * size as f64 * 1.05) as usize;
        estimate.max(len + len / 8)
    } else {
        2 * len
    };
    points.reserve_exact(want.max(len + row) - len);
}

/// Parses one row of `x,y` pairs, appending the real points (not the padding) to `points`.
fn parse_points(text: &str, points: &mut Vec<[f32; 2]>) -> Result<(), ErrorKind> {
    let mut count = 0;
    let mut x = 0.0f32;
    for (i, field) in fields(text).enumerate() {
        let v: f32 = field.parse().map_err(|_| ErrorKind::NotANumber {
            field: i + 1,
            text: field_text(field),
            expected: "a coordinate in metres",
        })?;
        if v.is_infinite() {
            return Err(ErrorKind::NotFinite {
                field: i + 1,
                value: v,
                hint: "a no-point is 0,0",
            });
        }
        if i % 2 == 0 {
            x = v;
        } else if x.is_nan() != v.is_nan() {
            return Err(ErrorKind::HalfPoint { field: i, x, y: v });
        } else if !is_no_point(f64::from(x), f64::from(v)) {
            points.push([x, v]);
        }
        count = i + 1;
    }
    if count % 2 != 0 {
        return Err(ErrorKind::OddValueCount { count });
    }
    Ok(())
}

/// Reads centers.csv: `frames` rows of four finite numbers.
pub(crate) fn read_centers(
    reader: impl BufRead,
    path: &Path,
    frames: usize,
) -> Result<Vec<[f32; 4]>, DatasetError> {
    let mut lines = Lines::new(reader, path);
    let mut centers = Vec::with_capacity(frames);
    while let Some((line, text)) = lines.next_line()? {
        if centers.len() == frames {
            let kind = ErrorKind::TooManyRows {
                expected: frames,
                reference: LASERPOINTS,
            };
            return Err(DatasetError::at(path, line, kind));
        }
        centers.push(parse_centres(text).map_err(|kind| DatasetError::at(path, line, kind))?);
    }
    check_rows(path, centers.len(), frames)?;
    Ok(centers)
}

fn parse_centres(text: &str) -> Result<[f32; 4], ErrorKind> {
    let mut row = [0.0f32; 4];
    let mut count = 0;
    for (i, field) in fields(text).enumerate() {
        if let Some(slot) = row.get_mut(i) {
            let v: f32 = field.parse().map_err(|_| ErrorKind::NotANumber {
                field: i + 1,
                text: field_text(field),
                expected: "a coordinate in metres",
            })?;
            if !v.is_finite() {
                return Err(ErrorKind::NotFinite {
                    field: i + 1,
                    value: v,
                    hint: "unlabelled centres are 0,0,0,0",
                });
            }
            *slot = v;
        }
        count = i + 1;
    }
    if count != 4 {
        return Err(ErrorKind::ValueCount {
            count,
            expected: 4,
            layout: "x_right,y_right,x_left,y_left",
        });
    }
    Ok(row)
}

/// Reads gait_states.csv: `frames` rows of one code 0-4.
pub(crate) fn read_gait(
    reader: impl BufRead,
    path: &Path,
    frames: usize,
) -> Result<Vec<u8>, DatasetError> {
    let mut lines = Lines::new(reader, path);
    let mut gait = Vec::with_capacity(frames);
    while let Some((line, text)) = lines.next_line()? {
        if gait.len() == frames {
            let kind = ErrorKind::TooManyRows {
                expected: frames,
                reference: LASERPOINTS,
            };
            return Err(DatasetError::at(path, line, kind));
        }
        gait.push(parse_gait(text).map_err(|kind| DatasetError::at(path, line, kind))?);
    }
    check_rows(path, gait.len(), frames)?;
    Ok(gait)
}

fn parse_gait(text: &str) -> Result<u8, ErrorKind> {
    let mut code = 0i64;
    let mut count = 0;
    for (i, field) in fields(text).enumerate() {
        if i == 0 {
            code = field.parse().map_err(|_| ErrorKind::NotANumber {
                field: 1,
                text: field_text(field),
                expected: "an integer gait code 0-4",
            })?;
        }
        count = i + 1;
    }
    if count != 1 {
        return Err(ErrorKind::ValueCount {
            count,
            expected: 1,
            layout: "one gait code per row",
        });
    }
    u8::try_from(code)
        .ok()
        .filter(|&c| c == 0 || GaitState::from_code(c).is_some())
        .ok_or(ErrorKind::GaitCode { code })
}

fn check_rows(path: &Path, rows: usize, frames: usize) -> Result<(), DatasetError> {
    if rows < frames {
        let kind = ErrorKind::TooFewRows {
            rows,
            expected: frames,
            reference: LASERPOINTS,
        };
        return Err(DatasetError::new(path, None, kind));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_is_dropped_but_axis_points_are_kept() {
        let mut points = Vec::new();
        parse_points("0,0.5, -0.2,0 ,0,0,nan,nan,-0,0", &mut points).unwrap();
        assert_eq!(points, [[0.0, 0.5], [-0.2, 0.0]]);
        assert!(matches!(
            parse_points("1,2,3", &mut points),
            Err(ErrorKind::OddValueCount { count: 3 })
        ));
    }

    #[test]
    fn capacity_follows_the_density_of_the_file() {
        let mut points: Vec<[f32; 2]> = Vec::new();
        reserve_points(&mut points, 10, 0, 1_000_000);
        assert_eq!(points.capacity(), 10, "nothing known yet: just the row");
        points.resize(10, [1.0, 1.0]);
        reserve_points(&mut points, 10, 100, 1_000_000);
        assert_eq!(points.capacity(), 20, "first 1/32 of the file: doubling");
        points.resize(20, [1.0, 1.0]);
        // 20 points in 40,000 bytes of a 1,000,000-byte file: about 500 points, plus 5 %.
        reserve_points(&mut points, 10, 40_000, 1_000_000);
        assert_eq!(points.capacity(), 525);
        reserve_points(&mut points, 10, 41_000, 1_000_000);
        assert_eq!(points.capacity(), 525, "room left: no change");
    }
}

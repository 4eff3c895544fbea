//! `valid.txt` and `gait_valid.txt`: one inclusive frame range per line, `start end` or `start,end`.

use crate::error::{DatasetError, ErrorKind};
use crate::lines::{field_text, fields, Lines};
use crate::Segment;
use std::io::{BufRead, Write};
use std::path::Path;

/// Reads ranges from `reader` (the file at `path`) for a recording of `frames` frames. Ranges must
/// lie inside the recording, have `start <= end`, and ascend without overlapping.
pub(crate) fn read_segments(
    reader: impl BufRead,
    path: &Path,
    frames: usize,
) -> Result<Vec<Segment>, DatasetError> {
    let mut lines = Lines::new(reader, path);
    let mut segments: Vec<Segment> = Vec::new();
    let mut prev_line = 0;
    while let Some((line, text)) = lines.next_line()? {
        let segment = parse_range(text).map_err(|kind| DatasetError::at(path, line, kind))?;
        check_range(segment, frames, segments.last().map(|&p| (p, prev_line)))
            .map_err(|kind| DatasetError::at(path, line, kind))?;
        segments.push(segment);
        prev_line = line;
    }
    Ok(segments)
}

/// Checks one range against the recording's length and the previous range (with its line).
pub(crate) fn check_range(
    s: Segment,
    frames: usize,
    prev: Option<(Segment, usize)>,
) -> Result<(), ErrorKind> {
    let (start, end) = (s.start, s.end);
    if start > end {
        return Err(ErrorKind::RangeReversed { start, end });
    }
    if end >= frames {
        return Err(ErrorKind::RangePastEnd { start, end, frames });
    }
    if let Some((p, prev_line)) = prev {
        if start <= p.end {
            return Err(ErrorKind::RangeOverlap {
                start,
                end,
                prev_start: p.start,
                prev_end: p.end,
                prev_line,
            });
        }
    }
    Ok(())
}

/// Parses `start end` or `start,end`.
fn parse_range(text: &str) -> Result<Segment, ErrorKind> {
    let mut bounds = [0usize; 2];
    let mut count = 0;
    for (i, field) in fields(text).enumerate() {
        if let Some(slot) = bounds.get_mut(i) {
            *slot = field.parse().map_err(|_| ErrorKind::NotANumber {
                field: i + 1,
                text: field_text(field),
                expected: "a frame index (an integer >= 0)",
            })?;
        }
        count += 1;
    }
    if count != 2 {
        return Err(ErrorKind::RangeFields { count });
    }
    Ok(Segment {
        start: bounds[0],
        end: bounds[1],
    })
}

/// Writes ranges as `start end` lines, like the original files.
pub(crate) fn write_segments(mut w: impl Write, segments: &[Segment]) -> std::io::Result<()> {
    for s in segments {
        writeln!(w, "{} {}", s.start, s.end)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, frames: usize) -> Result<Vec<Segment>, DatasetError> {
        read_segments(text.as_bytes(), Path::new("rec/valid.txt"), frames)
    }

    fn seg(start: usize, end: usize) -> Segment {
        Segment { start, end }
    }

    #[test]
    fn both_syntaxes_header_and_crlf() {
        let want = vec![seg(0, 4), seg(7, 9)];
        assert_eq!(read("0 4\n7 9\n", 10).unwrap(), want);
        assert_eq!(read("0,4\r\n7, 9\r\n\r\n", 10).unwrap(), want);
        assert_eq!(read("start,end\n0\t4\n7  9", 10).unwrap(), want);
        assert_eq!(read("", 10).unwrap(), vec![]);
        assert_eq!(read("3 3\n", 4).unwrap(), vec![seg(3, 3)]);
    }

    #[test]
    fn errors_name_line_and_expectation() {
        let err = read("0 4\n5 x\n", 10).unwrap_err();
        assert_eq!(
            err.to_string(),
            "rec/valid.txt line 2: field 2 is \"x\", expected a frame index (an integer >= 0)"
        );
        let err = read("0 4\n-1 3\n", 10).unwrap_err();
        assert!(
            matches!(err.kind, ErrorKind::NotANumber { field: 1, .. }),
            "{err}"
        );
        let err = read("0 4 5\n", 10).unwrap_err();
        assert_eq!(
            err.to_string(),
            "rec/valid.txt line 1: 3 fields, expected two frame indices `start end` or `start,end`"
        );
        let err = read("0\n", 10).unwrap_err();
        assert!(matches!(err.kind, ErrorKind::RangeFields { count: 1 }));
    }

    #[test]
    fn reversed_past_end_and_overlap() {
        let err = read("5 4\n", 10).unwrap_err();
        assert_eq!(err.line, Some(1));
        assert!(matches!(
            err.kind,
            ErrorKind::RangeReversed { start: 5, end: 4 }
        ));
        let err = read("0 4\n5 10\n", 10).unwrap_err();
        assert_eq!(err.line, Some(2));
        assert!(matches!(
            err.kind,
            ErrorKind::RangePastEnd {
                start: 5,
                end: 10,
                frames: 10
            }
        ));
        let err = read("0 4\n\n", 0).unwrap_err();
        assert!(matches!(
            err.kind,
            ErrorKind::RangePastEnd { frames: 0, .. }
        ));
        let err = read("start end\n0 4\n4 6\n", 10).unwrap_err();
        assert_eq!(
            err.to_string(),
            "rec/valid.txt line 3: range 4-6 overlaps or precedes range 0-4 on line 2, \
             expected ascending ranges that do not overlap"
        );
        let err = read("5 6\n0 1\n", 10).unwrap_err();
        assert!(matches!(
            err.kind,
            ErrorKind::RangeOverlap { prev_start: 5, .. }
        ));
    }

    #[test]
    fn write_then_read_back() {
        let segments = vec![seg(0, 0), seg(2, 9)];
        let mut out = Vec::new();
        write_segments(&mut out, &segments).unwrap();
        assert_eq!(String::from_utf8(out.clone()).unwrap(), "0 0\n2 9\n");
        assert_eq!(
            read_segments(&out[..], Path::new("v"), 10).unwrap(),
            segments
        );
    }
}

//! Line-by-line reading shared by every file of a recording: one reused buffer, CRLF and trailing
//! whitespace stripped, an optional header line skipped, trailing empty lines tolerated.

use crate::error::{DatasetError, ErrorKind};
use std::io::BufRead;
use std::ops::Range;
use std::path::Path;

/// The longest field text kept in an error message.
const MAX_FIELD_TEXT: usize = 32;

/// Data lines of one file, numbered from 1 as in an editor.
pub(crate) struct Lines<'p, R> {
    reader: R,
    path: &'p Path,
    buf: String,
    /// Number of the line in `buf`.
    line: usize,
    /// The first empty line since the last data line.
    empty_since: Option<usize>,
    /// Bytes consumed so far (to estimate how much of the file is left).
    consumed: u64,
}

impl<'p, R: BufRead> Lines<'p, R> {
    /// Reads `reader`, reporting errors against `path`.
    pub(crate) fn new(reader: R, path: &'p Path) -> Self {
        Lines {
            reader,
            path,
            buf: String::new(),
            line: 0,
            empty_since: None,
            consumed: 0,
        }
    }

    /// Bytes consumed so far.
    pub(crate) fn consumed(&self) -> u64 {
        self.consumed
    }

    /// The next data line and its number, trimmed; `None` at the end of the file.
    pub(crate) fn next_line(&mut self) -> Result<Option<(usize, &str)>, DatasetError> {
        loop {
            self.buf.clear();
            self.line += 1;
            let n = self
                .reader
                .read_line(&mut self.buf)
                .map_err(|e| DatasetError::at(self.path, self.line, ErrorKind::Io(e)))?;
            if n == 0 {
                return Ok(None);
            }
            self.consumed += n as u64;
            let range = trimmed(&self.buf, self.line == 1);
            let text = &self.buf[range.clone()];
            if self.line == 1 && is_header(text) {
                continue;
            }
            if text.is_empty() {
                self.empty_since.get_or_insert(self.line);
                continue;
            }
            if let Some(empty) = self.empty_since {
                return Err(DatasetError::at(self.path, empty, ErrorKind::EmptyLine));
            }
            return Ok(Some((self.line, &self.buf[range])));
        }
    }
}

/// Whether a first line is a column header: it has letters and no field is a number
/// (`nan,nan` is data, `x1,y1,x2,y2` and `start end` are headers).
fn is_header(line: &str) -> bool {
    line.bytes().any(|b| b.is_ascii_alphabetic()) && fields(line).all(|f| f.parse::<f64>().is_err())
}

/// The byte range of `line` without surrounding whitespace (and without a byte-order mark on the
/// first line of a file).
fn trimmed(line: &str, first: bool) -> Range<usize> {
    let mut start = line.len() - line.trim_start().len();
    if first && line[start..].starts_with('\u{feff}') {
        start += '\u{feff}'.len_utf8();
        start = line.len() - line[start..].trim_start().len();
    }
    let end = line.trim_end().len().max(start);
    start..end
}

/// The trimmed fields of a line: comma-separated if it has a comma, else whitespace-separated.
pub(crate) fn fields(line: &str) -> impl Iterator<Item = &str> {
    let by_comma = line.contains(',');
    line.split(move |c: char| {
        if by_comma {
            c == ','
        } else {
            c.is_whitespace()
        }
    })
    .map(str::trim)
    .filter(move |f| by_comma || !f.is_empty())
}

/// The field text for an error message, cut to a readable length.
pub(crate) fn field_text(field: &str) -> String {
    match field.char_indices().nth(MAX_FIELD_TEXT) {
        Some((cut, _)) => format!("{}...", &field[..cut]),
        None => field.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &str) -> Result<Vec<(usize, String)>, DatasetError> {
        let mut lines = Lines::new(text.as_bytes(), Path::new("f.csv"));
        let mut out = Vec::new();
        while let Some((n, l)) = lines.next_line()? {
            out.push((n, l.to_string()));
        }
        Ok(out)
    }

    #[test]
    fn crlf_header_bom_and_trailing_empty_lines() {
        let got = all("\u{feff}x1,y1\r\n1,2\r\n 3,4 \r\n\r\n\n").unwrap();
        assert_eq!(got, vec![(2, "1,2".to_string()), (3, "3,4".to_string())]);
        let got = all("start end\n0 4\n").unwrap();
        assert_eq!(got, vec![(2, "0 4".to_string())]);
        let got = all("nan,nan\n").unwrap();
        assert_eq!(
            got,
            vec![(1, "nan,nan".to_string())],
            "NaN data is not a header"
        );
        assert_eq!(all("1\n2").unwrap().len(), 2, "last line without a newline");
        assert!(all("").unwrap().is_empty());
    }

    #[test]
    fn empty_line_inside_is_an_error_at_its_line() {
        let err = all("1\n2\n\n\n3\n").unwrap_err();
        assert_eq!(err.line, Some(3));
        assert!(matches!(err.kind, ErrorKind::EmptyLine));
    }

    #[test]
    fn not_utf8_names_the_line() {
        let mut lines = Lines::new(&b"1\n\xff\n"[..], Path::new("f.csv"));
        assert!(lines.next_line().unwrap().is_some());
        let err = lines.next_line().unwrap_err();
        assert_eq!(err.line, Some(2));
        assert!(matches!(err.kind, ErrorKind::Io(_)));
    }

    #[test]
    fn fields_by_comma_or_whitespace() {
        assert_eq!(fields("1, 2,3").collect::<Vec<_>>(), ["1", "2", "3"]);
        assert_eq!(fields("1 \t 2").collect::<Vec<_>>(), ["1", "2"]);
        assert_eq!(fields("1,,2").collect::<Vec<_>>(), ["1", "", "2"]);
        assert_eq!(
            field_text(&"9".repeat(40)),
            format!("{}...", "9".repeat(32))
        );
    }
}

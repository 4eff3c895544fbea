//! Request lines: the commands a host sends, encoded and parsed (sans-IO).
//!
//! A request is a command name, fixed-width decimal parameters and an optional `;tag`, ended by LF.
//! [`Request::encode`] writes one for the host side; [`Request::parse`] reads one for the device
//! side, and its errors tell apart the cases a sensor answers with different status codes.

pub use crate::command::{Command, ScanEncoding, ScanRange};
use thiserror::Error;

/// Longest tag a sensor accepts after `;`.
pub const MAX_TAG_LEN: usize = 16;

/// A command with its optional tag: one request line.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Request {
    /// The command and its parameters.
    pub command: Command,
    /// Text after `;`, echoed by the sensor (at most 16 of `A-Za-z0-9 ._+@`).
    pub tag: Option<String>,
}

/// Why a request line is not a valid SCIP 2.0 request.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RequestError {
    /// The line holds no command (a bare line end).
    #[error("empty request line")]
    Empty,
    /// The command name is not one this crate knows.
    #[error("unknown command {name:?}")]
    UnknownCommand {
        /// The first two characters of the line (or fewer).
        name: String,
    },
    /// Fewer parameter digits than the command needs.
    #[error("{command} needs {expected} parameter characters, got {found}")]
    TooFewParameters {
        /// Command name.
        command: &'static str,
        /// Characters needed.
        expected: usize,
        /// Characters found.
        found: usize,
    },
    /// More parameter characters than the command takes.
    #[error("{command} takes {expected} parameter characters, got {found}")]
    TooManyParameters {
        /// Command name.
        command: &'static str,
        /// Characters taken.
        expected: usize,
        /// Characters found.
        found: usize,
    },
    /// A parameter field holds something other than decimal digits.
    #[error("{command} parameter {field} ({name}) is not decimal: {text:?}")]
    NotNumeric {
        /// Command name.
        command: &'static str,
        /// 0-based position of the field among the command's parameters.
        field: usize,
        /// Field name.
        name: &'static str,
        /// The field's characters.
        text: String,
    },
    /// A parameter is out of its range (when encoding, or `TM`/`HS` digits when parsing).
    #[error("{command} parameter {name} = {value} is out of range (max {max})")]
    OutOfRange {
        /// Command name.
        command: &'static str,
        /// Field name.
        name: &'static str,
        /// The value.
        value: u32,
        /// Largest accepted value.
        max: u32,
    },
    /// The tag is longer than 16 characters.
    #[error("tag of {len} characters is longer than {MAX_TAG_LEN}")]
    TagTooLong {
        /// Tag length.
        len: usize,
    },
    /// The tag holds a character outside `A-Za-z0-9 ._+@`.
    #[error("tag character 0x{byte:02x} at offset {offset} is not allowed")]
    BadTagCharacter {
        /// Offset in the tag.
        offset: usize,
        /// The byte.
        byte: u8,
    },
}

impl RequestError {
    /// The status a SCIP 2.0 sensor answers this error with, or `None` for an empty line (ignored).
    ///
    /// Unknown commands get `0E` (current firmware), missing or extra parameter characters `0C`,
    /// tag errors `0G`/`0H`. A non-numeric field gets its command's code: `01`-`03` for start,
    /// end and cluster, `06` for skip and `07` for the scan count (`04`/`05`, range errors, need
    /// the sensor's parameters and are the device's to send).
    pub fn status(&self) -> Option<[u8; 2]> {
        Some(match self {
            RequestError::Empty => return None,
            RequestError::UnknownCommand { .. } => *b"0E",
            RequestError::TooFewParameters { .. } | RequestError::TooManyParameters { .. } => {
                *b"0C"
            }
            RequestError::NotNumeric { field: 3, .. } => *b"06",
            RequestError::NotNumeric { field: 4, .. } => *b"07",
            RequestError::NotNumeric { field, .. } => [b'0', b'1' + (*field as u8).min(2)],
            RequestError::OutOfRange { .. } => *b"01",
            RequestError::TagTooLong { .. } => *b"0G",
            RequestError::BadTagCharacter { .. } => *b"0H",
        })
    }
}

type Fields = &'static [(usize, &'static str)];

const RANGE: Fields = &[(4, "start"), (4, "end"), (2, "cluster")];
const STREAM: Fields = &[
    (4, "start"),
    (4, "end"),
    (2, "cluster"),
    (1, "skip"),
    (2, "count"),
];

/// Every command name with the widths and names of its parameter fields.
const COMMANDS: [(&str, Fields); 17] = [
    ("VV", &[]),
    ("PP", &[]),
    ("II", &[]),
    ("BM", &[]),
    ("QT", &[]),
    ("RS", &[]),
    ("SCIP2.0", &[]),
    ("TM", &[(1, "mode")]),
    ("SS", &[(6, "bit rate")]),
    ("CR", &[(2, "speed")]),
    ("HS", &[(1, "mode")]),
    ("GS", RANGE),
    ("GD", RANGE),
    ("GE", RANGE),
    ("MS", STREAM),
    ("MD", STREAM),
    ("ME", STREAM),
];

/// The table entry of the command whose line starts with `body`.
fn lookup(body: &[u8]) -> Option<(&'static str, Fields)> {
    if body.starts_with(b"SCIP2.0") {
        return Some(COMMANDS[6]);
    }
    let name = body.get(..2)?;
    COMMANDS
        .into_iter()
        .find(|(n, _)| n.len() == 2 && n.as_bytes() == name)
}

fn tag_check(tag: &[u8]) -> Result<(), RequestError> {
    if tag.len() > MAX_TAG_LEN {
        return Err(RequestError::TagTooLong { len: tag.len() });
    }
    match tag
        .iter()
        .position(|&b| !(b.is_ascii_alphanumeric() || b" ._+@".contains(&b)))
    {
        Some(offset) => Err(RequestError::BadTagCharacter {
            offset,
            byte: tag[offset],
        }),
        None => Ok(()),
    }
}

impl Request {
    /// A request without a tag.
    pub fn new(command: Command) -> Request {
        Request { command, tag: None }
    }

    /// The same request with `tag` attached.
    pub fn with_tag(self, tag: impl Into<String>) -> Request {
        Request {
            tag: Some(tag.into()),
            ..self
        }
    }

    /// The command name as it appears on the wire (`"MD"`, `"TM"`, `"SCIP2.0"`, …).
    pub fn name(&self) -> &'static str {
        self.command.name()
    }

    /// Appends the request line, LF included, to `out`.
    ///
    /// Fails if a parameter does not fit its field width or the tag is invalid.
    pub fn encode_into(&self, out: &mut Vec<u8>) -> Result<(), RequestError> {
        let name = self.name();
        let spec = lookup(name.as_bytes()).map_or(&[][..], |c| c.1);
        let (values, n) = self.command.values();
        out.extend_from_slice(name.as_bytes());
        for (&value, &(width, field)) in values[..n].iter().zip(spec) {
            let max = 10u32.pow(width as u32) - 1;
            if value > max {
                return Err(RequestError::OutOfRange {
                    command: name,
                    name: field,
                    value,
                    max,
                });
            }
            let mut digits = [b'0'; 6];
            let mut v = value;
            for d in digits[..width].iter_mut().rev() {
                *d = b'0' + (v % 10) as u8;
                v /= 10;
            }
            out.extend_from_slice(&digits[..width]);
        }
        if let Some(tag) = &self.tag {
            tag_check(tag.as_bytes())?;
            out.push(b';');
            out.extend_from_slice(tag.as_bytes());
        }
        out.push(b'\n');
        Ok(())
    }

    /// The request line, LF included.
    pub fn encode(&self) -> Result<Vec<u8>, RequestError> {
        let mut out = Vec::with_capacity(32);
        self.encode_into(&mut out)?;
        Ok(out)
    }

    /// Parses one request line (with or without its LF, CR or CRLF end).
    pub fn parse(line: &[u8]) -> Result<Request, RequestError> {
        let line = line.strip_suffix(b"\n").unwrap_or(line);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        if line.is_empty() {
            return Err(RequestError::Empty);
        }
        let (body, tag) = match line.iter().position(|&b| b == b';') {
            Some(i) => (&line[..i], Some(&line[i + 1..])),
            None => (line, None),
        };
        let Some((name, spec)) = lookup(body) else {
            let shown = String::from_utf8_lossy(&line[..line.len().min(2)]).into_owned();
            return Err(RequestError::UnknownCommand { name: shown });
        };
        let params = &body[name.len()..];
        let expected: usize = spec.iter().map(|f| f.0).sum();
        if params.len() < expected {
            return Err(RequestError::TooFewParameters {
                command: name,
                expected,
                found: params.len(),
            });
        }
        if params.len() > expected {
            return Err(RequestError::TooManyParameters {
                command: name,
                expected,
                found: params.len(),
            });
        }
        let mut values = [0u32; 5];
        let mut at = 0;
        for (field, &(width, fname)) in spec.iter().enumerate() {
            let text = &params[at..at + width];
            if !text.iter().all(u8::is_ascii_digit) {
                let text = String::from_utf8_lossy(text).into_owned();
                return Err(RequestError::NotNumeric {
                    command: name,
                    field,
                    name: fname,
                    text,
                });
            }
            values[field] = text.iter().fold(0, |v, &d| v * 10 + u32::from(d - b'0'));
            at += width;
        }
        let tag = match tag {
            Some(t) => {
                tag_check(t)?;
                Some(String::from_utf8_lossy(t).into_owned())
            }
            None => None,
        };
        let command = build(name, values)?;
        Ok(Request { command, tag })
    }
}

fn build(name: &'static str, v: [u32; 5]) -> Result<Command, RequestError> {
    use Command::*;
    let range = ScanRange {
        start: v[0] as u16,
        end: v[1] as u16,
        cluster: v[2] as u8,
    };
    let encoding = match name.as_bytes()[1] {
        b'S' => ScanEncoding::Short,
        b'D' => ScanEncoding::Range,
        _ => ScanEncoding::RangeIntensity,
    };
    let out_of_range = |max| RequestError::OutOfRange {
        command: name,
        name: "mode",
        value: v[0],
        max,
    };
    Ok(match name {
        "VV" => Version,
        "PP" => Parameters,
        "II" => Info,
        "BM" => LaserOn,
        "QT" => Quit,
        "RS" => Reset,
        "SCIP2.0" => Scip20,
        "TM" => match v[0] {
            0 => TimeEnter,
            1 => TimeRead,
            2 => TimeLeave,
            _ => return Err(out_of_range(2)),
        },
        "SS" => BitRate(v[0]),
        "CR" => MotorSpeed(v[0] as u8),
        "HS" => match v[0] {
            0 | 1 => HighSensitivity(v[0] == 1),
            _ => return Err(out_of_range(1)),
        },
        "GS" | "GD" | "GE" => Single { encoding, range },
        _ => Stream {
            encoding,
            range,
            skip: v[3] as u8,
            count: v[4] as u8,
        },
    })
}

#[cfg(test)]
mod tests;

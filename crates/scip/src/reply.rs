//! Typed replies (sans-IO): block headers and statuses, `VV`, `PP` and `II`.
//!
//! Scan replies live in [`crate::scan`]. Every status line's checksum is verified; parameter
//! lines (`KEY:VALUE;S`) are parsed from the end (last byte = sum, the byte before = `;`) because
//! the sum may itself be `;` and values may hold `;` or `:`.

use crate::codec::checksum;
use crate::Parameters;
use thiserror::Error;

/// A reply status: two characters, compared as such (`0E` is not `0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Status(pub [u8; 2]);

impl Status {
    /// `00`: command accepted.
    pub const OK: Status = Status(*b"00");
    /// `99`: scan data follows.
    pub const SCAN: Status = Status(*b"99");

    /// Whether the status means success (`00` or `99`).
    pub fn is_ok(self) -> bool {
        self == Status::OK || self == Status::SCAN
    }

    /// The two characters as text.
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.0).unwrap_or("??")
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", String::from_utf8_lossy(&self.0))
    }
}

/// Why a reply block is not what the command should get.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ReplyError {
    /// The block has fewer lines than its kind needs.
    #[error("reply to {echo:?} has {found} lines, expected at least {expected}")]
    TooShort {
        /// The block's echo.
        echo: String,
        /// Lines needed.
        expected: usize,
        /// Lines present.
        found: usize,
    },
    /// The status line is not 2 characters and a sum.
    #[error("reply to {echo:?}: malformed status line {line:?}")]
    BadStatusLine {
        /// The block's echo.
        echo: String,
        /// The status line.
        line: String,
    },
    /// A line's sum character does not match its payload.
    #[error("reply to {echo:?} line {line}: checksum {found:?}, expected {expected:?}")]
    Checksum {
        /// The block's echo.
        echo: String,
        /// 0-based line index in the block.
        line: usize,
        /// Sum character received.
        found: char,
        /// Sum character computed.
        expected: char,
    },
    /// A `KEY:VALUE;S` line without its `:` or `;`.
    #[error("reply to {echo:?} line {line}: {text:?} is not KEY:VALUE;SUM")]
    BadParameterLine {
        /// The block's echo.
        echo: String,
        /// 0-based line index.
        line: usize,
        /// The line.
        text: String,
    },
    /// A key the reply must carry is absent, or its value does not parse.
    #[error("reply to {echo:?}: {key} missing or not a number")]
    MissingKey {
        /// The block's echo.
        echo: String,
        /// The key.
        key: &'static str,
    },
    /// The sensor refused the command (any status but the expected success).
    #[error("reply to {echo:?}: status {status}")]
    Status {
        /// The block's echo.
        echo: String,
        /// The status received.
        status: Status,
    },
    /// Scan data of the wrong shape or alphabet.
    #[error("reply to {echo:?}: {reason}")]
    BadData {
        /// The block's echo.
        echo: String,
        /// What is wrong.
        reason: String,
    },
}

pub(crate) fn echo_text(echo: &[u8]) -> String {
    String::from_utf8_lossy(&echo[..echo.len().min(40)]).into_owned()
}

/// Verifies a line ending in its own sum and returns the payload.
pub(crate) fn checked<'a>(
    echo: &[u8],
    index: usize,
    line: &'a [u8],
) -> Result<&'a [u8], ReplyError> {
    let Some((&sum, payload)) = line.split_last() else {
        return Err(ReplyError::TooShort {
            echo: echo_text(echo),
            expected: index + 1,
            found: index,
        });
    };
    let expected = checksum(payload);
    if sum != expected {
        return Err(ReplyError::Checksum {
            echo: echo_text(echo),
            line: index,
            found: char::from(sum),
            expected: char::from(expected),
        });
    }
    Ok(payload)
}

/// Reads a status line (`SS` + sum), verifying the sum.
pub fn parse_status(echo: &[u8], line: &[u8]) -> Result<Status, ReplyError> {
    if line.len() != 3 {
        return Err(ReplyError::BadStatusLine {
            echo: echo_text(echo),
            line: String::from_utf8_lossy(line).into_owned(),
        });
    }
    let payload = checked(echo, 1, line)?;
    Ok(Status([payload[0], payload[1]]))
}

/// The sensor time (24-bit ms) of a `TM1` reply's lines: echo, status, 4-character time + sum.
pub fn parse_time(lines: &[&[u8]]) -> Result<u32, ReplyError> {
    let echo = lines.first().copied().unwrap_or_default();
    let bad = |reason: &str| ReplyError::BadData {
        echo: echo_text(echo),
        reason: reason.into(),
    };
    let line = lines.get(2).ok_or_else(|| bad("no time line"))?;
    let payload = checked(echo, 2, line)?;
    if payload.len() != 4 {
        return Err(bad("time is not 4 characters"));
    }
    crate::codec::decode(payload).map_err(|e| bad(&e.to_string()))
}

/// One `KEY:VALUE;S` line, parsed from the end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyValue<'a> {
    /// Text before the first `:`.
    pub key: &'a [u8],
    /// Text between the first `:` and the `;` before the sum.
    pub value: &'a [u8],
    /// Whether the sum matched.
    pub sum_ok: bool,
}

/// Splits a parameter line. `None` if it is not `KEY:VALUE;S`.
pub fn parse_key_value(line: &[u8]) -> Option<KeyValue<'_>> {
    let (&sum, rest) = line.split_last()?;
    let payload = rest.strip_suffix(b";")?;
    let colon = payload.iter().position(|&b| b == b':')?;
    Some(KeyValue {
        key: &payload[..colon],
        value: &payload[colon + 1..],
        sum_ok: checksum(payload) == sum,
    })
}

/// The key/value lines of a `VV`/`PP`/`II` reply, in order, as text.
///
/// With `tolerate_sums` a wrong sum is logged and accepted (a URG-04LX firmware quirk in `VV`
/// and `II`); otherwise it is an error.
pub fn parse_key_values(
    lines: &[&[u8]],
    tolerate_sums: bool,
) -> Result<Vec<(String, String)>, ReplyError> {
    let echo = lines.first().copied().unwrap_or(b"");
    let mut out = Vec::with_capacity(lines.len().saturating_sub(2));
    for (i, line) in lines.iter().enumerate().skip(2) {
        let kv = parse_key_value(line).ok_or_else(|| ReplyError::BadParameterLine {
            echo: echo_text(echo),
            line: i,
            text: String::from_utf8_lossy(line).into_owned(),
        })?;
        if !kv.sum_ok {
            if tolerate_sums {
                log::warn!(
                    "reply to {:?} line {i}: wrong checksum accepted (known firmware quirk)",
                    echo_text(echo)
                );
            } else {
                // `parse_key_value` guarantees `KEY:VALUE ; SUM`.
                let (sum, payload) = (line[line.len() - 1], &line[..line.len() - 2]);
                return Err(ReplyError::Checksum {
                    echo: echo_text(echo),
                    line: i,
                    found: char::from(sum),
                    expected: char::from(checksum(payload)),
                });
            }
        }
        let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
        out.push((text(kv.key), text(kv.value)));
    }
    Ok(out)
}

fn get<'a>(kv: &'a [(String, String)], key: &str) -> Option<&'a str> {
    kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// The `VV` reply: vendor, product, firmware, protocol and serial number.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Version {
    /// `VEND`.
    pub vendor: String,
    /// `PROD`.
    pub product: String,
    /// `FIRM`.
    pub firmware: String,
    /// `PROT`.
    pub protocol: String,
    /// `SERI`.
    pub serial: String,
}

impl Version {
    /// Reads a `VV` reply's lines (echo, status, key/values), tolerating wrong sums with a warning.
    pub fn parse(lines: &[&[u8]]) -> Result<Version, ReplyError> {
        let kv = parse_key_values(lines, true)?;
        let field = |key| get(&kv, key).unwrap_or_default().to_string();
        Ok(Version {
            vendor: field("VEND"),
            product: field("PROD"),
            firmware: field("FIRM"),
            protocol: field("PROT"),
            serial: field("SERI"),
        })
    }
}

/// The `II` reply: every key/value in order (`MODL`, `LASR`, `SCSP`, `MESM`, `SBPS`, `TIME`,
/// `STAT`, …), since their formats differ between models.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Info {
    /// The key/value pairs as sent.
    pub entries: Vec<(String, String)>,
}

impl Info {
    /// Reads an `II` reply's lines, tolerating wrong sums with a warning.
    pub fn parse(lines: &[&[u8]]) -> Result<Info, ReplyError> {
        Ok(Info {
            entries: parse_key_values(lines, true)?,
        })
    }

    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&str> {
        get(&self.entries, key)
    }
}

/// Reads a `PP` reply's lines. Every sum must match; unknown keys are ignored.
pub fn parse_parameters(lines: &[&[u8]]) -> Result<Parameters, ReplyError> {
    let kv = parse_key_values(lines, false)?;
    let echo = echo_text(lines.first().copied().unwrap_or(b""));
    let num = |key: &'static str| {
        get(&kv, key)
            .and_then(|v| v.trim().parse::<u32>().ok())
            .ok_or_else(|| ReplyError::MissingKey {
                echo: echo.clone(),
                key,
            })
    };
    Ok(Parameters {
        model: get(&kv, "MODL")
            .ok_or_else(|| ReplyError::MissingKey {
                echo: echo.clone(),
                key: "MODL",
            })?
            .to_string(),
        dmin: num("DMIN")?,
        dmax: num("DMAX")?,
        ares: num("ARES")?,
        amin: num("AMIN")?,
        amax: num("AMAX")?,
        afrt: num("AFRT")?,
        scan_rpm: num("SCAN")?,
    })
}

#[cfg(test)]
mod tests;

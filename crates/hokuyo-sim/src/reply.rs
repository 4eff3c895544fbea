//! Writing reply blocks: echo, status, parameter fields, encoded data lines, final empty line.

use crate::config::LineEnd;
use scip::codec::checksum;

/// Payload characters per data line; longer data continues on the next line.
pub const DATA_LINE_LEN: usize = 64;

/// A reply block being written into an output buffer.
pub(crate) struct BlockWriter<'a> {
    out: &'a mut Vec<u8>,
    /// The line end written after every line.
    end: &'static [u8],
    /// Offsets in `out` of the sum characters written so far (for fault injection).
    sums: Vec<usize>,
}

impl<'a> BlockWriter<'a> {
    /// Starts a block with the echo line; every line will end with `end`.
    pub fn begin(out: &'a mut Vec<u8>, echo: &[u8], end: LineEnd) -> Self {
        let end = end.bytes();
        out.extend_from_slice(echo);
        out.extend_from_slice(end);
        BlockWriter {
            out,
            end,
            sums: Vec::new(),
        }
    }

    /// A SCIP 2.0 status line: two characters and their sum.
    pub fn status(mut self, code: [u8; 2]) -> Self {
        self.line(&code);
        self
    }

    /// A SCIP 1.1 status line: one character, no sum.
    pub fn status11(self, code: u8) -> Self {
        self.out.push(code);
        self.out.extend_from_slice(self.end);
        self
    }

    /// A `KEY:VALUE;S` line; the sum covers `KEY:VALUE`.
    pub fn field(&mut self, key: &str, value: &str) {
        let start = self.out.len();
        self.out.extend_from_slice(key.as_bytes());
        self.out.push(b':');
        self.out.extend_from_slice(value.as_bytes());
        let sum = checksum(&self.out[start..]);
        self.out.extend_from_slice(&[b';', sum]);
        self.out.extend_from_slice(self.end);
    }

    /// One line: payload, its sum, line end.
    pub fn line(&mut self, payload: &[u8]) {
        self.out.extend_from_slice(payload);
        self.sums.push(self.out.len());
        self.out.push(checksum(payload));
        self.out.extend_from_slice(self.end);
    }

    /// Encoded data split into lines of [`DATA_LINE_LEN`] characters, each with its sum.
    pub fn data(&mut self, chars: &[u8]) {
        for chunk in chars.chunks(DATA_LINE_LEN) {
            self.line(chunk);
        }
    }

    /// Offsets of the sums of the lines after the status line.
    pub fn line_sums(&self) -> &[usize] {
        self.sums.get(1..).unwrap_or(&[])
    }

    /// Replaces the sum at `offset` by a different SCIP character.
    pub fn corrupt_sum(&mut self, offset: usize) {
        let old = self.out[offset];
        self.out[offset] = 0x30 + ((old.wrapping_sub(0x30) + 1) & 0x3F);
    }

    /// Ends the block with its empty line.
    pub fn end(self) {
        self.out.extend_from_slice(self.end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_status_and_data_lines() {
        let mut out = Vec::new();
        let mut b = BlockWriter::begin(&mut out, b"PP", LineEnd::Lf).status(*b"00");
        b.field("ARES", "1024");
        b.end();
        assert_eq!(out, b"PP\n00P\nARES:1024;\\\n\n");

        let mut out = Vec::new();
        let mut b = BlockWriter::begin(&mut out, b"MD", LineEnd::Lf).status(*b"99");
        let data = vec![b'0'; 130];
        b.data(&data);
        assert_eq!(b.line_sums().len(), 3);
        let first = b.line_sums()[0];
        b.corrupt_sum(first);
        b.end();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.split('\n').collect();
        assert_eq!(lines[0], "MD");
        assert_eq!(lines[1], "99b");
        assert_eq!(lines[2].len(), 65);
        // 64 × '0' sums to 3072, & 0x3F = 0 → '0'; corrupted to '1'.
        assert!(lines[2].ends_with("01"));
        assert_eq!(lines[3].len(), 65);
        assert_eq!(lines[4], "00P");
        assert_eq!(&lines[5..], ["", ""]);
    }

    #[test]
    fn every_line_ends_with_the_chosen_end() {
        for (end, text) in [
            (LineEnd::Cr, "TM1\r00P\r000@\r\r"),
            (LineEnd::CrLf, "TM1\r\n00P\r\n000@\r\n\r\n"),
        ] {
            let mut out = Vec::new();
            let mut b = BlockWriter::begin(&mut out, b"TM1", end).status(*b"00");
            b.line(b"000");
            b.end();
            assert_eq!(String::from_utf8(out).unwrap(), text, "{end:?}");
        }
        let mut out = Vec::new();
        let mut b = BlockWriter::begin(&mut out, b"VV", LineEnd::CrLf).status11(b'0');
        b.field("A", "b");
        b.end();
        assert_eq!(out, b"VV\r\n0\r\nA:b;M\r\n\r\n");
    }
}

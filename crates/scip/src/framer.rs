//! Incremental reply framing (sans-IO): bytes in, complete reply blocks out.
//!
//! A reply block is a run of non-empty lines ended by an empty line. The framer takes bytes in any
//! chunking, accepts LF, CR and CRLF line ends, skips stray empty lines between blocks, and drops
//! garbage lines in front of a block's echo (a block starts at the first line followed by a status
//! line). It never holds more than [`Limits::max_block`] bytes: a longer line or block is dropped,
//! reported once as a [`FrameError`] and counted in [`FramerStats`].

use crate::codec::checksum;
use thiserror::Error;

/// Size caps that bound the framer's memory whatever the peer sends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Longest accepted line without its end (default 1024; sensor lines are at most ~100).
    pub max_line: usize,
    /// Most payload bytes in one block (default 64 KiB; a 1081-step ME scan is ~6.7 KB).
    pub max_block: usize,
    /// Most lines in one block (default 2048).
    pub max_lines: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_line: 1024,
            max_block: 64 * 1024,
            max_lines: 2048,
        }
    }
}

/// Input the framer dropped instead of buffering.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FrameError {
    /// A line grew past [`Limits::max_line`]; the line and its block so far were dropped.
    #[error("line longer than {limit} bytes dropped, with the {lines_dropped} lines before it")]
    LineTooLong {
        /// The limit.
        limit: usize,
        /// Complete lines of the block that were dropped with it.
        lines_dropped: usize,
    },
    /// A block grew past [`Limits::max_block`] bytes or [`Limits::max_lines`] lines; dropped.
    #[error("block larger than {limit_bytes} bytes or {limit_lines} lines dropped")]
    BlockTooLarge {
        /// The byte limit.
        limit_bytes: usize,
        /// The line limit.
        limit_lines: usize,
    },
}

/// What the framer has seen, for diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FramerStats {
    /// Complete blocks produced.
    pub blocks: u64,
    /// Empty lines outside any block.
    pub stray_empty_lines: u64,
    /// Lines dropped in front of a block's echo.
    pub garbage_lines: u64,
    /// Lines over [`Limits::max_line`].
    pub long_lines: u64,
    /// Blocks over [`Limits::max_block`] / [`Limits::max_lines`].
    pub large_blocks: u64,
    /// Bytes dropped for either reason.
    pub dropped_bytes: u64,
}

/// One complete reply block: its lines without line ends. Borrowed from the [`Framer`].
#[derive(Debug, Clone, Copy)]
pub struct Block<'a> {
    data: &'a [u8],
    lines: &'a [(u32, u32)],
}

impl<'a> Block<'a> {
    /// Number of lines (echo, status, data…).
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// Whether the block has no lines (never true for a block from [`Framer`]).
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// Line `i`, without its end.
    pub fn line(&self, i: usize) -> Option<&'a [u8]> {
        self.lines
            .get(i)
            .map(|&(s, e)| &self.data[s as usize..e as usize])
    }

    /// All lines in order.
    pub fn lines(&self) -> impl Iterator<Item = &'a [u8]> + 'a {
        let data = self.data;
        self.lines
            .iter()
            .map(move |&(s, e)| &data[s as usize..e as usize])
    }

    /// The echo (first line).
    pub fn echo(&self) -> &'a [u8] {
        self.line(0).unwrap_or(&[])
    }

    /// Copies the lines out, e.g. to keep a block past the next [`Framer::push`].
    pub fn to_lines(&self) -> Vec<Vec<u8>> {
        self.lines().map(<[u8]>::to_vec).collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    /// Collecting lines.
    Filling,
    /// A block is complete and waits for [`Framer::next_block`].
    Ready,
    /// The block was handed out; cleared on the next push.
    Taken,
}

/// Splits a byte stream into reply blocks. See the [module docs](self).
#[derive(Debug, Clone)]
pub struct Framer {
    limits: Limits,
    data: Vec<u8>,
    lines: Vec<(u32, u32)>,
    /// Index of the first line of the block handed out (after dropped garbage).
    first: usize,
    line_start: usize,
    state: State,
    error: Option<FrameError>,
    /// Skipping the rest of an over-long line.
    skipping: bool,
    /// The previous byte was CR: a following LF belongs to the same line end.
    after_cr: bool,
    stats: FramerStats,
}

impl Default for Framer {
    fn default() -> Framer {
        Framer::new(Limits::default())
    }
}

/// Whether `line` looks like a status line: 2 characters and their sum, or a 1-character SCIP 1.1
/// status.
fn is_status(line: &[u8]) -> bool {
    match line {
        [_] => true,
        [a, b, s] => checksum(&[*a, *b]) == *s,
        _ => false,
    }
}

/// Whether `line` starts like a request echo: two capital letters.
fn looks_like_echo(line: &[u8]) -> bool {
    line.len() >= 2 && line[..2].iter().all(u8::is_ascii_uppercase)
}

impl Framer {
    /// A framer with the given limits. Its buffers are allocated once, up front.
    pub fn new(limits: Limits) -> Framer {
        Framer {
            limits,
            data: Vec::with_capacity(limits.max_block.min(16 * 1024)),
            lines: Vec::with_capacity(256),
            first: 0,
            line_start: 0,
            state: State::Filling,
            error: None,
            skipping: false,
            after_cr: false,
            stats: FramerStats::default(),
        }
    }

    /// Counters of what was seen and dropped so far.
    pub fn stats(&self) -> FramerStats {
        self.stats
    }

    /// Forgets any partial block and pending output (e.g. after reconnecting).
    pub fn reset(&mut self) {
        self.data.clear();
        self.lines.clear();
        self.line_start = 0;
        self.first = 0;
        self.state = State::Filling;
        self.error = None;
        self.skipping = false;
        self.after_cr = false;
    }

    /// Consumes bytes from `input` and returns how many it took.
    ///
    /// It stops early when a block or an error is ready: take it with [`Framer::next_block`], then
    /// push the rest. Returns 0 while something waits to be taken.
    pub fn push(&mut self, input: &[u8]) -> usize {
        if self.state == State::Taken {
            self.data.clear();
            self.lines.clear();
            self.line_start = 0;
            self.first = 0;
            self.state = State::Filling;
        }
        if self.state == State::Ready || self.error.is_some() {
            return 0;
        }
        let mut at = 0;
        while at < input.len() {
            if self.after_cr {
                self.after_cr = false;
                if input[at] == b'\n' {
                    at += 1;
                    continue;
                }
            }
            let rest = &input[at..];
            let Some(end) = memchr::memchr2(b'\n', b'\r', rest) else {
                self.append(rest);
                return input.len();
            };
            self.append(&rest[..end]);
            self.after_cr = rest[end] == b'\r';
            at += end + 1;
            if self.end_line() || self.error.is_some() {
                return at;
            }
        }
        at
    }

    /// Whether a complete block waits for [`Framer::next_block`].
    pub fn has_block(&self) -> bool {
        self.state == State::Ready
    }

    /// Takes a pending report of dropped input, if any.
    pub fn take_error(&mut self) -> Option<FrameError> {
        self.error.take()
    }

    /// The next complete block, or a report of dropped input, if any.
    pub fn next_block(&mut self) -> Option<Result<Block<'_>, FrameError>> {
        if let Some(err) = self.error.take() {
            return Some(Err(err));
        }
        if self.state != State::Ready {
            return None;
        }
        self.state = State::Taken;
        Some(Ok(Block {
            data: &self.data,
            lines: &self.lines[self.first..],
        }))
    }

    /// Pushes all of `input`, calling `f` for every block and error that completes.
    pub fn feed(&mut self, mut input: &[u8], mut f: impl FnMut(Result<Block<'_>, FrameError>)) {
        loop {
            let n = self.push(input);
            input = &input[n..];
            let mut any = false;
            while let Some(item) = self.next_block() {
                f(item);
                any = true;
            }
            // `push` only stops early when it produced something; nothing produced means done.
            if !any {
                return;
            }
        }
    }

    fn append(&mut self, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        if self.skipping {
            self.stats.dropped_bytes += bytes.len() as u64;
            return;
        }
        let line_len = self.data.len() - self.line_start + bytes.len();
        if line_len > self.limits.max_line {
            let lines_dropped = self.lines.len();
            self.drop_block(bytes.len());
            self.stats.long_lines += 1;
            self.skipping = true;
            self.error = Some(FrameError::LineTooLong {
                limit: self.limits.max_line,
                lines_dropped,
            });
        } else if self.data.len() + bytes.len() > self.limits.max_block {
            self.drop_block(bytes.len());
            self.stats.large_blocks += 1;
            self.skipping = true;
            self.error = Some(self.too_large());
        } else {
            self.data.extend_from_slice(bytes);
        }
    }

    fn too_large(&self) -> FrameError {
        FrameError::BlockTooLarge {
            limit_bytes: self.limits.max_block,
            limit_lines: self.limits.max_lines,
        }
    }

    fn drop_block(&mut self, extra: usize) {
        self.stats.dropped_bytes += (self.data.len() + extra) as u64;
        self.data.clear();
        self.lines.clear();
        self.line_start = 0;
    }

    /// Ends the current line; returns true when it completed a block.
    fn end_line(&mut self) -> bool {
        if self.skipping {
            // The rest of an over-long line ended; framing restarts with the next line.
            self.skipping = false;
            return false;
        }
        let start = self.line_start;
        let end = self.data.len();
        if start == end {
            if self.lines.is_empty() {
                self.stats.stray_empty_lines += 1;
                return false;
            }
            return self.complete();
        }
        if self.lines.len() >= self.limits.max_lines {
            self.drop_block(0);
            self.stats.large_blocks += 1;
            self.error = Some(self.too_large());
            return false;
        }
        self.lines.push((start as u32, end as u32));
        self.line_start = end;
        false
    }

    fn complete(&mut self) -> bool {
        let data = &self.data;
        let line = |i: usize| {
            let (s, e) = self.lines[i];
            &data[s as usize..e as usize]
        };
        let n = self.lines.len();
        self.first = 0;
        // Resynchronise only when the block does not already start like a reply (an echo begins
        // with a command's capital letters), so a reply with a corrupted status stays whole and
        // fails its checksum where it is parsed.
        if n >= 2 && !is_status(line(1)) && !looks_like_echo(line(0)) {
            if let Some(i) = (1..n - 1).find(|&i| is_status(line(i + 1))) {
                self.first = i;
                self.stats.garbage_lines += i as u64;
            }
        }
        self.stats.blocks += 1;
        self.state = State::Ready;
        true
    }
}

#[cfg(test)]
mod tests;

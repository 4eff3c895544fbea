//! Tests of [`framer`](super).

use super::*;

fn blocks(framer: &mut Framer, input: &[u8]) -> Vec<Result<Vec<Vec<u8>>, FrameError>> {
    let mut out = Vec::new();
    framer.feed(input, |b| out.push(b.map(|b| b.to_lines())));
    out
}

fn lines(ls: &[&str]) -> Vec<Vec<u8>> {
    ls.iter().map(|l| l.as_bytes().to_vec()).collect()
}

#[test]
fn splits_blocks_across_chunks_and_line_ends() {
    let stream = b"\n\nBM\n02R\n\n\r\nCR00\r\n03S\r\n\r\nQT\r00P\r\rVV\n00P\nPROT:SCIP 2.0;N\n\n";
    let want = vec![
        Ok(lines(&["BM", "02R"])),
        Ok(lines(&["CR00", "03S"])),
        Ok(lines(&["QT", "00P"])),
        Ok(lines(&["VV", "00P", "PROT:SCIP 2.0;N"])),
    ];
    assert_eq!(blocks(&mut Framer::default(), stream), want);
    let mut framer = Framer::default();
    let mut got = Vec::new();
    for byte in stream.chunks(1) {
        got.extend(blocks(&mut framer, byte));
    }
    assert_eq!(got, want);
    assert_eq!(framer.stats().blocks, 4);
    assert_eq!(framer.stats().stray_empty_lines, 3);
}

#[test]
fn drops_garbage_in_front_of_the_echo() {
    let mut framer = Framer::default();
    let got = blocks(&mut framer, b"\x00\xff junk\nmore junk\nBM\n00P\n\n");
    assert_eq!(got, vec![Ok(lines(&["BM", "00P"]))]);
    assert_eq!(framer.stats().garbage_lines, 2);
    // A reply whose status line is corrupted is kept whole (its checksum fails later).
    let got = blocks(&mut framer, b"MD0044072500000\n99c\nCl21B\n0Jj\n\n");
    assert_eq!(
        got,
        vec![Ok(lines(&["MD0044072500000", "99c", "Cl21B", "0Jj"]))]
    );
    assert_eq!(framer.stats().garbage_lines, 2);
}

#[test]
fn long_lines_and_blocks_are_dropped_not_buffered() {
    let limits = Limits {
        max_line: 8,
        max_block: 20,
        max_lines: 3,
    };
    let mut framer = Framer::new(limits);
    let mut input = b"BM\n".to_vec();
    input.extend(std::iter::repeat_n(b'x', 10_000));
    input.extend_from_slice(b"\nQT\n00P\n\n");
    let got = blocks(&mut framer, &input);
    assert_eq!(
        got,
        vec![
            Err(FrameError::LineTooLong {
                limit: 8,
                lines_dropped: 1
            }),
            Ok(lines(&["QT", "00P"]))
        ]
    );
    assert!(framer.data.capacity() <= 16 * 1024);
    let got = blocks(&mut framer, b"a\nb\nc\nd\n\nBM\n00P\n\n");
    let too_large = FrameError::BlockTooLarge {
        limit_bytes: 20,
        limit_lines: 3,
    };
    assert_eq!(got, vec![Err(too_large.clone()), Ok(lines(&["BM", "00P"]))]);
    let got = blocks(&mut framer, b"1234567\n1234567\n1234567\n\nQT\n00P\n\n");
    assert_eq!(got, vec![Err(too_large), Ok(lines(&["QT", "00P"]))]);
    assert_eq!(framer.stats().long_lines, 1);
    assert_eq!(framer.stats().large_blocks, 2);
}

#[test]
fn push_waits_until_the_block_is_taken() {
    let mut framer = Framer::default();
    let input = b"BM\n00P\n\nQT\n00P\n\n";
    let n = framer.push(input);
    assert_eq!(n, 8);
    assert_eq!(framer.push(&input[n..]), 0);
    assert_eq!(framer.next_block().unwrap().unwrap().echo(), b"BM");
    assert!(framer.next_block().is_none());
    assert_eq!(framer.push(&input[n..]), 8);
    let block = framer.next_block().unwrap().unwrap();
    assert_eq!((block.len(), block.line(1)), (2, Some(&b"00P"[..])));
}

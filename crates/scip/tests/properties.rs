//! Property tests of the sans-IO layer: round trips, chunking independence, no panics.

use proptest::prelude::*;
use scip::codec::{checksum, decode, decode_all, encode};
use scip::{Command, Framer, Request, Scan, ScanEncoding, ScanRange};

fn encoding() -> impl Strategy<Value = ScanEncoding> {
    prop_oneof![
        Just(ScanEncoding::Short),
        Just(ScanEncoding::Range),
        Just(ScanEncoding::RangeIntensity)
    ]
}

fn command() -> impl Strategy<Value = Command> {
    let range = (0u16..=9999, 0u16..=9999, 0u8..=99).prop_map(|(start, end, cluster)| ScanRange {
        start,
        end,
        cluster,
    });
    prop_oneof![
        Just(Command::Version),
        Just(Command::Parameters),
        Just(Command::Info),
        Just(Command::LaserOn),
        Just(Command::Quit),
        Just(Command::Reset),
        Just(Command::TimeEnter),
        Just(Command::TimeRead),
        Just(Command::TimeLeave),
        Just(Command::Scip20),
        (0u32..=999_999).prop_map(Command::BitRate),
        (0u8..=99).prop_map(Command::MotorSpeed),
        any::<bool>().prop_map(Command::HighSensitivity),
        (encoding(), range.clone())
            .prop_map(|(encoding, range)| Command::Single { encoding, range }),
        (encoding(), range, 0u8..=9, 0u8..=99).prop_map(|(encoding, range, skip, count)| {
            Command::Stream {
                encoding,
                range,
                skip,
                count,
            }
        }),
    ]
}

/// A reply stream: blocks of lines over the SCIP alphabet, with mixed line ends and stray empty
/// lines, plus the blocks a framer must return.
fn stream() -> impl Strategy<Value = (Vec<u8>, Vec<Vec<Vec<u8>>>)> {
    let line = proptest::collection::vec(0x30u8..=0x6F, 1..80);
    let block = proptest::collection::vec(line, 1..6);
    let ends = prop_oneof![Just(&b"\n"[..]), Just(&b"\r\n"[..]), Just(&b"\r"[..])];
    proptest::collection::vec((block, ends, 0usize..3), 0..8).prop_map(|blocks| {
        let mut bytes = Vec::new();
        let mut want = Vec::new();
        for (block, end, stray) in blocks {
            for _ in 0..stray {
                bytes.extend_from_slice(end);
            }
            for line in &block {
                bytes.extend_from_slice(line);
                bytes.extend_from_slice(end);
            }
            bytes.extend_from_slice(end);
            want.push(block);
        }
        (bytes, want)
    })
}

fn frame_all(framer: &mut Framer, chunks: &[&[u8]]) -> Vec<Vec<Vec<u8>>> {
    let mut out = Vec::new();
    for chunk in chunks {
        framer.feed(chunk, |b| out.push(b.expect("no limits hit").to_lines()));
    }
    out
}

proptest! {
    #[test]
    fn encodings_round_trip(value in any::<u32>(), width in 1usize..=4) {
        let masked = value & ((1u32 << (6 * width)) - 1);
        let chars = encode(value, width);
        prop_assert_eq!(chars.len(), width);
        prop_assert_eq!(decode(&chars).unwrap(), masked);
        let mut out = Vec::new();
        decode_all(&[chars.clone(), chars].concat(), width, &mut out).unwrap();
        prop_assert_eq!(out, vec![masked, masked]);
    }

    #[test]
    fn requests_round_trip(command in command(), tag in proptest::option::of("[A-Za-z0-9 ._+@]{0,16}")) {
        let request = Request { command, tag };
        let line = request.encode().unwrap();
        prop_assert_eq!(Request::parse(&line).unwrap(), request);
    }

    #[test]
    fn any_chunking_gives_the_same_blocks((bytes, want) in stream(), cuts in proptest::collection::vec(any::<prop::sample::Index>(), 0..10)) {
        let whole = frame_all(&mut Framer::default(), &[&bytes]);
        let mut at: Vec<usize> = cuts.iter().map(|c| c.index(bytes.len() + 1)).collect();
        at.sort_unstable();
        let mut chunks = Vec::new();
        let mut prev = 0;
        for a in at.into_iter().chain([bytes.len()]) {
            chunks.push(&bytes[prev..a]);
            prev = a;
        }
        let pieces = frame_all(&mut Framer::default(), &chunks);
        prop_assert_eq!(&pieces, &whole);
        // Only the garbage-before-echo rule can shorten a block; never add or reorder lines.
        prop_assert_eq!(whole.len(), want.len());
        for (got, want) in whole.iter().zip(&want) {
            prop_assert!(want.ends_with(got));
        }
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let mut framer = Framer::default();
        let mut scan = Scan::new();
        framer.feed(&bytes, |b| {
            if let Ok(block) = b {
                let _ = scan.decode(&block);
                let lines: Vec<&[u8]> = block.lines().collect();
                let _ = scip::reply::parse_parameters(&lines);
                let _ = Request::parse(block.echo());
            }
        });
        let _ = Request::parse(&bytes);
    }

    /// An MD scan of 11 steps (100-110) with random ranges decodes to them, and any one data
    /// character changed by one (a flipped low bit) is refused: the checksum catches it.
    #[test]
    fn a_changed_data_character_is_caught(
        ranges in proptest::collection::vec(0u32..(1 << 18), 11),
        at in any::<prop::sample::Index>(),
    ) {
        let data: Vec<u8> = ranges.iter().flat_map(|&r| encode(r, 3)).collect();
        let block = |line: &[u8]| {
            let mut b = b"MD0100011000001;MD00000222\n99b\nCl21B\n".to_vec();
            b.extend_from_slice(line);
            b.extend_from_slice(b"\n\n");
            b
        };
        let mut line = data.clone();
        line.push(checksum(&data));
        let decoded = decode_block(&block(&line));
        prop_assert_eq!(decoded.map(|s| s.ranges), Ok(ranges.clone()));
        let k = at.index(data.len());
        let mut bad = line.clone();
        bad[k] ^= 0x01;
        prop_assert!(decode_block(&block(&bad)).is_err(), "flipped character {k} accepted");
    }
}

/// Decodes the one block of `bytes` as a scan.
fn decode_block(bytes: &[u8]) -> Result<Scan, String> {
    let mut framer = Framer::default();
    let mut out = Err("no block".to_string());
    framer.feed(bytes, |b| {
        let mut scan = Scan::new();
        out = match b {
            Ok(block) => scan.decode(&block).map(|_| scan).map_err(|e| e.to_string()),
            Err(e) => Err(e.to_string()),
        };
    });
    out
}

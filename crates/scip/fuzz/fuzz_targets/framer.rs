//! Fuzzes the framer and everything that reads its blocks: arbitrary bytes in arbitrary chunks
//! must never panic, never exceed the limits, and frame the same whatever the chunking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scip::{Framer, Info, Limits, Request, Scan, Version};

fn frame(chunks: &[&[u8]], limits: Limits) -> Vec<Result<Vec<Vec<u8>>, scip::FrameError>> {
    let mut framer = Framer::new(limits);
    let mut scan = Scan::new();
    let mut out = Vec::new();
    for chunk in chunks {
        framer.feed(chunk, |item| {
            if let Ok(block) = &item {
                assert!(block.lines().all(|l| !l.is_empty() && l.len() <= limits.max_line));
                assert!(block.len() <= limits.max_lines);
                let _ = scan.decode(block);
                let lines: Vec<&[u8]> = block.lines().collect();
                let _ = scip::reply::parse_parameters(&lines);
                let _ = Version::parse(&lines);
                let _ = Info::parse(&lines);
                let _ = Request::parse(block.echo());
            }
            out.push(item.map(|b| b.to_lines()));
        });
    }
    out
}

fuzz_target!(|data: &[u8]| {
    // The first byte picks a chunk size, so one input exercises two chunkings.
    let Some((&split, bytes)) = data.split_first() else { return };
    let limits = Limits { max_line: 96, max_block: 2048, max_lines: 64 };
    let whole = frame(&[bytes], limits);
    let size = usize::from(split).max(1);
    let chunks: Vec<&[u8]> = bytes.chunks(size).collect();
    assert_eq!(frame(&chunks, limits), whole);
});

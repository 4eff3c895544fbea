//! Decoding cost of one scan, from encoded reply bytes through the framer and the scan decoder:
//! a UBG-04LX `MD` scan (682 steps) and a UTM-30LX `ME` scan (1081 steps with intensities).
//!
//! Run: `cargo bench -p ltgad-scip --bench decode`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use scip::{Command, Framer, Request, Scan, ScanEncoding, ScanRange};
use std::hint::black_box;

fn block(encoding: ScanEncoding, start: u16, end: u16) -> Vec<u8> {
    let range = ScanRange {
        start,
        end,
        cluster: 0,
    };
    let command = Command::Stream {
        encoding,
        range,
        skip: 0,
        count: 0,
    };
    let echo = Request::new(command).encode().unwrap();
    common::scan_block(&echo[..echo.len() - 1], b"99", 1234, 0, &command, b"\n")
}

fn decode(c: &mut Criterion) {
    let mut group = c.benchmark_group("framer+decode");
    for (name, bytes, values) in [
        (
            "UBG-04LX MD 682 steps",
            block(ScanEncoding::Range, 44, 725),
            682,
        ),
        (
            "UTM-30LX ME 1081 steps",
            block(ScanEncoding::RangeIntensity, 0, 1080),
            1081,
        ),
    ] {
        let mut framer = Framer::default();
        let mut scan = Scan::new();
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut input = black_box(&bytes[..]);
                while !input.is_empty() {
                    let n = framer.push(input);
                    input = &input[n..];
                    if let Some(Ok(block)) = framer.next_block() {
                        scan.decode(&block).unwrap();
                    }
                }
                assert_eq!(scan.ranges.len(), values);
                black_box(scan.ranges[values / 2])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, decode);
criterion_main!(benches);

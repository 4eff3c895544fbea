//! Untrusted files: every truncation and a spread of corruptions give what is readable and then
//! one error naming the problem, never a panic; a file cut after a flush gives every scan
//! flushed before the cut.

mod common;

use geom::Mounting;
use record::{Entry, McapSink, Reader, RecordError, RunInfo, SinkOptions};
use scip::{Model, Version};
use std::path::Path;

/// A small finished recording: 12 scans with predictions, flushed every 4 scans. Returns the
/// file's bytes and the file size after each flush.
fn small_recording(path: &Path) -> (Vec<u8>, Vec<u64>) {
    let options = SinkOptions {
        sync: false,
        ..SinkOptions::default()
    };
    let run = RunInfo::new("test", Mounting::default());
    let mut sink = McapSink::create(path, &run, 0, &options).unwrap();
    sink.sensor(&Model::Ubg04lxF01.parameters(), &Version::default(), None)
        .unwrap();
    let mut flushed = Vec::new();
    for (i, f) in common::walk(12, 40.0, 0.0, 1).iter().enumerate() {
        sink.scan(&(&f.scan).into()).unwrap();
        sink.prediction(&f.prediction).unwrap();
        if i % 4 == 3 {
            sink.flush().unwrap();
            flushed.push(sink.bytes());
        }
    }
    sink.finish().unwrap();
    (std::fs::read(path).unwrap(), flushed)
}

/// Reads `bytes` as a file: the scans read and the error that ended the stream, if any.
fn read_bytes(dir: &Path, bytes: &[u8]) -> (usize, Option<RecordError>) {
    let path = dir.join("damaged.mcap");
    std::fs::write(&path, bytes).unwrap();
    let mut scans = 0;
    for entry in Reader::open(&path).unwrap() {
        match entry {
            Ok(Entry::Scan(_)) => scans += 1,
            Ok(_) => {}
            Err(e) => return (scans, Some(e)),
        }
    }
    (scans, None)
}

#[test]
fn every_truncation_reads_the_flushed_scans_then_says_truncated() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, flushed) = small_recording(&dir.path().join("full.mcap"));
    let (all, err) = read_bytes(dir.path(), &bytes);
    assert_eq!((all, err.is_none()), (12, true));
    // Every cut in the data section; past the last flush only the summary is lost.
    let data_end = *flushed.last().unwrap() as usize;
    for cut in (0..data_end)
        .step_by(29)
        .chain((data_end..bytes.len()).step_by(89))
    {
        let (scans, err) = read_bytes(dir.path(), &bytes[..cut]);
        let whole_chunks = flushed.iter().filter(|&&f| f as usize <= cut).count();
        assert!(
            scans >= 4 * whole_chunks,
            "cut at {cut}: {scans} scans, {whole_chunks} chunks were complete"
        );
        let err = err.unwrap_or_else(|| panic!("cut at {cut} of {} read as complete", bytes.len()));
        let text = err.to_string();
        assert!(text.contains("damaged.mcap"), "{text}");
        match err {
            RecordError::Truncated { size, .. } => assert_eq!(size, cut as u64),
            RecordError::Corrupt { .. } if cut < 8 => {}
            other => panic!("cut at {cut}: {other}"),
        }
    }
}

#[test]
fn corruption_is_an_error_naming_what_is_wrong_never_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, _) = small_recording(&dir.path().join("full.mcap"));
    let mut errors = 0;
    // Flip bits all over the file (magic, lengths, chunk bodies, CRCs, summary, footer).
    for at in (0..bytes.len()).step_by(61) {
        for bit in [0x01u8, 0x80] {
            let mut damaged = bytes.clone();
            damaged[at] ^= bit;
            let (scans, err) = read_bytes(dir.path(), &damaged);
            assert!(scans <= 12);
            if let Some(err) = err {
                errors += 1;
                let text = err.to_string();
                assert!(text.contains("damaged.mcap") && text.len() > 40, "{text}");
            }
        }
    }
    // Most flips land in compressed chunk data, where the chunk CRC catches them.
    let flips = 2 * bytes.len().div_ceil(61);
    assert!(
        errors * 10 >= flips * 8,
        "only {errors} of {flips} flips were noticed"
    );

    let (_, err) = read_bytes(dir.path(), b"not an MCAP file at all, but long enough");
    let text = err.unwrap().to_string();
    assert!(text.contains("magic"), "{text}");
    let (_, err) = read_bytes(dir.path(), b"");
    assert!(
        matches!(err, Some(RecordError::Truncated { size: 0, .. })),
        "{err:?}"
    );
}

#[test]
fn a_flip_inside_a_chunk_is_named_by_the_chunk_it_is_in() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, _) = small_recording(&dir.path().join("full.mcap"));
    // The chunks, from the file's own index (mcap's summary reader).
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.len() >= 3);
    for chunk in &summary.chunk_indexes {
        let start = chunk.chunk_start_offset;
        let flip = (start + chunk.chunk_length - 40) as usize;
        let mut damaged = bytes.clone();
        damaged[flip] ^= 0x01;
        let (_, err) = read_bytes(dir.path(), &damaged);
        let err = err.expect("a flipped chunk byte is noticed");
        let text = err.to_string();
        assert!(
            text.contains(&format!("chunk record at byte {start}:")),
            "flip at {flip} in the chunk at {start}: {text}"
        );
        match err {
            RecordError::Corrupt {
                damage: Some(d), ..
            } => {
                assert!(d.offset <= flip as u64 && (flip as u64) < start + chunk.chunk_length);
            }
            other => panic!("{other:?}"),
        }
    }
    // A flipped byte in a metadata value (outside the chunks, no CRC of its own): the data
    // section's CRC catches it, and the records it could be are named.
    let at = bytes
        .windows(12)
        .position(|w| w == b"command_line")
        .expect("the run record");
    let mut damaged = bytes.clone();
    damaged[at + 2] ^= 0x01;
    let (_, err) = read_bytes(dir.path(), &damaged);
    let text = err.expect("noticed").to_string();
    assert!(text.contains("metadata record `ltgad` at byte"), "{text}");

    // A damaged length field: named at the record whose header it is.
    let first = summary.chunk_indexes[0].chunk_start_offset as usize;
    let mut damaged = bytes.clone();
    damaged[first + 8] = 0x7f;
    let (_, err) = read_bytes(dir.path(), &damaged);
    let text = err.unwrap().to_string();
    assert!(
        text.contains(&format!("chunk record at byte {first} claims")),
        "{text}"
    );
}

#[test]
fn a_scan_whose_angles_do_not_fit_the_sensor_is_a_bad_message() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, _) = small_recording(&dir.path().join("full.mcap"));
    // Recompress nothing: edit the sensor record's ARES (outside the chunks), which moves
    // every scan off whole steps of the layout.
    let at = bytes
        .windows(8)
        .position(|w| w == b"ARES\x04\x00\x00\x00")
        .expect("the sensor record has ARES");
    let mut edited = bytes.clone();
    edited[at + 8..at + 12].copy_from_slice(b"1000");
    let (scans, err) = read_bytes(dir.path(), &edited);
    assert_eq!(scans, 0);
    let text = err.unwrap().to_string();
    assert!(
        text.contains("message 1 on /scan") || text.contains("on /scan"),
        "{text}"
    );
    assert!(text.contains("do not fall on whole steps"), "{text}");
}

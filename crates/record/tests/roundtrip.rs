//! A recording written by the recorder's thread reads back as written: scans value for value,
//! predictions as the JSON the CLI prints, metadata, transforms and diagnostics; log times never
//! decrease; a directory destination splits by log time.

mod common;

use geom::Mounting;
use record::{
    metadata, Destination, DiagnosticEvent, Entry, Reader, Recorder, RecorderOptions, RunInfo,
    State,
};
use scip::{Counter, Counters, Info, Model, Version};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

fn run_info() -> RunInfo {
    let mut run = RunInfo::new(
        "9.9.9",
        Mounting {
            upside_down: true,
            yaw: 0.2,
            offset: [0.0, -0.05],
        },
    );
    run.command_line = vec!["ltgad".into(), "run".into(), "--record".into(), "x".into()];
    run.config.insert("source".into(), "simulated".into());
    run
}

fn read_all(path: &std::path::Path) -> Vec<Entry> {
    Reader::open(path)
        .unwrap()
        .map(|e| e.unwrap_or_else(|err| panic!("{err}")))
        .collect()
}

/// Made-up parameters of stride `k` (all fields set, so each one is compared).
fn gait_parameters(p: &record::Prediction, k: usize) -> record::GaitParameters {
    let stat = |mean: f64, sd: f64| geom::summary::Stat {
        mean,
        sd: Some(sd),
        cv_pct: Some(100.0 * sd / mean),
        n: k + 1,
    };
    let t = 1.2 + 0.1 * k as f64;
    let summary = geom::summary::Summary {
        strides: k + 1,
        strides_excluded: k % 2,
        steps: 2 * k + 2,
        steps_excluded: 1,
        bouts: 1,
        turns: k % 2,
        turning_strides: k % 2,
        walking_time_s: t * (k + 1) as f64,
        cadence_steps_per_min: Some(120.0 / t),
        stride_time_s: Some(stat(t, 0.05)),
        step_time_s: Some(stat(t / 2.0, 0.03)),
        step_time_left_s: Some(stat(t / 2.0 + 0.01, 0.02)),
        step_time_right_s: Some(stat(t / 2.0 - 0.01, 0.02)),
        double_support_pct: Some(stat(24.5, 2.0)),
        stance_left_pct: Some(stat(62.0, 1.5)),
        stance_right_pct: Some(stat(61.0, 1.5)),
        swing_left_pct: Some(stat(38.0, 1.5)),
        swing_right_pct: Some(stat(39.0, 1.5)),
        step_length_m: Some(stat(0.31, 0.04)),
        step_length_left_m: Some(stat(0.32, 0.04)),
        step_length_right_m: None,
        step_width_m: Some(stat(0.12, 0.01)),
        speed_m_per_s: Some(stat(0.52, 0.05)),
        symmetry: geom::summary::Symmetry {
            step_time_pct: Some(3.3),
            stance_pct: Some(1.6),
            swing_pct: None,
            step_length_pct: None,
        },
    };
    record::GaitParameters {
        timestamp_ms: p.timestamp_ms,
        host_time_ns: p.host_time_ns,
        segment: p.segment,
        window_s: 60.0,
        parameters: summary,
    }
}

#[test]
fn everything_written_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let frames = common::walk(120, 40.0, 0.0, 3);
    let recorder = Recorder::start(
        Destination::File(path.clone()),
        run_info(),
        RecorderOptions {
            block_when_full: true,
            ..RecorderOptions::default()
        },
    )
    .unwrap();
    let params = Model::Ubg04lxF01.parameters();
    let version = Version {
        serial: "H1234567".into(),
        ..Version::default()
    };
    let info = Info {
        entries: vec![("STAT".into(), "Sensor works well.".into())],
    };
    let counters = Arc::new(Counters::default());
    recorder.counters(counters.clone());
    recorder.sensor(&params, &version, Some(&info));
    recorder.models(BTreeMap::from([(
        "spec".to_string(),
        "{\"name\":\"test\"}".to_string(),
    )]));
    let before = common::HOST_START_NS - 1_000_000;
    recorder.event_at(
        DiagnosticEvent::Connected,
        "connected to UBG-04LX-F01",
        before,
    );
    // A stride's parameters after every 48th scan, stamped with that scan.
    let mut strides = Vec::new();
    for (i, f) in frames.iter().enumerate() {
        counters.add(Counter::Scans);
        recorder.scan(&f.scan);
        recorder.prediction(&f.prediction);
        if i % 48 == 47 {
            let g = gait_parameters(&f.prediction, strides.len());
            recorder.gait_parameters(&g);
            strides.push(g);
        }
    }
    let status = recorder.finish().unwrap();
    assert_eq!(status.state, State::Finished);
    assert_eq!(status.dropped, 0);
    assert_eq!(status.bytes, std::fs::metadata(&path).unwrap().len());

    let entries = read_all(&path);
    let meta: BTreeMap<&str, &BTreeMap<String, String>> = entries
        .iter()
        .filter_map(|e| match e {
            Entry::Metadata { name, fields } => Some((name.as_str(), fields)),
            _ => None,
        })
        .collect();
    let run = meta[metadata::RUN];
    assert_eq!(run["version"], "9.9.9");
    assert_eq!(run["command_line"], r#"["ltgad","run","--record","x"]"#);
    assert_eq!(run["source"], "simulated");
    assert!(
        metadata::parse_mounting(&run["mounting"])
            .unwrap()
            .upside_down
    );
    assert_eq!(
        metadata::parse_parameters(meta[metadata::SENSOR]),
        Ok(params.clone())
    );
    assert_eq!(meta[metadata::SENSOR]["SERI"], "H1234567");
    assert_eq!(meta[metadata::SENSOR]["II.STAT"], "Sensor works well.");
    assert_eq!(meta[metadata::MODELS]["spec"], "{\"name\":\"test\"}");

    let geometry = geom::ScanGeometry::from(&params);
    let scans: Vec<_> = entries
        .iter()
        .filter_map(|e| match e {
            Entry::Scan(s) => Some(s),
            _ => None,
        })
        .collect();
    assert_eq!(scans.len(), frames.len());
    for (got, f) in scans.iter().zip(&frames) {
        let want: Vec<u32> = f
            .scan
            .ranges
            .iter()
            .map(|&r| if geometry.is_valid_range(r) { r } else { 0 })
            .collect();
        assert_eq!(got.ranges_mm, want);
        assert_eq!((got.first_step, got.cluster), (44, 1));
        assert_eq!(got.sensor_time_ms, f.scan.sensor_time_ms);
        assert_eq!(got.host_time_ns, f.scan.host_time_ns);
        let back = got.to_scan();
        assert_eq!(
            (back.range, back.sensor_time_ms),
            (f.scan.range, f.scan.sensor_time_ms)
        );
        // The pipeline sees the same points from the replayed scan.
        let points = |s: &scip::Scan| {
            let mut out = Vec::new();
            let m = Mounting::default();
            geometry.points_into(&m, u32::from(s.range.start), 1, &s.ranges, &mut out);
            out
        };
        assert_eq!(points(&back), points(&f.scan));
    }

    let predictions: Vec<_> = entries
        .iter()
        .filter_map(|e| match e {
            Entry::Prediction(p) => Some(p),
            _ => None,
        })
        .collect();
    assert_eq!(predictions.len(), frames.len());
    for (got, f) in predictions.iter().zip(&frames) {
        let line = |p: &record::Prediction| serde_json::to_string(p).unwrap();
        assert_eq!(line(got), line(&f.prediction));
    }

    let recorded: Vec<_> = entries
        .iter()
        .filter_map(|e| match e {
            Entry::GaitParameters(g) => Some(**g),
            _ => None,
        })
        .collect();
    assert_eq!(recorded, strides);
    assert_eq!(recorded[1].parameters.stride_time_s.unwrap().sd, Some(0.05));

    let diagnostics: Vec<_> = entries
        .iter()
        .filter_map(|e| match e {
            Entry::Diagnostics(d) => Some(d),
            _ => None,
        })
        .collect();
    assert_eq!(diagnostics[0].event, DiagnosticEvent::Connected);
    assert_eq!(diagnostics[0].detail, "connected to UBG-04LX-F01");
    // 120 scans at 40 Hz span 2.975 s: periodic reports at 1 s and 2 s of log time.
    let periodic: Vec<_> = diagnostics
        .iter()
        .filter(|d| d.event == DiagnosticEvent::Periodic)
        .collect();
    assert_eq!(periodic.len(), 2, "{diagnostics:?}");
    assert_eq!(periodic[0].latency_us.count, 40);
    assert!(periodic[1].counters.scans >= 80, "{:?}", periodic[1]);
    assert!(entries
        .iter()
        .any(|e| matches!(e, Entry::Transform(t) if t.child_frame_id == "laser")));

    let mut last = 0;
    for log_time in Reader::open(&path)
        .unwrap()
        .filter_map(|e| match e.unwrap() {
            Entry::Scan(s) => Some(s.host_time_ns),
            Entry::Other { log_time, .. } => Some(log_time),
            Entry::Diagnostics(d) => Some(d.host_time_ns),
            Entry::GaitParameters(g) => Some(g.host_time_ns),
            _ => None,
        })
    {
        assert!(log_time >= last, "log times go back: {log_time} < {last}");
        last = log_time;
    }
}

#[test]
fn a_directory_gets_one_file_per_split_each_complete() {
    let dir = tempfile::tempdir().unwrap();
    let frames = common::walk(100, 40.0, 0.0, 4);
    let recorder = Recorder::start(
        Destination::Directory {
            dir: dir.path().join("runs"),
            split: Duration::from_secs(1),
        },
        run_info(),
        RecorderOptions {
            block_when_full: true,
            ..RecorderOptions::default()
        },
    )
    .unwrap();
    recorder.sensor(&Model::Ubg04lxF01.parameters(), &Version::default(), None);
    for f in &frames {
        recorder.scan(&f.scan);
        recorder.prediction(&f.prediction);
    }
    let status = recorder.finish().unwrap();
    let mut files: Vec<_> = std::fs::read_dir(dir.path().join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    // 100 scans at 40 Hz: 2.475 s of log time, split every second → 3 files.
    assert_eq!((files.len(), status.files), (3, 3), "{files:?}");
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into())
        .collect();
    // The first file is named when the recorder starts (now), the next ones by the host time
    // of their first scan (the simulated walk's clock).
    assert_eq!(
        names[..2],
        ["ltgad-20251206T054641Z.mcap", "ltgad-20251206T054642Z.mcap"]
    );
    assert!(
        names[2] > names[1] && names[2].ends_with("Z.mcap"),
        "{names:?}"
    );
    assert_eq!(status.path, files[1]);
    let mut total = 0;
    for file in &files {
        let entries = read_all(file);
        let scans = entries
            .iter()
            .filter(|e| matches!(e, Entry::Scan(_)))
            .count();
        assert!(
            entries
                .iter()
                .any(|e| matches!(e, Entry::Metadata { name, .. } if name == "sensor")),
            "{} has no sensor record",
            file.display()
        );
        total += scans;
    }
    assert_eq!(total, 100);
}

#[test]
fn a_writer_that_never_flushes_still_closes_a_chunk_every_second_of_log_time() {
    // The sink alone, no clock-driven flushes: as if the writer thread ran 5 s behind.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("late.mcap");
    let options = record::SinkOptions {
        sync: false,
        ..record::SinkOptions::default()
    };
    let mut sink = record::McapSink::create(&path, &run_info(), 0, &options).unwrap();
    sink.sensor(&Model::Ubg04lxF01.parameters(), &Version::default(), None)
        .unwrap();
    let frames = common::walk(200, 40.0, 0.0, 5);
    for f in &frames {
        sink.scan(&(&f.scan).into()).unwrap();
        sink.prediction(&f.prediction).unwrap();
    }
    sink.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    // 200 scans 25 ms apart span 4.975 s: five chunks of at most 1 s each (besides the one of
    // the schema and channel records, which holds no message).
    let spans: Vec<u64> = summary
        .chunk_indexes
        .iter()
        .filter(|c| !c.message_index_offsets.is_empty())
        .map(|c| c.message_end_time - c.message_start_time)
        .collect();
    assert_eq!(spans.len(), 5, "{spans:?}");
    assert!(spans.iter().all(|&s| s <= 1_000_000_000), "{spans:?}");
    // Every chunk starts with the transform, so each one alone places the scans.
    let entries = read_all(&path);
    let transforms = entries
        .iter()
        .filter(|e| matches!(e, Entry::Transform(_)))
        .count();
    assert_eq!(transforms, 5);
    assert_eq!(
        entries
            .iter()
            .filter(|e| matches!(e, Entry::Scan(_)))
            .count(),
        200
    );
}

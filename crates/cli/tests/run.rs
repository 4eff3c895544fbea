//! `ltgad run` end to end: the built-in simulated walker sensor, served over loopback TCP, read by
//! the supervised driver, tracked by the inference pipeline on the shipped models.

use std::process::{Command, Stdio};
use std::time::Duration;

mod common;
use common::ltgad;

/// Sends `sig` (`INT`, `TERM`) to a child.
fn signal(child: &std::process::Child, sig: &str) {
    let status = Command::new("kill")
        .args([format!("-{sig}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// A simulated walker sensor with `faults` on a free loopback port, given time to listen.
fn sim_sensor(faults: &[&str]) -> (std::process::Child, String) {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let sensor = ltgad()
        .args(["sim", "sensor", "--tcp", &addr, "--scene", "walker"])
        .args(faults)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    (sensor, addr)
}

/// The JSON lines of a run's stdout.
fn json_lines(stdout: &[u8]) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn run_simulate_tracks_legs_and_gait_for_five_seconds() {
    let out = ltgad()
        .args([
            "run",
            "--simulate",
            "--duration",
            "5",
            "--format",
            "jsonl",
            "--seed",
            "4",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("simulated UBG-04LX-F01"), "{stderr}");
    let lines = json_lines(&out.stdout);
    // 5 s at the UBG's 28 ms period is at most 179 scans; connecting takes a little of it.
    assert!(
        (120..=179).contains(&lines.len()),
        "{} scans in 5 s",
        lines.len()
    );
    let mut last_ms = None;
    let mut phases = std::collections::BTreeSet::new();
    let mut ordered = 0;
    for l in &lines {
        assert_eq!(l["segment"], 0, "{l}");
        let ms = l["timestamp_ms"].as_u64().unwrap();
        if let Some(prev) = last_ms {
            assert_eq!(ms - prev, 28, "UBG scans 28 ms apart");
        }
        last_ms = Some(ms);
        assert!(l["host_time_ns"].as_u64().unwrap() > 1_700_000_000_000_000_000);
        assert!(l["latency_us"].as_u64().unwrap() > 0);
        let (r, lf) = (&l["legs"]["right"], &l["legs"]["left"]);
        for leg in [r, lf] {
            let y = leg["y"].as_f64().unwrap();
            assert!((0.2..=1.2).contains(&y), "leg outside the box: {l}");
            assert!(
                leg["vx"].as_f64().unwrap().abs() < 5.0 && leg["vy"].as_f64().unwrap().abs() < 5.0,
                "{l}"
            );
            assert!(leg["occluded"].is_boolean(), "{l}");
        }
        if r["x"].as_f64().unwrap() < lf["x"].as_f64().unwrap() {
            ordered += 1;
        }
        let p: Vec<f64> = l["gait"]["probabilities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-4, "{l}");
        let code = l["gait"]["code"].as_u64().unwrap();
        let best = (0..4).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap() as u64 + 1;
        assert_eq!(code, best, "phase is the most probable one: {l}");
        let names = ["LDS", "LS/RW", "RDS", "RS/LW"];
        assert_eq!(l["gait"]["phase"], names[code as usize - 1]);
        phases.insert(code);
    }
    // The right leg (x < 0) stays right of the left one, and a 5 s walk goes through every phase.
    assert!(
        ordered * 10 >= lines.len() * 9,
        "{ordered} of {} frames with x_right < x_left",
        lines.len()
    );
    assert_eq!(phases.len(), 4, "phases seen: {phases:?}");
    assert!(stderr.contains("1 segments, 0 discontinuities"), "{stderr}");
}

#[test]
fn a_dropped_connection_starts_a_new_segment() {
    let (mut sensor, addr) = sim_sensor(&["--drop-after", "40"]);
    let out = ltgad()
        .args(["run", "--tcp", &addr, "--scans", "90", "--format", "jsonl"])
        .output()
        .unwrap();
    let _ = sensor.kill();
    let _ = sensor.wait();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let segments: Vec<u64> = json_lines(&out.stdout)
        .iter()
        .map(|l| l["segment"].as_u64().unwrap())
        .collect();
    assert_eq!(segments.len(), 90);
    let first_new = segments
        .iter()
        .position(|&s| s > 0)
        .expect("a second segment");
    assert!(
        segments[..first_new].iter().all(|&s| s == 0)
            && segments[first_new..]
                .iter()
                .all(|&s| s == segments[first_new])
    );
    assert!(
        (35..=41).contains(&first_new),
        "reset after about 40 scans, at {first_new}: {stderr}"
    );
    assert!(stderr.contains("reconnected to"), "{stderr}");
    // the old segment ended at the lost link (its last frames out then), counted once
    assert!(stderr.contains(" 2 segments, "), "{stderr}");
}

#[test]
fn run_without_models_or_onnx_runtime_says_what_to_do() {
    let out = ltgad()
        .args(["run", "--models", "/nonexistent/models", "--scans", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("/nonexistent/models") && stderr.contains("model-spec.json"),
        "{stderr}"
    );

    // A copy of the binary far from the project's .venv, with a library that is not ONNX Runtime.
    let dir = std::env::temp_dir().join(format!("ltgad-noort-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("ltgad");
    std::fs::copy(env!("CARGO_BIN_EXE_ltgad"), &exe).unwrap();
    let fake = dir.join("libonnxruntime.so");
    std::fs::write(&fake, b"not a library").unwrap();
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let out = Command::new(&exe)
        .args(["run", "--scans", "1", "--models"])
        .arg(&models)
        .current_dir(&dir)
        .env_remove("VIRTUAL_ENV")
        .env_remove("ORT_DYLIB_PATH")
        .env("LD_LIBRARY_PATH", "")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no usable ONNX Runtime library found"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&fake.display().to_string()),
        "the bad candidate is listed: {stderr}"
    );
    assert!(stderr.contains("pip install 'onnxruntime"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_keeps_retrying_an_unreachable_sensor_until_interrupted() {
    // Nothing listens on port 1: the supervisor retries with backoff and says why, once (the
    // reason does not change); interrupted without a scan tracked, the run exits 1.
    let child = ltgad()
        .args(["run", "--tcp", "127.0.0.1:1"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr.matches("waiting for sensor at 127.0.0.1:1").count(),
        1,
        "{stderr}"
    );
    assert!(stderr.contains("0 scans"), "{stderr}");
    assert!(stderr.contains("no scan tracked"), "{stderr}");

    let out = ltgad()
        .args(["run", "--tcp", "127.0.0.1:notaport"])
        .output()
        .unwrap();
    assert!(common::failed(&out, 2).contains("notaport"));
}

#[test]
fn run_rejects_two_transports() {
    let out = ltgad()
        .args(["run", "--tcp", "a", "--serial", "b"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_stalled_sensor_is_reported_and_sigterm_stops_cleanly() {
    let (mut sensor, addr) = sim_sensor(&["--stall-after", "30", "--stall-ms", "2500"]);
    let run = ltgad()
        .args(["run", "--tcp", &addr, "--status-every", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(4000));
    signal(&run, "TERM");
    let out = run.wait_with_output().unwrap();
    let _ = sensor.kill();
    let _ = sensor.wait();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "SIGTERM ends the run cleanly: {stderr}"
    );
    let lines: Vec<&str> = stdout.lines().collect();
    // Status lines keep coming once a second while no scan arrives, and say so.
    assert!(lines.len() >= 3, "{stdout}");
    assert!(!lines[0].contains("STALLED"), "scans flow first: {stdout}");
    assert!(lines.iter().any(|l| l.contains("STALLED")), "{stdout}");
    assert!(
        lines.iter().all(|l| l.contains(" Hz  latency p50")),
        "{stdout}"
    );
    assert!(
        stderr.contains("scans in") && stderr.contains("segments"),
        "summary on stderr: {stderr}"
    );
}

//! Recordings end to end: `ltgad run --record` over a connection that drops, `ltgad replay`
//! reproducing its predictions byte for byte (latency aside, which measures each run), and
//! `ltgad recording info` on complete, truncated and damaged files.

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

mod common;
use common::{ltgad, ok};

/// The JSON lines of stdout with `"latency_us":N` cut out, as text.
fn lines_without_latency(stdout: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| {
            let at = l.rfind(",\"latency_us\":").unwrap_or_else(|| panic!("{l}"));
            l[..at].to_string()
        })
        .collect()
}

/// 90 scans of the simulated walker over TCP with the link dropped after 40, recorded to `path`:
/// the JSON lines and the run's stderr.
fn record_dropped_run(path: &Path) -> (Vec<String>, String) {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let mut sensor = ltgad()
        .args(["sim", "sensor", "--tcp", &addr, "--scene", "walker"])
        .args(["--drop-after", "40"])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let out = ltgad()
        .args(["run", "--tcp", &addr, "--scans", "90", "--format", "jsonl"])
        .arg("--record")
        .arg(path)
        .output()
        .unwrap();
    let _ = sensor.kill();
    let _ = sensor.wait();
    let stderr = ok(&out);
    assert!(stderr.contains("reconnected to"), "{stderr}");
    (lines_without_latency(&out.stdout), stderr)
}

/// `recording info --json` of a file that must read (complete or truncated: exit 0).
fn info(path: &Path) -> serde_json::Value {
    info_exiting(path, 0)
}

/// `recording info --json` of a file, exiting with `code`.
fn info_exiting(path: &Path, code: i32) -> serde_json::Value {
    let out = ltgad()
        .args(["recording", "info", "--json"])
        .arg(path)
        .output()
        .unwrap();
    common::failed(&out, code);
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn replay_reproduces_a_recorded_run_across_a_dropped_connection() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let (live, run_stderr) = record_dropped_run(&path);
    assert_eq!(live.len(), 90);
    assert!(
        live.iter().any(|l| !l.contains("\"segment\":0,")),
        "a second segment"
    );

    let out = ltgad()
        .args(["replay", "--format", "jsonl"])
        .arg(&path)
        .arg("--record")
        .arg(dir.path().join("again.mcap"))
        .output()
        .unwrap();
    let stderr = ok(&out);
    assert_eq!(lines_without_latency(&out.stdout), live);
    assert!(
        stderr.contains("90 of 90 recorded predictions reproduced exactly"),
        "{stderr}"
    );
    // The replay's own recording replays to the same predictions again.
    let out = ltgad()
        .arg("replay")
        .arg(dir.path().join("again.mcap"))
        .output()
        .unwrap();
    let stderr = ok(&out);
    assert!(
        stderr.contains("90 of 90 recorded predictions reproduced exactly"),
        "{stderr}"
    );

    let i = info(&path);
    assert_eq!(
        (i["status"].as_str(), i["scans"].as_u64()),
        (Some("complete"), Some(90))
    );
    assert_eq!(i["predictions"], 90);
    // The run's own count ("N discontinuities" in its summary), and the reconnect apart.
    let run_count: u64 = run_stderr
        .split(" discontinuities")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{run_stderr}"));
    assert_eq!(i["discontinuities"].as_u64(), Some(run_count), "{i}");
    assert!(run_count >= 1, "{run_stderr}");
    assert_eq!(i["reconnects"], 1, "{i}");
    assert_eq!(i["clock_restarts"], 0, "{i}");
    assert!(i["mounting"].as_str().unwrap().contains("yaw_deg"), "{i}");
    assert!(i["segments"].as_u64().unwrap() >= 2, "{i}");
    assert!(
        i["gaps"].as_u64().unwrap() >= 1,
        "the reconnect is a gap: {i}"
    );
    assert!(
        (i["scan_period_ms"].as_f64().unwrap() - 28.0).abs() < 1.0,
        "{i}"
    );
    assert!(
        i["sensor"].as_str().unwrap().starts_with("UBG-04LX-F01"),
        "{i}"
    );
    assert!(
        i["models"].as_str().unwrap().starts_with("tracker.onnx "),
        "{i}"
    );
}

#[test]
fn truncated_files_replay_up_to_the_cut_and_damaged_ones_fail_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let out = ltgad()
        .args([
            "run",
            "--simulate",
            "--scans",
            "80",
            "--seed",
            "2",
            "--format",
            "jsonl",
        ])
        .arg("--record")
        .arg(&path)
        .output()
        .unwrap();
    ok(&out);
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.path().join("cut.mcap");
    // A third in: past the schemas, inside the scans (the summary repeats the schemas at the end).
    std::fs::write(&cut, &bytes[..bytes.len() / 3]).unwrap();
    let i = info(&cut);
    assert!(
        i["status"].as_str().unwrap().starts_with("truncated: "),
        "{i}"
    );
    let scans = i["scans"].as_u64().unwrap();
    assert!((10..80).contains(&scans), "{i}");

    let out = ltgad().arg("replay").arg(&cut).output().unwrap();
    let stderr = ok(&out);
    assert!(
        stderr.contains(&format!("replayed {scans} scans")),
        "{stderr}"
    );
    assert!(
        stderr.contains("truncated") && stderr.contains("cut.mcap"),
        "{stderr}"
    );

    let mut damaged = bytes.clone();
    let middle = damaged.len() / 2;
    for b in &mut damaged[middle..middle + 64] {
        *b ^= 0x5a;
    }
    let bad = dir.path().join("damaged.mcap");
    std::fs::write(&bad, &damaged).unwrap();
    let out = ltgad().arg("replay").arg(&bad).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("damaged.mcap") && stderr.contains("byte"),
        "{stderr}"
    );
    let i = info_exiting(&bad, 1);
    assert!(
        i["status"].as_str().unwrap().starts_with("damaged: "),
        "{i}"
    );
    // Not a recording at all: exit 1 too, naming the file.
    let junk = dir.path().join("junk.mcap");
    std::fs::write(&junk, vec![0x42u8; 5000]).unwrap();
    let out = ltgad()
        .args(["recording", "info"])
        .arg(&junk)
        .output()
        .unwrap();
    assert!(common::failed(&out, 1).contains("junk.mcap"));
    // An OS error is said once.
    let out = ltgad()
        .args(["recording", "info"])
        .arg(dir.path().join("missing.mcap"))
        .output()
        .unwrap();
    let e = common::failed(&out, 1);
    assert_eq!(e.matches("No such file").count(), 1, "{e}");

    let out = ltgad()
        .arg("replay")
        .arg(dir.path().join("missing.mcap"))
        .output()
        .unwrap();
    assert!(common::failed(&out, 1).contains("missing.mcap"));
}

#[test]
fn replay_speed_paces_the_scans() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let out = ltgad()
        .args(["run", "--simulate", "--scans", "60", "--format", "jsonl"])
        .arg("--record")
        .arg(&path)
        .output()
        .unwrap();
    ok(&out);
    let span = info(&path)["duration_s"].as_f64().unwrap();
    let start = Instant::now();
    let out = ltgad()
        .args(["replay", "--speed", "4"])
        .arg(&path)
        .output()
        .unwrap();
    ok(&out);
    let took = start.elapsed().as_secs_f64();
    assert!(took >= span / 4.0, "{took} s for {span} s at 4x");
    let out = ltgad()
        .args(["replay", "--speed", "fast"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(common::failed(&out, 2).contains("not a speed"));
}

#[test]
fn import_export_round_trip_and_replay_of_an_ltgad_recording() {
    let dir = tempfile::tempdir().unwrap();
    let (sim, mcap, back, predicted) = (
        dir.path().join("sim"),
        dir.path().join("sim.mcap"),
        dir.path().join("back"),
        dir.path().join("predicted.mcap"),
    );
    let out = ltgad()
        .args([
            "dataset", "generate", "--frames", "200", "--seed", "8", "--out",
        ])
        .arg(&sim)
        .output()
        .unwrap();
    ok(&out);
    let out = ltgad()
        .arg("import")
        .arg(&sim)
        .arg("--out")
        .arg(&mcap)
        .output()
        .unwrap();
    ok(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    // The simulator casts the nominal layout's own beams: the round trip is exact.
    assert!(stdout.contains("0 points shared a beam"), "{stdout}");
    assert!(stdout.contains("max 0.00 mm"), "{stdout}");
    let i = info(&mcap);
    assert_eq!(
        (i["scans"].as_u64(), i["status"].as_str()),
        (Some(200), Some("complete"))
    );

    let out = ltgad()
        .arg("export")
        .arg(&mcap)
        .arg("--ltgad")
        .arg(&back)
        .output()
        .unwrap();
    ok(&out);
    let original = dataset::read_recording(&sim).unwrap();
    let exported = dataset::read_recording(&back).unwrap();
    assert_eq!(exported.frame_starts(), original.frame_starts());
    let worst = original
        .points()
        .iter()
        .zip(exported.points())
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0f32, f32::max);
    assert!(
        worst < 6e-4,
        "points moved by up to {worst} m (ranges are whole mm)"
    );
    assert!(
        exported.centers().iter().all(|c| *c == [0.0; 4]),
        "no predictions, no labels"
    );
    assert!(exported.gait().is_none());
    assert_eq!(exported.segments(), original.segments());

    // Replayed with the models, the import gets predictions; exported again, they become labels.
    let out = ltgad()
        .arg("replay")
        .arg(&mcap)
        .arg("--record")
        .arg(&predicted)
        .output()
        .unwrap();
    ok(&out);
    let out = ltgad()
        .arg("export")
        .arg(&predicted)
        .arg("--ltgad")
        .arg(&back)
        .arg("--overwrite")
        .output()
        .unwrap();
    ok(&out);
    let labelled = dataset::read_recording(&back).unwrap();
    assert_eq!(labelled.frames(), 200);
    let gait = labelled.gait().expect("predicted phases");
    assert!(gait.iter().all(|c| (1..=4).contains(c)));
    // The predicted centres sit near the simulator's labels.
    let near = labelled
        .centers()
        .iter()
        .zip(original.centers())
        .filter(|(p, t)| (p[0] - t[0]).hypot(p[1] - t[1]) < 0.1)
        .count();
    assert!(
        near >= 150,
        "only {near} of 200 predicted right legs within 10 cm"
    );
}

#[test]
fn a_recorded_run_has_its_strides_gait_parameters_and_replay_reproduces_them() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let live = dir.path().join("strides.jsonl");
    let out = ltgad()
        .args(["run", "--simulate", "--scans", "300", "--seed", "4"])
        .args(["--format", "jsonl", "--record"])
        .arg(&path)
        .arg("--gait-out")
        .arg(&live)
        .output()
        .unwrap();
    ok(&out);
    let strides = std::fs::read_to_string(&live).unwrap().lines().count();
    assert!(strides >= 4, "{strides} strides in 300 scans");
    let i = info(&path);
    assert_eq!(i["gait_parameters"], strides as u64, "{i}");
    assert!(
        (60.0..=125.0).contains(&i["last_cadence_steps_per_min"].as_f64().unwrap()),
        "{i}"
    );
    let out = ltgad().arg("replay").arg(&path).output().unwrap();
    let stderr = ok(&out);
    let want = format!("{strides} of {strides} recorded gait parameters reproduced exactly");
    assert!(stderr.contains(&want), "{stderr}");
    assert!(!stderr.contains("first difference"), "{stderr}");
}

#[test]
fn a_reader_that_stops_early_ends_the_printing_commands_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    let tmp = tempfile::tempdir().unwrap();
    let walk = tmp.path().join("walk.mcap");
    common::record_simulated(&walk, 40, &[]);
    let files: Vec<&str> = vec![walk.to_str().unwrap(); 400];
    let mut child = common::ltgad()
        .args(["recording", "info"])
        .args(&files)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one line, then close the pipe (as `| head -1` does).
    let mut first = [0u8; 64];
    let n = child.stdout.take().unwrap().read(&mut first).unwrap();
    assert!(n > 0);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(status.code(), Some(101), "{err}");
}

//! `ltgad run` end to end: the built-in simulated walker sensor, served over loopback TCP, read by
//! the supervised driver, turned into points and rasters.

use std::process::{Command, Stdio};
use std::time::Duration;

fn ltgad() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ltgad"))
}

#[test]
fn run_without_a_sensor_tracks_the_simulated_walker() {
    let out = ltgad()
        .args(["run", "--scans", "30", "--format", "jsonl", "--seed", "4"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("simulated UBG-04LX-F01"), "{stderr}");
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 30);
    let mut last_ms = None;
    for l in &lines {
        let in_box = l["points_in_box"].as_u64().unwrap();
        // Two shins 4-5.5 cm in radius at 0.3-0.9 m: dozens of 0.35° beams, minus occlusion.
        assert!((15..200).contains(&in_box), "{l}");
        assert!(l["occupied_pixels"].as_u64().unwrap() > 5, "{l}");
        let ms = l["timestamp_ms"].as_u64().unwrap();
        if let Some(prev) = last_ms {
            assert_eq!(ms - prev, 28, "UBG scans 28 ms apart");
        }
        last_ms = Some(ms);
    }
    assert!(stderr.contains("30 scans, 0 discontinuities"), "{stderr}");
}

#[test]
fn run_keeps_retrying_an_unreachable_sensor_until_interrupted() {
    // Nothing listens on port 1: the supervisor retries with backoff and says so.
    let child = ltgad()
        .args(["run", "--tcp", "127.0.0.1:1"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "interrupted cleanly: {stderr}");
    let attempts = stderr.matches("reconnect attempt").count();
    assert!(
        (2..=10).contains(&attempts),
        "{attempts} attempts in 1.5 s: {stderr}"
    );
    assert!(stderr.contains("tcp://127.0.0.1:1"), "{stderr}");
    assert!(stderr.contains("0 scans"), "{stderr}");

    let out = ltgad()
        .args(["run", "--tcp", "127.0.0.1:notaport"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("notaport"));
}

#[test]
fn run_rejects_two_transports() {
    let out = ltgad()
        .args(["run", "--tcp", "a", "--serial", "b"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

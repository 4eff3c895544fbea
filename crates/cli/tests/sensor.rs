//! `ltgad sim sensor` and `ltgad sensor info|scan`, run as the built binary.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

const LTGAD: &str = env!("CARGO_BIN_EXE_ltgad");

mod common;
use common::Sim;

fn ltgad(args: &[&str]) -> Output {
    Command::new(LTGAD).args(args).output().unwrap()
}

fn stdout_of(out: &Output) -> String {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn info_json_reports_the_simulated_model() {
    let sim = Sim::start(&["--tcp", "127.0.0.1:0"]);
    let out = ltgad(&["sensor", "info", "--tcp", sim.addr(), "--json"]);
    let doc: Value = serde_json::from_str(&stdout_of(&out)).unwrap();
    let p = &doc["parameters"];
    assert_eq!(p["model"], "UBG-04LX-F01(Hokuyo Automatic Co.,Ltd.)");
    for (key, value) in [
        ("dmin", 20),
        ("dmax", 5600),
        ("ares", 1024),
        ("amin", 44),
        ("amax", 725),
        ("afrt", 384),
        ("scan_rpm", 2143),
    ] {
        assert_eq!(p[key], value, "{key}");
    }
    assert_eq!(doc["version"]["protocol"], "SCIP 2.0");
    assert_eq!(doc["version"]["vendor"], "Hokuyo Automatic Co.,Ltd.");
    assert_eq!(doc["status"]["LASR"], "OFF");
    assert_eq!(doc["status"]["STAT"], "Sensor works well.");
    let (code, err) = sim.interrupt();
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("stopped: "), "{err}");
}

#[test]
fn scan_jsonl_prints_one_object_per_scan() {
    let sim = Sim::start(&["--tcp", "127.0.0.1:0", "--model", "ubg-04lx-f01"]);
    let out = ltgad(&[
        "sensor",
        "scan",
        "--tcp",
        sim.addr(),
        "--count",
        "3",
        "--format",
        "jsonl",
    ]);
    let text = stdout_of(&out);
    let scans: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(scans.len(), 3);
    let mut last = 0;
    for scan in &scans {
        assert_eq!(scan["ranges_mm"].as_array().unwrap().len(), 682);
        assert_eq!(scan["first_step"], 44);
        assert!(scan.get("intensities").is_none());
        assert!(scan["host_time_ns"].as_u64().unwrap() > 1_600_000_000_000_000_000);
        let t = scan["timestamp_ms"].as_u64().unwrap();
        assert!(t > last);
        last = t;
    }
    // Straight ahead (step 384) the room's front wall is 3.2 m away.
    assert_eq!(scans[0]["ranges_mm"][384 - 44], 3200);
}

#[test]
fn scan_with_intensities_on_an_ethernet_model() {
    let sim = Sim::start(&["--tcp", "127.0.0.1:0", "--model", "UST-10LX"]);
    let out = ltgad(&[
        "sensor",
        "scan",
        "--tcp",
        sim.addr(),
        "--count",
        "1",
        "--intensity",
        "--format",
        "jsonl",
    ]);
    let scan: Value = serde_json::from_str(stdout_of(&out).trim()).unwrap();
    assert_eq!(scan["ranges_mm"].as_array().unwrap().len(), 1081);
    assert_eq!(scan["intensities"].as_array().unwrap().len(), 1081);
    assert_eq!(scan["intensities"][540], 625); // 3.2 m wall
    let text = stdout_of(&ltgad(&[
        "sensor",
        "scan",
        "--tcp",
        sim.addr(),
        "--count",
        "2",
    ]));
    assert_eq!(text.lines().count(), 2);
    assert!(
        text.lines().all(|l| l.contains("values=1081 valid=1081")),
        "{text}"
    );
}

#[test]
fn pseudo_terminal_with_link_removed_on_exit() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("ttyACM-sim");
    let link_arg = link.to_str().unwrap();
    let sim = Sim::start(&[
        "--pty-link",
        link_arg,
        "--model",
        "URG-04LX",
        "--boot-scip11",
    ]);
    assert!(sim.endpoint.starts_with("/dev/pts/"), "{}", sim.endpoint);
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new(&sim.endpoint));
    let out = ltgad(&["sensor", "info", "--serial", link_arg]);
    let text = stdout_of(&out);
    assert!(
        text.contains("  model: URG-04LX(Hokuyo Automatic Co.,Ltd.)\n"),
        "{text}"
    );
    assert!(text.contains("  scan_rpm: 600\n"), "{text}");
    assert!(text.contains("  TIME: "), "{text}");
    let (code, err) = sim.interrupt();
    assert_eq!(code, Some(0), "{err}");
    assert!(
        std::fs::symlink_metadata(&link).is_err(),
        "link left behind"
    );
}

#[test]
fn usage_errors_exit_with_2() {
    for args in [
        &["sensor", "info"][..],
        &["sensor", "scan", "--count", "1"],
        &[
            "sensor",
            "info",
            "--serial",
            "/dev/null",
            "--tcp",
            "127.0.0.1",
        ],
        &["sensor", "scan", "--tcp", "127.0.0.1", "--format", "xml"],
        &["sim", "sensor", "--model", "LMS-111"],
        &[
            "sim",
            "sensor",
            "--tcp",
            "127.0.0.1:0",
            "--pty-link",
            "/tmp/x",
        ],
    ] {
        let out = ltgad(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = ltgad(&["sim", "sensor", "--model", "LMS-111"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("UBG-04LX-F01"));
}

#[test]
fn nothing_listening_is_a_runtime_error_naming_the_address() {
    let port = {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        listener.local_addr().unwrap().port()
    };
    let addr = format!("127.0.0.1:{port}");
    for command in ["info", "scan"] {
        let out = ltgad(&["sensor", command, "--tcp", &addr]);
        assert_eq!(out.status.code(), Some(1), "{command}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&addr) && err.contains("ltgad: error:"),
            "{command}: {err}"
        );
        assert!(out.stdout.is_empty());
    }
    let busy = Sim::start(&["--tcp", "127.0.0.1:0"]);
    let out = ltgad(&["sim", "sensor", "--tcp", busy.addr()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("cannot listen on {}", busy.addr())),
        "{err}"
    );
}

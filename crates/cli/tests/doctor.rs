//! `ltgad doctor`: every check passes on a good installation (with the simulated sensor), and each
//! one fails, with its fix, when its part is broken.

mod common;

/// The JSON report of `ltgad doctor ARGS` and its exit code.
fn doctor(args: &[&str]) -> (serde_json::Value, Option<i32>) {
    let out = common::ltgad()
        .arg("doctor")
        .arg("--json")
        .args(args)
        .env_remove("LTGAD_CONFIG")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let doc = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{e}: {text} {}", String::from_utf8_lossy(&out.stderr)));
    (doc, out.status.code())
}

/// The outcome of check `name`.
fn outcome<'a>(doc: &'a serde_json::Value, name: &str) -> &'a str {
    doc["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no {name} check: {doc}"))["outcome"]
        .as_str()
        .unwrap()
}

/// Checks that failed.
fn failures(doc: &serde_json::Value) -> Vec<String> {
    doc["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["outcome"] == "fail")
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn a_good_installation_passes_every_check() {
    let dir = tempfile::tempdir().unwrap();
    let (doc, code) = doctor(&[
        "--simulate",
        "--record",
        dir.path().to_str().unwrap(),
        "--foxglove",
        "127.0.0.1:0",
    ]);
    assert_eq!(code, Some(0), "{doc}");
    assert_eq!(doc["ok"], true);
    for name in [
        "config",
        "onnx runtime",
        "models",
        "sensor",
        "scene",
        "recording directory",
        "live-view port",
        "clock",
    ] {
        assert_eq!(outcome(&doc, name), "pass", "{name}: {doc}");
    }
    let sensor = doc["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "sensor")
        .unwrap();
    let detail = sensor["detail"].as_str().unwrap();
    assert!(
        detail.contains("UBG-04LX-F01") && detail.contains("scans/s"),
        "{detail}"
    );
    eprintln!("ltgad doctor --simulate took {} s", doc["seconds"]);
    // The text form: one line per check and the summary.
    let out = common::run(&[
        "doctor",
        "--simulate",
        "--record",
        dir.path().to_str().unwrap(),
        "--foxglove",
        "127.0.0.1:0",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("pass  sensor")),
        "{text}"
    );
    assert!(text.contains("0 failed"), "{text}");
}

/// The detail of check `name`.
fn detail<'a>(doc: &'a serde_json::Value, name: &str) -> &'a str {
    doc["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no {name} check: {doc}"))["detail"]
        .as_str()
        .unwrap()
}

#[test]
fn the_scene_check_warns_when_the_laser_sees_no_shins_in_front() {
    let ok = ["--foxglove", "127.0.0.1:0"];
    // A user walking behind the walker, but the laser configured as turned around.
    let (doc, code) = doctor(&[ok[0], ok[1], "--simulate", "--yaw-deg", "180"]);
    assert_eq!(code, Some(0), "a warning is not a failure: {doc}");
    assert_eq!(outcome(&doc, "scene"), "warn", "{doc}");
    assert!(detail(&doc, "scene").contains("faces away"), "{doc}");
    // The room scene: nobody behind the walker.
    let sim = common::Sim::start(&["--tcp", "127.0.0.1:0", "--scene", "room"]);
    let (doc, code) = doctor(&[ok[0], ok[1], "--tcp", sim.addr()]);
    assert_eq!(code, Some(0), "{doc}");
    assert_eq!(outcome(&doc, "sensor"), "pass", "{doc}");
    assert_eq!(outcome(&doc, "scene"), "warn", "{doc}");
    let scene = detail(&doc, "scene");
    assert!(
        scene.contains("nobody in view") || scene.contains("not two shins"),
        "{scene}"
    );
    // The same room with the walker's user: a pass.
    let sim = common::Sim::start(&["--tcp", "127.0.0.1:0", "--scene", "walker"]);
    let (doc, _) = doctor(&[ok[0], ok[1], "--tcp", sim.addr()]);
    assert_eq!(outcome(&doc, "scene"), "pass", "{doc}");
}

#[test]
fn each_check_fails_when_its_part_is_broken() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec");
    let rec = rec.to_str().unwrap();
    let ok = ["--record", rec, "--foxglove", "127.0.0.1:0"];
    let with = |extra: &[&str]| {
        let mut v: Vec<&str> = ok.to_vec();
        v.extend_from_slice(extra);
        doctor(&v)
    };
    let bad_lib = dir.path().join("libonnxruntime.so");
    std::fs::write(&bad_lib, b"no").unwrap();
    let (doc, code) = with(&["--simulate", "--ort-lib", bad_lib.to_str().unwrap()]);
    assert_eq!(
        (code, failures(&doc).contains(&"onnx runtime".to_string())),
        (Some(1), true),
        "{doc}"
    );

    let (doc, code) = with(&["--simulate", "--models", "/nonexistent/models"]);
    assert_eq!(
        (code, failures(&doc)),
        (Some(1), vec!["models".to_string()]),
        "{doc}"
    );

    let bad_config = dir.path().join("bad.toml");
    std::fs::write(&bad_config, "[sensor]\nserail = \"/dev/hokuyo\"\n").unwrap();
    let (doc, code) = with(&["--simulate", "--config", bad_config.to_str().unwrap()]);
    assert_eq!(
        (code, failures(&doc)),
        (Some(1), vec!["config".to_string()]),
        "{doc}"
    );
    assert!(
        doc.to_string().contains("did you mean `sensor.serial`"),
        "{doc}"
    );

    let (doc, code) = with(&["--tcp", "127.0.0.1:1"]);
    assert_eq!(
        (code, failures(&doc)),
        (Some(1), vec!["sensor".to_string()]),
        "{doc}"
    );

    let (doc, code) = with(&["--serial", "/dev/ltgad-absent"]);
    assert_eq!(code, Some(1));
    assert_eq!(failures(&doc), ["serial permission", "sensor"], "{doc}");
    assert!(
        doc.to_string().contains("/dev/ltgad-absent does not exist"),
        "{doc}"
    );

    let (doc, code) = doctor(&[
        "--simulate",
        "--record",
        "/proc/ltgad-recordings",
        "--foxglove",
        "127.0.0.1:0",
    ]);
    assert_eq!(
        (code, failures(&doc)),
        (Some(1), vec!["recording directory".to_string()]),
        "{doc}"
    );

    let busy = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = busy.local_addr().unwrap().to_string();
    let (doc, code) = doctor(&["--simulate", "--record", rec, "--foxglove", &addr]);
    assert_eq!(
        (code, failures(&doc)),
        (Some(1), vec!["live-view port".to_string()]),
        "{doc}"
    );
    // The clock check is failed in its unit test (a clock at 1970).
}

#[test]
fn config_show_names_the_source_of_every_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ltgad.toml");
    std::fs::write(&path, "# walker 3\n[mounting]\nyaw_deg = 12.5\n").unwrap();
    let out = common::ltgad()
        .args(["config", "show", "--config"])
        .arg(&path)
        .output()
        .unwrap();
    common::ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!("yaw_deg = 12.5  # {}:3", path.display())),
        "{text}"
    );
    assert!(text.contains("upside_down = false  # default"), "{text}");
    // A config file naming a sensor is never replaced by the simulator.
    std::fs::write(&path, "[sensor]\nserial = \"/dev/ltgad-absent\"\n").unwrap();
    let out = common::ltgad()
        .args(["run", "--duration", "2", "--config"])
        .arg(&path)
        .output()
        .unwrap();
    let stderr = common::failed(&out, 1);
    assert!(!stderr.contains("SIMULATED"), "{stderr}");
    assert!(
        stderr.contains("/dev/ltgad-absent does not exist"),
        "{stderr}"
    );
    // $LTGAD_CONFIG is read too, and a bad file stops the run before it starts (exit 2).
    std::fs::write(&path, "[mounting]\nyaw = 3\n").unwrap();
    let out = common::ltgad()
        .args(["run", "--duration", "2"])
        .env("LTGAD_CONFIG", &path)
        .output()
        .unwrap();
    let stderr = common::failed(&out, 2);
    assert!(
        stderr.contains(&format!("{}:2: unknown key `mounting.yaw`", path.display())),
        "{stderr}"
    );
}

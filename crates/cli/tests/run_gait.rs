//! `ltgad run --gait-out`: the live gait parameters on the `/gait/parameters` channel, one line
//! per completed stride, over 300 scans (8.4 s) of the built-in simulated walker; the cadence is
//! checked against the simulator's truth of the same run (recorded on `/truth`).

mod common;

#[test]
fn run_writes_gait_parameters_per_stride() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("gait.jsonl");
    let mcap = tmp.path().join("walk.mcap");
    let out = common::ltgad()
        .args([
            "run",
            "--simulate",
            "--scans",
            "300",
            "--seed",
            "4",
            "--format",
            "jsonl",
        ])
        .arg("--gait-out")
        .arg(&path)
        .arg("--record")
        .arg(&mcap)
        .output()
        .unwrap();
    common::ok(&out);
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    // The simulated user walks at 70-110 steps/min: 8.4 s hold 4 to 7 strides, the first
    // completing after its second left landing.
    assert!(
        (3..=7).contains(&lines.len()),
        "{} strides: {text}",
        lines.len()
    );
    let mut last_ms = 0;
    for (k, l) in lines.iter().enumerate() {
        assert_eq!(l["channel"], "/gait/parameters");
        let ms = l["timestamp_ms"].as_u64().unwrap();
        assert!(ms > last_ms, "{l}");
        last_ms = ms;
        let p = &l["parameters"];
        let strides = p["strides"].as_u64().unwrap() + p["strides_excluded"].as_u64().unwrap();
        assert_eq!(strides, k as u64 + 1, "one more stride per line: {l}");
        let cadence = p["cadence_steps_per_min"].as_f64().unwrap();
        assert!((60.0..=125.0).contains(&cadence), "{l}");
    }
    // The last line's cadence against the true cadence of the run: a wrong frame period (28 ms
    // read as 25 ms is 12 %) misses by 8 steps/min or more.
    let report = common::run(&["report", mcap.to_str().unwrap(), "--json"]);
    common::ok(&report);
    let doc: serde_json::Value = serde_json::from_slice(&report.stdout).unwrap();
    let truth = doc["walks"][0]["vs_annotations"]["annotated"]["cadence_steps_per_min"]
        .as_f64()
        .unwrap();
    let live = lines.last().unwrap()["parameters"]["cadence_steps_per_min"]
        .as_f64()
        .unwrap();
    assert!(
        (live - truth).abs() <= 3.0,
        "live {live} vs true {truth} steps/min"
    );
    // The per-scan JSON on stdout is unchanged by the gait channel.
    let first = String::from_utf8_lossy(&out.stdout);
    let frame: serde_json::Value = serde_json::from_str(first.lines().next().unwrap()).unwrap();
    assert!(frame.get("channel").is_none() && frame["gait"]["phase"].is_string());
}

//! Library log records reach the operator on stderr, at the level `LTGAD_LOG` names.

use std::io::{BufRead, BufReader};
use std::net::TcpListener;
use std::process::{Command, Stdio};

mod common;
use common::ltgad;

fn serve_and_query(level: &str) -> String {
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let mut sim = ltgad()
        .args(["sim", "sensor", "--tcp", &addr])
        .env("LTGAD_LOG", level)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(sim.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(line.contains("listening"), "{line}");
    let info = ltgad()
        .args(["sensor", "info", "--tcp", &addr])
        .output()
        .unwrap();
    assert!(info.status.success());
    std::thread::sleep(std::time::Duration::from_millis(300));
    Command::new("kill")
        .args(["-INT", &sim.id().to_string()])
        .status()
        .unwrap();
    let out = sim.wait_with_output().unwrap();
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn info_level_shows_client_connections_and_the_default_hides_them() {
    let stderr = serve_and_query("info");
    assert!(
        stderr.contains("ltgad: info: ") && stderr.contains("connected"),
        "{stderr}"
    );
    assert!(stderr.contains("left"), "{stderr}");
    let quiet = serve_and_query("warn");
    assert!(!quiet.contains("ltgad: info: "), "{quiet}");
}

#[test]
fn an_invalid_level_is_reported_not_ignored() {
    let out = ltgad()
        .args(["dataset", "info", "/nonexistent"])
        .env("LTGAD_LOG", "verbose")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("LTGAD_LOG=\"verbose\" is not a level") && stderr.contains("using warn"),
        "{stderr}"
    );
}

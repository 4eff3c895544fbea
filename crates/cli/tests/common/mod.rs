//! What the CLI's integration tests share: the `ltgad` binary under test and the check of a run
//! that must succeed.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, ChildStdout, Command, Output, Stdio};

/// The `ltgad` binary under test.
pub fn ltgad() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ltgad"))
}

/// Runs `ltgad ARGS` to its end.
pub fn run(args: &[&str]) -> Output {
    ltgad().args(args).output().expect("run ltgad")
}

/// The stderr of a run that must have succeeded; fails the test with that stderr otherwise.
pub fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{}: {stderr}", out.status);
    stderr
}

/// Records `scans` scans of the built-in simulated walker into `path` (`ltgad run --simulate
/// --scans N --record PATH EXTRA...`), which must succeed.
pub fn record_simulated(path: &std::path::Path, scans: u32, extra: &[&str]) {
    let scans = scans.to_string();
    let mut args = vec!["run", "--simulate", "--scans", &scans, "--record"];
    args.push(path.to_str().expect("a UTF-8 path"));
    args.extend_from_slice(extra);
    ok(&run(&args));
}

/// The JSON on stdout of `ltgad ARGS`, which must succeed.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    ok(&out);
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

/// The stderr of a run that must have exited with `code`; fails the test with that stderr
/// otherwise.
pub fn failed(out: &Output, code: i32) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{stderr}");
    stderr
}

/// A `ltgad sim sensor` child process, interrupted (SIGINT) and reaped on drop.
pub struct Sim {
    child: Child,
    /// The endpoint it printed: `tcp://127.0.0.1:PORT` or the pseudo-terminal device.
    pub endpoint: String,
    _stdout: BufReader<ChildStdout>,
}

impl Sim {
    pub fn start(args: &[&str]) -> Sim {
        let mut child = ltgad()
            .args(["sim", "sensor"])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap();
        assert!(line.starts_with("simulated "), "first line {line:?}");
        let endpoint = line
            .split_whitespace()
            .nth(4)
            .unwrap_or_default()
            .to_string();
        Sim {
            child,
            endpoint,
            _stdout: stdout,
        }
    }

    /// `HOST:PORT` of a TCP simulator.
    pub fn addr(&self) -> &str {
        self.endpoint.strip_prefix("tcp://").unwrap()
    }

    /// Interrupts the simulator and returns its exit code and standard error.
    pub fn interrupt(mut self) -> (Option<i32>, String) {
        let pid = self.child.id().to_string();
        assert!(Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success());
        let status = self.child.wait().unwrap();
        let mut err = String::new();
        self.child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        (status.code(), err)
    }
}

impl Drop for Sim {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

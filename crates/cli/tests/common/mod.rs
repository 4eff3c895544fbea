//! What the CLI's integration tests share: the `ltgad` binary under test and the check of a run
//! that must succeed.
#![allow(dead_code)]

use std::process::{Command, Output};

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

/// The stderr of a run that must have exited with `code`; fails the test with that stderr
/// otherwise.
pub fn failed(out: &Output, code: i32) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{stderr}");
    stderr
}

//! Retention on a real small filesystem: a 3 MB tmpfs, more recorded than it holds, the oldest
//! finished files deleted (each logged) so that the recording never stops and the disk never
//! fills. Needs root for the mount: ignored by default, run by `.ci/run` where it is root.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

/// A tmpfs of `size` mounted at a fresh folder, unmounted on drop.
struct SmallDisk {
    dir: tempfile::TempDir,
}

impl SmallDisk {
    fn mount(size: &str) -> SmallDisk {
        let dir = tempfile::tempdir().unwrap();
        let status = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .status()
            .expect("run mount");
        assert!(status.success(), "mount a {size} tmpfs (needs root)");
        SmallDisk { dir }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.dir.path()).status();
    }
}

/// Free bytes on the filesystem holding `path`.
fn free_bytes(path: &Path) -> u64 {
    let out = Command::new("df")
        .args(["--output=avail", "-B1"])
        .arg(path)
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .nth(1)
        .and_then(|l| l.trim().parse().ok())
        .expect("df gives the free bytes")
}

#[test]
#[ignore = "needs root to mount a 3 MB tmpfs; .ci/run runs it where it is root"]
fn a_small_disk_keeps_recording_by_deleting_the_oldest_files() {
    let disk = SmallDisk::mount("3m");
    let rec: PathBuf = disk.path().join("rec");
    // 3.4 MB per minute into 6-second files; keep 1.5 MB free.
    let out = common::run(&[
        "run",
        "--simulate",
        "--record",
        rec.to_str().unwrap(),
        "--split-minutes",
        "0.1",
        "--min-free-gb",
        "0.0015",
        "--duration",
        "70",
    ]);
    let stderr = common::ok(&out);
    let deleted = stderr.matches("retention: deleted").count();
    assert!(deleted >= 3, "{deleted} deletions: {stderr}");
    let written: f64 = stderr
        .lines()
        .find_map(|l| {
            let rest = l.strip_prefix("recorded ")?;
            let mb = rest.split(", ").nth(1)?.split(" MB").next()?;
            mb.trim().parse().ok()
        })
        .unwrap_or_else(|| panic!("no recorded summary: {stderr}"));
    assert!(written > 3.0, "wrote {written} MB on a 3 MB disk");
    assert!(
        free_bytes(disk.path()) >= 500_000,
        "the disk filled up: {stderr}"
    );
    // What is left is readable: every file complete.
    let mut files: Vec<PathBuf> = std::fs::read_dir(&rec)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 2, "{files:?}");
    for f in &files {
        let info = common::json(&["recording", "info", f.to_str().unwrap(), "--json"]);
        assert_eq!(info["status"], "complete", "{}: {info}", f.display());
    }
}

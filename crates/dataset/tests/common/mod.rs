//! Small recording folders written by the tests themselves (no checked-in fixtures).

use std::path::Path;

/// A valid 5-frame recording as file texts: (file name, content).
pub const FILES: [(&str, &str); 5] = [
    ("laserpoints.csv", "0,0,0,0,0,0\n-0.1,0.5,0.12,0.55,0,0\n-0.11,0.51,0.12,0.56,0.2,0.9\n0.05,0.3,0,0,0,0\n0,0,0,0,0,0\n"),
    ("centers.csv", "0,0,0,0\n-0.1,0.52,0.12,0.57\n-0.11,0.53,0.12,0.58\n-0.1,0.5,0.1,0.5\n0,0,0,0\n"),
    ("gait_states.csv", "0\n1\n2\n3\n0\n"),
    ("valid.txt", "1 3\n"),
    ("gait_valid.txt", "0 2\n3 4\n"),
];

/// Writes the valid recording into `dir`, with `file` replaced by `content` (if given).
pub fn write_fixture(dir: &Path, replace: Option<(&str, &str)>) {
    for (name, text) in FILES {
        let text = match replace {
            Some((file, content)) if file == name => content,
            _ => text,
        };
        std::fs::write(dir.join(name), text).unwrap();
    }
}

//! The config file of `ltgad run` and `ltgad doctor` (TOML): `--config FILE`, else
//! `$LTGAD_CONFIG`, else `/etc/ltgad/ltgad.toml` when it exists. Every key is in [`KEYS`], with
//! its type, range and meaning (the commented default config, `packaging/ltgad.toml`, documents
//! the same keys; a test keeps the two equal). A bad file is refused before anything starts,
//! naming the file, the line, the key and what is expected; an unknown key names the nearest
//! valid one. Flags override the file.

use anyhow::{bail, Context};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The system-wide config file, used when it exists and no other is named.
pub const SYSTEM_CONFIG: &str = "/etc/ltgad/ltgad.toml";
/// The environment variable naming a config file.
pub const CONFIG_ENV: &str = "LTGAD_CONFIG";

/// What a key holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// Text (a path, an address).
    Text,
    /// `true` or `false`.
    Bool,
    /// A number from `min` to `max`.
    Number {
        /// Smallest value.
        min: f64,
        /// Largest value.
        max: f64,
    },
}

/// One key of the file: `section.name`, its kind, and what it means.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// `section.name`.
    pub name: &'static str,
    /// What it holds.
    pub kind: Kind,
    /// What it means.
    pub doc: &'static str,
}

const fn key(name: &'static str, kind: Kind, doc: &'static str) -> Key {
    Key { name, kind, doc }
}

const fn number(min: f64, max: f64) -> Kind {
    Kind::Number { min, max }
}

/// Every key of the config file.
pub const KEYS: &[Key] = &[
    key(
        "sensor.serial",
        Kind::Text,
        "serial device of the sensor (PATH or PATH@BAUD)",
    ),
    key(
        "sensor.baud",
        number(1200.0, 1e7),
        "serial bit rate (RS-232 only)",
    ),
    key("sensor.tcp", Kind::Text, "Ethernet sensor at HOST[:PORT]"),
    key(
        "mounting.upside_down",
        Kind::Bool,
        "the laser is mounted upside down",
    ),
    key(
        "mounting.yaw_deg",
        number(-180.0, 180.0),
        "yaw of the laser from the walker's axis, degrees",
    ),
    key(
        "models.dir",
        Kind::Text,
        "model directory (with model-spec.json)",
    ),
    key("models.ort_lib", Kind::Text, "ONNX Runtime library to load"),
    key(
        "recording.dir",
        Kind::Text,
        "directory recordings go into (one file per split)",
    ),
    key(
        "recording.split_minutes",
        number(0.1, 10080.0),
        "minutes per recording file",
    ),
    key(
        "recording.max_gb",
        number(0.0, 1e6),
        "most space recordings may take (0: no limit)",
    ),
    key(
        "recording.min_free_gb",
        number(0.0, 1e6),
        "space to leave free on the disk",
    ),
    key(
        "live_view.foxglove",
        Kind::Text,
        "live view address IP:PORT (empty: off)",
    ),
    key(
        "log.level",
        Kind::Text,
        "error, warn, info, debug, trace or off",
    ),
    key(
        "log.status_every_s",
        number(0.1, 86400.0),
        "seconds between status lines in the log",
    ),
];

/// A value of the file and where it was set.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The value.
    pub value: toml::Value,
    /// `FILE:LINE`.
    pub source: String,
}

/// A checked config file (or none).
#[derive(Debug, Clone, Default)]
pub struct Config {
    /// The file, if one was read.
    pub path: Option<PathBuf>,
    /// `section.name` → its setting.
    pub settings: BTreeMap<&'static str, Setting>,
}

/// Which file to read: `flag`, else `$LTGAD_CONFIG`, else [`SYSTEM_CONFIG`] if it exists.
pub fn locate(flag: Option<&Path>) -> Option<PathBuf> {
    flag.map(Path::to_path_buf)
        .or_else(|| {
            std::env::var_os(CONFIG_ENV)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        })
        .or_else(|| Some(PathBuf::from(SYSTEM_CONFIG)).filter(|p| p.is_file()))
}

/// The edit distance of two short strings.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The valid key nearest to `name`.
pub fn nearest(name: &str) -> &'static str {
    KEYS.iter()
        .map(|k| k.name)
        .min_by_key(|k| distance(name, k))
        .expect("keys")
}

/// The 1-based line of `section.name` in `text` (the line that sets it), if found.
fn line_of(text: &str, full: &str) -> Option<usize> {
    let (section, name) = full.split_once('.').unwrap_or(("", full));
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(s) = t.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
            current = s.trim().to_string();
            if section.is_empty() && current == name {
                return Some(i + 1);
            }
            continue;
        }
        let Some((k, _)) = t.split_once('=') else {
            continue;
        };
        let k = k.trim().trim_matches('"');
        if (current == section && k == name) || (current.is_empty() && k == full) {
            return Some(i + 1);
        }
    }
    None
}

impl Config {
    /// Reads and checks the file [`locate`] finds; an empty config when there is none.
    pub fn load(flag: Option<&Path>) -> anyhow::Result<Config> {
        match locate(flag) {
            Some(path) => {
                let text = std::fs::read_to_string(&path)
                    .with_context(|| format!("config file {}", path.display()))?;
                Config::parse(&text, &path)
            }
            None => Ok(Config::default()),
        }
    }

    /// Checks `text`, read from `path`.
    pub fn parse(text: &str, path: &Path) -> anyhow::Result<Config> {
        let file = path.display();
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
            let at = line.map_or(String::new(), |l| format!(":{l}"));
            anyhow::anyhow!("{file}{at}: not valid TOML: {}", e.message())
        })?;
        let mut settings = BTreeMap::new();
        for (section, value) in &table {
            let Some(inner) = value.as_table() else {
                let line = line_of(text, section).map_or(String::new(), |l| format!(":{l}"));
                bail!(
                    "{file}{line}: `{section}` is not a section; did you mean `{}`?",
                    nearest(section)
                );
            };
            for (name, value) in inner {
                let full = format!("{section}.{name}");
                let line = line_of(text, &full);
                let at = line.map_or(String::new(), |l| format!(":{l}"));
                let Some(key) = KEYS.iter().find(|k| k.name == full) else {
                    bail!(
                        "{file}{at}: unknown key `{full}`; did you mean `{}`?",
                        nearest(&full)
                    );
                };
                check(key, value).map_err(|expected| {
                    anyhow::anyhow!("{file}{at}: `{full}` = {value}: expected {expected}")
                })?;
                settings.insert(
                    key.name,
                    Setting {
                        value: value.clone(),
                        source: format!("{file}{at}"),
                    },
                );
            }
        }
        if settings.contains_key("sensor.serial") && settings.contains_key("sensor.tcp") {
            bail!("{file}: name the sensor once: `sensor.serial` or `sensor.tcp`, not both");
        }
        Ok(Config {
            path: Some(path.to_path_buf()),
            settings,
        })
    }

    /// The text of `name`, if set.
    pub fn text(&self, name: &str) -> Option<String> {
        self.settings
            .get(name)
            .and_then(|s| s.value.as_str().map(str::to_string))
    }

    /// The number of `name`, if set.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.settings.get(name).and_then(|s| as_number(&s.value))
    }

    /// The flag of `name`, if set.
    pub fn flag(&self, name: &str) -> Option<bool> {
        self.settings.get(name).and_then(|s| s.value.as_bool())
    }

    /// How the laser is mounted: `--upside-down` or `mounting.upside_down`; `--yaw-deg`, else
    /// `mounting.yaw_deg`, else 0.
    pub fn mounting(&self, upside_down: bool, yaw_deg: Option<f64>) -> geom::Mounting {
        geom::Mounting {
            upside_down: upside_down || self.flag("mounting.upside_down").unwrap_or(false),
            yaw: yaw_deg
                .or(self.number("mounting.yaw_deg"))
                .unwrap_or(0.0)
                .to_radians(),
            offset: [0.0, 0.0],
        }
    }
}

fn as_number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// `Err(what is expected)` when `value` does not fit `key`.
fn check(key: &Key, value: &toml::Value) -> Result<(), String> {
    match key.kind {
        Kind::Text => {
            let s = value.as_str().ok_or("text in quotes")?;
            match key.name {
                "sensor.serial" => crate::values::serial_endpoint(s, None).map(drop),
                "sensor.tcp" => crate::values::tcp_sensor(s).map(drop),
                "live_view.foxglove" if !s.is_empty() => crate::values::listen_addr(s).map(drop),
                "log.level" => s
                    .parse::<log::LevelFilter>()
                    .map(drop)
                    .map_err(|_| "error, warn, info, debug, trace or off".into()),
                _ => Ok(()),
            }
        }
        Kind::Bool => value.as_bool().map(drop).ok_or("true or false".into()),
        Kind::Number { min, max } => match as_number(value) {
            Some(v) if v.is_finite() && (min..=max).contains(&v) => Ok(()),
            _ => Err(format!("a number from {min} to {max}")),
        },
    }
}

#[cfg(test)]
mod tests;

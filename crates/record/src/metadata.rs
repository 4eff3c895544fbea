//! The metadata records of a recording: what ran (`ltgad`), on which sensor (`sensor`), with which
//! models (`models`). MCAP metadata are string maps; structured values are JSON text.
//!
//! | record | keys |
//! |---|---|
//! | `ltgad` | `version`, `command_line` (JSON array), `mounting` (JSON: `upside_down`, `yaw_deg`, `offset_m`), `started_utc`, `simulated` (see [`SIMULATED`]), `patient` and `session` when given (see [`PATIENT`], [`SESSION`]), plus the caller's configuration keys (`ltgad run`: `source`) |
//! | `sensor` | the `PP` keys (`MODL`, `DMIN`, `DMAX`, `ARES`, `AMIN`, `AMAX`, `AFRT`, `SCAN`), the `VV` keys (`VEND`, `PROD`, `FIRM`, `PROT`, `SERI`), the `II` keys prefixed `II.` |
//! | `models` | the caller's keys, e.g. `spec` (the model spec JSON) |
//!
//! A `sensor` record is written at every (re)connect, before the scans it describes.

use geom::Mounting;
use scip::{Info, Parameters, Version};
use std::collections::BTreeMap;

/// Name of the run record.
pub const RUN: &str = "ltgad";
/// Name of the sensor record.
pub const SENSOR: &str = "sensor";
/// Name of the models record.
pub const MODELS: &str = "models";
/// Key of the run record that says whether the scans came from a simulated sensor: `"true"` for
/// the built-in simulator of `ltgad run --simulate`, `"false"` for a sensor on a serial device or
/// TCP (which may still be `ltgad sim sensor`: the driver cannot tell). Absent in recordings made
/// before the key existed. Readers show `SIMULATED` when it is `"true"`.
pub const SIMULATED: &str = "simulated";
/// Key of the run record naming the patient (`ltgad run --patient ID`): an identifier chosen by
/// the clinic, absent when none was given.
pub const PATIENT: &str = "patient";
/// Key of the run record describing the session (`ltgad run --session TEXT`), absent when none
/// was given.
pub const SESSION: &str = "session";
/// The keys a run record passes on to the recordings made from it (`ltgad replay --record`).
pub const CARRIED: [&str; 3] = [SIMULATED, PATIENT, SESSION];

/// What a recording was made by: written as the `ltgad` metadata record of every file.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The ltgad version.
    pub version: String,
    /// The command line (program and arguments).
    pub command_line: Vec<String>,
    /// How the laser sits on the walker; also the `/tf` transform.
    pub mounting: Mounting,
    /// Further configuration, key → value (e.g. `source` → `simulated`).
    pub config: BTreeMap<String, String>,
}

impl RunInfo {
    /// A run of `version` with `mounting`, the current process's command line and no further
    /// configuration.
    pub fn new(version: impl Into<String>, mounting: Mounting) -> RunInfo {
        RunInfo {
            version: version.into(),
            command_line: std::env::args().collect(),
            mounting,
            config: BTreeMap::new(),
        }
    }

    /// The record's fields; `started_utc` is the start of the file it goes into.
    pub(crate) fn fields(&self, started_utc: &str) -> BTreeMap<String, String> {
        let mut map = self.config.clone();
        map.insert("version".into(), self.version.clone());
        map.insert(
            "command_line".into(),
            serde_json::to_string(&self.command_line).unwrap_or_default(),
        );
        map.insert("mounting".into(), mounting_json(&self.mounting));
        map.insert("started_utc".into(), started_utc.into());
        map
    }
}

/// The mounting as JSON: `{"upside_down": .., "yaw_deg": .., "offset_m": [x, y]}`.
pub fn mounting_json(m: &Mounting) -> String {
    serde_json::json!({
        "upside_down": m.upside_down,
        "yaw_deg": m.yaw.to_degrees(),
        "offset_m": m.offset,
    })
    .to_string()
}

/// The mounting back from [`mounting_json`].
pub fn parse_mounting(text: &str) -> Result<Mounting, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let upside_down = v["upside_down"]
        .as_bool()
        .ok_or("upside_down is not a boolean")?;
    let yaw_deg = v["yaw_deg"].as_f64().ok_or("yaw_deg is not a number")?;
    let offset = match v["offset_m"].as_array().map(Vec::as_slice) {
        Some([x, y]) => [x.as_f64(), y.as_f64()],
        _ => [None, None],
    };
    let [Some(x), Some(y)] = offset else {
        return Err("offset_m is not [x, y]".into());
    };
    Ok(Mounting {
        upside_down,
        yaw: yaw_deg.to_radians(),
        offset: [x, y],
    })
}

/// The `sensor` record's fields.
pub fn sensor_fields(
    parameters: &Parameters,
    version: &Version,
    info: Option<&Info>,
) -> BTreeMap<String, String> {
    let mut map: BTreeMap<String, String> = parameters
        .fields()
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    for (key, value) in [
        ("VEND", &version.vendor),
        ("PROD", &version.product),
        ("FIRM", &version.firmware),
        ("PROT", &version.protocol),
        ("SERI", &version.serial),
    ] {
        map.insert(key.into(), value.clone());
    }
    for (key, value) in info.map(|i| i.entries.as_slice()).unwrap_or_default() {
        map.insert(format!("II.{key}"), value.clone());
    }
    map
}

/// A `sensor` record's sensor as shown to people: `MODL (SERI)`.
pub fn sensor_name(fields: &BTreeMap<String, String>) -> String {
    let get = |key: &str| fields.get(key).map_or("", String::as_str);
    format!("{} ({})", get("MODL"), get("SERI"))
}

/// The sensor parameters of a `sensor` record.
pub fn parse_parameters(fields: &BTreeMap<String, String>) -> Result<Parameters, String> {
    let number = |key: &str| -> Result<u32, String> {
        let text = fields.get(key).ok_or_else(|| format!("no {key}"))?;
        text.parse()
            .map_err(|_| format!("{key} is {text:?}, expected a whole number"))
    };
    Ok(Parameters {
        model: fields.get("MODL").cloned().ok_or("no MODL")?,
        dmin: number("DMIN")?,
        dmax: number("DMAX")?,
        ares: number("ARES")?.max(1),
        amin: number("AMIN")?,
        amax: number("AMAX")?,
        afrt: number("AFRT")?,
        scan_rpm: number("SCAN")?,
    })
}

/// The sensor version of a `sensor` record (missing keys are empty).
pub fn parse_version(fields: &BTreeMap<String, String>) -> Version {
    let get = |key: &str| fields.get(key).cloned().unwrap_or_default();
    Version {
        vendor: get("VEND"),
        product: get("PROD"),
        firmware: get("FIRM"),
        protocol: get("PROT"),
        serial: get("SERI"),
    }
}

/// The sensor state (`II`) of a `sensor` record, if it has any.
pub fn parse_info(fields: &BTreeMap<String, String>) -> Option<Info> {
    let entries: Vec<(String, String)> = fields
        .iter()
        .filter_map(|(k, v)| Some((k.strip_prefix("II.")?.to_string(), v.clone())))
        .collect();
    (!entries.is_empty()).then_some(Info { entries })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_and_mounting_round_trip() {
        let params = scip::Model::Utm30lx.parameters();
        let version = Version {
            serial: "H0000".into(),
            ..Version::default()
        };
        let info = Info {
            entries: vec![("STAT".into(), "Sensor works well.".into())],
        };
        let fields = sensor_fields(&params, &version, Some(&info));
        assert_eq!(fields["SERI"], "H0000");
        assert_eq!(fields["II.STAT"], "Sensor works well.");
        assert_eq!(parse_parameters(&fields), Ok(params));
        assert_eq!(parse_version(&fields), version);
        assert_eq!(parse_info(&fields), Some(info));
        let mut broken = fields.clone();
        broken.insert("ARES".into(), "x".into());
        assert_eq!(
            parse_parameters(&broken),
            Err("ARES is \"x\", expected a whole number".into())
        );
        let m = Mounting {
            upside_down: true,
            yaw: 0.25,
            offset: [0.1, -0.02],
        };
        let back = parse_mounting(&mounting_json(&m)).unwrap();
        assert_eq!(back.upside_down, m.upside_down);
        assert!((back.yaw - m.yaw).abs() < 1e-12 && back.offset == m.offset);
        assert!(parse_mounting("{}").is_err());
    }
}

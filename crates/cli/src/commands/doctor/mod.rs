//! `ltgad doctor`: what is wrong with this installation and how to fix it, one line per check
//! (pass, warn or fail, and the fix). Exit 0 only when nothing fails; `--json` for scripts;
//! `--simulate` runs the sensor checks against the built-in simulated sensor.

mod host;
mod scene;

use crate::config::Config;
use crate::models_args::ModelArgs;
use crate::{reach, values};
use host::{clock_check, permission_check, port_check, recording_check};
use scip::{ConnectOptions, Device, Endpoint, StreamSpec};
use serde::Serialize;
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};

/// Options.
#[derive(Debug, clap::Args)]
#[command(group = clap::ArgGroup::new("transport").multiple(false))]
pub struct Args {
    /// Config file (default: $LTGAD_CONFIG, /etc/ltgad/ltgad.toml when it exists).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Sensor on a serial device (default: the config file's).
    #[arg(long, value_name = "PATH[@BAUD]", group = "transport")]
    pub serial: Option<String>,
    /// Sensor on TCP.
    #[arg(long, value_name = "HOST[:PORT]", group = "transport", value_parser = values::tcp_sensor)]
    pub tcp: Option<String>,
    /// Check against the built-in simulated sensor instead.
    #[arg(long, group = "transport")]
    pub simulate: bool,
    /// The laser is mounted upside down (default: the config file's `mounting.upside_down`).
    #[arg(long)]
    pub upside_down: bool,
    /// Yaw of the laser, degrees (default: the config file's `mounting.yaw_deg`, else 0).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = values::yaw_deg)]
    pub yaw_deg: Option<f64>,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Recording directory to check (default: the config file's).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// Live-view address to check (default: the config file's, else 127.0.0.1:8765).
    #[arg(long, value_name = "IP:PORT", value_parser = values::listen_addr)]
    pub foxglove: Option<String>,
    /// One JSON object with every check.
    #[arg(long)]
    pub json: bool,
}

/// The outcome of a check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Fine.
    Pass,
    /// Works, but look at it.
    Warn,
    /// Broken: `ltgad run` will not work.
    Fail,
}

/// One check.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// What was checked.
    pub name: &'static str,
    /// How it went.
    pub outcome: Outcome,
    /// What was found.
    pub detail: String,
    /// How to fix it (empty when it passed).
    pub fix: String,
}

fn check(name: &'static str, outcome: Outcome, detail: String, fix: &str) -> Check {
    Check {
        name,
        outcome,
        detail,
        fix: fix.to_string(),
    }
}

/// Bytes a recording takes per scan of `beams` ranges (scan, prediction, gait; measured on
/// `ltgad run --simulate --record` with the UBG-04LX-F01: ≈ 1.5 kB per 682-beam scan).
fn bytes_per_scan(beams: usize) -> f64 {
    500.0 + 1.5 * beams as f64
}

/// What the sensor check took: a second of scans and the sensor's geometry.
struct Taken {
    geometry: geom::ScanGeometry,
    scans: Vec<scip::Scan>,
    mb_per_min: f64,
}

/// The sensor: model, serial number, scan rate over a second, checksum errors.
fn sensor_check(endpoint: &Endpoint) -> (Check, Option<Taken>) {
    let started = Instant::now();
    let options = ConnectOptions {
        endpoint: endpoint.name(),
        ..ConnectOptions::default()
    };
    let opened = endpoint
        .open(Duration::from_millis(200))
        .map_err(|source| scip::Error::Io {
            endpoint: endpoint.name(),
            source,
        })
        .and_then(|io| Device::connect_with(io, &options));
    let mut device = match opened {
        Ok(d) => d,
        Err(e) => {
            let fix = match endpoint {
                Endpoint::Serial { .. } => "plug the sensor in (USB), or set sensor.serial in the config file to one of the devices present",
                Endpoint::Tcp { .. } => "check the sensor's power and network address (sensor.tcp)",
            };
            return (
                check("sensor", Outcome::Fail, reach::explain(endpoint, &e), fix),
                None,
            );
        }
    };
    let (model, serial) = (
        device.parameters().model.clone(),
        device.version().serial.clone(),
    );
    let beams = (device.parameters().amax - device.parameters().amin + 1) as usize;
    let spec = StreamSpec::full(device.parameters(), scip::ScanEncoding::Range);
    let geometry = geom::ScanGeometry::from(device.parameters());
    let mut taken = Vec::new();
    let mut scans = 0u32;
    let mut bad = 0u32;
    if device.start_stream(StreamSpec { count: 0, ..spec }).is_ok() {
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(1) {
            match device.next_scan() {
                Ok(scan) => {
                    scans += 1;
                    taken.push(scan.clone());
                }
                Err(e) if e.link_is_alive() => bad += 1,
                Err(_) => break,
            }
        }
        let _ = device.quit();
    }
    let rate = f64::from(scans) / 1.0;
    let detail = format!(
        "{model} ({serial}) at {endpoint}: {rate:.1} scans/s, {bad} bad scans in 1 s (checked in {:.1} s)",
        started.elapsed().as_secs_f64()
    );
    let outcome = if scans == 0 {
        Outcome::Fail
    } else if bad > 0 {
        Outcome::Warn
    } else {
        Outcome::Pass
    };
    let fix = match outcome {
        Outcome::Pass => "",
        Outcome::Warn => "corrupted scans: check the cable (a shorter one, no USB hub)",
        Outcome::Fail => "the sensor answers but sends no scan: power-cycle it",
    };
    let mb_per_min = rate * 60.0 * bytes_per_scan(beams) / 1e6;
    let taken = Taken {
        geometry,
        scans: taken,
        mb_per_min,
    };
    (check("sensor", outcome, detail, fix), Some(taken))
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let started = Instant::now();
    let mut checks = Vec::new();
    let config = match Config::load(args.config.as_deref()) {
        Ok(c) => {
            let what = c
                .path
                .as_ref()
                .map_or("no config file (defaults)".to_string(), |p| {
                    format!("{} valid ({} keys set)", p.display(), c.settings.len())
                });
            checks.push(check("config", Outcome::Pass, what, ""));
            c
        }
        Err(e) => {
            checks.push(check(
                "config",
                Outcome::Fail,
                format!("{e:#}"),
                "fix the file (ltgad config show explains every key)",
            ));
            Config::default()
        }
    };
    let models = ModelArgs {
        models: args
            .models
            .models
            .clone()
            .or_else(|| config.text("models.dir").map(PathBuf::from)),
        ort_lib: args
            .models
            .ort_lib
            .clone()
            .or_else(|| config.text("models.ort_lib").map(PathBuf::from)),
    };
    match infer::runtime::environment(&models.runtime()) {
        Ok(_) => {
            let path = infer::runtime::loaded_library()
                .map(|p| p.display().to_string())
                .unwrap_or_default();
            let version = path
                .rsplit_once(".so.")
                .map_or("unknown version", |(_, v)| v)
                .to_string();
            checks.push(check(
                "onnx runtime",
                Outcome::Pass,
                format!("{path} (version {version})"),
                "",
            ));
        }
        Err(e) => checks.push(check(
            "onnx runtime",
            Outcome::Fail,
            e.to_string(),
            "reinstall the package (it bundles ONNX Runtime), or fix models.ort_lib",
        )),
    }
    let loaded = match models.load() {
        Ok(m) => {
            checks.push(check(
                "models",
                Outcome::Pass,
                format!("{} valid against its spec", m.spec.path.display()),
                "",
            ));
            Some(m)
        }
        Err(e) => {
            checks.push(check(
                "models",
                Outcome::Fail,
                format!("{e:#}"),
                "reinstall the package, or point models.dir at a folder with model-spec.json",
            ));
            None
        }
    };
    let mounting = config.mounting(args.upside_down, args.yaw_deg);
    let simulator;
    let endpoint = if args.simulate {
        let (endpoint, thread) =
            crate::commands::run::simulated_sensor(scip::Model::Ubg04lxF01, 0)?;
        simulator = Some(thread);
        Some(endpoint)
    } else {
        simulator = None;
        let serial = args.serial.clone().or_else(|| config.text("sensor.serial"));
        let tcp = args.tcp.clone().or_else(|| config.text("sensor.tcp"));
        match (serial, tcp) {
            (Some(s), _) => Some(
                values::serial_endpoint(&s, config.number("sensor.baud").map(|b| b as u32))
                    .unwrap_or_else(|e| values::usage_error(e)),
            ),
            (None, Some(t)) => Some(format!("tcp://{t}").parse()?),
            (None, None) => None,
        }
    };
    let mut mb_per_min = None;
    match &endpoint {
        Some(e) => {
            if let Endpoint::Serial { path, .. } = e {
                checks.push(permission_check(path));
            }
            let (c, taken) = sensor_check(e);
            checks.push(c);
            if let Some(taken) = taken {
                mb_per_min = Some(taken.mb_per_min);
                match (loaded, taken.scans.is_empty()) {
                    (Some(models), false) => checks.push(
                        scene::scene_check(models, mounting, &taken.geometry, &taken.scans)
                            .unwrap_or_else(|e| {
                                check("scene", Outcome::Warn, format!("{e:#}"), "")
                            }),
                    ),
                    _ => checks.push(check(
                        "scene",
                        Outcome::Warn,
                        "not checked: no models or no scans".into(),
                        "fix the checks above",
                    )),
                }
            }
        }
        None => checks.push(check("sensor", Outcome::Fail, "no sensor named".into(), "set sensor.serial (e.g. /dev/hokuyo) in the config file, or pass --serial / --tcp / --simulate")),
    }
    if let Some(thread) = simulator {
        let _ = thread.stop();
    }
    let dir = args
        .record
        .clone()
        .or_else(|| config.text("recording.dir").map(PathBuf::from));
    match dir {
        Some(dir) => checks.push(recording_check(&dir, mb_per_min)),
        None => checks.push(check(
            "recording directory",
            Outcome::Warn,
            "none configured: nothing is recorded".into(),
            "set recording.dir in the config file",
        )),
    }
    let addr = args
        .foxglove
        .clone()
        .or_else(|| config.text("live_view.foxglove"))
        .unwrap_or_else(|| live::DEFAULT_ADDR.to_string());
    if !addr.is_empty() {
        checks.push(port_check(&addr));
    }
    checks.push(clock_check(SystemTime::now()));
    let failed = checks.iter().filter(|c| c.outcome == Outcome::Fail).count();
    let elapsed = started.elapsed().as_secs_f64();
    if args.json {
        let doc = serde_json::json!({ "ok": failed == 0, "seconds": elapsed, "checks": checks });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        for c in &checks {
            let tag = match c.outcome {
                Outcome::Pass => "pass",
                Outcome::Warn => "WARN",
                Outcome::Fail => "FAIL",
            };
            println!("{tag}  {:<20} {}", c.name, c.detail);
            if !c.fix.is_empty() {
                println!("      {:<20} fix: {}", "", c.fix);
            }
        }
        println!(
            "{} checks, {failed} failed, in {elapsed:.1} s",
            checks.len()
        );
    }
    if failed > 0 {
        anyhow::bail!("{failed} check(s) failed");
    }
    Ok(())
}

//! `ltgad run`: the live pipeline on the walker's computer. Streams scans from the sensor (or,
//! with `--simulate` or no sensor named, from a built-in simulated sensor watching a simulated
//! user walk), runs every scan through the inference pipeline (legs, velocities, occlusion, gait
//! phase), analyses the gait per stride (status line, `/gait/parameters`), and reports a status line
//! per second or one JSON object per scan. Survives unplugged cables, power-cycled sensors and
//! stalls (the driver's supervisor reconnects and the run waits for a sensor that is absent,
//! saying why); see [`crate::live_run`] for what each event does. A run that tracked no scan
//! exits 1 and says why.

use crate::config::Config;
use crate::live_gait::{gait_delay_ms, GaitChannel};
use crate::live_run::LiveRun;
use crate::models_args::ModelArgs;
pub use crate::outputs::Format;
use crate::outputs::Outputs;
use crate::recording::{self, OutputArgs};
use crate::retention::{Limits, Retention};
use crate::scene::walker_source;
use crate::sim_truth::TruthFeed;
use crate::{status, values};
use anyhow::Context;
use hokuyo_sim::{SimConfig, SimSensor, SimThread, TcpServer};
use infer::{Pipeline, PipelineConfig};
use record::RecorderOptions;
use scip::{Endpoint, Model, Supervisor, SupervisorConfig};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Options.
#[derive(Debug, clap::Args)]
#[command(after_long_help = status::LEGEND)]
#[command(group = clap::ArgGroup::new("transport").multiple(false))]
pub struct Args {
    /// Sensor on a serial device (`/dev/hokuyo`, `/dev/ttyACM0`; `PATH@BAUD` or `--baud` for
    /// RS-232).
    #[arg(long, value_name = "PATH[@BAUD]", group = "transport")]
    pub serial: Option<String>,
    /// Serial bit rate (RS-232 only; USB ignores it; default 115200).
    #[arg(long, value_name = "BPS", requires = "serial")]
    pub baud: Option<u32>,
    /// Sensor on TCP (`HOST[:PORT]`, port 10940 by default).
    #[arg(long, value_name = "HOST[:PORT]", group = "transport", value_parser = values::tcp_sensor)]
    pub tcp: Option<String>,
    /// The built-in simulated walker sensor (also the default when no sensor is named).
    #[arg(long, group = "transport")]
    pub simulate: bool,
    /// Stop after N scans (default: run until interrupted).
    #[arg(long, value_name = "N", value_parser = values::count)]
    pub scans: Option<u64>,
    /// Stop after S seconds (default: run until interrupted).
    #[arg(long, value_name = "S", value_parser = values::seconds)]
    pub duration: Option<f64>,
    /// Config file (default: $LTGAD_CONFIG, else /etc/ltgad/ltgad.toml when it exists); flags
    /// override its keys. A config naming a sensor never falls back to the simulator.
    #[arg(long, value_name = "FILE")]
    pub config: Option<std::path::PathBuf>,
    /// Recordings may take at most this many GB (oldest finished files deleted first; default:
    /// the config's `recording.max_gb`, else no limit).
    #[arg(long, value_name = "GB", requires = "record")]
    pub max_gb: Option<f64>,
    /// Leave at least this many GB free on the recording's disk (default: the config's
    /// `recording.min_free_gb`, else 0).
    #[arg(long, value_name = "GB", requires = "record")]
    pub min_free_gb: Option<f64>,
    /// Seconds between status lines (default: 1 on a terminal, 10 into a log or journal).
    #[arg(long, value_name = "S", value_parser = values::seconds)]
    pub status_every: Option<f64>,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Model of the built-in simulated sensor.
    #[arg(long, value_name = "NAME", default_value = "UBG-04LX-F01")]
    pub sim_model: Model,
    /// Seed of the simulated walk.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Simulated walk in directions where one leg hides the other.
    #[arg(long)]
    pub occlusions: bool,
    /// The laser is mounted upside down.
    #[arg(long)]
    pub upside_down: bool,
    /// Yaw of the laser's forward step from the walker's axis, degrees counter-clockwise
    /// (-180 to 180).
    #[arg(
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        value_parser = values::yaw_deg
    )]
    pub yaw_deg: Option<f64>,
    /// Also write the gait parameters (last 60 s of walking) after every stride to FILE, as
    /// JSON lines: the `/gait/parameters` messages of `--record` and `--foxglove`, each with a
    /// `channel` field.
    #[arg(long, value_name = "FILE")]
    pub gait_out: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The built-in simulated walker sensor (`model`, walk `seed`), served on an ephemeral loopback
/// port.
pub fn simulated_sensor(model: Model, seed: u64) -> anyhow::Result<(Endpoint, SimThread)> {
    start_simulated(model, seed, false).map(|(e, t, _)| (e, t))
}

/// The simulated sensor, and the feed of its walker's truth.
fn start_simulated(
    model: Model,
    seed: u64,
    occlusions: bool,
) -> anyhow::Result<(Endpoint, SimThread, TruthFeed)> {
    let mut source = walker_source(model, seed, occlusions)?;
    let feed = TruthFeed::new(source.truth_feed());
    let sensor = SimSensor::with_source(SimConfig::for_model(model), Box::new(source))?;
    let server = TcpServer::bind("127.0.0.1:0")?;
    let port = server.local_addr().port();
    let endpoint = Endpoint::Tcp {
        host: "127.0.0.1".into(),
        port,
    };
    Ok((endpoint, server.spawn(sensor), feed))
}

/// The sensor named on the command line, if any.
fn named_endpoint(args: &Args) -> anyhow::Result<Option<Endpoint>> {
    match (&args.serial, &args.tcp) {
        (Some(path), _) => Ok(Some(
            values::serial_endpoint(path, args.baud).unwrap_or_else(|e| values::usage_error(e)),
        )),
        (None, Some(addr)) => Ok(Some(
            format!("tcp://{addr}")
                .parse()
                .with_context(|| format!("sensor address {addr:?}"))?,
        )),
        (None, None) => Ok(None),
    }
}

/// Fills what the flags leave open from the config file (flags win). A config naming a sensor
/// is used unless `--simulate` is given: never a fallback to the simulator.
fn apply_config(args: &mut Args, config: &Config) {
    if !args.simulate && args.serial.is_none() && args.tcp.is_none() {
        args.serial = config.text("sensor.serial");
        args.tcp = config.text("sensor.tcp");
    }
    if args.baud.is_none() {
        args.baud = config.number("sensor.baud").map(|b| b as u32);
    }
    args.models.models = args
        .models
        .models
        .take()
        .or(config.text("models.dir").map(Into::into));
    args.models.ort_lib = args
        .models
        .ort_lib
        .take()
        .or(config.text("models.ort_lib").map(Into::into));
    if args.output.record.record.is_none() {
        args.output.record.record = config.text("recording.dir").map(Into::into);
    }
    args.output.record.split_minutes = args
        .output
        .record
        .split_minutes
        .or(config.number("recording.split_minutes"));
    args.max_gb = args.max_gb.or(config.number("recording.max_gb"));
    args.min_free_gb = args.min_free_gb.or(config.number("recording.min_free_gb"));
    if args.output.live.foxglove.is_none() {
        args.output.live.foxglove = config.text("live_view.foxglove").filter(|a| !a.is_empty());
    }
    args.status_every = args.status_every.or(config.number("log.status_every_s"));
    if std::env::var_os("LTGAD_LOG").is_none() {
        if let Some(level) = config.text("log.level").and_then(|l| l.parse().ok()) {
            log::set_max_level(level);
        }
    }
}

/// How often the status line is printed.
fn status_interval(args: &Args) -> Duration {
    let default = if std::io::stdout().is_terminal() {
        1.0
    } else {
        10.0
    };
    Duration::from_secs_f64(args.status_every.unwrap_or(default))
}

/// Runs the command.
pub fn run(mut args: Args) -> anyhow::Result<()> {
    let config = Config::load(args.config.as_deref())
        .unwrap_or_else(|e| values::usage_error(format!("{e:#}")));
    apply_config(&mut args, &config);
    for (name, gb) in [
        ("--max-gb", args.max_gb),
        ("--min-free-gb", args.min_free_gb),
    ] {
        if gb.is_some_and(|v| !(v.is_finite() && v >= 0.0)) {
            values::usage_error(format!("{name}: expected a number of GB ≥ 0"));
        }
    }
    let named = named_endpoint(&args)?;
    let models = args.models.load()?;
    let class_weights = crate::models_args::class_weights(&args.models.dir()?)?;
    let gait = GaitChannel::new(
        class_weights,
        gait_delay_ms(&models),
        args.gait_out.as_deref(),
    )?;
    let models_fields = recording::models_fields(&models, &args.models.dir()?);
    let mounting = config.mounting(args.upside_down, args.yaw_deg);
    let pipeline = Pipeline::new(
        models,
        PipelineConfig {
            mounting,
            ..PipelineConfig::default()
        },
    )?;
    let (endpoint, simulator, truth) = match named {
        Some(endpoint) => (endpoint, None, None),
        None => {
            let (endpoint, thread, truth) =
                start_simulated(args.sim_model, args.seed, args.occlusions)?;
            eprintln!(
                "SIMULATED: no sensor named; the built-in simulated {} with a simulated user \
                 walking, at {endpoint} (not a patient)",
                args.sim_model.name()
            );
            (endpoint, Some(thread), Some(truth))
        }
    };
    let simulated = simulator.is_some();
    let source = match &endpoint {
        _ if simulated => {
            format!("SIMULATED {} seed {}", args.sim_model.name(), args.seed)
        }
        endpoint => endpoint.to_string(),
    };
    let run = recording::run_info(
        mounting,
        &[
            ("source", source),
            (record::metadata::SIMULATED, simulated.to_string()),
        ],
    );
    let recorder = args.output.record.start(run, RecorderOptions::default())?;
    let mut retention = match (
        &args.output.record.destination(),
        args.max_gb,
        args.min_free_gb,
    ) {
        (Some(record::Destination::Directory { dir, .. }), max, min)
            if max.is_some() || min.is_some() =>
        {
            Some(Retention::new(
                dir.clone(),
                Limits::from_gb(max.unwrap_or(0.0), min.unwrap_or(0.0)),
            ))
        }
        _ => None,
    };
    if let Some(r) = &recorder {
        r.models(models_fields);
    }
    let view = args.output.live.start(mounting)?;
    let mut outputs = Outputs::new(recorder, view, gait, args.output.format);
    if let Some(feed) = truth {
        outputs = outputs.with_truth(feed);
    }
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .context("cannot install the signal handler")?;

    let connect_endpoint = endpoint.clone();
    let mut reader = Supervisor::new(
        move || connect_endpoint.open(Duration::from_millis(200)),
        SupervisorConfig {
            endpoint: endpoint.name(),
            ..SupervisorConfig::default()
        },
    );
    if let Some(r) = &outputs.recorder {
        r.counters(reader.counters().clone());
    }
    let window = status::shared();
    window.lock().expect("status window").simulated = simulated;
    let printer_stop = Arc::new(AtomicBool::new(false));
    let printer = (args.output.format == Format::Text).then(|| {
        status::spawn_printer(
            window.clone(),
            reader.counters().clone(),
            printer_stop.clone(),
            status_interval(&args),
        )
    });
    let started = Instant::now();
    let deadline = args.duration.map(|s| started + Duration::from_secs_f64(s));
    let mut live = LiveRun::new(pipeline, outputs, window, endpoint);
    let mut failed = None;
    while !stop.load(Ordering::SeqCst)
        && args.scans.is_none_or(|n| live.summary.scans < n)
        && deadline.is_none_or(|d| Instant::now() < d)
    {
        let connected = match live.handle(reader.next_event()) {
            Ok(connected) => connected,
            Err(e) => {
                failed = Some(e);
                break;
            }
        };
        if let (true, Some(device)) = (connected, reader.device()) {
            live.outputs
                .sensor(device.parameters(), device.version(), device.info())?;
        }
        if let (Some(ret), Some(r)) = (retention.as_mut(), &live.outputs.recorder) {
            ret.tick(|| Some(r.status().path));
        }
    }
    // the last scans' frames, still waiting for scans after them, go out (and into the recording)
    let segments = live.segments();
    let finished = live.finish();
    if failed.is_none() {
        failed = finished.err();
    }
    printer_stop.store(true, Ordering::SeqCst);
    if let Some(p) = printer {
        let _ = p.join();
    }
    let stats = reader.stats();
    drop(reader);
    let LiveRun {
        outputs,
        mut summary,
        last_failure,
        ..
    } = live;
    let recorded = outputs.finish_checked();
    if let Some(thread) = simulator {
        thread.stop().context("simulated sensor")?;
    }
    let (p50, p99) = (summary.percentile_ms(50.0), summary.percentile_ms(99.0));
    eprintln!(
        "{}{} scans in {:.1} s ({} with a user in view), {} segments, {} discontinuities; \
         latency p50 {:.2} ms p99 {:.2} ms; corrupted {} (checksum {}, rejected {}, lost {}), \
         timeouts {}, reconnects {}",
        if simulated { "SIMULATED: " } else { "" },
        summary.scans,
        started.elapsed().as_secs_f64(),
        summary.present_scans,
        segments,
        stats.discontinuities,
        p50,
        p99,
        stats.checksum_errors + stats.bad_replies + summary.rejected,
        stats.checksum_errors,
        summary.rejected,
        summary.lost,
        stats.timeouts,
        stats.reconnects
    );
    if let Some(e) = failed {
        return Err(e);
    }
    recorded?;
    if summary.scans == 0 {
        let why = match last_failure {
            Some(why) => format!("the sensor could not be reached: {why}"),
            None if stats.checksum_errors + stats.bad_replies > 0 => format!(
                "every scan was corrupted ({} checksum errors, {} bad replies)",
                stats.checksum_errors, stats.bad_replies
            ),
            None => "the sensor sent no scan".to_string(),
        };
        anyhow::bail!("no scan tracked: {why}");
    }
    Ok(())
}

//! `ltgad run`: the live pipeline on the walker's computer. Streams scans from the sensor (or, with
//! none named, from a built-in simulated sensor watching a simulated user walk), turns each scan
//! into walker-frame points and the occupancy raster, and reports what it sees. Survives unplugged
//! cables and stalls (the driver's supervisor reconnects), marking each gap as a discontinuity.

use crate::scene::{range_source, Scene};
use anyhow::Context;
use geom::{Mounting, Raster, ScanGeometry};
use hokuyo_sim::{SimConfig, SimSensor, SimThread, TcpServer};
use scip::{Endpoint, Event, Model, Supervisor, SupervisorConfig};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Options.
#[derive(Debug, clap::Args)]
#[command(group = clap::ArgGroup::new("transport").multiple(false))]
pub struct Args {
    /// Sensor on a serial device (`/dev/ttyACM0`, optionally `@BAUD`).
    #[arg(long, value_name = "PATH", group = "transport")]
    pub serial: Option<String>,
    /// Sensor on TCP (`HOST[:PORT]`, port 10940 by default).
    #[arg(long, value_name = "HOST[:PORT]", group = "transport")]
    pub tcp: Option<String>,
    /// Stop after N scans (default: run until interrupted).
    #[arg(long, value_name = "N")]
    pub scans: Option<u64>,
    /// Model of the built-in simulated sensor used when no sensor is named.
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
    /// Yaw of the laser's forward step from the walker's axis, degrees counter-clockwise.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub yaw_deg: f64,
    /// Output: a status line per second (text) or one JSON object per scan (jsonl).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A status line per second.
    Text,
    /// One JSON object per scan.
    Jsonl,
}

/// The built-in simulated walker sensor, served on an ephemeral loopback port.
fn start_simulated(args: &Args) -> anyhow::Result<(Endpoint, SimThread)> {
    let source = range_source(Scene::Walker, args.sim_model, args.seed, args.occlusions)?;
    let sensor = SimSensor::with_source(SimConfig::for_model(args.sim_model), source)?;
    let server = TcpServer::bind("127.0.0.1:0")?;
    let port = server.local_addr().port();
    let endpoint = Endpoint::Tcp {
        host: "127.0.0.1".into(),
        port,
    };
    Ok((endpoint, server.spawn(sensor)))
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let named = args.serial.as_deref().or(args.tcp.as_deref());
    let (endpoint, simulator) = match named {
        Some(addr) => {
            let prefixed = if args.tcp.is_some() {
                format!("tcp://{addr}")
            } else {
                addr.to_string()
            };
            let endpoint: Endpoint = prefixed
                .parse()
                .with_context(|| format!("sensor address {addr:?}"))?;
            (endpoint, None)
        }
        None => {
            let (endpoint, thread) = start_simulated(&args)?;
            eprintln!(
                "no sensor named: simulated {} with a walking user at {endpoint}",
                args.sim_model.name()
            );
            (endpoint, Some(thread))
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .context("cannot install the signal handler")?;

    let mounting = Mounting {
        upside_down: args.upside_down,
        yaw: args.yaw_deg.to_radians(),
        offset: [0.0, 0.0],
    };
    let raster = Raster::default();
    let connect_endpoint = endpoint.clone();
    let mut reader = Supervisor::new(
        move || connect_endpoint.open(Duration::from_millis(200)),
        SupervisorConfig::default(),
    );
    let mut pipeline = Pipeline::new(raster, mounting, args.format);
    while !stop.load(Ordering::SeqCst) && args.scans.is_none_or(|n| pipeline.scans < n) {
        match reader.next_event() {
            Event::Connected {
                parameters,
                version,
                reconnected,
            } => {
                pipeline.geometry = Some(ScanGeometry::from(parameters));
                let what = if reconnected {
                    "reconnected to"
                } else {
                    "connected to"
                };
                eprintln!(
                    "{what} {} ({}) at {endpoint}",
                    parameters.model, version.serial
                );
            }
            Event::Scan(scan) => pipeline.scan(scan),
            Event::Discontinuity(gap) => {
                pipeline.discontinuities += 1;
                eprintln!(
                    "gap in the scan stream ({}); tracking state reset",
                    gap.error
                );
            }
            Event::Retrying {
                attempt,
                delay,
                error,
            } => {
                eprintln!("reconnect attempt {attempt} to {endpoint} failed ({error}); retrying in {delay:?}");
            }
        }
    }
    let stats = reader.stats();
    drop(reader);
    if let Some(thread) = simulator {
        thread.stop().context("simulated sensor")?;
    }
    eprintln!(
        "{} scans, {} discontinuities; checksum errors {}, timeouts {}, reconnects {}",
        pipeline.scans,
        pipeline.discontinuities,
        stats.checksum_errors,
        stats.timeouts,
        stats.reconnects
    );
    Ok(())
}

/// Per-scan work: points, raster, reporting.
struct Pipeline {
    raster: Raster,
    mounting: Mounting,
    format: Format,
    geometry: Option<ScanGeometry>,
    points: Vec<[f64; 2]>,
    image: Vec<u8>,
    scans: u64,
    discontinuities: u64,
    window_start: Instant,
    window_scans: u64,
    window_points: u64,
}

impl Pipeline {
    fn new(raster: Raster, mounting: Mounting, format: Format) -> Pipeline {
        Pipeline {
            raster,
            mounting,
            format,
            geometry: None,
            points: Vec::with_capacity(1100),
            image: vec![0; raster.pixels()],
            scans: 0,
            discontinuities: 0,
            window_start: Instant::now(),
            window_scans: 0,
            window_points: 0,
        }
    }

    fn scan(&mut self, scan: &scip::Scan) {
        let Some(geometry) = self.geometry else {
            return;
        };
        self.points.clear();
        let range = scan.range;
        geometry.points_into(
            &self.mounting,
            u32::from(range.start),
            u32::from(range.cluster),
            &scan.ranges,
            &mut self.points,
        );
        let in_box = self
            .raster
            .rasterize_into(self.points.iter().map(|p| (p[0], p[1])), &mut self.image);
        let occupied = self.image.iter().filter(|&&p| p != 0).count();
        self.scans += 1;
        match self.format {
            Format::Jsonl => println!(
                "{}",
                serde_json::json!({
                    "timestamp_ms": scan.sensor_time_ms,
                    "host_time_ns": scan.host_time_ns,
                    "points": self.points.len(),
                    "points_in_box": in_box,
                    "occupied_pixels": occupied,
                })
            ),
            Format::Text => {
                self.window_scans += 1;
                self.window_points += in_box as u64;
                let elapsed = self.window_start.elapsed();
                if elapsed >= Duration::from_secs(1) {
                    println!(
                        "scans {:>6}  {:5.1} Hz  points in box {:5.1}/scan  sensor time {} ms",
                        self.scans,
                        self.window_scans as f64 / elapsed.as_secs_f64(),
                        self.window_points as f64 / self.window_scans as f64,
                        scan.sensor_time_ms
                    );
                    self.window_start = Instant::now();
                    self.window_scans = 0;
                    self.window_points = 0;
                }
            }
        }
    }
}

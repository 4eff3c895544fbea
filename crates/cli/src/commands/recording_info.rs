//! `ltgad recording info FILE.mcap...`: what a recording holds: duration, scans, gaps, the
//! sensor, the models, predictions and segments, size per minute, and whether the file is
//! complete, truncated or damaged (read to the end either way). A damaged file (not a recording
//! at all, or unreadable before its end) makes the command exit 1 after every file is shown.

use record::{metadata, DiagnosticEvent, Entry, Reader, RecordError};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recordings.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// One JSON object per file instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What one recording holds.
#[derive(Debug, Default, Serialize)]
pub struct Info {
    /// The file.
    pub file: PathBuf,
    /// `complete`, or what ends the readable part (`truncated: ...`, `damaged: ...`).
    pub status: String,
    /// Bytes.
    pub size_bytes: u64,
    /// From the first to the last scan (host clock), seconds.
    pub duration_s: f64,
    /// Scans.
    pub scans: u64,
    /// Mean time between consecutive scans outside the gaps (host clock), ms: a burst of late
    /// deliveries averages out, where the median of the intervals reads short.
    pub scan_period_ms: f64,
    /// Pauses between scans longer than 1.5 times the median interval.
    pub gaps: u64,
    /// The longest of them, ms.
    pub longest_gap_ms: f64,
    /// Discontinuities the live run reported (the count of its summary line).
    pub discontinuities: u64,
    /// Reconnects the live run reported (each also a discontinuity).
    pub reconnects: u64,
    /// Scans whose sensor time does not come after the previous one's (a sensor clock that
    /// restarted, or a duplicated scan): the report starts a new segment at each.
    pub clock_restarts: u64,
    /// Predictions (track and gait messages joined).
    pub predictions: u64,
    /// Tracking segments among the predictions.
    pub segments: u64,
    /// `/gait/parameters` messages (one per stride the live analysis completed).
    pub gait_parameters: u64,
    /// Scans with the built-in simulator's truth (`/truth`; 0 for a real sensor).
    pub truth: u64,
    /// Cadence of the last of them, steps/min.
    pub last_cadence_steps_per_min: Option<f64>,
    /// `MODL` and `SERI` of the sensor record.
    pub sensor: String,
    /// The run record says the scans came from the built-in simulator.
    pub simulated: bool,
    /// The model graphs and the start of their SHA-256 (from the spec).
    pub models: String,
    /// `version` of the ltgad record.
    pub ltgad_version: String,
    /// Where the scans came from (`source` of the run's configuration: a sensor, the
    /// simulator, an import).
    pub source: String,
    /// The patient (`ltgad run --patient`), empty when not given.
    pub patient: String,
    /// The session (`ltgad run --session`), empty when not given.
    pub session: String,
    /// How the laser was mounted (the ltgad record's `mounting`).
    pub mounting: String,
    /// When the file was started (UTC).
    pub started_utc: String,
    /// The command line of the run.
    pub command_line: String,
    /// Megabytes per minute of recording.
    pub mb_per_minute: f64,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut damaged = Vec::new();
    for file in &args.files {
        let info = inspect(file)?;
        if args.json {
            println!("{}", serde_json::to_string(&info)?);
        } else {
            print_text(&info);
        }
        if info.status.starts_with("damaged") {
            damaged.push(file.display().to_string());
        }
    }
    if !damaged.is_empty() {
        anyhow::bail!("damaged: {}", damaged.join(", "));
    }
    Ok(())
}

/// Reads a recording to its end.
pub fn inspect(file: &Path) -> anyhow::Result<Info> {
    let mut reader = Reader::open(file)?;
    let mut info = Info {
        file: file.to_path_buf(),
        size_bytes: reader.size(),
        status: "complete".into(),
        ..Info::default()
    };
    let mut times = Vec::new();
    let mut last_segment = None;
    let mut last_sensor_ms = None;
    for entry in reader.by_ref() {
        match entry {
            Ok(Entry::Scan(scan)) => {
                if last_sensor_ms.is_some_and(|t| scan.sensor_time_ms <= t) {
                    info.clock_restarts += 1;
                }
                last_sensor_ms = Some(scan.sensor_time_ms);
                times.push(scan.host_time_ns);
            }
            Ok(Entry::Prediction(p)) => {
                info.predictions += 1;
                if last_segment != Some(p.segment) {
                    info.segments += 1;
                    last_segment = Some(p.segment);
                }
            }
            Ok(Entry::Truth(_)) => info.truth += 1,
            Ok(Entry::GaitParameters(g)) => {
                info.gait_parameters += 1;
                info.last_cadence_steps_per_min = g.parameters.cadence_steps_per_min;
            }
            Ok(Entry::Diagnostics(d)) => {
                // A reconnect is recorded as a reconnect and as a discontinuity: counted once.
                match d.event {
                    DiagnosticEvent::Discontinuity => info.discontinuities += 1,
                    DiagnosticEvent::Reconnected => info.reconnects += 1,
                    _ => {}
                }
            }
            Ok(Entry::Metadata { name, fields }) => {
                let get = |k: &str| fields.get(k).cloned().unwrap_or_default();
                match name.as_str() {
                    metadata::RUN => {
                        info.ltgad_version = get("version");
                        info.simulated = get(metadata::SIMULATED) == "true";
                        info.started_utc = get("started_utc");
                        let line: Vec<String> =
                            serde_json::from_str(&get("command_line")).unwrap_or_default();
                        info.command_line = line.join(" ");
                        info.mounting = get("mounting");
                        info.source = get("source");
                        info.patient = get(metadata::PATIENT);
                        info.session = get(metadata::SESSION);
                    }
                    metadata::SENSOR => info.sensor = metadata::sensor_name(&fields),
                    metadata::MODELS => info.models = spec_summary(&get("spec")),
                    _ => {}
                }
            }
            Ok(_) => {}
            Err(e @ RecordError::Truncated { .. }) => {
                info.status = format!("truncated: {e}");
                break;
            }
            Err(e) => {
                info.status = format!("damaged: {e}");
                break;
            }
        }
    }
    info.scans = times.len() as u64;
    if let (Some(first), Some(last)) = (times.first(), times.last()) {
        info.duration_s = (last - first) as f64 / 1e9;
    }
    let mut periods: Vec<u64> = times
        .windows(2)
        .map(|w| w[1].saturating_sub(w[0]))
        .collect();
    let gaps_over = |limit: u64, periods: &[u64]| periods.iter().filter(|&&p| p > limit).count();
    if !periods.is_empty() {
        let mut sorted = periods.clone();
        sorted.sort_unstable();
        let median = sorted[sorted.len() / 2];
        let limit = median + median / 2;
        let steady: Vec<u64> = periods.iter().copied().filter(|&p| p <= limit).collect();
        info.scan_period_ms = steady.iter().sum::<u64>() as f64 / steady.len() as f64 / 1e6;
        info.gaps = gaps_over(limit, &periods) as u64;
        periods.retain(|&p| p > limit);
        info.longest_gap_ms = periods.iter().max().map_or(0.0, |&p| p as f64 / 1e6);
    }
    if info.duration_s > 0.0 {
        info.mb_per_minute = info.size_bytes as f64 / 1e6 / (info.duration_s / 60.0);
    }
    Ok(info)
}

/// The graphs of a model spec: `tracker.onnx aa15c617… + gait.onnx 30e6e80d…`.
fn spec_summary(spec: &str) -> String {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(spec) else {
        return String::new();
    };
    let graph = |key: &str| {
        let file = v[key]["file"].as_str()?;
        let sha = v[key]["sha256"].as_str().unwrap_or("");
        Some(format!("{file} {}", &sha[..sha.len().min(8)]))
    };
    [graph("tracker"), graph("gait")]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(" + ")
}

fn print_text(i: &Info) {
    println!("{}", i.file.display());
    println!("  status      {}", i.status);
    println!(
        "  duration    {:.1} s, {} scans every {:.1} ms, {} gaps (longest {:.0} ms), {} discontinuities ({} reconnects), {} sensor clock restarts",
        i.duration_s,
        i.scans,
        i.scan_period_ms,
        i.gaps,
        i.longest_gap_ms,
        i.discontinuities,
        i.reconnects,
        i.clock_restarts
    );
    println!("  predictions {} in {} segments", i.predictions, i.segments);
    let cadence = i.last_cadence_steps_per_min.map_or(String::new(), |c| {
        format!(", last cadence {c:.1} steps/min")
    });
    println!(
        "  strides     {} gait parameter updates{cadence}",
        i.gait_parameters
    );
    if i.truth > 0 {
        println!(
            "  truth       {} scans with the simulator's true legs and phase",
            i.truth
        );
    }
    println!("  source      {}", or_none(&i.source));
    println!("  patient     {}", or_none(&i.patient));
    println!("  session     {}", or_none(&i.session));
    println!(
        "  sensor      {}{}",
        or_none(&i.sensor),
        if i.simulated {
            "  SIMULATED (not a patient)"
        } else {
            ""
        }
    );
    println!("  mounting    {}", or_none(&i.mounting));
    println!("  models      {}", or_none(&i.models));
    println!(
        "  recorded    by ltgad {} at {}: {}",
        or_none(&i.ltgad_version),
        or_none(&i.started_utc),
        i.command_line
    );
    println!(
        "  size        {:.2} MB, {:.2} MB per minute",
        i.size_bytes as f64 / 1e6,
        i.mb_per_minute
    );
}

fn or_none(s: &str) -> &str {
    if s.is_empty() {
        "(none)"
    } else {
        s
    }
}

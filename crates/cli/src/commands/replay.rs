//! `ltgad replay FILE.mcap`: runs the recorded scans through the same pipeline as `ltgad run`,
//! resetting it where the live run did (the same rule, [`crate::continuity`], on the recorded scans
//! and reconnects) and analysing gait only while a user is in view ([`crate::presence`]), and prints
//! or records what it predicts. With the models of the recording it reproduces the recorded
//! predictions exactly (the JSON, but for `latency_us`, which measures this run); the summary says
//! how many did, and the same for the recorded `/gait/parameters`. A truncated file is replayed up to where it is readable. With `--foxglove` the
//! replay is also served live (at `--speed 1`, as it happened).

use crate::agreement::{self, Agreement};
use crate::continuity::Continuity;
use crate::live_gait::{gait_delay_ms, GaitChannel};
use crate::models_args::ModelArgs;
use crate::outputs::{Format, Outputs};
use crate::presence::Presence;
use crate::recording::{self, OutputArgs};
use crate::status;
use anyhow::Context;
use geom::ScanGeometry;
use infer::{Pipeline, PipelineConfig, ScanInput};
use record::{
    metadata, DiagnosticEvent, Entry, GaitParameters, Prediction, Reader, RecordError,
    RecorderOptions,
};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording.
    pub file: PathBuf,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Replay speed: 1 (real time), N (N times faster) or max (as fast as the pipeline runs).
    #[arg(long, value_name = "1|N|max", default_value = "max")]
    pub speed: Speed,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The slowest replay: a thousandth of real time (slower, and a second of recording takes
/// longer than a quarter of an hour).
const MIN_SPEED: f64 = 0.001;
/// The fastest timed replay; beyond it, `max`.
const MAX_SPEED: f64 = 1e6;

/// How fast to replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// This many times real time.
    Times(f64),
    /// As fast as possible.
    Max,
}

impl std::str::FromStr for Speed {
    type Err = String;

    fn from_str(s: &str) -> Result<Speed, String> {
        if s.eq_ignore_ascii_case("max") {
            return Ok(Speed::Max);
        }
        match s.parse::<f64>() {
            Ok(v) if (MIN_SPEED..=MAX_SPEED).contains(&v) => Ok(Speed::Times(v)),
            _ => Err(format!(
                "{s:?} is not a speed: 1, a factor from {MIN_SPEED} to {MAX_SPEED}, or max"
            )),
        }
    }
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    // Before anything is read: a replay that records over its own input loses it.
    args.output.record.check(&[&args.file])?;
    let models = args.models.load()?;
    let class_weights = crate::models_args::class_weights(&args.models.dir()?)?;
    let gait = GaitChannel::new(class_weights, gait_delay_ms(&models), None)?;
    let models_fields = recording::models_fields(&models, &args.models.dir()?);
    let mut reader = Reader::open(&args.file)?;
    // The run record comes first: it says how the laser was mounted.
    let mut entries = Vec::new();
    let (mounting, carried) = loop {
        match reader.next() {
            Some(Ok(Entry::Metadata { name, fields })) if name == metadata::RUN => {
                let text = fields.get("mounting").map_or("", String::as_str);
                let mounting = metadata::parse_mounting(text).map_err(|e| {
                    anyhow::anyhow!("{}: the ltgad record's mounting: {e}", args.file.display())
                })?;
                // Simulated stays simulated, and the patient stays named.
                let carried: Vec<(&str, String)> = metadata::CARRIED
                    .iter()
                    .filter_map(|&k| Some((k, fields.get(k)?.clone())))
                    .collect();
                break (mounting, carried);
            }
            Some(Ok(other)) => entries.push(other),
            Some(Err(e)) => return Err(e.into()),
            None => anyhow::bail!(
                "{}: no ltgad metadata record (not a recording of ltgad)",
                args.file.display()
            ),
        }
    };
    let mut pipeline = Pipeline::new(
        models,
        PipelineConfig {
            mounting,
            ..PipelineConfig::default()
        },
    )?;
    let source = format!("replay of {}", args.file.display());
    let mut config = vec![("source", source)];
    config.extend(carried);
    let run = recording::run_info(mounting, &config);
    let options = RecorderOptions {
        block_when_full: true,
        ..RecorderOptions::default()
    };
    let recorder = args.output.record.start(run, options)?;
    if let Some(r) = &recorder {
        r.models(models_fields);
    }
    let view = args.output.live.start(mounting)?;
    let mut outputs = Outputs::new(recorder, view, gait, args.output.format);
    let mut replay = Replay::default();
    // The sensor's geometry and scan period, from its latest record.
    let mut geometry: Option<(ScanGeometry, f64)> = None;
    let started = Instant::now();
    let mut first_host: Option<u64> = None;
    // the status line once a second of the recording, in text format
    let mut text = (args.output.format == Format::Text).then(|| Text {
        window: status::shared(),
        counters: scip::Counters::default(),
        next_ns: 0,
    });
    let mut ended = None;
    // The live run's own rules, applied to the recorded scans: where the pipeline resets (a
    // reconnect, a sensor clock that restarted, a long gap; not a lost scan) and when a user is
    // in view (gait is analysed only then).
    let mut continuity = Continuity::default();
    let mut presence = Presence::default();
    for entry in entries.into_iter().map(Ok).chain(reader.by_ref()) {
        let entry = match entry {
            Ok(entry) => entry,
            Err(e) => {
                ended = Some(e);
                break;
            }
        };
        // A reconnect: a diagnostics event says so, or a sensor record after the first (it is
        // written at every connect).
        let reconnected = match &entry {
            Entry::Metadata { name, .. } => name == metadata::SENSOR && geometry.is_some(),
            Entry::Diagnostics(d) => d.event == DiagnosticEvent::Reconnected,
            _ => false,
        };
        if reconnected {
            reconnect(
                &mut pipeline,
                &mut continuity,
                &mut presence,
                &mut outputs,
                &mut replay,
                &mut text,
            )?;
        }
        match entry {
            Entry::Metadata { name, fields } if name == metadata::SENSOR => {
                let parameters = metadata::parse_parameters(&fields)
                    .map_err(|e| anyhow::anyhow!("{}: sensor record: {e}", args.file.display()))?;
                geometry = Some((ScanGeometry::from(&parameters), parameters.scan_period_ms()));
                let info = metadata::parse_info(&fields);
                let version = metadata::parse_version(&fields);
                outputs.sensor(&parameters, &version, info.as_ref())?;
            }
            Entry::Diagnostics(d) => {
                if let Some(v) = outputs.view.as_mut() {
                    v.diagnostics(&d);
                }
                if let (Some(r), true) = (&outputs.recorder, d.event != DiagnosticEvent::Periodic) {
                    r.event_at(d.event, d.detail, d.host_time_ns);
                }
            }
            Entry::Scan(scan) => {
                let Some((geometry, period_ms)) = geometry.as_ref() else {
                    anyhow::bail!("{}: a scan before any sensor record", args.file.display());
                };
                if continuity.scan(scan.sensor_time_ms, *period_ms).is_some() {
                    let frames = pipeline.reset()?;
                    emit(frames, &mut presence, &mut outputs, &mut replay, &mut text)?;
                    replay.resets += 1;
                }
                let first = *first_host.get_or_insert(scan.host_time_ns);
                if let Speed::Times(factor) = args.speed {
                    let due = Duration::from_nanos(scan.host_time_ns.saturating_sub(first));
                    let due = started + due.div_f64(factor);
                    std::thread::sleep(due.saturating_duration_since(Instant::now()));
                }
                let input = ScanInput {
                    ranges_mm: &scan.ranges_mm,
                    first_step: scan.first_step,
                    // Saturating: a crafted step count is refused by the pipeline, not a panic.
                    last_step: u32::try_from(scan.ranges_mm.len().max(1))
                        .unwrap_or(u32::MAX)
                        .saturating_mul(scan.cluster.max(1))
                        .saturating_add(scan.first_step)
                        - 1,
                    cluster: scan.cluster,
                    sensor_time_ms: scan.sensor_time_ms,
                    host_time_ns: scan.host_time_ns,
                };
                replay.scans += 1;
                outputs.recorded_scan(&scan);
                match pipeline.push_scan(geometry, &input) {
                    Ok(frames) => {
                        emit(frames, &mut presence, &mut outputs, &mut replay, &mut text)?
                    }
                    Err(err) => {
                        replay.rejected += 1;
                        if replay.rejected <= 10 {
                            eprintln!("scan skipped: {err}");
                        }
                    }
                }
            }
            Entry::Prediction(recorded) => replay.predictions.recorded(key(&recorded), &recorded),
            Entry::GaitParameters(recorded) => {
                let k = (
                    recorded.segment,
                    recorded.timestamp_ms,
                    recorded.host_time_ns,
                );
                replay.strides.recorded(k, &recorded)
            }
            // A simulated walk stays scoreable.
            Entry::Truth(truth) => outputs.recorded_truth(*truth),
            _ => {}
        }
    }
    // the last scans' frames
    let frames = pipeline.reset()?;
    emit(frames, &mut presence, &mut outputs, &mut replay, &mut text)?;
    replay.predictions.finish();
    replay.strides.finish();
    outputs.finish();
    eprintln!("{}", replay.summary(&args.file));
    match ended {
        None => Ok(()),
        Some(e @ RecordError::Truncated { .. }) => {
            eprintln!("ltgad: warning: {e}; replayed what came before");
            Ok(())
        }
        Some(e) => Err(e).context("the recording is damaged; replayed what came before"),
    }
}

/// Counts of a replay.
#[derive(Debug)]
struct Replay {
    scans: u64,
    rejected: u64,
    resets: u64,
    predictions: Agreement<Prediction>,
    strides: Agreement<GaitParameters>,
}

impl Default for Replay {
    fn default() -> Self {
        Replay {
            scans: 0,
            rejected: 0,
            resets: 0,
            predictions: Agreement::new(|p| Prediction {
                latency_us: 0,
                ..*p
            }),
            strides: Agreement::new(|g| *g),
        }
    }
}

/// The scan a prediction belongs to.
fn key(p: &Prediction) -> agreement::Key {
    (p.segment, p.timestamp_ms, p.host_time_ns)
}

/// The status line of a text replay.
struct Text {
    window: status::Shared,
    counters: scip::Counters,
    /// When the next line is due, in the recording's receive time.
    next_ns: u64,
}

/// A recorded reconnect, replayed as the live run handled it: the live run ended the segment when
/// the link was lost, before its presence rule restarted, so the segment's last frames go out
/// here, judged as it judged them; then the continuity and presence rules restart.
fn reconnect(
    pipeline: &mut Pipeline,
    continuity: &mut Continuity,
    presence: &mut Presence,
    outputs: &mut Outputs,
    replay: &mut Replay,
    text: &mut Option<Text>,
) -> anyhow::Result<()> {
    let frames = pipeline.reset()?;
    emit(frames, presence, outputs, replay, text)?;
    continuity.link_lost();
    presence.reset();
    Ok(())
}

/// Sends frames made final to the presence rule, the outputs, the status line and the comparison
/// with the recorded ones.
fn emit(
    frames: &[infer::Frame],
    presence: &mut Presence,
    outputs: &mut Outputs,
    replay: &mut Replay,
    text: &mut Option<Text>,
) -> anyhow::Result<()> {
    for frame in frames {
        presence.update(frame.points_in_box, &frame.prediction.legs);
        let emitted = outputs.frame_seen(frame, presence.present())?;
        replay
            .predictions
            .replayed(key(&emitted.prediction), &emitted.prediction);
        if let Some(g) = &emitted.stride {
            replay
                .strides
                .replayed((g.segment, g.timestamp_ms, g.host_time_ns), g);
        }
        let Some(t) = text.as_mut() else {
            continue;
        };
        let mut w = t.window.lock().expect("status window");
        if let Some(g) = &emitted.stride {
            w.gait = Some(g.parameters);
        }
        w.scan(&frame.prediction);
        let at = frame.prediction.host_time_ns;
        if at >= t.next_ns {
            t.next_ns = at + 1_000_000_000;
            println!("{}", status::line(&mut w, &t.counters, Instant::now(), 0));
        }
    }
    Ok(())
}

impl Replay {
    fn summary(&self, file: &std::path::Path) -> String {
        let (predictions, first_prediction) =
            self.predictions.describe("predictions", " (latency aside)");
        let (strides, first_stride) = self.strides.describe("gait parameters", "");
        format!(
            "replayed {} scans of {} ({} resets, {} skipped){predictions}{strides}{first_prediction}{first_stride}",
            self.scans,
            file.display(),
            self.resets,
            self.rejected
        )
    }
}

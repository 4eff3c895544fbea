//! The scan loop of `ltgad run`: what each event of the sensor supervisor does to the pipeline,
//! the outputs, the status line and the log. The rules: a lost scan carries the state over, a
//! real discontinuity resets it ([`crate::continuity`]; a lost link ends the segment at once, so
//! its last frames, which wait for the scans after them, go out then and not at the reconnect);
//! gait is analysed only while a user is in view ([`crate::presence`]); a sensor that cannot be
//! reached is waited for, with the reason on the status line and in the log ([`crate::reach`]).

use crate::continuity::{Continuity, Reset};
use crate::outputs::Outputs;
use crate::presence::Presence;
use crate::{reach, recording, status};
use geom::ScanGeometry;
use infer::{Frame, Pipeline, ScanInput};
use record::DiagnosticEvent;
use scip::{Endpoint, Event};
use std::time::{Duration, Instant};

/// A failed connect attempt is logged when its reason changes, and at least this often.
const RETRY_LOG_EVERY: Duration = Duration::from_secs(30);

/// The state of one live run.
pub struct LiveRun {
    /// The pipeline.
    pub pipeline: Pipeline,
    /// Where its results go.
    pub outputs: Outputs,
    /// What the status line shows.
    pub window: status::Shared,
    /// Counts for the summary.
    pub summary: Summary,
    endpoint: Endpoint,
    geometry: Option<(ScanGeometry, f64)>,
    continuity: Continuity,
    presence: Presence,
    last_retry: Option<(String, Instant)>,
    /// Why the sensor could not be reached, last time it could not.
    pub last_failure: Option<String>,
    /// The frames the pipeline made final with the last scan (reused).
    ready: Vec<Frame>,
}

impl LiveRun {
    /// A run of `pipeline` on the sensor at `endpoint`, into `outputs`.
    pub fn new(
        pipeline: Pipeline,
        outputs: Outputs,
        window: status::Shared,
        endpoint: Endpoint,
    ) -> LiveRun {
        LiveRun {
            pipeline,
            outputs,
            window,
            summary: Summary::default(),
            endpoint,
            geometry: None,
            continuity: Continuity::default(),
            presence: Presence::default(),
            last_retry: None,
            last_failure: None,
            ready: Vec::with_capacity(16),
        }
    }

    fn event(&self, event: DiagnosticEvent, text: impl Into<String>) {
        if let Some(r) = &self.outputs.recorder {
            r.event(event, text);
        }
    }

    /// Handles one event of the supervisor. Returns true when a sensor has just connected (the
    /// caller then hands its description to [`Outputs::sensor`]).
    pub fn handle(&mut self, event: Event<'_>) -> anyhow::Result<bool> {
        match event {
            Event::Connected {
                parameters,
                version,
                reconnected,
            } => {
                let geometry = ScanGeometry::from(parameters);
                self.geometry = Some((geometry, parameters.scan_period_ms()));
                if reconnected {
                    self.continuity.link_lost();
                }
                self.window.lock().expect("status window").waiting = None;
                self.last_retry = None;
                let what = if reconnected {
                    "reconnected to"
                } else {
                    "connected to"
                };
                let text = format!(
                    "{what} {} ({}) at {}",
                    parameters.model, version.serial, self.endpoint
                );
                eprintln!("{text}");
                let event = if reconnected {
                    DiagnosticEvent::Reconnected
                } else {
                    DiagnosticEvent::Connected
                };
                self.event(event, text);
                return Ok(true);
            }
            Event::Scan(scan) => {
                let Some((geometry, period_ms)) = self.geometry else {
                    return Ok(false);
                };
                if let Some(reset) = self.continuity.scan(scan.sensor_time_ms, period_ms) {
                    // the old segment's last frames come out before the reset is logged (after a
                    // lost link they already have, and the reset changes nothing more)
                    self.end_segment()?;
                    let text = format!(
                        "{}: tracking state reset, segment {}",
                        reset.describe(),
                        self.pipeline.segment()
                    );
                    // A reconnect is already recorded (the lost link's discontinuity and the
                    // reconnect); the other resets are recorded here, stamped with the scan they
                    // come before so that it keeps its receive time as its log time.
                    if reset != Reset::Reconnected {
                        eprintln!("{text}");
                        if let Some(r) = &self.outputs.recorder {
                            r.event_at(DiagnosticEvent::Discontinuity, text, scan.host_time_ns);
                        }
                    }
                }
                self.outputs.scan(scan);
                let input = ScanInput {
                    ranges_mm: &scan.ranges,
                    first_step: u32::from(scan.range.start),
                    last_step: u32::from(scan.range.end),
                    cluster: u32::from(scan.range.cluster),
                    sensor_time_ms: scan.sensor_time_ms,
                    host_time_ns: scan.host_time_ns,
                };
                match self.pipeline.push_scan(&geometry, &input) {
                    Ok(frames) => {
                        self.ready.clear();
                        self.ready.extend_from_slice(frames);
                        self.summary.scan(self.pipeline.stage_times().stages[6]);
                        self.emit()?;
                    }
                    Err(err) => {
                        self.summary.rejected += 1;
                        self.window.lock().expect("status window").rejected += 1;
                        if self.summary.rejected <= 10 {
                            eprintln!("scan skipped: {err}");
                        }
                    }
                }
            }
            Event::Discontinuity(gap) => {
                if gap.link_lost {
                    // the segment is over: its last frames go out now, not at the reconnect
                    self.end_segment()?;
                    self.continuity.link_lost();
                    self.presence.reset();
                    let text = format!("link to {} lost ({})", self.endpoint, gap.error);
                    eprintln!("{text}; reconnecting");
                    self.event(DiagnosticEvent::Discontinuity, text);
                } else {
                    self.summary.lost += 1;
                    if self.summary.lost <= 10 {
                        eprintln!("scan lost ({}); tracking carries on", gap.error);
                    }
                }
            }
            Event::Retrying { attempt, error, .. } => {
                let why = reach::explain(&self.endpoint, error);
                let text = format!("waiting for sensor at {}: {why}", self.endpoint.name());
                let log_it = self
                    .last_retry
                    .as_ref()
                    .is_none_or(|(last, at)| *last != why || at.elapsed() >= RETRY_LOG_EVERY);
                if log_it {
                    eprintln!("{text} (attempt {attempt}; retrying)");
                    self.event(DiagnosticEvent::Retrying, text.clone());
                    self.last_retry = Some((why.clone(), Instant::now()));
                }
                self.window.lock().expect("status window").waiting = Some(text);
                self.last_failure = Some(why);
            }
        }
        Ok(false)
    }

    /// Ends the run: the frames still waiting for scans after them are made final and go out.
    pub fn finish(&mut self) -> anyhow::Result<()> {
        self.end_segment()
    }

    /// The segments the run has tracked scans in.
    pub fn segments(&self) -> u64 {
        (self.pipeline.segment() + u64::from(self.pipeline.segment_started())).max(1)
    }

    /// Ends the pipeline's segment: its last frames go out, and a new segment starts.
    fn end_segment(&mut self) -> anyhow::Result<()> {
        self.ready.clear();
        self.ready.extend_from_slice(self.pipeline.reset()?);
        self.emit()
    }

    /// Sends the frames in `self.ready` (final, oldest first) to the presence rule, the outputs
    /// and the status line.
    fn emit(&mut self) -> anyhow::Result<()> {
        for i in 0..self.ready.len() {
            let frame = self.ready[i];
            if let Some(present) = self
                .presence
                .update(frame.points_in_box, &frame.prediction.legs)
            {
                let (event, text) = if present {
                    (DiagnosticEvent::Present, "a user is in view")
                } else {
                    (
                        DiagnosticEvent::Absent,
                        "no user in view: gait not analysed",
                    )
                };
                eprintln!("{text}");
                if let Some(r) = &self.outputs.recorder {
                    r.event(event, text);
                }
            }
            let present = self.presence.present();
            self.summary.frames += 1;
            self.summary.present_scans += u64::from(present);
            let emitted = self.outputs.frame_seen(&frame, present)?;
            let mut w = self.window.lock().expect("status window");
            w.present = present;
            w.scan(&frame.prediction);
            if let Some(g) = &emitted.stride {
                w.gait = Some(g.parameters);
                self.summary.strides = g.parameters.strides;
            }
            if let (Some(r), 1) = (&self.outputs.recorder, self.summary.frames % 20) {
                w.recording = recording::status_note(r);
            }
        }
        Ok(())
    }
}

/// Latencies kept for the summary's percentiles (1.6 MB).
const LATENCY_SAMPLES: usize = 200_000;

/// Counts for the summary printed at the end.
#[derive(Debug, Default)]
pub struct Summary {
    /// Scans tracked.
    pub scans: u64,
    /// Frames made final (every tracked scan's, once the run has finished).
    pub frames: u64,
    /// Frames made final while a user was in view.
    pub present_scans: u64,
    /// Strides in the last gait window.
    pub strides: usize,
    /// Scans the pipeline refused.
    pub rejected: u64,
    /// Scans lost without losing the link (checksum errors, bad replies).
    pub lost: u64,
    latencies_us: Vec<u64>,
}

impl Summary {
    fn scan(&mut self, latency: Duration) {
        let latency_us = latency.as_micros() as u64;
        self.scans += 1;
        // Bounded (a service runs for days): the first LATENCY_SAMPLES values, then a uniform
        // reservoir sample of all of them (a fixed multiplicative hash picks the slot).
        if self.latencies_us.len() < LATENCY_SAMPLES {
            self.latencies_us.push(latency_us);
        } else {
            let slot = self.scans.wrapping_mul(0x9E37_79B9_7F4A_7C15) % self.scans;
            if let Some(v) = self.latencies_us.get_mut(slot as usize) {
                *v = latency_us;
            }
        }
    }

    /// The p-th latency percentile, ms.
    pub fn percentile_ms(&mut self, p: f64) -> f64 {
        self.latencies_us.sort_unstable();
        geom::stats::percentile_u64(&self.latencies_us, p) / 1000.0
    }
}

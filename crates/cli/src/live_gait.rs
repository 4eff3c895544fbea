//! Gait parameters in `ltgad run` and `ltgad replay`: the live analysis of the gait crate fed with
//! every frame, its numbers in the status line and one `/gait/parameters` message per stride (in
//! the recording, on the live view and, with `--gait-out FILE`, as JSON lines).

use anyhow::{Context, Result};
use gait::{ChainConfig, Config, LiveGait, Summary};
use geom::Prediction;
use record::{GaitParameters, Topic};
use serde::Serialize;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Frames the phases are read ahead in all (8 at 40 Hz is 200 ms): a delayed gait graph's own
/// delay (`gait.delay_steps`, in frames at the sensor's period) plus the live smoother's lag.
pub const LAG_FRAMES: usize = 8;

/// How far after its frame the gait graph of `models` reads a phase, ms.
pub fn gait_delay_ms(models: &infer::Models) -> f64 {
    models.spec.gait_delay_steps as f64 * models.spec.gait_period_ms
}

/// The live smoother's lag, frames, for a gait graph that already reads `delay_ms` ahead at
/// frames `period_ms` apart: what [`LAG_FRAMES`] leaves.
pub fn smoother_lag(delay_ms: f64, period_ms: f64) -> usize {
    let ahead = (delay_ms / period_ms).round().max(0.0) as usize;
    LAG_FRAMES.saturating_sub(ahead)
}
/// Seconds of walking the live parameters summarise.
pub const WINDOW_S: f64 = 60.0;

/// One line of `--gait-out`: the channel's name and its message.
#[derive(Serialize)]
struct Line<'a> {
    channel: &'static str,
    #[serde(flatten)]
    message: &'a GaitParameters,
}

/// The live analysis and where its numbers go.
pub struct GaitChannel {
    live: Option<LiveGait>,
    period_ms: f64,
    /// How far ahead the gait graph reads its phases, ms.
    delay_ms: f64,
    class_weights: Option<[f32; 4]>,
    out: Option<(PathBuf, BufWriter<File>)>,
    /// The analysis's segment: the pipeline's, plus one for every time the user left the view.
    segment: u64,
    /// The pipeline's segment of the last frame analysed, and whether the user left since.
    last: Option<(u64, bool)>,
}

impl GaitChannel {
    /// Undoing `class_weights` (if any), writing to `out` (if given), for a gait graph that reads
    /// its phases `delay_ms` after their frames.
    pub fn new(
        class_weights: Option<[f32; 4]>,
        delay_ms: f64,
        out: Option<&Path>,
    ) -> Result<GaitChannel> {
        let out = match out {
            Some(p) => {
                let f = File::create(p).with_context(|| format!("creating {}", p.display()))?;
                Some((p.to_path_buf(), BufWriter::new(f)))
            }
            None => None,
        };
        Ok(GaitChannel {
            live: None,
            period_ms: 0.0,
            delay_ms,
            class_weights,
            out,
            segment: 0,
            last: None,
        })
    }

    /// A sensor with this scan period is connected: (re)starts the analysis if the period is new.
    pub fn connected(&mut self, period_ms: f64) -> Result<()> {
        if self.live.is_none() || period_ms != self.period_ms {
            let chain = ChainConfig::at(period_ms / 1000.0);
            let live = LiveGait::new(
                &chain,
                smoother_lag(self.delay_ms, period_ms),
                self.class_weights,
                Config::default(),
                WINDOW_S,
            )?;
            self.live = Some(live);
            self.period_ms = period_ms;
        }
        Ok(())
    }

    /// The user is out of view: frames are not analysed, and the next one analysed starts a new
    /// segment of the analysis (no stride joins the walks before and after).
    pub fn absent(&mut self) {
        if let Some((_, away)) = self.last.as_mut() {
            *away = true;
        }
    }

    /// Adds the prediction of one scan; returns the `/gait/parameters` message when a stride has
    /// just completed (after writing it to `--gait-out`).
    pub fn frame(&mut self, p: &Prediction) -> Result<Option<GaitParameters>> {
        let Some(live) = self.live.as_mut() else {
            return Ok(None);
        };
        if self
            .last
            .is_some_and(|(segment, away)| away || segment != p.segment)
        {
            self.segment += 1;
        }
        self.last = Some((p.segment, false));
        let (r, l) = (&p.legs.right, &p.legs.left);
        let leg = |x: f64, occluded: bool| if occluded { f64::NAN } else { x };
        let legs = [
            leg(r.x, r.occluded),
            leg(r.y, r.occluded),
            leg(l.x, l.occluded),
            leg(l.y, l.occluded),
        ];
        let time_s = p.timestamp_ms as f64 / 1000.0;
        let Some(summary) = live
            .push(time_s, p.gait.probabilities, legs, self.segment)
            .with_context(|| format!("gait analysis at {} ms", p.timestamp_ms))?
            .copied()
        else {
            return Ok(None);
        };
        let message = GaitParameters {
            timestamp_ms: p.timestamp_ms,
            host_time_ns: p.host_time_ns,
            segment: p.segment,
            window_s: WINDOW_S,
            parameters: summary,
        };
        if let Some((path, out)) = self.out.as_mut() {
            let line = Line {
                channel: Topic::GaitParameters.name(),
                message: &message,
            };
            serde_json::to_writer(&mut *out, &line)?;
            out.write_all(b"\n")
                .and_then(|()| out.flush())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        Ok(Some(message))
    }
}

/// The parameters as the status line shows them.
pub fn status_text(s: &Summary) -> String {
    if s.strides == 0 {
        return format!(
            "no stride included yet ({} left out, {} turning)",
            s.strides_excluded, s.turning_strides
        );
    }
    let mean = |x: Option<gait::Stat>| x.map_or(f64::NAN, |x| x.mean);
    format!(
        "cadence {:.0}/min stride {:.2} s DS {:.0}% SI {:.0}%",
        s.cadence_steps_per_min.unwrap_or(f64::NAN),
        mean(s.stride_time_s),
        mean(s.double_support_pct),
        s.symmetry.step_time_pct.unwrap_or(f64::NAN)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_text_names_each_parameter() {
        let stat = |mean| gait::Stat::of([mean]);
        let mut s = gait::analyse(&[], &Config::default()).unwrap().summary;
        s.strides_excluded = 2;
        s.turning_strides = 1;
        assert_eq!(
            status_text(&s),
            "no stride included yet (2 left out, 1 turning)"
        );
        s.strides = 1;
        s.cadence_steps_per_min = Some(96.4);
        s.stride_time_s = stat(1.245);
        s.double_support_pct = stat(30.2);
        s.symmetry.step_time_pct = Some(19.6);
        assert_eq!(
            status_text(&s),
            "cadence 96/min stride 1.25 s DS 30% SI 20%"
        );
    }
}

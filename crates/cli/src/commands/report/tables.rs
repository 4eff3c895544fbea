//! The report's HTML tables, and the typical ranges it compares against.

use super::html::esc;
use analysis::compare::{Comparison, Reference};
use analysis::report::Accuracy;
use analysis::{Decoder, Phases, Walk};
use gait::{Stat, Stride, Summary};
use std::fmt::Write as _;

/// Typical ranges for older adults, as the project's method notes give them (see
/// [`REFERENCES`]): cadence, double support, stride time.
pub const CADENCE_RANGE: (f64, f64) = (100.0, 120.0);
/// Double support, % of the stride (rollator users often 35-45 %).
pub const DOUBLE_SUPPORT_RANGE: (f64, f64) = (25.0, 30.0);
/// Stride time, s.
pub const STRIDE_TIME_RANGE: (f64, f64) = (1.0, 1.2);

/// Where the ranges and the method come from, printed in full (a reader needs no other
/// document), and how far to trust the shin-based numbers.
pub const REFERENCES: &str = "<section><h2>Notes and references</h2><ul>\
<li>Method: D. P. Efstathiou, <i>Deep Neural Network for Human Gait Tracking and Analysis using a \
2D LiDAR on a Robotic Rollator</i>, diploma thesis, School of Electrical and Computer Engineering, \
National Technical University of Athens, 22 September 2021 (LTGADnet: a convolutional network on an \
occupancy grid of the laser points, a tracking LSTM and a gait-phase LSTM). This system re-trains and \
re-evaluates that method; the accuracy figures in this report are its own measurements, not the \
thesis's.</li>\
<li>Typical ranges (cadence about 100–120 steps/min, double support 25–30 % of the gait cycle with \
rollator users often at 35–45 %, stride time 1.0–1.2 s) are orientation values for older adults \
compiled for this system; they are not norms for an individual patient: compare a patient with \
their own earlier walks.</li>\
<li>Definitions: a stride runs from one entry into left double support (LDS) to the next; a step \
from an entry into one double support to the next; cadence = 60 / mean step time; symmetry index \
SI = 2·|L − R| / (L + R) · 100 %.</li>\
<li>The laser sees the shins at about 40 cm height, not the feet. Step length (the shins' \
separation along the walking direction during double support), step width and the speed \
derived from them are biased low against foot-based measures: compare them between walks of \
the same patient, not with foot-based norms.</li>\
<li>Strides are left out of the summaries when their phases do not follow the chain \
LDS → LS/RW → RDS → RS/LW, when a step lasts longer than 2 s (a stop), when they are \
implausibly short, or when the walker turned; walking bouts end there.</li>\
<li>Turns: the laser turns with the walker, so a foot standing on the floor drifts sideways in \
its view at the walker's yaw rate times the foot's distance from the laser. Each step's yaw \
rate comes from the stance leg's drift during single support; a stride whose heading changes \
by more than 20° (about 16°/s, the threshold of trunk-worn turn detectors) is a turn and is \
left out, with its steps; consecutive turning strides the same way are one turn. The heading \
column is positive to the left. This assumes a walker that turns about an axis near the laser \
and does not slide sideways.</li>\
<li>Gait phases come from a neural network over the tracked legs and are then decoded along \
the phase chain. Accuracy on new patients (the column of the summary): each patient's \
recordings were analysed by models trained without that patient, and the parameters from the \
network's phases compared with those from phases annotated by hand; a parameter is marked as \
meeting its target when it was within it on at least five of six such recordings.</li></ul></section>";

/// The summary's accuracy cell for a parameter (`None`: not measured).
fn accuracy_cell(accuracy: &[Accuracy], parameter: &str) -> String {
    match accuracy.iter().find(|a| a.measured.parameter == parameter) {
        Some(a) => format!(
            "<td class=\"{}\">within {} on {} of {}</td>",
            if a.meets_target { "in" } else { "out" },
            esc(&a.measured.target),
            a.measured.met,
            a.measured.of
        ),
        None => "<td>–</td>".into(),
    }
}

/// The decoder as the report names it.
pub fn decoder_name(d: &Decoder) -> String {
    let base = match d.phases {
        Phases::Raw => "most probable per frame".to_owned(),
        Phases::Online => format!("online chain smoother, lag {} frames", d.lag_frames),
        Phases::Offline => "offline chain smoother (Viterbi)".to_owned(),
    };
    if d.class_weights.is_some() {
        format!("{base}, training class weights undone")
    } else {
        base
    }
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{v:.digits$}"))
}

fn mean(s: &Option<Stat>) -> Option<f64> {
    s.map(|s| s.mean)
}

fn mean_sd(s: &Option<Stat>, digits: usize) -> String {
    match s {
        Some(Stat {
            mean, sd: Some(sd), ..
        }) => format!("{mean:.digits$} ± {sd:.digits$}"),
        Some(s) => format!("{:.digits$}", s.mean),
        None => "–".to_owned(),
    }
}

/// "typical" cell: the range, and whether the value is inside it.
fn typical(value: Option<f64>, range: Option<(f64, f64)>, text: &str) -> String {
    match (value, range) {
        (Some(v), Some((lo, _))) if v < lo => {
            format!("<td>{text} <span class=\"out\">below</span></td>")
        }
        (Some(v), Some((_, hi))) if v > hi => {
            format!("<td>{text} <span class=\"out\">above</span></td>")
        }
        (Some(_), Some(_)) => format!("<td>{text} <span class=\"in\">within</span></td>"),
        _ => format!("<td>{text}</td>"),
    }
}

/// The summary table: value, left, right, symmetry, variability, typical range.
pub fn summary(s: &Summary, accuracy: &[Accuracy]) -> String {
    let cv = |x: &Option<Stat>| num(x.and_then(|x| x.cv_pct), 1);
    let sym = &s.symmetry;
    let acc = |parameter: &str| accuracy_cell(accuracy, parameter);
    let rows: Vec<[String; 8]> = vec![
        [
            "Cadence (steps/min)".into(),
            num(s.cadence_steps_per_min, 1),
            "".into(),
            "".into(),
            "".into(),
            cv(&s.step_time_s),
            typical(s.cadence_steps_per_min, Some(CADENCE_RANGE), "100–120"),
            acc("cadence"),
        ],
        [
            "Stride time (s)".into(),
            mean_sd(&s.stride_time_s, 3),
            "".into(),
            "".into(),
            "".into(),
            cv(&s.stride_time_s),
            typical(mean(&s.stride_time_s), Some(STRIDE_TIME_RANGE), "1.0–1.2"),
            acc("stride time"),
        ],
        [
            "Step time (s)".into(),
            mean_sd(&s.step_time_s, 3),
            mean_sd(&s.step_time_left_s, 3),
            mean_sd(&s.step_time_right_s, 3),
            num(sym.step_time_pct, 1),
            cv(&s.step_time_s),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
        [
            "Double support (% of stride)".into(),
            mean_sd(&s.double_support_pct, 1),
            "".into(),
            "".into(),
            "".into(),
            cv(&s.double_support_pct),
            typical(
                mean(&s.double_support_pct),
                Some(DOUBLE_SUPPORT_RANGE),
                "25–30 (rollator 35–45)",
            ),
            acc("double support"),
        ],
        [
            "Stance (% of stride)".into(),
            "".into(),
            mean_sd(&s.stance_left_pct, 1),
            mean_sd(&s.stance_right_pct, 1),
            num(sym.stance_pct, 1),
            "".into(),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
        [
            "Swing (% of stride)".into(),
            "".into(),
            mean_sd(&s.swing_left_pct, 1),
            mean_sd(&s.swing_right_pct, 1),
            num(sym.swing_pct, 1),
            "".into(),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
        [
            "Step length, shins (m) *".into(),
            mean_sd(&s.step_length_m, 3),
            mean_sd(&s.step_length_left_m, 3),
            mean_sd(&s.step_length_right_m, 3),
            num(sym.step_length_pct, 1),
            cv(&s.step_length_m),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
        [
            "Step width, shins (m) *".into(),
            mean_sd(&s.step_width_m, 3),
            "".into(),
            "".into(),
            "".into(),
            cv(&s.step_width_m),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
        [
            "Walking speed (m/s) *".into(),
            mean_sd(&s.speed_m_per_s, 2),
            "".into(),
            "".into(),
            "".into(),
            cv(&s.speed_m_per_s),
            "<td>–</td>".into(),
            "<td>–</td>".into(),
        ],
    ];
    let mut h = String::from("<table><tr><th>parameter</th><th>value (mean ± sd)</th><th>left</th><th>right</th><th>symmetry index (%)</th><th>CV (%)</th><th>typical, older adults</th><th>accuracy on new patients</th></tr>");
    for r in rows {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{}{}</tr>",
            r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]
        );
    }
    let _ = write!(
        h,
        "</table><p class=\"note\">{} strides in {} walking bouts ({:.1} s of walking), {} left out ({} in {} turns); {} steps, {} left out. * from the shins at about 40 cm height: biased low, see the notes.</p>",
        s.strides, s.bouts, s.walking_time_s, s.strides_excluded, s.turning_strides, s.turns, s.steps, s.steps_excluded
    );
    for caveat in accuracy.iter().filter_map(|a| a.caveat.as_deref()) {
        let _ = write!(h, "<p class=\"warn\">{}.</p>", esc(caveat));
    }
    h
}

/// The data-quality table and warnings.
pub fn quality(w: &Walk) -> String {
    let q = &w.quality;
    let s = &w.analysis.summary;
    let mut h = format!(
        "<table><tr><th>measure</th><th>value</th></tr><tr><td>frames tracked</td><td>{} of {} ({:.1} s untracked)</td></tr><tr><td>gaps (tracking restarts)</td><td>{}</td></tr><tr><td>frames with a leg occluded</td><td>{:.1} %</td></tr><tr><td>frames with a low-confidence phase (all probabilities &lt; 0.5)</td><td>{:.1} %</td></tr><tr><td>frames whose phase the chain smoother changed</td><td>{:.1} %</td></tr><tr><td>strides left out</td><td>{} of {}</td></tr></table>",
        q.tracked_frames, q.frames, q.untracked_s, q.gaps, q.occluded_pct, q.low_confidence_pct,
        q.smoothed_pct, s.strides_excluded, s.strides + s.strides_excluded
    );
    let mut warn = |text: &str| {
        let _ = write!(h, "<p class=\"warn\">{text}</p>");
    };
    if s.strides < 10 {
        warn("Fewer than 10 strides: means are rough and variability (CV) is unreliable.");
    }
    if q.occluded_pct > 15.0 {
        warn("A leg is occluded in more than 15 % of frames: step length and width are less reliable.");
    }
    if q.low_confidence_pct > 10.0 || q.smoothed_pct > 15.0 {
        warn("The phase network is often unsure here: treat phase percentages with caution.");
    }
    let total = s.strides + s.strides_excluded;
    if total > 0 && s.strides_excluded * 5 > total {
        warn(
            "More than a fifth of the strides were left out (stops, turns or implausible phases).",
        );
    }
    h
}

/// Annotated vs predicted parameters, for the report's decoder.
pub fn vs_annotations(c: &Comparison, d: &Decoder) -> String {
    let key = d.key();
    let Some(p) = c.decoders.get(&key) else {
        return String::new();
    };
    let a = &c.annotated;
    let row = |name: &str, ann: Option<f64>, pred: Option<f64>, err: Option<f64>, digits: usize| {
        format!(
            "<tr><td>{name}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            num(ann, digits),
            num(pred, digits),
            num(err, digits)
        )
    };
    let s = &p.summary;
    format!(
        "<table><tr><th>over {} labelled frames</th><th>{}</th><th>this report</th><th>difference</th></tr>{}{}{}<tr><td>strides</td><td>{}</td><td>{}</td><td></td></tr><tr><td>turns (strides)</td><td>{} ({})</td><td>{} ({})</td><td></td></tr><tr><td>phase accuracy</td><td></td><td>{:.1} %</td><td></td></tr></table>",
        c.frames,
        match c.reference {
            Reference::Annotations => "annotated phases",
            Reference::SimulatorTruth => "true phases",
        },
        row("cadence (steps/min)", a.cadence_steps_per_min, s.cadence_steps_per_min, p.error.cadence_steps_per_min, 1),
        row("double support (%)", mean(&a.double_support_pct), mean(&s.double_support_pct), p.error.double_support_pct, 1),
        row("stride time (s)", mean(&a.stride_time_s), mean(&s.stride_time_s), p.error.stride_time_s, 3),
        a.strides,
        s.strides,
        a.turns,
        a.turning_strides,
        s.turns,
        s.turning_strides,
        p.phase_accuracy_pct
    )
}

/// The per-stride table.
pub fn strides(strides: &[Stride]) -> String {
    let mut h = String::from("<table><tr><th>#</th><th>start (s)</th><th>stride time (s)</th><th>cadence</th><th>double support (%)</th><th>stance L / R (%)</th><th>swing L / R (%)</th><th>step time L / R (s)</th><th>step length L / R (m)</th><th>width (m)</th><th>speed (m/s)</th><th>heading (°)</th><th>bout</th><th>left out</th></tr>");
    for (k, s) in strides.iter().enumerate() {
        let reason = s.exclusion.map_or(String::new(), |e| {
            serde_json::to_value(e)
                .ok()
                .and_then(|v| v.as_str().map(|s| s.replace('_', " ")))
                .unwrap_or_default()
        });
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{:.2}</td><td>{:.3}</td><td>{:.1}</td><td>{:.1}</td><td>{:.1} / {:.1}</td><td>{:.1} / {:.1}</td><td>{} / {}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            k + 1,
            s.start_s,
            s.stride_time_s,
            s.cadence_steps_per_min,
            s.double_support_pct,
            s.stance_left_pct,
            s.stance_right_pct,
            s.swing_left_pct,
            s.swing_right_pct,
            num(s.step_time_left_s, 3),
            num(s.step_time_right_s, 3),
            num(s.step_length_left_m, 3),
            num(s.step_length_right_m, 3),
            num(s.step_width_m, 3),
            num(s.speed_m_per_s, 2),
            num(s.heading_change_deg, 0),
            s.bout.map_or(String::new(), |b| (b + 1).to_string()),
            esc(&reason)
        );
    }
    h.push_str("</table>");
    h
}

/// Several walks side by side.
pub fn comparison(walks: &[Walk]) -> String {
    let mut h = String::from("<table><tr><th>parameter</th>");
    for w in walks {
        let _ = write!(h, "<th>{}</th>", esc(&w.name));
    }
    h.push_str("</tr>");
    type Row = (&'static str, fn(&Walk) -> String);
    let rows: [Row; 10] = [
        ("cadence (steps/min)", |w| {
            num(w.analysis.summary.cadence_steps_per_min, 1)
        }),
        ("stride time (s)", |w| {
            mean_sd(&w.analysis.summary.stride_time_s, 3)
        }),
        ("stride time CV (%)", |w| {
            num(w.analysis.summary.stride_time_s.and_then(|s| s.cv_pct), 1)
        }),
        ("double support (%)", |w| {
            mean_sd(&w.analysis.summary.double_support_pct, 1)
        }),
        ("step time SI (%)", |w| {
            num(w.analysis.summary.symmetry.step_time_pct, 1)
        }),
        ("step length, shins (m)", |w| {
            mean_sd(&w.analysis.summary.step_length_m, 3)
        }),
        ("walking speed (m/s)", |w| {
            mean_sd(&w.analysis.summary.speed_m_per_s, 2)
        }),
        ("strides (left out)", |w| {
            format!(
                "{} ({})",
                w.analysis.summary.strides, w.analysis.summary.strides_excluded
            )
        }),
        ("turns (strides)", |w| {
            format!(
                "{} ({})",
                w.analysis.summary.turns, w.analysis.summary.turning_strides
            )
        }),
        ("frames with a leg occluded (%)", |w| {
            format!("{:.1}", w.quality.occluded_pct)
        }),
    ];
    for (name, f) in rows {
        let _ = write!(h, "<tr><td>{name}</td>");
        for w in walks {
            let _ = write!(h, "<td>{}</td>", f(w));
        }
        h.push_str("</tr>");
    }
    h.push_str("</table>");
    h
}

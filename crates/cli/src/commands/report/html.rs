//! The HTML page: one self-contained file (inline CSS and SVG, no scripts, no network).

use super::svg::{self, Series, LEFT, PHASE_COLOURS, RIGHT};
use super::tables;
use analysis::about::About;
use analysis::compare::Reference;
use analysis::report::Accuracy;
use analysis::walk::{Settings, Tracked, Walk};
use std::fmt::Write as _;

/// Seconds of walk per row of the trajectory and timeline plots.
const ROW_S: f64 = 30.0;
/// Plot width, px.
const WIDTH: f64 = 1180.0;

/// `text` with HTML's special characters escaped.
pub fn esc(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;margin:24px;color:#222;max-width:1220px}\
table{border-collapse:collapse;margin:8px 0 16px}td,th{border:1px solid #ccc;padding:3px 8px;\
text-align:right;font-size:13px}th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}\
.out{color:#b00;font-weight:bold}.in{color:#070}.note{font-size:12px;color:#555}\
.sim{background:#b00;color:#fff;font-weight:bold;padding:8px 12px;font-size:16px}\
.about td{border:none;padding:1px 12px 1px 0;font-size:14px}\
.warn{background:#fff3cd;padding:6px 10px;border-left:4px solid #e0a800;margin:6px 0}\
section{border-top:2px solid #444;margin-top:28px}.legend span{display:inline-block;\
width:12px;height:12px;margin:0 4px 0 12px;vertical-align:middle}";

/// The report page of `walks`.
pub fn page(walks: &[Walk], settings: &Settings) -> String {
    let mut h = String::new();
    let simulated = walks.iter().any(|w| w.about.simulated == Some(true));
    let label = if simulated { "SIMULATED " } else { "" };
    let _ = write!(
        h,
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{label}Gait report: {}</title><style>{STYLE}</style></head><body>",
        esc(&walks.iter().map(|w| w.name.as_str()).collect::<Vec<_>>().join(", "))
    );
    let _ = write!(h, "<h1>{label}Gait report</h1>");
    if simulated {
        h.push_str("<p class=\"sim\">SIMULATED: walks marked below come from the built-in simulated walker, not from a patient.</p>");
    }
    let accuracy = Accuracy::all();
    let _ = write!(
        h,
        "<p class=\"note\">ltgad {} · models {} · phases: {}</p>",
        env!("CARGO_PKG_VERSION"),
        esc(&settings.models.display().to_string()),
        tables::decoder_name(&settings.decoder),
    );
    if walks.len() > 1 {
        h.push_str("<h2>Walks compared</h2>");
        h.push_str(&tables::comparison(walks));
        h.push_str(&stride_overlay(walks));
    }
    for w in walks {
        walk_section(&mut h, w, &accuracy);
    }
    h.push_str(tables::REFERENCES);
    h.push_str("</body></html>\n");
    h
}

/// Where a walk's frame period came from, in words.
fn period_source(source: analysis::period::PeriodSource) -> &'static str {
    use analysis::period::PeriodSource;
    match source {
        PeriodSource::Recording => "the recording's period.txt",
        PeriodSource::Sensor => "the sensor's scan period",
        PeriodSource::Given => "--period-ms",
        PeriodSource::Assumed => "assumed: the LTGAD database's 40 Hz",
    }
}

/// Who and what the walk is: patient, session, when, from where.
fn about(h: &mut String, a: &About) {
    if a.simulated == Some(true) {
        h.push_str("<p class=\"sim\">SIMULATED: the built-in simulated walker, not a patient.</p>");
    }
    let none = "(not given)".to_string();
    h.push_str("<table class=\"about\">");
    for (key, value) in [
        ("Patient", a.patient.as_ref().unwrap_or(&none)),
        ("Session", a.session.as_ref().unwrap_or(&none)),
        ("Recorded (UTC)", a.started_utc.as_ref().unwrap_or(&none)),
        ("Source", a.source.as_ref().unwrap_or(&none)),
        ("Sensor", a.sensor.as_ref().unwrap_or(&none)),
    ] {
        let _ = write!(h, "<tr><td><b>{key}</b></td><td>{}</td></tr>", esc(value));
    }
    h.push_str("</table>");
}

fn walk_section(h: &mut String, w: &Walk, accuracy: &[Accuracy]) {
    let _ = write!(h, "<section><h2>{}</h2>", esc(&w.name));
    about(h, &w.about);
    let _ = write!(
        h,
        "<p class=\"note\">{} · {:.1} s recorded · {:.2} ms per frame ({})</p>",
        esc(&w.source.display().to_string()),
        w.duration_s,
        w.period.ms,
        period_source(w.period.source)
    );
    for note in &w.notes {
        let _ = write!(h, "<p class=\"warn\">{}</p>", esc(note));
    }
    h.push_str("<h3>Summary</h3>");
    h.push_str(&tables::summary(&w.analysis.summary, accuracy));
    h.push_str("<h3>Data quality</h3>");
    h.push_str(&tables::quality(w));
    if let Some(c) = &w.vs_annotations {
        h.push_str(match c.reference {
            Reference::Annotations => "<h3>Against the recording's gait annotations</h3>",
            Reference::SimulatorTruth => {
                "<h3>Against the simulator's truth (exact phases of the simulated walk)</h3>"
            }
        });
        h.push_str(&tables::vs_annotations(c, &w.decoder));
    }
    h.push_str("<h3>Leg trajectories</h3><p class=\"note\">Distance of each shin from the laser (y, m; smaller = further forward). Lines break where the leg is occluded or untracked.</p>");
    let (t0, t1) = span(&w.frames);
    let rows = rows(t0, t1 + w.period.seconds());
    for &row in &rows {
        h.push_str(&trajectory_row(&w.frames, row));
    }
    h.push_str("<h3>Gait phases</h3><p class=\"legend note\">");
    for (k, name) in ["LDS", "LS/RW", "RDS", "RS/LW"].iter().enumerate() {
        let _ = write!(
            h,
            "<span style=\"background:{}\"></span>{name}",
            PHASE_COLOURS[k]
        );
    }
    h.push_str(" · black ticks: strides included · grey bar: strides left out</p>");
    let spans = phase_spans(&w.frames, w.period.seconds());
    let included: Vec<f64> = w
        .analysis
        .strides
        .iter()
        .filter(|s| s.exclusion.is_none())
        .map(|s| s.start_s)
        .collect();
    let excluded: Vec<(f64, f64)> = w
        .analysis
        .strides
        .iter()
        .filter(|s| s.exclusion.is_some())
        .map(|s| (s.start_s, s.end_s))
        .collect();
    for &row in &rows {
        let inside = |a: f64, b: f64| b >= row.0 && a <= row.1;
        let sp: Vec<_> = spans
            .iter()
            .filter(|s| inside(s.0, s.1))
            .copied()
            .map(|(a, b, p)| (a.max(row.0), b.min(row.1), p))
            .collect();
        let mk: Vec<f64> = included.iter().copied().filter(|&m| inside(m, m)).collect();
        let ex: Vec<_> = excluded
            .iter()
            .filter(|s| inside(s.0, s.1))
            .map(|&(a, b)| (a.max(row.0), b.min(row.1)))
            .collect();
        h.push_str(&svg::timeline_row(&sp, &mk, &ex, row, WIDTH));
        h.push_str("<br>");
    }
    h.push_str("<h3>Variability</h3>");
    h.push_str(&per_stride_chart(
        w,
        "stride time (s)",
        |s| s.stride_time_s,
        Some(tables::STRIDE_TIME_RANGE),
    ));
    h.push_str(&per_stride_chart(
        w,
        "double support (%)",
        |s| s.double_support_pct,
        Some(tables::DOUBLE_SUPPORT_RANGE),
    ));
    h.push_str("<p class=\"note\">Included strides only; green: the typical range for older adults (see references).</p>");
    h.push_str("<h3>Symmetry</h3>");
    let sym = &w.analysis.summary.symmetry;
    let items = vec![
        ("step time".to_owned(), sym.step_time_pct),
        ("stance".to_owned(), sym.stance_pct),
        ("swing".to_owned(), sym.swing_pct),
        ("step length (shins)".to_owned(), sym.step_length_pct),
    ];
    h.push_str(&svg::bars(&items, "%", 10.0));
    h.push_str("<p class=\"note\">Symmetry index SI = 2·|L − R| / (L + R) · 100 %: 0 is a symmetric gait.</p>");
    h.push_str("<h3>Strides</h3>");
    h.push_str(&tables::strides(&w.analysis.strides));
    h.push_str("</section>");
}

/// First and last tracked time.
/// The plot rows of a walk from `t0` to `t1` s: equal rows of at most [`ROW_S`], except that a
/// walk up to 20 % longer than whole rows stretches them rather than leaving a last row nearly
/// empty (a 30.4 s walk is one row, not 30 s and 0.4 s).
fn rows(t0: f64, t1: f64) -> Vec<(f64, f64)> {
    let span = (t1 - t0).max(1e-3);
    let n = ((span / ROW_S) - 0.2).ceil().max(1.0) as usize;
    let row_s = span / n as f64;
    (0..n)
        .map(|k| (t0 + k as f64 * row_s, t0 + (k + 1) as f64 * row_s))
        .collect()
}

fn span(frames: &[Tracked]) -> (f64, f64) {
    match (frames.first(), frames.last()) {
        (Some(a), Some(b)) => (a.time_s, b.time_s),
        _ => (0.0, 0.0),
    }
}

/// Runs of one decoded phase over consecutive frames: (start s, end s, phase index).
fn phase_spans(frames: &[Tracked], period_s: f64) -> Vec<(f64, f64, usize)> {
    let mut out: Vec<(f64, f64, usize)> = Vec::new();
    for (k, f) in frames.iter().enumerate() {
        let joined = k > 0 && frames[k - 1].frame + 1 == f.frame;
        let p = f.phase.index();
        match out.last_mut() {
            Some(last) if joined && last.2 == p => last.1 = f.time_s + period_s,
            _ => out.push((f.time_s, f.time_s + period_s, p)),
        }
    }
    out
}

fn trajectory_row(frames: &[Tracked], (t0, t1): (f64, f64)) -> String {
    let mut right = Vec::new();
    let mut left = Vec::new();
    for (k, f) in frames.iter().enumerate() {
        if f.time_s < t0 || f.time_s > t1 {
            continue;
        }
        if k > 0 && frames[k - 1].frame + 1 != f.frame {
            right.push((f.time_s, f64::NAN));
            left.push((f.time_s, f64::NAN));
        }
        right.push((f.time_s, if f.occluded[0] { f64::NAN } else { f.legs[1] }));
        left.push((f.time_s, if f.occluded[1] { f64::NAN } else { f.legs[3] }));
    }
    let series = [
        Series {
            label: "right",
            colour: RIGHT,
            points: right,
            dots: false,
        },
        Series {
            label: "left",
            colour: LEFT,
            points: left,
            dots: false,
        },
    ];
    svg::line_chart(&series, "time (s)", "y (m)", (WIDTH, 160.0), None)
}

fn per_stride_chart(
    w: &Walk,
    label: &str,
    value: fn(&gait::Stride) -> f64,
    band: Option<(f64, f64)>,
) -> String {
    let points = w
        .analysis
        .strides
        .iter()
        .filter(|s| s.exclusion.is_none())
        .map(|s| (s.start_s, value(s)))
        .collect();
    let series = [Series {
        label,
        colour: "#444",
        points,
        dots: true,
    }];
    svg::line_chart(
        &series,
        "stride start (s)",
        label,
        (WIDTH / 2.0 - 10.0, 220.0),
        band,
    )
}

fn stride_overlay(walks: &[Walk]) -> String {
    const COLOURS: [&str; 6] = [
        "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
    ];
    let series: Vec<Series> = walks
        .iter()
        .enumerate()
        .map(|(k, w)| Series {
            label: &w.name,
            colour: COLOURS[k % COLOURS.len()],
            points: w
                .analysis
                .strides
                .iter()
                .filter(|s| s.exclusion.is_none())
                .enumerate()
                .map(|(i, s)| ((i + 1) as f64, s.stride_time_s))
                .collect(),
            dots: true,
        })
        .collect();
    svg::line_chart(
        &series,
        "stride number",
        "stride time (s)",
        (WIDTH, 240.0),
        Some(tables::STRIDE_TIME_RANGE),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_a_little_longer_than_a_row_stays_one_row() {
        assert_eq!(rows(0.0, 30.4).len(), 1);
        assert_eq!(rows(0.0, 10.0), [(0.0, 10.0)]);
        let two = rows(1.0, 46.0);
        assert_eq!(two.len(), 2);
        assert!((two[0].1 - 23.5).abs() < 1e-9 && (two[1].1 - 46.0).abs() < 1e-9);
        assert_eq!(rows(0.0, 95.0).len(), 3, "95 s: 3 rows of 31.7 s");
        assert_eq!(rows(0.0, 120.0).len(), 4);
    }
}

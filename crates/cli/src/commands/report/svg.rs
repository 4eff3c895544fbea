//! Inline SVG plots: line charts with axes, phase timelines and bar charts. Plain strings, no
//! scripts, so the page renders the same offline in any browser.

use std::fmt::Write as _;

/// Colours of the phases LDS, LS/RW, RDS, RS/LW.
pub const PHASE_COLOURS: [&str; 4] = ["#d62728", "#f4b6b6", "#1f77b4", "#aec7e8"];
/// Colour of the right leg.
pub const RIGHT: &str = "#1f77b4";
/// Colour of the left leg.
pub const LEFT: &str = "#d62728";

/// One line of a chart.
pub struct Series<'a> {
    /// Legend text.
    pub label: &'a str,
    /// Stroke colour.
    pub colour: &'a str,
    /// Points; NaN `y` breaks the line.
    pub points: Vec<(f64, f64)>,
    /// Draw a dot at every point.
    pub dots: bool,
}

/// Axis range with a little padding; a flat or empty range gets a unit span.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}

/// About five round tick values in `[lo, hi]`.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 {
        out.push(t);
        t += step;
    }
    out
}

fn tick_label(v: f64) -> String {
    // Adding 0.0 turns −0 into 0.
    let s = format!("{:.2}", v + 0.0);
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// A line chart `width × height` px with axes, ticks, axis labels, a legend, and optional
/// shaded horizontal band (`y` from, to) such as a typical range.
pub fn line_chart(
    series: &[Series],
    x_label: &str,
    y_label: &str,
    size: (f64, f64),
    band: Option<(f64, f64)>,
) -> String {
    let (width, height) = size;
    let (l, r, t, b) = (56.0, 12.0, 22.0, 34.0);
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let band_ys = band.into_iter().flat_map(|(a, b)| [a, b]);
    let (y0, y1) = range(
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(band_ys),
    );
    let sx = |x: f64| l + (x - x0) / (x1 - x0) * (width - l - r);
    let sy = |y: f64| height - b - (y - y0) / (y1 - y0) * (height - t - b);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-size="11" font-family="sans-serif">"#
    );
    if let Some((a, c)) = band {
        let _ = write!(
            s,
            r##"<rect x="{l}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#2ca02c" opacity="0.12"/>"##,
            sy(c),
            width - l - r,
            (sy(a) - sy(c)).max(0.0)
        );
    }
    for v in ticks(y0, y1) {
        let y = sy(v);
        let _ = write!(
            s,
            r##"<line x1="{l}" x2="{:.1}" y1="{y:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            width - r,
            l - 4.0,
            y + 4.0,
            tick_label(v)
        );
    }
    for v in ticks(x0, x1) {
        let x = sx(v);
        let _ = write!(
            s,
            r##"<line x1="{x:.1}" x2="{x:.1}" y1="{:.1}" y2="{:.1}" stroke="#888"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            height - b,
            height - b + 4.0,
            height - b + 15.0,
            tick_label(v)
        );
    }
    let _ = write!(
        s,
        r##"<rect x="{l}" y="{t}" width="{:.1}" height="{:.1}" fill="none" stroke="#888"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text transform="translate(12 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"##,
        width - l - r,
        height - t - b,
        (l + width - r) / 2.0,
        height - 4.0,
        super::html::esc(x_label),
        (t + height - b) / 2.0,
        super::html::esc(y_label)
    );
    let mut legend_x = l;
    for se in series {
        let mut d = String::new();
        let mut pen_up = true;
        for &(x, y) in &se.points {
            if !y.is_finite() {
                pen_up = true;
                continue;
            }
            let _ = write!(
                d,
                "{}{:.1},{:.1} ",
                if pen_up { "M" } else { "L" },
                sx(x),
                sy(y)
            );
            pen_up = false;
        }
        let _ = write!(
            s,
            r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.4"/>"#,
            se.colour
        );
        if se.dots {
            for &(x, y) in se.points.iter().filter(|p| p.1.is_finite()) {
                let _ = write!(
                    s,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{}"/>"#,
                    sx(x),
                    sy(y),
                    se.colour
                );
            }
        }
        let _ = write!(
            s,
            r#"<rect x="{legend_x:.1}" y="6" width="10" height="10" fill="{}"/><text x="{:.1}" y="15">{}</text>"#,
            se.colour,
            legend_x + 14.0,
            super::html::esc(se.label)
        );
        legend_x += 24.0 + 6.5 * se.label.len() as f64;
    }
    s.push_str("</svg>");
    s
}

/// One row of a phase timeline: coloured spans (start s, end s, phase index) over
/// `[t0, t1]`, with tick marks at `marks` (stride starts) in black and `excluded` spans hatched.
pub fn timeline_row(
    spans: &[(f64, f64, usize)],
    marks: &[f64],
    excluded: &[(f64, f64)],
    (t0, t1): (f64, f64),
    width: f64,
) -> String {
    let (l, r, h) = (56.0, 12.0, 40.0);
    let sx = |x: f64| l + (x - t0) / (t1 - t0) * (width - l - r);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h}" font-size="11" font-family="sans-serif"><text x="4" y="22">{:.0} s</text>"#,
        t0
    );
    for &(a, b, p) in spans {
        let _ = write!(
            s,
            r#"<rect x="{:.2}" y="6" width="{:.2}" height="22" fill="{}"/>"#,
            sx(a),
            (sx(b) - sx(a)).max(0.3),
            PHASE_COLOURS[p]
        );
    }
    for &(a, b) in excluded {
        let _ = write!(
            s,
            r##"<rect x="{:.2}" y="30" width="{:.2}" height="6" fill="#555"/>"##,
            sx(a),
            (sx(b) - sx(a)).max(0.5)
        );
    }
    for &m in marks {
        let _ = write!(
            s,
            r##"<line x1="{x:.2}" x2="{x:.2}" y1="2" y2="30" stroke="#000" stroke-width="1"/>"##,
            x = sx(m)
        );
    }
    s.push_str("</svg>");
    s
}

/// Horizontal bars `(label, value)` on a 0-based axis up to at least `min_max`.
pub fn bars(items: &[(String, Option<f64>)], unit: &str, min_max: f64) -> String {
    let (l, w, row) = (170.0, 420.0, 24.0);
    let max = items
        .iter()
        .filter_map(|i| i.1)
        .fold(min_max, f64::max)
        .max(1e-9);
    let height = row * items.len() as f64 + 24.0;
    let sx = |v: f64| l + v / max * (w - l - 60.0);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{height}" font-size="11" font-family="sans-serif">"#
    );
    for (k, (label, v)) in items.iter().enumerate() {
        let y = 6.0 + row * k as f64;
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            l - 6.0,
            y + 14.0,
            super::html::esc(label)
        );
        match v {
            Some(v) => {
                let _ = write!(
                    s,
                    r##"<rect x="{l}" y="{y:.1}" width="{:.1}" height="16" fill="#9467bd"/><text x="{:.1}" y="{:.1}">{v:.1} {unit}</text>"##,
                    sx(*v) - l,
                    sx(*v) + 4.0,
                    y + 13.0
                );
            }
            None => {
                let _ = write!(s, r#"<text x="{l}" y="{:.1}">n/a</text>"#, y + 13.0);
            }
        }
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(0.93, 1.31);
        assert!(t.iter().all(|v| (0.93..=1.31).contains(v)), "{t:?}");
        assert_eq!(tick_label(1.10), "1.1");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(range([3.0, 3.0].into_iter()), (2.5, 3.5));
    }

    #[test]
    fn a_nan_breaks_the_line() {
        let s = Series {
            label: "a",
            colour: "red",
            points: vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 2.0), (3.0, 1.0)],
            dots: false,
        };
        let svg = line_chart(&[s], "t", "y", (300.0, 100.0), None);
        let d = svg.split("<path d=\"").nth(1).unwrap();
        assert_eq!(d.matches('M').count(), 2, "{d}");
        assert_eq!(d.matches('L').count(), 1, "{d}");
    }
}

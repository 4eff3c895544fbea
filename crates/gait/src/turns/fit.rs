//! The robust pieces of [`super::yaw_rate`]: the legs followed by continuity through a
//! tracker's identity swaps, and line fits that strays do not move.

use crate::phases::Sample;

/// A position `(time, x, y)`.
pub(crate) type Point = (f64, f64, f64);

/// How much faster (m/s, along `y`) the other leg must walk away from the laser than the
/// phase's stance leg for it to be taken as the stance leg instead: a tenth of a slow walking
/// speed, well above what a tracker's noise makes of two standing feet.
pub const MIN_SPLIT_M_PER_S: f64 = 0.1;

/// Distance (m) from the robust line through a stance leg's `x` beyond which a position is an
/// outlier (see [`super::yaw_rate`]): twice a tracker's typical lateral error.
pub const OUTLIER_M: f64 = 0.03;

/// The least-squares slope over time of `value` of `points`; `None` below two points or when
/// they span no time.
pub(crate) fn least_squares(points: &[Point], value: fn(&Point) -> f64) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let t_mean = points.iter().map(|p| p.0).sum::<f64>() / n;
    let v_mean = points.iter().map(value).sum::<f64>() / n;
    let (mut stt, mut stv) = (0.0, 0.0);
    for p in points {
        stt += (p.0 - t_mean) * (p.0 - t_mean);
        stv += (p.0 - t_mean) * (value(p) - v_mean);
    }
    (stt > 0.0).then(|| stv / stt)
}

/// The median of `v` (sorted in place); `None` when empty.
fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

/// The Theil-Sen slope over time of `value` of `points`: the median of the slopes between all
/// pairs, which a minority of strays does not move; `None` without two distinct times.
pub(crate) fn theil_sen(points: &[Point], value: fn(&Point) -> f64) -> Option<f64> {
    let mut slopes = Vec::with_capacity(points.len() * points.len() / 2);
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            if b.0 != a.0 {
                slopes.push((value(b) - value(a)) / (b.0 - a.0));
            }
        }
    }
    median(&mut slopes)
}

/// The positions of `points` within [`OUTLIER_M`] (or three robust standard deviations, if
/// more) of their Theil-Sen line in `x`; all of them below three points.
pub(crate) fn inliers(points: &[Point]) -> Vec<Point> {
    let Some(slope) = theil_sen(points, |p| p.1).filter(|_| points.len() >= 3) else {
        return points.to_vec();
    };
    let mut offsets: Vec<f64> = points.iter().map(|p| p.1 - slope * p.0).collect();
    let Some(offset) = median(&mut offsets) else {
        return points.to_vec();
    };
    let residual = |p: &Point| (p.1 - slope * p.0 - offset).abs();
    let mut residuals: Vec<f64> = points.iter().map(residual).collect();
    let sd = 1.4826 * median(&mut residuals).unwrap_or(0.0);
    let limit = OUTLIER_M.max(3.0 * sd);
    points
        .iter()
        .filter(|p| residual(p) <= limit)
        .copied()
        .collect()
}

/// How fast a shin centre can move, m/s: a swinging foot's peak speed (about 1 m/s behind a
/// rollator) with a margin. [`leg_tracks`] drops positions that would need more.
pub const MAX_LEG_SPEED_M_PER_S: f64 = 1.5;

/// What [`leg_tracks`] allows beyond [`MAX_LEG_SPEED_M_PER_S`], m: the tracker's noise.
pub const TRACK_GATE_M: f64 = 0.03;

/// The two legs' finite positions `(time, x, y)` over `samples`, followed by continuity: the
/// tracks start as the right and the left leg, and each frame's positions go to the tracks
/// they are nearest to (both legs: the pairing that keeps more positions, then the smaller
/// summed distance). A position further from a track's last one than a leg moves in the time
/// between ([`MAX_LEG_SPEED_M_PER_S`], plus [`TRACK_GATE_M`]) does not go to it, and one that
/// fits neither track is dropped. So a swap of the tracker's identities does not swap the
/// tracks, and the frames in which a filter glides from one leg to the other are left out.
pub fn leg_tracks(samples: &[Sample]) -> [Vec<(f64, f64, f64)>; 2] {
    let mut tracks: [Vec<Point>; 2] = [Vec::new(), Vec::new()];
    // Last position and its time, per track.
    let mut last: [Option<(f64, [f64; 2])>; 2] = [None; 2];
    for s in samples {
        let leg = |k: usize| {
            let p = [s.legs[2 * k], s.legs[2 * k + 1]];
            p.iter().all(|v| v.is_finite()).then_some(p)
        };
        let seen = [leg(0), leg(1)];
        // Distance of `p` to track `k`, when within reach; a track not started takes the leg
        // of its own identity at any distance.
        let fits = |k: usize, p: [f64; 2], own: bool| match last[k] {
            Some((t, q)) => {
                let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                (d <= MAX_LEG_SPEED_M_PER_S * (s.time_s - t) + TRACK_GATE_M).then_some(d)
            }
            None => own.then_some(0.0),
        };
        // Pairings: identity (leg k to track k) or swapped.
        let pairing = |swap: bool| {
            let (mut kept, mut cost) = (0, 0.0);
            let mut to = [None; 2];
            for (k, p) in seen.iter().enumerate() {
                let track = if swap { 1 - k } else { k };
                if let Some(d) = p.and_then(|p| fits(track, p, !swap)) {
                    kept += 1;
                    cost += d;
                    to[k] = Some(track);
                }
            }
            (kept, cost, to)
        };
        let (same, swapped) = (pairing(false), pairing(true));
        let better = swapped.0 > same.0 || (swapped.0 == same.0 && swapped.1 < same.1);
        let to = if better { swapped.2 } else { same.2 };
        for (p, track) in seen.iter().zip(to) {
            if let (Some(p), Some(track)) = (p, track) {
                tracks[track].push((s.time_s, p[0], p[1]));
                last[track] = Some((s.time_s, *p));
            }
        }
    }
    tracks
}

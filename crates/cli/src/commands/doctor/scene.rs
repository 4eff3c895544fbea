//! The `scene` check of `ltgad doctor`: whether the second of scans the sensor check took looks
//! like shins in front of the laser, as the models expect (a laser about 40 cm above the floor,
//! facing the user). The scans are run through the live pipeline with the configured mounting and
//! judged by the live run's own rule for "a user is in view" ([`crate::presence`]).
//!
//! What it can tell: a user in view (pass); nothing in front of the laser but something behind
//! it (the laser faces away, or `mounting.yaw_deg` is wrong); points in the tracking box that are
//! not two shins (a wall, the walker's frame, a laser mounted too low or too high); nobody in view
//! (expected with a parked walker). What it cannot tell: an upside-down laser that is not
//! configured so sees the legs mirrored left for right, which still look like two shins — the
//! check's text says to verify `mounting.upside_down` by hand.

use super::{check, Check, Outcome};
use crate::presence;
use geom::{Mounting, ScanGeometry};
use infer::{Models, Pipeline, PipelineConfig};

/// What a second of scans showed under one mounting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seen {
    /// Scans run.
    pub scans: usize,
    /// Scans that show a user (the live run's rule).
    pub with_user: usize,
    /// Median number of points inside the tracking box.
    pub median_points: usize,
}

/// Runs `scans` through `pipeline` (reset first, and after them for their last frames) as a
/// laser mounted as `mounting` would see them.
pub fn seen(
    pipeline: &mut Pipeline,
    mounting: &Mounting,
    geometry: &ScanGeometry,
    scans: &[scip::Scan],
) -> anyhow::Result<Seen> {
    let _ = pipeline.reset()?;
    let mut in_box = Vec::with_capacity(scans.len());
    let mut with_user = 0;
    let mut points = Vec::new();
    let mut count = |frames: &[infer::Frame]| {
        for frame in frames {
            in_box.push(frame.points_in_box);
            with_user += usize::from(presence::shows_user(
                frame.points_in_box,
                &frame.prediction.legs,
            ));
        }
    };
    for scan in scans {
        points.clear();
        geometry.points_into(
            mounting,
            u32::from(scan.range.start),
            u32::from(scan.range.cluster),
            &scan.ranges,
            &mut points,
        );
        count(pipeline.push_points(&points, scan.sensor_time_ms, scan.host_time_ns)?);
    }
    count(pipeline.reset()?);
    in_box.sort_unstable();
    Ok(Seen {
        scans: scans.len(),
        with_user,
        median_points: in_box.get(in_box.len() / 2).copied().unwrap_or(0),
    })
}

/// The scene check of `scans` taken by a sensor of `geometry` mounted as `mounting`.
pub fn scene_check(
    models: Models,
    mounting: Mounting,
    geometry: &ScanGeometry,
    scans: &[scip::Scan],
) -> anyhow::Result<Check> {
    let mut pipeline = Pipeline::new(models, PipelineConfig::default())?;
    let configured = seen(&mut pipeline, &mounting, geometry, scans)?;
    let turned = seen(&mut pipeline, &turned_around(mounting), geometry, scans)?;
    Ok(judge(configured, turned, &mounting))
}

/// The mounting turned half a turn about the vertical: what the laser would see facing the other
/// way.
pub fn turned_around(m: Mounting) -> Mounting {
    let yaw = m.yaw + std::f64::consts::PI;
    Mounting {
        yaw: yaw.sin().atan2(yaw.cos()),
        ..m
    }
}

/// The check, from what the configured mounting and the turned-around one showed.
pub fn judge(configured: Seen, turned: Seen, mounting: &Mounting) -> Check {
    let how = format!(
        "mounting: upside down {}, yaw {:.0}°",
        mounting.upside_down,
        mounting.yaw.to_degrees()
    );
    let mount_fix = "mount the laser about 40 cm above the floor, level, facing the user's shins; \
                     set mounting.upside_down and mounting.yaw_deg in the config file to match";
    if configured.scans > 0 && 2 * configured.with_user >= configured.scans {
        return check(
            "scene",
            Outcome::Pass,
            format!(
                "two shins in front of the laser in {} of {} scans ({} points in the tracking box; {how}; \
                 an upside-down laser looks the same, mirrored: check mounting.upside_down by hand)",
                configured.with_user, configured.scans, configured.median_points
            ),
            "",
        );
    }
    if configured.median_points < presence::MIN_POINTS
        && 2 * turned.with_user >= turned.scans.max(1)
    {
        return check(
            "scene",
            Outcome::Warn,
            format!(
                "nothing in front of the laser, but two shins behind it ({} of {} scans): the laser \
                 faces away from the user, or mounting.yaw_deg is wrong ({how})",
                turned.with_user, turned.scans
            ),
            "turn the laser to face the user, or set mounting.yaw_deg (180 if it is mounted backwards)",
        );
    }
    if configured.median_points >= presence::MIN_POINTS {
        return check(
            "scene",
            Outcome::Warn,
            format!(
                "{} points in the tracking box, but not two shins (a user in {} of {} scans): a wall \
                 or the walker's frame in view, or a laser at the wrong height ({how})",
                configured.median_points, configured.with_user, configured.scans
            ),
            mount_fix,
        );
    }
    check(
        "scene",
        Outcome::Warn,
        format!(
            "nobody in view ({} points in the tracking box, {} scans; {how}): expected with nobody \
             behind the walker",
            configured.median_points, configured.scans
        ),
        "stand behind the walker and run ltgad doctor again; if it still says so, check the mounting",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seen(with_user: usize, median_points: usize) -> Seen {
        Seen {
            scans: 30,
            with_user,
            median_points,
        }
    }

    #[test]
    fn each_scene_gets_its_verdict() {
        let m = Mounting::default();
        assert_eq!(judge(seen(25, 30), seen(0, 0), &m).outcome, Outcome::Pass);
        let away = judge(seen(0, 0), seen(28, 30), &m);
        assert_eq!(away.outcome, Outcome::Warn);
        assert!(away.detail.contains("faces away"), "{}", away.detail);
        let wall = judge(seen(2, 120), seen(0, 0), &m);
        assert!(wall.detail.contains("not two shins"), "{}", wall.detail);
        let nobody = judge(seen(0, 1), seen(0, 2), &m);
        assert!(
            nobody.detail.contains("nobody in view"),
            "{}",
            nobody.detail
        );
        // Just under half the scans is not a user in view.
        assert_eq!(judge(seen(14, 30), seen(0, 0), &m).outcome, Outcome::Warn);
    }

    #[test]
    fn turned_around_is_half_a_turn_within_plus_minus_180() {
        let m = Mounting {
            yaw: 170f64.to_radians(),
            ..Mounting::default()
        };
        let t = turned_around(m);
        assert!(
            (t.yaw.to_degrees() - -10.0).abs() < 1e-9,
            "{}",
            t.yaw.to_degrees()
        );
        assert_eq!(
            turned_around(Mounting::default()).yaw.abs(),
            std::f64::consts::PI
        );
    }
}

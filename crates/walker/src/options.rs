//! Every knob of the simulator, with documented defaults.
//!
//! A [`Span`] is drawn once per walk (one simulated subject); within the walk cadence, step
//! amplitude, leg separation and the user's distance wander slowly around the drawn values.

use crate::error::{check_in, WalkerError};
pub use crate::schedule::{TurnOptions, MAX_YAW_RATE_DEG_S};
pub use crate::span::Span;
use geom::{BoundingBox, Mounting};
use hokuyo::Model;

/// The simulated subject's gait.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitOptions {
    /// Share of a cycle each leg spends in stance. Default 0.6 (the thesis's 60/40), giving
    /// 10 % LDS, 40 % LS/RW, 10 % RDS, 40 % RS/LW; each double support lasts `stance − 0.5`.
    pub stance_fraction: f64,
    /// The swing leg's speed, as a share of its peak speed, at which the labels change between
    /// double and single support. Default 0: the labels follow the feet's contacts and each swing
    /// lies wholly inside its single support. With `r > 0` every swing starts before the labelled
    /// double support ends and finishes after the next begins, by the part of a half-cosine swing
    /// slower than `r` times its peak, so a double support also holds the slow ends of a swing;
    /// the labels (and so `stance_fraction`'s phase shares) stay where they were. The real
    /// recordings' annotations match about 1/3 (`training/scripts/ds_kinematic.py`). At most 0.5,
    /// so that the longest swing (asymmetry 0.3) still leaves the leg a stance.
    pub support_swing_speed: f64,
    /// Swing-time asymmetry `a`: the right leg's forward half-cycle lasts `(1 + a)/2` of the cycle,
    /// the left's `(1 − a)/2`. Default [−0.05, 0.05]; 0 is a symmetric gait.
    pub asymmetry: Span,
    /// Excursion asymmetry `e`: right amplitude `A·(1 + e)`, left `A·(1 − e)`. Default [−0.1, 0.1].
    pub excursion_asymmetry: Span,
    /// Mean cadence, steps per minute. Default [70, 110] (rollator users walk slowly).
    pub cadence_spm: Span,
    /// Relative spread of the cadence's slow wander within a walk. Default 0.08.
    pub cadence_variation: f64,
    /// Shin excursion along the walking direction (half peak-to-peak), metres. Default [0.05, 0.12].
    pub step_amplitude: Span,
    /// Relative spread of the step amplitude's slow wander within a walk. Default 0.12.
    pub step_variation: f64,
    /// Lateral distance between the two shin centres, metres. Default [0.12, 0.28].
    pub leg_separation: Span,
    /// Offset of the right leg's movement centre behind the left's, metres. Default [−0.03, 0.03].
    pub stagger: Span,
    /// Distance of the gait centre from the laser along `y`, metres. Default [0.45, 0.70].
    pub user_distance: Span,
    /// Lateral position of the gait centre, metres. Default [−0.04, 0.04] (less than half the
    /// narrowest separation, so the right leg stays at `x < 0` on average).
    pub user_offset: Span,
    /// Amplitude of the slow, slightly irregular lateral drift, metres. Default [0.005, 0.03].
    pub sway_amplitude: Span,
    /// Period of that drift, seconds. Default [4, 12].
    pub sway_period_s: Span,
}

impl Default for GaitOptions {
    fn default() -> Self {
        GaitOptions {
            stance_fraction: 0.6,
            support_swing_speed: 0.0,
            asymmetry: Span::new(-0.05, 0.05),
            excursion_asymmetry: Span::new(-0.1, 0.1),
            cadence_spm: Span::new(70.0, 110.0),
            cadence_variation: 0.08,
            step_amplitude: Span::new(0.05, 0.12),
            step_variation: 0.12,
            leg_separation: Span::new(0.12, 0.28),
            stagger: Span::new(-0.03, 0.03),
            user_distance: Span::new(0.45, 0.70),
            user_offset: Span::new(-0.04, 0.04),
            sway_amplitude: Span::new(0.005, 0.03),
            sway_period_s: Span::new(4.0, 12.0),
        }
    }
}

/// Shin cross-sections at the laser's height (about 40 cm).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyOptions {
    /// Mean shin radius, metres. Default [0.04, 0.055] (real scans show shins 8-11 cm wide).
    pub radius: Span,
    /// Largest difference between the two legs' radii, metres. Default 0.01 (the thesis's ±1 cm).
    pub radius_difference: f64,
    /// Ratio of the front-back to the lateral semi-axis (elliptical shins). Default [1.0, 1.2].
    pub ellipticity: Span,
    /// Probability that the subject wears trousers: a wider, slightly irregular, flapping
    /// cross-section. Default 0.5.
    pub trousers_probability: f64,
    /// How much trousers widen the shin, metres. Default [0.003, 0.012].
    pub trouser_widening: Span,
    /// Relative amplitude of the trousers' irregularity (radial harmonics 2-5). Default 0.04.
    pub irregularity: f64,
}

impl Default for BodyOptions {
    fn default() -> Self {
        BodyOptions {
            radius: Span::new(0.04, 0.055),
            radius_difference: 0.01,
            ellipticity: Span::new(1.0, 1.2),
            trousers_probability: 0.5,
            trouser_widening: Span::new(0.003, 0.012),
            irregularity: 0.04,
        }
    }
}

impl BodyOptions {
    /// Two round shins of exactly `radius` metres: no ellipses, no trousers.
    pub fn circles(radius: f64) -> BodyOptions {
        BodyOptions {
            radius: Span::fixed(radius),
            radius_difference: 0.0,
            ellipticity: Span::fixed(1.0),
            trousers_probability: 0.0,
            ..BodyOptions::default()
        }
    }
}

/// Mixed pixels at grazing incidence ("faulty trails").
#[derive(Debug, Clone, PartialEq)]
pub struct TrailOptions {
    /// Incidence angle (from the surface normal) beyond which a return is a mixed pixel, degrees.
    /// Default 65.
    pub start_deg: f64,
    /// Push along the beam per unit of `tan(incidence)`, metres. Default 0.008.
    pub gain: f64,
    /// Largest push, metres; pushes cluster here, as observed. Default 0.10.
    pub cap: f64,
    /// Noise added to the push, metres. Default 0.01.
    pub sigma: f64,
}

impl Default for TrailOptions {
    fn default() -> Self {
        TrailOptions {
            start_deg: 65.0,
            gain: 0.008,
            cap: 0.10,
            sigma: 0.01,
        }
    }
}

/// The virtual laser's imperfections.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserOptions {
    /// Gaussian range noise along the beam, metres. Default 0.002 (the sensor's nominal error).
    pub sigma: f64,
    /// Faulty trails; `None` disables them. Default on.
    pub trails: Option<TrailOptions>,
    /// Incidence beyond which nothing comes back, degrees. Default 88.
    pub grazing_drop_deg: f64,
    /// Probability that any return is lost. Default 0.01.
    pub drop_probability: f64,
}

impl Default for LaserOptions {
    fn default() -> Self {
        LaserOptions {
            sigma: 0.002,
            trails: Some(TrailOptions::default()),
            grazing_drop_deg: 88.0,
            drop_probability: 0.01,
        }
    }
}

/// What else the laser sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClutterOptions {
    /// Two posts of the walker's own frame beside the user (fixed in the walker frame).
    pub frame_posts: bool,
    /// Corridor walls on both sides, outside the box.
    pub walls: bool,
    /// Another person's legs, now and then, beyond the box.
    pub bystander: bool,
}

impl Default for ClutterOptions {
    /// Everything on.
    fn default() -> Self {
        ClutterOptions {
            frame_posts: true,
            walls: true,
            bystander: true,
        }
    }
}

impl ClutterOptions {
    /// No clutter at all: only the two legs.
    pub const NONE: ClutterOptions = ClutterOptions {
        frame_posts: false,
        walls: false,
        bystander: false,
    };
}

/// Walking direction relative to the walker's axis.
///
/// The thesis draws directions for variety; read physically, walking at an angle to the
/// walker's axis means a walker that slides sideways (its stance feet drift sideways in its
/// frame), which the gait analysis's turn detector cannot tell from a turn. Set
/// `max_target_deg` to 0 for a user straight behind a walker that does not slide.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingOptions {
    /// Targets are drawn from `[−max, max]`, degrees. Default 45.
    pub max_target_deg: f64,
    /// Seconds between two targets. Default [1.25, 5] (the thesis's 50-200 frames at 40 Hz).
    pub retarget_s: Span,
    /// Time constant of the smooth approach to a target, seconds. Default 0.8.
    pub approach_s: f64,
    /// Keep the heading where one leg passes behind the other at every step (the thesis's
    /// occlusion option). Default off.
    pub occlusions: bool,
}

impl Default for HeadingOptions {
    fn default() -> Self {
        HeadingOptions {
            max_target_deg: 45.0,
            retarget_s: Span::new(1.25, 5.0),
            approach_s: 0.8,
            occlusions: false,
        }
    }
}

/// Everything that defines a simulated walk.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Sensor model: beam count, field, resolution and scan period. Default UBG-04LX-F01.
    pub model: Model,
    /// How the laser is mounted. Default upright, facing the user, at the origin.
    pub mounting: Mounting,
    /// The box the labels refer to. Default the thesis's.
    pub bbox: BoundingBox,
    /// How far inside the box labelled centres stay, metres. Default 0.03.
    pub margin: f64,
    /// Frames produced by [`crate::simulate`]. Default 1000.
    pub frames: usize,
    /// Seed: the same options and seed give the same walk, bit for bit. Default 0.
    pub seed: u64,
    /// The subject's gait.
    pub gait: GaitOptions,
    /// The subject's shins.
    pub body: BodyOptions,
    /// The virtual laser.
    pub laser: LaserOptions,
    /// Other objects.
    pub clutter: ClutterOptions,
    /// Walking direction.
    pub heading: HeadingOptions,
    /// The walker's turns; `None` (the default): it rolls straight on, and the walk is the
    /// same, bit for bit, as before turns existed.
    pub turns: Option<TurnOptions>,
    /// Distance from the shin's true centre towards the sensor at which the label is placed,
    /// metres. Default 0.025, which reproduces the real LTGAD annotations (a median 1-3 cm from the
    /// nearest laser point, 3-5 cm behind the leg's nearest point along `y`) with the default
    /// 4-5.5 cm radii. The thesis authors used 0.06 with 8-10 cm radii; with these shins that
    /// would put labels on the front surface.
    pub centre_offset: f64,
    /// Keep only points inside [`Options::bbox`] in recordings, as the real recordings do.
    /// Default true.
    pub crop_to_box: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            model: Model::Ubg04lxF01,
            mounting: Mounting::default(),
            bbox: BoundingBox::default(),
            margin: 0.03,
            frames: 1000,
            seed: 0,
            gait: GaitOptions::default(),
            body: BodyOptions::default(),
            laser: LaserOptions::default(),
            clutter: ClutterOptions::default(),
            heading: HeadingOptions::default(),
            turns: None,
            centre_offset: 0.025,
            crop_to_box: true,
        }
    }
}

impl Options {
    /// The thesis's set-up, idealised: round shins, no clutter, no trails, no drops, symmetric
    /// gait with no stagger between the legs. Statistics tests start from here.
    pub fn clean() -> Options {
        let mut o = Options {
            body: BodyOptions::circles(0.055),
            clutter: ClutterOptions::NONE,
            ..Options::default()
        };
        o.laser.trails = None;
        o.laser.drop_probability = 0.0;
        o.gait.asymmetry = Span::fixed(0.0);
        o.gait.excursion_asymmetry = Span::fixed(0.0);
        o.gait.stagger = Span::fixed(0.0);
        o
    }

    /// Checks every option against the interval the simulator supports.
    pub fn validate(&self) -> Result<(), WalkerError> {
        let g = &self.gait;
        check_in("gait.stance_fraction", g.stance_fraction, 0.5, 0.9)?;
        check_in("gait.support_swing_speed", g.support_swing_speed, 0.0, 0.5)?;
        g.asymmetry.check("gait.asymmetry", -0.3, 0.3)?;
        let widest = g.asymmetry.lo.abs().max(g.asymmetry.hi.abs());
        if (1.0 - widest) / 2.0 - (g.stance_fraction - 0.5) < 0.02 {
            return Err(WalkerError::InvalidOption {
                name: "gait.asymmetry",
                value: widest.to_string(),
                expected: "a smaller asymmetry or stance fraction: the shorter swing vanishes"
                    .into(),
            });
        }
        g.excursion_asymmetry
            .check("gait.excursion_asymmetry", -0.5, 0.5)?;
        g.cadence_spm.check("gait.cadence_spm", 20.0, 200.0)?;
        check_in("gait.cadence_variation", g.cadence_variation, 0.0, 0.3)?;
        g.step_amplitude.check("gait.step_amplitude", 0.0, 0.3)?;
        check_in("gait.step_variation", g.step_variation, 0.0, 0.3)?;
        g.leg_separation.check("gait.leg_separation", 0.05, 0.5)?;
        g.stagger.check("gait.stagger", -0.2, 0.2)?;
        g.user_distance.check("gait.user_distance", 0.0, 5.0)?;
        g.user_offset.check("gait.user_offset", -2.0, 2.0)?;
        g.sway_amplitude.check("gait.sway_amplitude", 0.0, 0.2)?;
        g.sway_period_s.check("gait.sway_period_s", 0.5, 600.0)?;
        let b = &self.body;
        b.radius.check("body.radius", 0.01, 0.15)?;
        check_in("body.radius_difference", b.radius_difference, 0.0, 0.05)?;
        b.ellipticity.check("body.ellipticity", 1.0, 2.0)?;
        check_in(
            "body.trousers_probability",
            b.trousers_probability,
            0.0,
            1.0,
        )?;
        b.trouser_widening
            .check("body.trouser_widening", 0.0, 0.1)?;
        check_in("body.irregularity", b.irregularity, 0.0, 0.15)?;
        let l = &self.laser;
        check_in("laser.sigma", l.sigma, 0.0, 0.1)?;
        check_in("laser.grazing_drop_deg", l.grazing_drop_deg, 0.0, 90.0)?;
        check_in("laser.drop_probability", l.drop_probability, 0.0, 1.0)?;
        if let Some(t) = &l.trails {
            check_in("laser.trails.start_deg", t.start_deg, 0.0, 90.0)?;
            check_in("laser.trails.gain", t.gain, 0.0, 1.0)?;
            check_in("laser.trails.cap", t.cap, 0.0, 2.0)?;
            check_in("laser.trails.sigma", t.sigma, 0.0, 0.5)?;
        }
        let h = &self.heading;
        check_in("heading.max_target_deg", h.max_target_deg, 0.0, 80.0)?;
        h.retarget_s.check("heading.retarget_s", 0.05, 3600.0)?;
        check_in("heading.approach_s", h.approach_s, 0.0, 60.0)?;
        if let Some(t) = &self.turns {
            t.validate()?;
        }
        check_in("margin", self.margin, 0.0, 0.5)?;
        check_in("centre_offset", self.centre_offset, 0.0, 0.2)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests;

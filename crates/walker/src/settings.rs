//! [`Settings`]: the options a person sets for a simulated recording, shared by
//! `ltgad dataset generate` and the binding's `ltgad.simulate`.

use crate::error::WalkerError;
use crate::options::{ClutterOptions, Options, Span, TrailOptions, TurnOptions};
use hokuyo::Model;

/// The simulator options exposed to users. Every `None` keeps the value of the base set-up
/// ([`Options::default`], or [`Options::clean`] with `clean`), so the defaults live in one place.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Settings {
    /// Frames to simulate; `None`: [`Options::frames`]'s default.
    pub frames: Option<usize>,
    /// Seed: the same settings and seed give the same recording.
    pub seed: u64,
    /// Sensor model; `None`: [`Options::model`]'s default.
    pub model: Option<Model>,
    /// Start from [`Options::clean`] (round shins, symmetric gait, no clutter, trails or drops);
    /// the other settings still apply on top.
    pub clean: bool,
    /// Keep the walking direction where one leg hides the other at every step.
    pub occlusions: bool,
    /// [`crate::GaitOptions::stance_fraction`].
    pub stance_fraction: Option<f64>,
    /// [`crate::GaitOptions::support_swing_speed`].
    pub support_swing_speed: Option<f64>,
    /// [`Options::centre_offset`], metres.
    pub centre_offset: Option<f64>,
    /// A fixed mean cadence, steps/min ([`crate::GaitOptions::cadence_spm`]).
    pub cadence_spm: Option<f64>,
    /// [`crate::GaitOptions::cadence_variation`].
    pub cadence_variation: Option<f64>,
    /// A fixed swing-time asymmetry ([`crate::GaitOptions::asymmetry`]).
    pub asymmetry: Option<f64>,
    /// Range noise, metres ([`crate::LaserOptions::sigma`]).
    pub noise_sigma: Option<f64>,
    /// [`crate::LaserOptions::drop_probability`].
    pub drop_probability: Option<f64>,
    /// Faulty trails at grazing incidence on (the default trails) or off.
    pub trails: Option<bool>,
    /// Walker frame posts, walls and a bystander on (the default clutter) or off.
    pub clutter: Option<bool>,
    /// [`Options::margin`], metres.
    pub margin: Option<f64>,
    /// [`Options::crop_to_box`].
    pub crop_to_box: Option<bool>,
    /// The walker's turns ([`Options::turns`]); `None`: it rolls straight on.
    pub turns: Option<TurnOptions>,
    /// Largest walking direction relative to the walker's axis, degrees
    /// ([`crate::HeadingOptions::max_target_deg`]); 0: the user walks straight behind the
    /// walker, whose stance feet then only drift sideways while it turns.
    pub max_heading_deg: Option<f64>,
    /// Range of the gait centre's distance from the laser, metres
    /// ([`crate::GaitOptions::user_distance`]); one distance is drawn per walk.
    pub user_distance: Option<Span>,
}

impl Settings {
    /// The simulator options these settings select, checked ([`Options::validate`]).
    pub fn options(&self) -> Result<Options, WalkerError> {
        let mut o = if self.clean {
            Options::clean()
        } else {
            Options::default()
        };
        o.seed = self.seed;
        o.heading.occlusions = self.occlusions;
        set(&mut o.frames, self.frames);
        set(&mut o.model, self.model);
        set(&mut o.gait.stance_fraction, self.stance_fraction);
        set(&mut o.gait.support_swing_speed, self.support_swing_speed);
        set(&mut o.centre_offset, self.centre_offset);
        set(&mut o.gait.cadence_spm, self.cadence_spm.map(Span::fixed));
        set(&mut o.gait.cadence_variation, self.cadence_variation);
        set(&mut o.gait.asymmetry, self.asymmetry.map(Span::fixed));
        set(&mut o.laser.sigma, self.noise_sigma);
        set(&mut o.laser.drop_probability, self.drop_probability);
        set(
            &mut o.laser.trails,
            self.trails.map(|on| on.then(TrailOptions::default)),
        );
        set(
            &mut o.clutter,
            self.clutter.map(|on| {
                if on {
                    ClutterOptions::default()
                } else {
                    ClutterOptions::NONE
                }
            }),
        );
        set(&mut o.margin, self.margin);
        set(&mut o.crop_to_box, self.crop_to_box);
        set(&mut o.turns, self.turns.clone().map(Some));
        set(&mut o.heading.max_target_deg, self.max_heading_deg);
        set(&mut o.gait.user_distance, self.user_distance);
        o.validate()?;
        Ok(o)
    }
}

/// Overwrites `field` when a value is given.
fn set<T>(field: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *field = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unset_values_keep_the_base_set_up() {
        let o = Settings::default().options().unwrap();
        assert_eq!(o, Options::default());
        let clean = Settings {
            clean: true,
            ..Settings::default()
        };
        assert_eq!(clean.options().unwrap(), Options::clean());
    }

    #[test]
    fn each_value_lands_in_its_option() {
        let s = Settings {
            frames: Some(12),
            seed: 9,
            model: Some(Model::Utm30lx),
            clean: true,
            occlusions: true,
            stance_fraction: Some(0.7),
            support_swing_speed: Some(0.3),
            centre_offset: Some(0.04),
            cadence_spm: Some(90.0),
            cadence_variation: Some(0.0),
            asymmetry: Some(0.02),
            noise_sigma: Some(0.004),
            drop_probability: Some(0.05),
            trails: Some(true),
            clutter: Some(true),
            margin: Some(0.05),
            crop_to_box: Some(false),
            turns: Some(TurnOptions::default()),
            max_heading_deg: Some(0.0),
            user_distance: Some(Span::new(0.6, 0.9)),
        };
        let o = s.options().unwrap();
        assert_eq!((o.frames, o.seed, o.model), (12, 9, Model::Utm30lx));
        assert!(o.heading.occlusions);
        assert_eq!(o.body, Options::clean().body, "clean shins");
        assert_eq!(o.gait.stance_fraction, 0.7);
        assert_eq!(o.gait.support_swing_speed, 0.3);
        assert_eq!(o.centre_offset, 0.04);
        assert_eq!(o.gait.cadence_spm, Span::fixed(90.0));
        assert_eq!(o.gait.cadence_variation, 0.0);
        assert_eq!(o.gait.asymmetry, Span::fixed(0.02));
        assert_eq!(o.laser.sigma, 0.004);
        assert_eq!(o.laser.drop_probability, 0.05, "applies on top of clean");
        assert_eq!(o.laser.trails, Some(TrailOptions::default()));
        assert_eq!(o.clutter, ClutterOptions::default());
        assert_eq!(o.margin, 0.05);
        assert!(!o.crop_to_box);
        assert_eq!(o.turns, Some(TurnOptions::default()));
        assert_eq!(o.heading.max_target_deg, 0.0);
        assert_eq!(o.gait.user_distance, Span::new(0.6, 0.9));
        let off = Settings {
            trails: Some(false),
            clutter: Some(false),
            ..Settings::default()
        }
        .options()
        .unwrap();
        assert_eq!(
            (off.laser.trails, off.clutter),
            (None, ClutterOptions::NONE)
        );
    }

    #[test]
    fn invalid_values_are_refused_by_name() {
        let err = Settings {
            stance_fraction: Some(0.95),
            ..Settings::default()
        }
        .options()
        .unwrap_err();
        assert!(err.to_string().contains("gait.stance_fraction"), "{err}");
        let err = Settings {
            user_distance: Some(Span::new(0.9, 0.6)),
            ..Settings::default()
        }
        .options()
        .unwrap_err();
        assert!(err.to_string().contains("gait.user_distance"), "{err}");
    }
}

//! `simulate`: labelled walks from the walker simulator.

use crate::errors::{unknown_sensor, Raise};
use crate::recording::Recording;
use pyo3::prelude::*;
use walker::{Settings, Span, TurnOptions};

/// The walker's turns, switched on with their defaults by the first `turn_*` option.
fn turns(settings: &mut Settings) -> &mut TurnOptions {
    settings.turns.get_or_insert_with(TurnOptions::default)
}

/// A labelled walk from the walker simulator, deterministic by seed: `frames` scans of `sensor`
/// (None: the simulator's default model), with one leg hiding the other at every step when
/// `occlusions`.
///
/// Every other option is keyword-only; None (the default) keeps the simulator's own value
/// (`walker::Options::default`, or `walker::Options::clean` with `clean=True`):
///
/// - `clean` (bool): start from the idealised thesis set-up (round shins, symmetric gait, no
///   clutter, trails or drops); the other options still apply on top.
/// - `stance_fraction` (float): share of a cycle each leg is in stance (0.6 gives the phases
///   10/40/10/40 %).
/// - `support_swing_speed` (float, in [0, 0.5]): the swing leg's speed, as a share of its peak,
///   at which the labels change between double and single support (0: the feet's contacts;
///   about 1/3 matches the real recordings' annotations); the labels stay, the swings lengthen.
/// - `centre_offset` (float, m): the label is placed this far from the shin centre towards the
///   laser.
/// - `noise_sigma` (float, m): range noise.
/// - `drop_probability` (float): probability that a return is lost.
/// - `trails` (bool): faulty trails at grazing incidence.
/// - `clutter` (bool): walker frame posts, walls and a bystander.
/// - `asymmetry` (float): swing-time asymmetry of the gait (0 symmetric).
/// - `cadence_spm` (float, steps/min): a fixed mean cadence.
/// - `cadence_variation` (float): relative spread of the cadence within the walk.
/// - `margin` (float, m): how far inside the box labelled centres stay.
/// - `crop_to_box` (bool): keep only the points inside the box, like the real recordings.
/// - `max_heading_deg` (float, degrees): largest walking direction relative to the walker's
///   axis (0: straight behind it).
/// - `user_distance` ((float, float), m): range from which the walk's distance of the gait
///   centre from the laser is drawn (the simulator's default 0.45-0.70 m; up to 0.9 m puts the
///   rear leg near the end of the box, with the few points a laser gives that far).
/// - The walker's turns (any `turn_*` option turns them on; the others keep their defaults):
///   `turn_every_s` (float, s, default 15) from one turn's start to the next, `turn_deg` (float,
///   degrees, default 90, positive to the left) heading change of each turn, `turn_s` (float, s,
///   default 4) duration of each turn, `turn_first_s` (float, s, default 5) when the first
///   starts, `turn_alternate` (bool, default True) left and right by turns.
///
/// Values outside what the simulator accepts raise `SimulationError` naming the option. The
/// result carries `leg_hits`: laser points on each leg per frame (0 = hidden).
#[pyfunction]
#[pyo3(
    signature = (
        frames, seed=0, sensor=None, occlusions=false, *, clean=false, stance_fraction=None,
        support_swing_speed=None, centre_offset=None, noise_sigma=None, drop_probability=None,
        trails=None, clutter=None, asymmetry=None, cadence_spm=None, cadence_variation=None,
        margin=None, crop_to_box=None, max_heading_deg=None, user_distance=None, turn_every_s=None,
        turn_deg=None, turn_s=None, turn_first_s=None, turn_alternate=None
    ),
    text_signature = "(frames, seed=0, sensor=None, occlusions=False, *, clean=False, \
        stance_fraction=None, support_swing_speed=None, centre_offset=None, noise_sigma=None, \
        drop_probability=None, trails=None, clutter=None, asymmetry=None, cadence_spm=None, \
        cadence_variation=None, margin=None, crop_to_box=None, max_heading_deg=None, \
        user_distance=None, turn_every_s=None, turn_deg=None, turn_s=None, turn_first_s=None, \
        turn_alternate=None)"
)]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    frames: usize,
    seed: u64,
    sensor: Option<&str>,
    occlusions: bool,
    clean: bool,
    stance_fraction: Option<f64>,
    support_swing_speed: Option<f64>,
    centre_offset: Option<f64>,
    noise_sigma: Option<f64>,
    drop_probability: Option<f64>,
    trails: Option<bool>,
    clutter: Option<bool>,
    asymmetry: Option<f64>,
    cadence_spm: Option<f64>,
    cadence_variation: Option<f64>,
    margin: Option<f64>,
    crop_to_box: Option<bool>,
    max_heading_deg: Option<f64>,
    user_distance: Option<(f64, f64)>,
    turn_every_s: Option<f64>,
    turn_deg: Option<f64>,
    turn_s: Option<f64>,
    turn_first_s: Option<f64>,
    turn_alternate: Option<bool>,
) -> PyResult<Recording> {
    let model = sensor
        .map(hokuyo::Model::parse)
        .transpose()
        .map_err(unknown_sensor)?;
    let mut settings = Settings {
        frames: Some(frames),
        seed,
        model,
        occlusions,
        clean,
        stance_fraction,
        support_swing_speed,
        centre_offset,
        noise_sigma,
        drop_probability,
        trails,
        clutter,
        asymmetry,
        cadence_spm,
        cadence_variation,
        margin,
        crop_to_box,
        max_heading_deg,
        user_distance: user_distance.map(|(lo, hi)| Span::new(lo, hi)),
        ..Settings::default()
    };
    if let Some(v) = turn_every_s {
        turns(&mut settings).every_s = v;
    }
    if let Some(v) = turn_deg {
        turns(&mut settings).angle_deg = v;
    }
    if let Some(v) = turn_s {
        turns(&mut settings).duration_s = v;
    }
    if let Some(v) = turn_first_s {
        turns(&mut settings).first_s = v;
    }
    if let Some(v) = turn_alternate {
        turns(&mut settings).alternate = v;
    }
    let opts = settings.options().map_err(Raise::raise)?;
    let sim = py
        .detach(|| walker::simulate(&opts))
        .map_err(Raise::raise)?;
    Ok(Recording {
        inner: sim.recording,
        leg_hits: Some(sim.leg_points),
    })
}

/// Adds the function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)
}

//! `simulate`: labelled walks from the walker simulator.

use crate::errors::SimulationError;
use crate::recording::Recording;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use walker::{ClutterOptions, Options, Span};

/// The keyword options `simulate` understands, each with what it sets.
const OPTIONS: &[(&str, &str)] = &[
    (
        "clean",
        "bool: start from the idealised thesis set-up (round shins, no clutter, trails or drops)",
    ),
    (
        "stance_fraction",
        "float: share of a cycle each leg is in stance (0.6 → 10/40/10/40)",
    ),
    (
        "centre_offset",
        "float: label placed this far from the shin centre towards the laser, metres",
    ),
    ("noise_sigma", "float: range noise, metres"),
    (
        "drop_probability",
        "float: probability that a return is lost",
    ),
    ("trails", "bool: faulty trails at grazing incidence"),
    ("clutter", "bool: walker frame posts, walls and a bystander"),
    (
        "asymmetry",
        "float: swing-time asymmetry of the gait (0 symmetric)",
    ),
    (
        "margin",
        "float: how far inside the box labelled centres stay, metres",
    ),
    (
        "crop_to_box",
        "bool: keep only points inside the box, like the real recordings",
    ),
];

fn apply(options: &mut Options, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    match key {
        "clean" => {
            if value.extract::<bool>()? {
                let keep = (
                    options.frames,
                    options.seed,
                    options.model,
                    options.heading.occlusions,
                );
                *options = Options::clean();
                (
                    options.frames,
                    options.seed,
                    options.model,
                    options.heading.occlusions,
                ) = keep;
            }
        }
        "stance_fraction" => options.gait.stance_fraction = value.extract()?,
        "centre_offset" => options.centre_offset = value.extract()?,
        "noise_sigma" => options.laser.sigma = value.extract()?,
        "drop_probability" => options.laser.drop_probability = value.extract()?,
        "trails" => {
            options.laser.trails = value.extract::<bool>()?.then(Default::default);
        }
        "clutter" => {
            options.clutter = if value.extract()? {
                ClutterOptions::default()
            } else {
                ClutterOptions::NONE
            };
        }
        "asymmetry" => options.gait.asymmetry = Span::fixed(value.extract()?),
        "margin" => options.margin = value.extract()?,
        "crop_to_box" => options.crop_to_box = value.extract()?,
        other => {
            let known: Vec<String> = OPTIONS
                .iter()
                .map(|(k, what)| format!("{k} ({what})"))
                .collect();
            return Err(PyValueError::new_err(format!(
                "unknown simulate option {other:?}; known: {}",
                known.join("; ")
            )));
        }
    }
    Ok(())
}

/// A labelled walk from the walker simulator, deterministic by seed.
///
/// Options: clean, stance_fraction, centre_offset, noise_sigma, drop_probability, trails, clutter,
/// asymmetry, margin, crop_to_box (see the error of an unknown option for what each does).
/// The result carries `leg_hits`: laser points on each leg per frame (0 = hidden).
#[pyfunction]
#[pyo3(signature = (frames, seed=0, sensor="UBG-04LX-F01", occlusions=false, **options))]
fn simulate(
    py: Python<'_>,
    frames: usize,
    seed: u64,
    sensor: &str,
    occlusions: bool,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Recording> {
    let model = scip::Model::parse(sensor).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mut opts = Options {
        frames,
        seed,
        model,
        ..Options::default()
    };
    opts.heading.occlusions = occlusions;
    if let Some(dict) = options {
        // `clean` replaces the whole set-up, so it goes first.
        if let Some(v) = dict.get_item("clean")? {
            apply(&mut opts, "clean", &v)?;
        }
        for (k, v) in dict.iter() {
            let key: String = k.extract()?;
            if key != "clean" {
                apply(&mut opts, &key, &v)?;
            }
        }
    }
    let sim = py
        .detach(|| walker::simulate(&opts))
        .map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok(Recording {
        inner: sim.recording,
        leg_hits: Some(sim.leg_points),
    })
}

/// Adds the function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)
}

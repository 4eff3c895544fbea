//! `ltgad dataset generate --out DIR --frames N --seed S [--sensor MODEL] [--occlusions] ...`:
//! a labelled LTGAD recording from the walker simulator (one tracking and one gait segment over
//! all frames). `--truth` adds walker_truth.csv, which the LTGAD format has no place for.

use anyhow::{Context, Result};
use scip::Model;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use walker::{simulate, ClutterOptions, Options, Simulated, Span};

/// File written by `--truth`, one row per frame.
pub const TRUTH_FILE: &str = "walker_truth.csv";

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recording folder to write (created if needed; its LTGAD files are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Number of frames (scans).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: u64,
    /// Seed: the same options and seed give the same recording.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Sensor model: URG-04LX, UBG-04LX-F01, UTM-30LX or UST-10LX (beams, field, period).
    #[arg(long, default_value = "UBG-04LX-F01")]
    pub sensor: Model,
    /// Keep the walking direction where one leg hides the other at every step.
    #[arg(long)]
    pub occlusions: bool,
    /// Share of the gait cycle each leg spends in stance, in [0.5, 0.9].
    #[arg(long, default_value_t = 0.6)]
    pub stance: f64,
    /// Distance (m) from the true shin centre towards the laser at which labels are placed. The
    /// default matches where the real LTGAD annotations sit relative to the laser points; the
    /// thesis used 0.06 (with 8-10 cm radii).
    #[arg(long, default_value_t = walker::Options::default().centre_offset)]
    pub centre_offset: f64,
    /// Mean cadence, steps/min. Without it each walk draws one from [70, 110].
    #[arg(long, value_name = "SPM")]
    pub cadence: Option<f64>,
    /// Relative spread of the cadence's slow wander within the walk (0: a steady cadence).
    #[arg(long, default_value_t = walker::GaitOptions::default().cadence_variation)]
    pub cadence_variation: f64,
    /// Swing-time asymmetry: the right leg's forward half-cycle lasts (1 + A)/2 of the cycle.
    /// Without it each walk draws A from [-0.05, 0.05].
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub asymmetry: Option<f64>,
    /// Probability that any return is lost.
    #[arg(long, default_value_t = 0.01)]
    pub drop_probability: f64,
    /// No walker frame posts, walls or bystander: only the two legs.
    #[arg(long)]
    pub no_clutter: bool,
    /// No faulty trails at grazing incidence.
    #[arg(long)]
    pub no_trails: bool,
    /// The thesis's idealised set-up: round 5.5 cm shins, symmetric gait, no clutter, trails or
    /// drops (other options still apply on top).
    #[arg(long)]
    pub clean: bool,
    /// Keep points outside the bounding box (walls, far clutter) instead of cropping to it.
    #[arg(long)]
    pub keep_all_points: bool,
    /// Also write walker_truth.csv: per frame the true shin centres
    /// `x_right,y_right,x_left,y_left` (before the label offset) and the number of laser points on
    /// the right and the left leg (0 = hidden).
    #[arg(long)]
    pub truth: bool,
}

impl Args {
    /// The simulator options these arguments select.
    fn options(&self) -> Result<Options> {
        let base = if self.clean {
            Options::clean()
        } else {
            Options::default()
        };
        let mut o = Options {
            model: self.sensor,
            frames: usize::try_from(self.frames)
                .context("--frames is too large for this machine")?,
            seed: self.seed,
            centre_offset: self.centre_offset,
            crop_to_box: !self.keep_all_points,
            ..base
        };
        o.gait.stance_fraction = self.stance;
        o.gait.cadence_variation = self.cadence_variation;
        if let Some(c) = self.cadence {
            o.gait.cadence_spm = Span::fixed(c);
        }
        o.heading.occlusions = self.occlusions;
        if let Some(a) = self.asymmetry {
            o.gait.asymmetry = Span::fixed(a);
        }
        if !self.clean {
            o.laser.drop_probability = self.drop_probability;
        }
        if self.no_clutter {
            o.clutter = ClutterOptions::NONE;
        }
        if self.no_trails {
            o.laser.trails = None;
        }
        o.validate()?;
        Ok(o)
    }
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let options = args.options()?;
    let sim = simulate(&options)?;
    dataset::write_recording(&args.out, &sim.recording)?;
    if args.truth {
        write_truth(&args.out.join(TRUTH_FILE), &sim)?;
    }
    let frames = sim.recording.frames();
    let hidden = sim.hidden.iter().filter(|h| h[0] || h[1]).count();
    println!(
        "wrote {frames} frames ({} points, {:.1} % of frames with a hidden leg, {}) to {}",
        sim.recording.points().len(),
        100.0 * hidden as f64 / frames as f64,
        options.model.name(),
        args.out.display()
    );
    Ok(())
}

fn write_truth(path: &Path, sim: &Simulated) -> Result<()> {
    let mut text = String::with_capacity(sim.true_centres.len() * 48);
    for (c, n) in sim.true_centres.iter().zip(&sim.leg_points) {
        writeln!(
            text,
            "{},{},{},{},{},{}",
            c[0], c[1], c[2], c[3], n[0], n[1]
        )?;
    }
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

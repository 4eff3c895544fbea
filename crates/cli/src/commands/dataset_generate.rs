//! `ltgad dataset generate --out DIR --frames N --seed S [--sensor MODEL] [--occlusions] ...`:
//! a labelled LTGAD recording from the walker simulator (one tracking and one gait segment over
//! all frames). `--truth` adds walker_truth.csv, which the LTGAD format has no place for.
//! `--turn-every S` makes the walker turn (by `--turn-deg`, over `--turn-s`) every S seconds from
//! `--turn-first` on, left and right by turns; without it the walker rolls straight on and the
//! recording is the same as before turns existed.

use anyhow::{Context, Result};
use scip::Model;
use std::path::PathBuf;
use walker::{simulate, Options, Settings, Span, TurnOptions};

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
    /// Default: the simulator's (UBG-04LX-F01).
    #[arg(long)]
    pub sensor: Option<Model>,
    /// Keep the walking direction where one leg hides the other at every step.
    #[arg(long)]
    pub occlusions: bool,
    /// Share of the gait cycle each leg spends in stance, in [0.5, 0.9]. Default: the
    /// simulator's.
    #[arg(long)]
    pub stance: Option<f64>,
    /// The swing leg's speed, as a share of its peak, at which the labels change between double
    /// and single support, in [0, 0.5]: 0 (the simulator's default) labels the feet's contacts;
    /// about 1/3 matches the real recordings' annotations. The labels stay; the swings lengthen.
    #[arg(long)]
    pub support_swing_speed: Option<f64>,
    /// Distance (m) from the true shin centre towards the laser at which labels are placed. The
    /// simulator's default matches where the real LTGAD annotations sit relative to the laser
    /// points; the thesis used 0.06 (with 8-10 cm radii).
    #[arg(long)]
    pub centre_offset: Option<f64>,
    /// Mean cadence, steps/min. Without it each walk draws one from the simulator's range.
    #[arg(long, value_name = "SPM")]
    pub cadence: Option<f64>,
    /// Relative spread of the cadence's slow wander within the walk (0: a steady cadence).
    /// Default: the simulator's.
    #[arg(long)]
    pub cadence_variation: Option<f64>,
    /// Swing-time asymmetry: the right leg's forward half-cycle lasts (1 + A)/2 of the cycle.
    /// Without it each walk draws A from the simulator's range.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub asymmetry: Option<f64>,
    /// Probability that any return is lost. Default: the simulator's (none with --clean).
    #[arg(long)]
    pub drop_probability: Option<f64>,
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
    /// Make the walker turn every S seconds (from one turn's start to the next): its stance
    /// feet then drift in its frame as on a real floor. Default: no turns.
    #[arg(long, value_name = "S")]
    pub turn_every: Option<f64>,
    /// Heading change of each turn, degrees, positive to the left; turns alternate left and
    /// right unless --turn-same-way. Default: the simulator's (90).
    #[arg(
        long,
        value_name = "D",
        allow_negative_numbers = true,
        requires = "turn_every"
    )]
    pub turn_deg: Option<f64>,
    /// Duration of each turn, seconds (constant yaw rate, at most 60°/s). Default: the
    /// simulator's (4).
    #[arg(long, value_name = "S", requires = "turn_every")]
    pub turn_s: Option<f64>,
    /// When the first turn starts, seconds from the first frame. Default: the simulator's (5).
    #[arg(long, value_name = "S", requires = "turn_every")]
    pub turn_first: Option<f64>,
    /// Every turn the same way (the sign of --turn-deg) instead of left and right by turns.
    #[arg(long, requires = "turn_every")]
    pub turn_same_way: bool,
    /// Largest walking direction relative to the walker's axis, degrees (the simulator draws
    /// directions up to 45° for variety; 0: the user walks straight behind the walker).
    #[arg(long, value_name = "D")]
    pub max_heading_deg: Option<f64>,
    /// Range of the user's distance from the laser (the gait centre's), metres, as MIN,MAX: one
    /// distance is drawn per walk (default 0.45,0.70; up to 0.9 the rear leg is near the end of
    /// the box, with the few points a laser gives that far).
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_span)]
    pub user_distance: Option<Span>,
    /// Also write walker_truth.csv: per frame the true shin centres
    /// `x_right,y_right,x_left,y_left` (before the label offset) and the number of laser points on
    /// the right and the left leg (0 = hidden).
    #[arg(long)]
    pub truth: bool,
}

impl Args {
    /// The simulator options these arguments select.
    fn options(&self) -> Result<Options> {
        let off = |flag: bool| flag.then_some(false);
        let settings = Settings {
            frames: Some(
                usize::try_from(self.frames).context("--frames is too large for this machine")?,
            ),
            seed: self.seed,
            model: self.sensor,
            clean: self.clean,
            occlusions: self.occlusions,
            stance_fraction: self.stance,
            support_swing_speed: self.support_swing_speed,
            centre_offset: self.centre_offset,
            cadence_spm: self.cadence,
            cadence_variation: self.cadence_variation,
            asymmetry: self.asymmetry,
            drop_probability: self.drop_probability,
            trails: off(self.no_trails),
            clutter: off(self.no_clutter),
            crop_to_box: off(self.keep_all_points),
            turns: self.turn_every.map(|every_s| {
                let d = TurnOptions::default();
                TurnOptions {
                    first_s: self.turn_first.unwrap_or(d.first_s),
                    every_s,
                    angle_deg: self.turn_deg.unwrap_or(d.angle_deg),
                    duration_s: self.turn_s.unwrap_or(d.duration_s),
                    alternate: !self.turn_same_way,
                }
            }),
            max_heading_deg: self.max_heading_deg,
            user_distance: self.user_distance,
            ..Settings::default()
        };
        Ok(settings.options()?)
    }
}

/// Runs the command.
/// `MIN,MAX` (two numbers) as a [`Span`]; the simulator checks their order and range.
fn parse_span(text: &str) -> Result<Span, String> {
    let parsed = text
        .split_once(',')
        .and_then(|(lo, hi)| Some(Span::new(lo.trim().parse().ok()?, hi.trim().parse().ok()?)));
    parsed.ok_or_else(|| format!("expected MIN,MAX (two numbers, metres), got {text:?}"))
}

pub fn run(args: Args) -> Result<()> {
    let options = args.options()?;
    let sim = simulate(&options)?;
    dataset::write_recording(&args.out, &sim.recording)?;
    if args.truth {
        walker::write_truth(&args.out.join(walker::TRUTH_FILE), &sim)?;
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

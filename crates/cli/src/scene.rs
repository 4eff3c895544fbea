//! What a simulated sensor looks at: a static room, or a user walking behind the walker.

use hokuyo_sim::{RangeSource, StaticRoom};
use scip::{Model, Parameters};
use walker::{Options, Walk};

/// The scenes the simulated laser can look at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Scene {
    /// A static room with one pillar.
    Room,
    /// A user walking behind the walker (the walker simulator), shins at laser height.
    Walker,
}

/// Serves a [`Walk`] to the simulated sensor: one simulated scan per sensor scan, placed at steps
/// `AMIN..=AMAX` of the sensor's layout.
struct WalkerSource {
    walk: Walk,
    scan: Vec<u32>,
}

impl RangeSource for WalkerSource {
    fn ranges(&mut self, t_ms: u64, _params: &Parameters, out: &mut [u32]) {
        out.fill(0);
        let first = self.walk.first_step() as usize;
        // Times only increase, and the buffer has the walk's beam count, so this cannot fail; a
        // scan of no returns is the safe answer should it ever.
        if self.walk.scan_at(t_ms as f64, &mut self.scan).is_ok() {
            let n = self.scan.len().min(out.len().saturating_sub(first));
            out[first..first + n].copy_from_slice(&self.scan[..n]);
        }
    }
}

/// The range source of a scene for a sensor `model`; `seed` and `occlusions` shape the walk.
pub fn range_source(
    scene: Scene,
    model: Model,
    seed: u64,
    occlusions: bool,
) -> anyhow::Result<Box<dyn RangeSource>> {
    Ok(match scene {
        Scene::Room => Box::new(StaticRoom::default()),
        Scene::Walker => {
            let mut options = Options {
                model,
                seed,
                crop_to_box: false,
                ..Options::default()
            };
            options.heading.occlusions = occlusions;
            let walk = Walk::new(&options)?;
            let scan = vec![0; walk.beam_count()];
            Box::new(WalkerSource { walk, scan })
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walker_scene_puts_legs_in_front_of_the_laser() {
        let model = Model::Ubg04lxF01;
        let params = model.parameters();
        let mut source = range_source(Scene::Walker, model, 3, false).unwrap();
        let mut out = vec![0u32; params.amax as usize + 1];
        source.ranges(0, &params, &mut out);
        assert!(
            out[..params.amin as usize].iter().all(|&r| r == 0),
            "steps below AMIN stay empty"
        );
        // The shins stand 0.3-0.9 m in front of the laser, around step AFRT.
        let ahead = &out[params.afrt as usize - 40..params.afrt as usize + 40];
        let near = ahead.iter().filter(|&&r| (250..1000).contains(&r)).count();
        assert!(near >= 10, "only {near} returns from the legs");
        let mut later = vec![0u32; out.len()];
        source.ranges(500, &params, &mut later);
        assert_ne!(out, later, "the user moves");
    }
}

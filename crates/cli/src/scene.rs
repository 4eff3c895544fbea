//! What a simulated sensor looks at: a static room, or a user walking behind the walker.

use hokuyo_sim::{RangeSource, StaticRoom, WalkerSource};
use scip::Model;
use walker::Options;

/// The scenes the simulated laser can look at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Scene {
    /// A static room with one pillar.
    Room,
    /// A user walking behind the walker (the walker simulator), shins at laser height.
    Walker,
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
        Scene::Walker => Box::new(walker_source(model, seed, occlusions)?),
    })
}

/// The walker scene's source for a sensor `model`: a user walking behind the walker (`seed`,
/// `occlusions` shape the walk), its legs not cropped to the tracking box.
pub fn walker_source(model: Model, seed: u64, occlusions: bool) -> anyhow::Result<WalkerSource> {
    let mut options = Options {
        model,
        seed,
        crop_to_box: false,
        ..Options::default()
    };
    options.heading.occlusions = occlusions;
    Ok(WalkerSource::new(&options)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_scene_serves_its_own_ranges() {
        let model = Model::Ubg04lxF01;
        let params = model.parameters();
        let scan = |scene| {
            let mut source = range_source(scene, model, 3, false).unwrap();
            let mut out = vec![0u32; params.amax as usize + 1];
            source.ranges(0, &params, &mut out);
            out
        };
        let mut room = vec![0u32; params.amax as usize + 1];
        StaticRoom::default().ranges(0, &params, &mut room);
        assert_eq!(scan(Scene::Room), room);
        let mut walker = vec![0u32; room.len()];
        let options = Options {
            model,
            seed: 3,
            crop_to_box: false,
            ..Options::default()
        };
        WalkerSource::new(&options)
            .unwrap()
            .ranges(0, &params, &mut walker);
        assert_eq!(scan(Scene::Walker), walker);
        assert_ne!(room, walker);
    }
}

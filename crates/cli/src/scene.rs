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

    /// Returns 0.25-1.0 m away within 40 steps of straight ahead (where shins stand) of one
    /// source's scans at 0 and at 500 ms.
    fn near_ahead(scene: Scene) -> [Vec<u32>; 2] {
        let model = Model::Ubg04lxF01;
        let params = model.parameters();
        let mut source = range_source(scene, model, 3, false).unwrap();
        [0, 500].map(|t_ms| {
            let mut out = vec![0u32; params.amax as usize + 1];
            source.ranges(t_ms, &params, &mut out);
            let ahead = params.afrt as usize;
            out[ahead - 40..ahead + 40]
                .iter()
                .map(|&r| if (250..1000).contains(&r) { r } else { 0 })
                .collect()
        })
    }

    #[test]
    fn the_walker_scene_has_moving_shins_in_front_and_the_room_has_none() {
        let [legs, later] = near_ahead(Scene::Walker);
        assert!(legs.iter().filter(|&&r| r > 0).count() >= 10, "{legs:?}");
        assert_ne!(legs, later, "the user moves");
        let [room, later] = near_ahead(Scene::Room);
        assert!(room.iter().all(|&r| r == 0), "{room:?}");
        assert_eq!(room, later, "the room stands still");
    }
}

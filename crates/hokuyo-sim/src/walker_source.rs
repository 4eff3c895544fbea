//! The walker simulator as a range source: a user walking behind the walker, seen by the sensor.

use crate::RangeSource;
use scip::Parameters;
use walker::{Options, Walk, WalkerError};

/// Serves a [`Walk`] to the simulated sensor: one simulated scan per sensor scan, placed at steps
/// `AMIN..=AMAX` of the sensor's layout.
pub struct WalkerSource {
    walk: Walk,
    scan: Vec<u32>,
}

impl WalkerSource {
    /// A source walking by `options` (its `model` should be the served sensor's).
    pub fn new(options: &Options) -> Result<WalkerSource, WalkerError> {
        let walk = Walk::new(options)?;
        let scan = vec![0; walk.beam_count()];
        Ok(WalkerSource { walk, scan })
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use scip::Model;

    #[test]
    fn the_walkers_legs_stand_in_front_of_the_laser() {
        let model = Model::Ubg04lxF01;
        let params = model.parameters();
        let options = Options {
            model,
            seed: 3,
            ..Options::default()
        };
        let mut source = WalkerSource::new(&options).unwrap();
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

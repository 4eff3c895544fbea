//! The virtual Hokuyo: one ray per measurable step, cast with [`geom::Mounting::beam`] at
//! [`geom::ScanGeometry::step_angle`], so the ranges it produces land back on the surfaces when
//! [`geom::ScanGeometry::points_into`] turns them into points.
//!
//! Imperfections, in order: returns beyond the grazing limit are lost; any return is lost with
//! the drop probability; the range gets Gaussian noise along the beam; past the trail onset the
//! return is a mixed pixel pushed further along the beam by `gain·tan(incidence)`, capped, plus
//! noise (the thesis's faulty trails).

use crate::options::LaserOptions;
use crate::scene::{Owner, Scene};
use crate::shape::Hit;
use geom::{Mounting, ScanGeometry};
use rand::Rng;
use rand_distr::StandardNormal;

/// The range value written for a beam that brings nothing back: below every model's `DMIN`, so
/// readers treat it as a no-return code.
pub const NO_RETURN: u32 = 0;

#[derive(Debug, Clone, PartialEq)]
struct Trail {
    cos_start: f64,
    gain: f64,
    cap: f64,
    sigma: f64,
}

/// Beams and imperfections of one sensor.
#[derive(Debug, Clone)]
pub(crate) struct Laser {
    geometry: ScanGeometry,
    /// Origin and unit direction of each step `AMIN..=AMAX`, walker frame.
    beams: Vec<([f64; 2], [f64; 2])>,
    sigma: f64,
    drop_probability: f64,
    cos_drop: f64,
    trail: Option<Trail>,
}

impl Laser {
    pub fn new(geometry: ScanGeometry, mounting: &Mounting, o: &LaserOptions) -> Laser {
        let beams = (geometry.amin..=geometry.amax)
            .map(|step| mounting.beam(geometry.step_angle(f64::from(step))))
            .collect();
        Laser {
            geometry,
            beams,
            sigma: o.sigma,
            drop_probability: o.drop_probability,
            cos_drop: o.grazing_drop_deg.to_radians().cos(),
            trail: o.trails.as_ref().map(|t| Trail {
                cos_start: t.start_deg.to_radians().cos(),
                gain: t.gain,
                cap: t.cap,
                sigma: t.sigma,
            }),
        }
    }

    /// Number of beams (`AMAX − AMIN + 1`).
    pub fn beam_count(&self) -> usize {
        self.beams.len()
    }

    /// Fills `out` (one value per beam, mm or [`NO_RETURN`]) and returns how many valid returns
    /// came from the right and the left leg.
    pub fn scan(&self, scene: &Scene, rng: &mut impl Rng, out: &mut [u32]) -> [u16; 2] {
        let mut leg_points = [0u16; 2];
        for (value, &(o, d)) in out.iter_mut().zip(&self.beams) {
            *value = NO_RETURN;
            let Some((hit, owner)) = nearest(scene, o, d) else {
                continue;
            };
            if hit.cos_incidence < self.cos_drop {
                continue;
            }
            if self.drop_probability > 0.0 && rng.random::<f64>() < self.drop_probability {
                continue;
            }
            let noise: f64 = rng.sample(StandardNormal);
            let mut range = hit.t + self.sigma * noise;
            if let Some(trail) = &self.trail {
                if hit.cos_incidence < trail.cos_start {
                    let c = hit.cos_incidence.max(1e-9);
                    let tan = (1.0 - c * c).sqrt() / c;
                    let jitter: f64 = rng.sample(StandardNormal);
                    range += ((trail.gain * tan).min(trail.cap) + trail.sigma * jitter).max(0.0);
                }
            }
            let mm = (range * 1000.0).round();
            // `as` saturates (negative and NaN to 0, huge to u32::MAX): all outside [DMIN, DMAX].
            if !self.geometry.is_valid_range(mm as u32) {
                continue;
            }
            *value = mm as u32;
            match owner {
                Owner::Right => leg_points[0] += 1,
                Owner::Left => leg_points[1] += 1,
                Owner::Clutter => {}
            }
        }
        leg_points
    }
}

/// The nearest surface along the ray and whose it is.
fn nearest(scene: &Scene, o: [f64; 2], d: [f64; 2]) -> Option<(Hit, Owner)> {
    let mut best: Option<(Hit, Owner)> = None;
    let mut best_t = f64::INFINITY;
    for item in &scene.items {
        let oc = [item.centre[0] - o[0], item.centre[1] - o[1]];
        let tc = oc[0] * d[0] + oc[1] * d[1];
        if tc + item.bound <= 0.0 || tc - item.bound >= best_t {
            continue;
        }
        let h2 = oc[0] * oc[0] + oc[1] * oc[1] - tc * tc;
        if h2 >= item.bound * item.bound {
            continue;
        }
        if let Some(hit) = item.shape.intersect(o, d) {
            if hit.t < best_t {
                best_t = hit.t;
                best = Some((hit, item.owner));
            }
        }
    }
    for wall in &scene.walls {
        if let Some(hit) = wall.intersect(o, d) {
            if hit.t < best_t {
                best_t = hit.t;
                best = Some((hit, Owner::Clutter));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{ClutterOptions, TrailOptions};
    use crate::shape::Shape;
    use geom::BoundingBox;
    use hokuyo::Model;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    fn one_leg_scene(c: [f64; 2], r: f64) -> Scene {
        let mut rng = StdRng::seed_from_u64(0);
        let mut s = Scene::new(&ClutterOptions::NONE, &BoundingBox::default(), &mut rng);
        let far = Shape::Circle {
            c: [0.0, -50.0],
            r: 0.01,
        };
        s.update(0.0, [Shape::Circle { c, r }, far], &mut rng);
        s
    }

    #[test]
    fn noiseless_ranges_land_on_the_circle() {
        let g = ScanGeometry::from(&Model::Utm30lx.parameters());
        let m = Mounting::default();
        let o = LaserOptions {
            sigma: 0.0,
            trails: None,
            drop_probability: 0.0,
            ..LaserOptions::default()
        };
        let laser = Laser::new(g, &m, &o);
        assert_eq!(laser.beam_count(), 1081);
        let scene = one_leg_scene([-0.12, 0.55], 0.05);
        let mut out = vec![0; laser.beam_count()];
        let counts = laser.scan(&scene, &mut StdRng::seed_from_u64(1), &mut out);
        let mut pts = Vec::new();
        g.points_into(&m, g.amin, 1, &out, &mut pts);
        assert_eq!(counts, [pts.len() as u16, 0]);
        // 2·asin(0.05/0.563) at 0.25° per step, less the grazing rim: about 40 beams.
        assert!((35..=42).contains(&pts.len()), "{}", pts.len());
        for p in &pts {
            let dist = (p[0] + 0.12).hypot(p[1] - 0.55);
            assert!((dist - 0.05).abs() < 0.0006, "{p:?} {dist}");
        }
    }

    #[test]
    fn trails_push_grazing_returns_away_and_drops_lose_them() {
        let g = ScanGeometry::from(&Model::Utm30lx.parameters());
        let m = Mounting::default();
        let scene = one_leg_scene([0.0, 0.6], 0.06);
        let plain = LaserOptions {
            sigma: 0.0,
            drop_probability: 0.0,
            trails: None,
            ..LaserOptions::default()
        };
        let trail = TrailOptions {
            sigma: 0.0,
            ..TrailOptions::default()
        };
        let trailing = LaserOptions {
            trails: Some(trail.clone()),
            ..plain.clone()
        };
        let (mut a, mut b) = (vec![0; 1081], vec![0; 1081]);
        Laser::new(g, &m, &plain).scan(&scene, &mut StdRng::seed_from_u64(2), &mut a);
        Laser::new(g, &m, &trailing).scan(&scene, &mut StdRng::seed_from_u64(2), &mut b);
        let pushed: Vec<i64> = a
            .iter()
            .zip(&b)
            .map(|(&x, &y)| i64::from(y) - i64::from(x))
            .filter(|&d| d != 0)
            .collect();
        // Beams past 65° incidence, pushed by 8 mm·tan(incidence) ≥ 17 mm, capped at 100 mm.
        let least = (trail.gain * trail.start_deg.to_radians().tan() * 1000.0).floor() as i64;
        assert!(pushed.len() >= 4, "{pushed:?}");
        assert!(
            pushed.iter().all(|&d| (least..=100).contains(&d)),
            "{pushed:?}"
        );
        let all_drop = LaserOptions {
            drop_probability: 1.0,
            ..plain
        };
        let counts =
            Laser::new(g, &m, &all_drop).scan(&scene, &mut StdRng::seed_from_u64(2), &mut b);
        assert_eq!(counts, [0, 0]);
        assert!(b.iter().all(|&v| v == NO_RETURN));
    }
}

//! Everything the laser can hit: the user's legs plus clutter that real scans have and the
//! thesis's generator lacked — the walker's own frame (two posts beside the user, fixed in the
//! walker frame), corridor walls outside the box, and now and then another person's legs beyond
//! the far edge of the box.

use crate::options::ClutterOptions;
use crate::shape::{Shape, Wall};
use geom::BoundingBox;
use rand::Rng;
use std::f64::consts::TAU;

/// Who a return came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Owner {
    /// The user's right leg.
    Right,
    /// The user's left leg.
    Left,
    /// Anything else.
    Clutter,
}

/// A shape with its bounding circle, ready for the laser's quick rejection test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Item {
    pub shape: Shape,
    pub owner: Owner,
    pub centre: [f64; 2],
    pub bound: f64,
}

impl Item {
    pub fn new(shape: Shape, owner: Owner) -> Item {
        let (centre, bound) = shape.bound();
        Item {
            shape,
            owner,
            centre,
            bound,
        }
    }
}

/// The scene of one frame.
#[derive(Debug, Clone)]
pub(crate) struct Scene {
    /// Shapes of this frame: the legs first, then clutter.
    pub items: Vec<Item>,
    /// Straight walls.
    pub walls: Vec<Wall>,
    posts: Vec<Item>,
    bystander: Option<Bystander>,
}

/// Another person walking about beyond the box.
#[derive(Debug, Clone)]
struct Bystander {
    far: f64,
    present: bool,
    until_s: f64,
    centre: [f64; 2],
    velocity: [f64; 2],
    phase: f64,
    stride_hz: f64,
    radius: f64,
}

impl Scene {
    pub fn new(o: &ClutterOptions, bbox: &BoundingBox, rng: &mut impl Rng) -> Scene {
        let mut posts = Vec::new();
        if o.frame_posts {
            for side in [-1.0, 1.0] {
                let x = side * rng.random_range(0.34..=0.46);
                let c = [x, rng.random_range(0.25..=0.6)];
                posts.push(Item::new(
                    Shape::Circle {
                        c,
                        r: rng.random_range(0.01..=0.02),
                    },
                    Owner::Clutter,
                ));
            }
        }
        let mut walls = Vec::new();
        if o.walls {
            let right = bbox.x_min - rng.random_range(0.2..=1.0);
            let left = bbox.x_max + rng.random_range(0.2..=1.0);
            walls.push(Wall {
                p: [right, 0.0],
                n: [1.0, 0.0],
            });
            walls.push(Wall {
                p: [left, 0.0],
                n: [-1.0, 0.0],
            });
        }
        let bystander = o.bystander.then(|| Bystander {
            far: bbox.y_max,
            present: false,
            until_s: rng.random_range(0.5..=5.0),
            centre: [0.0, 0.0],
            velocity: [0.0, 0.0],
            phase: 0.0,
            stride_hz: 0.9,
            radius: 0.055,
        });
        Scene {
            items: Vec::with_capacity(2 + posts.len() + 2),
            walls,
            posts,
            bystander,
        }
    }

    /// Advances the clutter by `dt` seconds and rebuilds this frame's items around `legs`
    /// (right, left).
    pub fn update(&mut self, dt: f64, legs: [Shape; 2], rng: &mut impl Rng) {
        self.items.clear();
        self.items.push(Item::new(legs[0], Owner::Right));
        self.items.push(Item::new(legs[1], Owner::Left));
        self.items.extend_from_slice(&self.posts);
        if let Some(b) = &mut self.bystander {
            b.advance(dt, rng);
            if b.present {
                self.items
                    .extend(b.legs().map(|s| Item::new(s, Owner::Clutter)));
            }
        }
    }
}

impl Bystander {
    fn advance(&mut self, dt: f64, rng: &mut impl Rng) {
        self.until_s -= dt;
        if self.until_s <= 0.0 {
            self.present = !self.present;
            if self.present {
                self.until_s = rng.random_range(2.0..=8.0);
                self.centre = [
                    rng.random_range(-0.8..=0.8),
                    self.far + rng.random_range(0.35..=1.3),
                ];
                self.velocity = [rng.random_range(-0.4..=0.4), rng.random_range(-0.1..=0.1)];
                self.stride_hz = rng.random_range(0.7..=1.0);
                self.radius = rng.random_range(0.045..=0.065);
            } else {
                self.until_s = rng.random_range(2.0..=10.0);
            }
        }
        self.phase += self.stride_hz * dt;
        for (c, v) in self.centre.iter_mut().zip(self.velocity) {
            *c += v * dt;
        }
        // Legs reach 18 cm plus a radius from the centre: keep all of them beyond the far edge.
        self.centre[1] = self.centre[1].max(self.far + 0.35);
    }

    /// Two legs in antiphase, 20 cm apart, stepping along the direction of travel.
    fn legs(&self) -> [Shape; 2] {
        let speed = self.velocity[0].hypot(self.velocity[1]).max(1e-9);
        let along = [self.velocity[0] / speed, self.velocity[1] / speed];
        let across = [-along[1], along[0]];
        let swing = 0.15 * (TAU * self.phase).sin();
        [(-1.0, swing), (1.0, -swing)].map(|(side, s)| Shape::Circle {
            c: [
                self.centre[0] + 0.1 * side * across[0] + s * along[0],
                self.centre[1] + 0.1 * side * across[1] + s * along[1],
            ],
            r: self.radius,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn clutter_sits_where_documented() {
        let mut rng = StdRng::seed_from_u64(4);
        let bbox = BoundingBox::default();
        let legs = [
            Shape::Circle {
                c: [-0.1, 0.6],
                r: 0.05,
            },
            Shape::Circle {
                c: [0.1, 0.6],
                r: 0.05,
            },
        ];
        let mut scene = Scene::new(&ClutterOptions::default(), &bbox, &mut rng);
        assert_eq!(scene.walls.len(), 2);
        for w in &scene.walls {
            assert!(w.p[0].abs() >= 0.7 && w.p[0].abs() <= 1.5);
        }
        let mut seen_bystander = 0;
        for _ in 0..4000 {
            scene.update(0.025, legs, &mut rng);
            assert_eq!(scene.items[0].owner, Owner::Right);
            assert_eq!(scene.items[1].owner, Owner::Left);
            for item in &scene.items[4..] {
                assert!(
                    item.centre[1] - item.bound > bbox.y_max,
                    "bystander beyond the box"
                );
            }
            seen_bystander += usize::from(scene.items.len() == 6);
        }
        // Present for 2-8 s, absent 2-10 s: some of the 100 s, not all.
        assert!((400..3600).contains(&seen_bystander), "{seen_bystander}");
        let none = Scene::new(&ClutterOptions::NONE, &bbox, &mut rng);
        assert!(none.walls.is_empty() && none.posts.is_empty() && none.bystander.is_none());
    }
}

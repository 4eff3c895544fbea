//! `/legs` as a `foxglove.SceneUpdate`: per leg a sphere, a velocity arrow and a label, and the
//! gait label at the laser, built from a [`Prediction`].

use super::{Pose, Time, Vector3};
use crate::channels::WALKER_FRAME;
use crate::prediction::{round_to, Leg, Prediction};
use serde::Serialize;

/// `foxglove.Color`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

impl Color {
    const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
        Color { r, g, b, a }
    }
}

/// The right leg's colour.
const RED: Color = Color::rgba(0.9, 0.2, 0.2, 1.0);
/// The left leg's colour.
const BLUE: Color = Color::rgba(0.2, 0.4, 0.95, 1.0);
/// An occluded leg's colour, whatever its side.
const OCCLUDED_GREY: Color = Color::rgba(0.6, 0.6, 0.6, 0.5);
/// The gait label's colour.
const WHITE: Color = Color::rgba(1.0, 1.0, 1.0, 1.0);

#[derive(Serialize)]
struct Sphere {
    pose: Pose,
    size: Vector3,
    color: Color,
}

#[derive(Serialize)]
struct Arrow {
    pose: Pose,
    shaft_length: f64,
    shaft_diameter: f64,
    head_length: f64,
    head_diameter: f64,
    color: Color,
}

#[derive(Serialize)]
struct Text {
    pose: Pose,
    billboard: bool,
    font_size: f64,
    scale_invariant: bool,
    color: Color,
    text: String,
}

impl Text {
    /// A label facing the viewer at a fixed size on screen, [`LABEL_HEIGHT`] above (`x`, `y`).
    fn label(x: f64, y: f64, font_size: f64, color: Color, text: String) -> Text {
        Text {
            pose: Pose::at(x, y, LABEL_HEIGHT, 0.0),
            billboard: true,
            font_size,
            scale_invariant: true,
            color,
            text,
        }
    }
}

/// A `foxglove.SceneEntity`, with every array of the schema present (viewers index them).
#[derive(Serialize)]
struct Entity {
    timestamp: Time,
    frame_id: &'static str,
    id: &'static str,
    lifetime: Time,
    frame_locked: bool,
    metadata: [(); 0],
    arrows: Vec<Arrow>,
    cubes: [(); 0],
    spheres: Vec<Sphere>,
    cylinders: [(); 0],
    lines: [(); 0],
    triangles: [(); 0],
    texts: Vec<Text>,
    models: [(); 0],
}

/// `foxglove.SceneUpdate` of the legs: per leg a sphere (the shin, 10 cm), an arrow (velocity,
/// 0.5 s of motion long) and a label (side and confidence to 0.1, or occluded), the sphere's
/// opacity following the confidence; a gait label at the laser.
#[derive(Serialize)]
pub(crate) struct LegScene {
    deletions: [(); 0],
    entities: [Entity; 3],
}

/// Seconds of motion an arrow's length shows.
const ARROW_SECONDS: f64 = 0.5;
/// Height of the labels above the legs, metres.
const LABEL_HEIGHT: f64 = 0.15;

impl LegScene {
    /// The scene of one prediction.
    pub(crate) fn of(p: &Prediction) -> LegScene {
        let stamp = Time::from_ns(p.timestamp_ms.saturating_mul(1_000_000));
        let entity = |id, arrows, spheres, texts| Entity {
            timestamp: stamp,
            frame_id: WALKER_FRAME,
            id,
            lifetime: Time::default(),
            frame_locked: false,
            metadata: [],
            arrows,
            cubes: [],
            spheres,
            cylinders: [],
            lines: [],
            triangles: [],
            texts,
            models: [],
        };
        let leg = |id: &'static str, leg: &Leg, base: Color| {
            let color = if leg.occluded {
                OCCLUDED_GREY
            } else {
                Color {
                    a: round_to(0.3 + 0.7 * f64::from(leg.confidence.clamp(0.0, 1.0)), 10.0),
                    ..base
                }
            };
            let speed = leg.vx.hypot(leg.vy);
            let arrow = Arrow {
                pose: Pose::at(leg.x, leg.y, 0.0, leg.vy.atan2(leg.vx)),
                shaft_length: round_to(speed * ARROW_SECONDS, 1e3),
                shaft_diameter: 0.01,
                head_length: 0.03,
                head_diameter: 0.03,
                color,
            };
            let sphere = Sphere {
                pose: Pose::at(leg.x, leg.y, 0.0, 0.0),
                size: Vector3 {
                    x: 0.1,
                    y: 0.1,
                    z: 0.1,
                },
                color,
            };
            let state = if leg.occluded { " (occluded)" } else { "" };
            let confidence = round_to(f64::from(leg.confidence.clamp(0.0, 1.0)), 10.0);
            let text = Text::label(
                leg.x,
                leg.y,
                14.0,
                color,
                format!("{id} {confidence:.1}{state}"),
            );
            entity(id, vec![arrow], vec![sphere], vec![text])
        };
        let gait = Text::label(0.0, 0.0, 16.0, WHITE, p.gait.phase.name().to_string());
        LegScene {
            deletions: [],
            entities: [
                leg("right", &p.legs.right, RED),
                leg("left", &p.legs.left, BLUE),
                entity("gait", vec![], vec![], vec![gait]),
            ],
        }
    }
}

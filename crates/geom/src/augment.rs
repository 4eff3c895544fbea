//! Augmentations that respect the conventions: the mirror image and pixel shifts.

use crate::{frame::is_no_point, LegCentres, Raster, LEGS};

/// Mirrors points in place (`x → −x`); no-points stay no-points.
pub fn mirror_points(points: &mut [[f64; 2]]) {
    for p in points.iter_mut().filter(|p| !is_no_point(p[0], p[1])) {
        p[0] = -p[0];
    }
}

/// Slot `i` of a mirrored frame holds the leg of slot `MIRRORED_LEG_SLOTS[i]` of the original: the
/// legs swap (the mirrored right leg is a left leg). Applies to every per-leg value (centres,
/// visibility, point counts).
pub const MIRRORED_LEG_SLOTS: [usize; LEGS] = [1, 0];

/// The centres in the mirror: `x → −x`, and the legs change slots by [`MIRRORED_LEG_SLOTS`].
pub fn mirror_centres(c: &LegCentres) -> LegCentres {
    let legs = c.legs();
    let [right, left] = MIRRORED_LEG_SLOTS.map(|s| [-legs[s][0], legs[s][1]]);
    LegCentres { right, left }
}

/// A shift by whole raster pixels: positive `rows` moves content towards the near edge (smaller y),
/// positive `cols` towards larger x.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelShift {
    /// Rows to move by.
    pub rows: i32,
    /// Columns to move by.
    pub cols: i32,
}

/// The (rows, cols) shifts of the thesis's ×8 augmentation.
pub const THESIS_SHIFTS: [PixelShift; 6] = [
    PixelShift {
        rows: -15,
        cols: 10,
    },
    PixelShift {
        rows: -10,
        cols: -10,
    },
    PixelShift {
        rows: -10,
        cols: 10,
    },
    PixelShift { rows: -5, cols: 10 },
    PixelShift { rows: -7, cols: 5 },
    PixelShift { rows: 0, cols: 10 },
];

impl PixelShift {
    /// The shift in metres `(dx, dy)` on `raster`.
    pub fn metres(&self, raster: &Raster) -> (f64, f64) {
        let (px, py) = raster.pixel_size();
        (f64::from(self.cols) * px, -f64::from(self.rows) * py)
    }

    /// Shifts points in place; no-points stay no-points.
    pub fn apply_points(&self, raster: &Raster, points: &mut [[f64; 2]]) {
        let (dx, dy) = self.metres(raster);
        for p in points.iter_mut().filter(|p| !is_no_point(p[0], p[1])) {
            p[0] += dx;
            p[1] += dy;
        }
    }

    /// The shifted centres.
    pub fn apply_centres(&self, raster: &Raster, c: &LegCentres) -> LegCentres {
        let (dx, dy) = self.metres(raster);
        LegCentres {
            right: [c.right[0] + dx, c.right[1] + dy],
            left: [c.left[0] + dx, c.left[1] + dy],
        }
    }

    /// Whether both shifted centres stay at least `margin` metres inside the raster's box.
    pub fn keeps_inside(&self, raster: &Raster, c: &LegCentres, margin: f64) -> bool {
        let s = self.apply_centres(raster, c);
        s.legs()
            .iter()
            .all(|[x, y]| raster.bbox.contains_with_margin(*x, *y, margin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_twice_is_identity_and_swaps_legs() {
        let c = LegCentres {
            right: [-0.1, 0.6],
            left: [0.15, 0.5],
        };
        let m = mirror_centres(&c);
        assert_eq!(m.right, [-0.15, 0.5]);
        assert_eq!(m.left, [0.1, 0.6]);
        assert_eq!(mirror_centres(&m), c);
        let mut pts = [[0.1, 0.5], [0.0, 0.0], [f64::NAN, f64::NAN]];
        mirror_points(&mut pts);
        mirror_points(&mut pts);
        assert_eq!(pts[0], [0.1, 0.5]);
        assert_eq!(pts[1], [0.0, 0.0]);
    }

    #[test]
    fn shift_moves_pixels_exactly() {
        let r = Raster::default();
        let s = PixelShift { rows: 3, cols: -2 };
        let mut pts = [[0.01, 0.705], [0.0, 0.0]];
        let before = r.cell(pts[0][0], pts[0][1]).unwrap();
        s.apply_points(&r, &mut pts);
        let after = r.cell(pts[0][0], pts[0][1]).unwrap();
        assert_eq!(
            (
                after.0 as i32 - before.0 as i32,
                after.1 as i32 - before.1 as i32
            ),
            (3, -2)
        );
        assert_eq!(pts[1], [0.0, 0.0]);
        let c = LegCentres {
            right: [-0.1, 0.3],
            left: [0.1, 0.3],
        };
        assert!(!PixelShift { rows: 10, cols: 0 }.keeps_inside(&r, &c, 0.05));
        assert!(PixelShift { rows: -10, cols: 0 }.keeps_inside(&r, &c, 0.05));
    }
}

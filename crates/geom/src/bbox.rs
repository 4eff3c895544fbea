//! The region of the walker frame that the raster and the label grid cover.

/// An axis-aligned box in the walker frame, metres. `y` points from the laser towards the user,
/// `x` towards the user's left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundingBox {
    /// Lateral lower limit (the user's right side), metres.
    pub x_min: f64,
    /// Lateral upper limit (the user's left side), metres.
    pub x_max: f64,
    /// Near limit (closest to the laser), metres.
    pub y_min: f64,
    /// Far limit, metres; raster row 0 lies here.
    pub y_max: f64,
}

impl Default for BoundingBox {
    /// The thesis's box: x in [−0.5, 0.5] m, y in [0.2, 1.2] m.
    fn default() -> Self {
        BoundingBox {
            x_min: -0.5,
            x_max: 0.5,
            y_min: 0.2,
            y_max: 1.2,
        }
    }
}

impl BoundingBox {
    /// A box from its limits; `None` unless both extents are finite and positive.
    pub fn new(x_min: f64, x_max: f64, y_min: f64, y_max: f64) -> Option<Self> {
        let ok = [x_min, x_max, y_min, y_max].iter().all(|v| v.is_finite())
            && x_max > x_min
            && y_max > y_min;
        ok.then_some(BoundingBox {
            x_min,
            x_max,
            y_min,
            y_max,
        })
    }

    /// Lateral extent, metres.
    pub fn width(&self) -> f64 {
        self.x_max - self.x_min
    }

    /// Depth extent, metres.
    pub fn height(&self) -> f64 {
        self.y_max - self.y_min
    }

    /// Fractional (row, col) of a point on a `cells`×`cells` lattice over the box: row 0 at the far
    /// edge, col 0 at `x_min`. Not clamped; values outside `[0, cells)` are outside the box.
    pub fn to_lattice(&self, x: f64, y: f64, cells: usize) -> (f64, f64) {
        let n = cells as f64;
        (
            (self.y_max - y) / self.height() * n,
            (x - self.x_min) / self.width() * n,
        )
    }

    /// Inverse of [`BoundingBox::to_lattice`]: the point at fractional (row, col).
    pub fn from_lattice(&self, row: f64, col: f64, cells: usize) -> (f64, f64) {
        let n = cells as f64;
        (
            self.x_min + col / n * self.width(),
            self.y_max - row / n * self.height(),
        )
    }

    /// Whether the point lies at least `margin` metres inside the box.
    pub fn contains_with_margin(&self, x: f64, y: f64, margin: f64) -> bool {
        x >= self.x_min + margin
            && x <= self.x_max - margin
            && y >= self.y_min + margin
            && y <= self.y_max - margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_round_trip_and_orientation() {
        let b = BoundingBox::default();
        assert_eq!(b.to_lattice(-0.5, 1.2, 112), (0.0, 0.0));
        let (r, c) = b.to_lattice(0.25, 0.45, 7);
        assert!((r - 5.25).abs() < 1e-12 && (c - 5.25).abs() < 1e-12);
        let (x, y) = b.from_lattice(r, c, 7);
        assert!((x - 0.25).abs() < 1e-12 && (y - 0.45).abs() < 1e-12);
        assert!(BoundingBox::new(0.0, 0.0, 0.0, 1.0).is_none());
        assert!(BoundingBox::new(f64::NAN, 1.0, 0.0, 1.0).is_none());
    }
}

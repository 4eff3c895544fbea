//! The 7×7×6 label grid: two leg centres encoded YOLO-style, one box per leg.
//!
//! Layout of the flat grid: `index = (cell_row·cells + cell_col)·6 + leg·3 + k`, leg 0 = right,
//! leg 1 = left; `k` 0 = confidence that the leg's centre is in the cell, 1 = the centre's offset
//! inside the cell along rows, 2 = along columns, each in `[0, 1)`. Cells tile the same box as the
//! raster (16×16 pixels each for 112 pixels and 7 cells); row 0 is the far edge.

use crate::BoundingBox;
use thiserror::Error;

/// Cells per side of the default grid.
pub const GRID_CELLS: usize = 7;
/// Leg slots per frame: 0 = right, 1 = left.
pub const LEGS: usize = 2;
/// Values per leg in a cell: `k` 0 = confidence, 1 = row offset, 2 = col offset.
pub const VALUES_PER_LEG: usize = 3;
/// Values per cell: (confidence, row offset, col offset) for each of the two legs.
pub const VALUES_PER_CELL: usize = LEGS * VALUES_PER_LEG;
/// Values in the default 7×7 grid.
pub const GRID_VALUES: usize = GRID_CELLS * GRID_CELLS * VALUES_PER_CELL;

/// The two leg centres of one frame in the walker frame, metres, as `[x, y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegCentres {
    /// The right leg (slot 0).
    pub right: [f64; 2],
    /// The left leg (slot 1).
    pub left: [f64; 2],
}

impl LegCentres {
    /// From the LTGAD column order `x_right, y_right, x_left, y_left`.
    pub fn from_array(v: [f64; 4]) -> Self {
        LegCentres {
            right: [v[0], v[1]],
            left: [v[2], v[3]],
        }
    }

    /// To the LTGAD column order `x_right, y_right, x_left, y_left`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.right[0], self.right[1], self.left[0], self.left[1]]
    }

    /// The centres by slot (0 right, 1 left).
    pub fn legs(&self) -> [[f64; 2]; 2] {
        [self.right, self.left]
    }
}

/// A decoded grid: the centres and the confidence of the cell each was taken from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decoded {
    /// Leg centres, metres.
    pub centres: LegCentres,
    /// Confidence of the chosen cell, right then left.
    pub confidence: [f32; 2],
}

/// Why two centres could not be encoded.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LabelError {
    /// A centre coordinate is NaN or infinite.
    #[error("{leg} leg centre ({x}, {y}) is not finite")]
    NotFinite {
        /// "right" or "left".
        leg: &'static str,
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
    },
    /// A centre lies outside the grid's box.
    #[error("{leg} leg centre ({x:.4}, {y:.4}) m is outside the box x [{x_min}, {x_max}), y ({y_min}, {y_max}]")]
    OutsideBox {
        /// "right" or "left".
        leg: &'static str,
        /// x, metres.
        x: f64,
        /// y, metres.
        y: f64,
        /// Box limits.
        x_min: f64,
        /// Box limits.
        x_max: f64,
        /// Box limits.
        y_min: f64,
        /// Box limits.
        y_max: f64,
    },
}

const LEG_NAMES: [&str; LEGS] = ["right", "left"];

/// The label grid over a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelGrid {
    /// The covered region (the raster's box).
    pub bbox: BoundingBox,
    /// Cells per side.
    pub cells: usize,
}

impl Default for LabelGrid {
    /// 7×7 cells over the default box.
    fn default() -> Self {
        LabelGrid {
            bbox: BoundingBox::default(),
            cells: GRID_CELLS,
        }
    }
}

impl LabelGrid {
    /// Values in one encoded grid (`cells²·6`).
    pub fn values(&self) -> usize {
        self.cells * self.cells * VALUES_PER_CELL
    }

    /// Fractional cell coordinates `(row, col)` of each leg, in the order
    /// `row_right, col_right, row_left, col_left` (the units of the detection loss).
    pub fn to_cells(&self, centres: &LegCentres) -> [f64; 4] {
        let mut out = [0.0; 4];
        for (leg, [x, y]) in centres.legs().into_iter().enumerate() {
            let (r, c) = self.bbox.to_lattice(x, y, self.cells);
            out[2 * leg] = r;
            out[2 * leg + 1] = c;
        }
        out
    }

    /// Inverse of [`LabelGrid::to_cells`].
    pub fn from_cells(&self, cells: [f64; 4]) -> LegCentres {
        let leg = |i: usize| {
            let (x, y) = self
                .bbox
                .from_lattice(cells[2 * i], cells[2 * i + 1], self.cells);
            [x, y]
        };
        LegCentres {
            right: leg(0),
            left: leg(1),
        }
    }

    /// Writes the target grid of two centres into `out` (length [`LabelGrid::values`]).
    ///
    /// # Panics
    /// If `out` has the wrong length (a programming error, not an input error).
    pub fn encode_into(&self, centres: &LegCentres, out: &mut [f32]) -> Result<(), LabelError> {
        assert_eq!(out.len(), self.values(), "label buffer length");
        let cells = self.to_cells(centres);
        let n = self.cells as f64;
        let mut chosen = [(0usize, 0.0f64, 0.0f64); 2];
        for (leg, [x, y]) in centres.legs().into_iter().enumerate() {
            let name = LEG_NAMES[leg];
            if !x.is_finite() || !y.is_finite() {
                return Err(LabelError::NotFinite { leg: name, x, y });
            }
            let (r, c) = (cells[2 * leg], cells[2 * leg + 1]);
            if !((0.0..n).contains(&r) && (0.0..n).contains(&c)) {
                let b = self.bbox;
                return Err(LabelError::OutsideBox {
                    leg: name,
                    x,
                    y,
                    x_min: b.x_min,
                    x_max: b.x_max,
                    y_min: b.y_min,
                    y_max: b.y_max,
                });
            }
            let (row, col) = (r.floor(), c.floor());
            chosen[leg] = (row as usize * self.cells + col as usize, r - row, c - col);
        }
        out.fill(0.0);
        for (leg, (cell, dr, dc)) in chosen.into_iter().enumerate() {
            let base = cell * VALUES_PER_CELL + leg * VALUES_PER_LEG;
            out[base] = 1.0;
            out[base + 1] = dr as f32;
            out[base + 2] = dc as f32;
        }
        Ok(())
    }

    /// The target grid of two centres.
    pub fn encode(&self, centres: &LegCentres) -> Result<Vec<f32>, LabelError> {
        let mut out = vec![0.0; self.values()];
        self.encode_into(centres, &mut out)?;
        Ok(out)
    }

    /// Decodes a grid: per leg the cell of highest confidence (the first on ties; NaN never wins)
    /// plus its offsets, mapped back to metres.
    ///
    /// # Panics
    /// If `grid` has the wrong length (a programming error, not an input error).
    pub fn decode(&self, grid: &[f32]) -> Decoded {
        assert_eq!(grid.len(), self.values(), "label grid length");
        let mut cells = [0.0f64; 4];
        let mut confidence = [f32::NEG_INFINITY; 2];
        for leg in 0..LEGS {
            let mut best = 0;
            for cell in 0..self.cells * self.cells {
                let conf = grid[cell * VALUES_PER_CELL + leg * VALUES_PER_LEG];
                if conf > confidence[leg] {
                    confidence[leg] = conf;
                    best = cell;
                }
            }
            let base = best * VALUES_PER_CELL + leg * VALUES_PER_LEG;
            cells[2 * leg] = (best / self.cells) as f64 + f64::from(grid[base + 1]);
            cells[2 * leg + 1] = (best % self.cells) as f64 + f64::from(grid[base + 2]);
        }
        Decoded {
            centres: self.from_cells(cells),
            confidence,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn known_cell_and_offsets() {
        let g = LabelGrid::default();
        // x = 0.25 → col 5.25; y = 0.45 → row 5.25.
        let c = LegCentres {
            right: [-0.2, 0.9],
            left: [0.25, 0.45],
        };
        let v = g.encode(&c).unwrap();
        let left = (5 * 7 + 5) * 6 + 3;
        assert_eq!(v[left], 1.0);
        assert!((v[left + 1] - 0.25).abs() < 1e-6 && (v[left + 2] - 0.25).abs() < 1e-6);
        assert_eq!(v.iter().filter(|&&x| x == 1.0).count(), 2);
        let right = (2 * 7 + 2) * 6; // row (1.2-0.9)*7 = 2.1, col 0.3*7 = 2.1
        assert_eq!(v[right], 1.0);
    }

    #[test]
    fn outside_and_non_finite_are_errors() {
        let g = LabelGrid::default();
        let outside = LegCentres {
            right: [-0.2, 0.9],
            left: [0.5, 0.5],
        };
        assert!(matches!(
            g.encode(&outside),
            Err(LabelError::OutsideBox { leg: "left", .. })
        ));
        let nan = LegCentres {
            right: [f64::NAN, 0.9],
            left: [0.0, 0.5],
        };
        assert!(matches!(
            g.encode(&nan),
            Err(LabelError::NotFinite { leg: "right", .. })
        ));
    }

    #[test]
    fn decode_ignores_nan_and_reports_confidence() {
        let g = LabelGrid::default();
        let mut v = vec![0.0f32; 294];
        v[0] = f32::NAN;
        v[6 * 10] = 0.7;
        v[6 * 10 + 1] = 0.5;
        v[6 * 48 + 3] = 0.9;
        let d = g.decode(&v);
        assert_eq!(d.confidence, [0.7, 0.9]);
        let cells = g.to_cells(&d.centres);
        assert!((cells[0] - 1.5).abs() < 1e-9 && (cells[1] - 3.0).abs() < 1e-9);
        assert!((cells[2] - 6.0).abs() < 1e-9 && (cells[3] - 6.0).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn encode_then_decode_is_within_a_micrometre(
            xr in -0.5f64..0.4999, yr in 0.2001f64..1.2, xl in -0.5f64..0.4999, yl in 0.2001f64..1.2
        ) {
            let g = LabelGrid::default();
            let c = LegCentres { right: [xr, yr], left: [xl, yl] };
            let d = g.decode(&g.encode(&c).unwrap());
            for (a, b) in d.centres.to_array().iter().zip(c.to_array()) {
                prop_assert!((a - b).abs() < 1e-6, "{a} vs {b}");
            }
            prop_assert_eq!(d.confidence, [1.0, 1.0]);
        }
    }
}

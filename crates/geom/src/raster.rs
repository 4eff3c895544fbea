//! The binary occupancy raster the CNN sees.

use crate::{frame::is_no_point, BoundingBox};

/// Pixels per side of the default raster (the CNN's input).
pub const RASTER_SIZE: usize = 112;

/// A `size`×`size` binary occupancy image over a box: `row = floor((y_max − y)/(y_max − y_min)·size)`,
/// `col = floor((x − x_min)/(x_max − x_min)·size)`; points whose row or col falls outside
/// `[0, size)` are dropped. Pixels are row-major, 1 where at least one point falls, else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Raster {
    /// The covered region of the walker frame.
    pub bbox: BoundingBox,
    /// Pixels per side.
    pub size: usize,
}

impl Default for Raster {
    /// 112×112 over the default box.
    fn default() -> Self {
        Raster {
            bbox: BoundingBox::default(),
            size: RASTER_SIZE,
        }
    }
}

impl Raster {
    /// Pixels in one image (`size²`).
    pub fn pixels(&self) -> usize {
        self.size * self.size
    }

    /// The (row, col) pixel of a point, or `None` when it is outside the raster or is no point.
    #[inline]
    pub fn cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        if is_no_point(x, y) {
            return None;
        }
        let (r, c) = self.bbox.to_lattice(x, y, self.size);
        let n = self.size as f64;
        // Written so that NaN fails both tests.
        if (0.0..n).contains(&r) && (0.0..n).contains(&c) {
            Some((r as usize, c as usize))
        } else {
            None
        }
    }

    /// Clears `out` (length [`Raster::pixels`]) and marks the pixel of every point; returns how
    /// many points fell inside the raster.
    pub fn rasterize_into<I: IntoIterator<Item = (f64, f64)>>(
        &self,
        points: I,
        out: &mut [u8],
    ) -> usize {
        out.fill(0);
        self.mark_into(points, out)
    }

    /// Marks the pixel of every point in `out` without clearing it first (for buffers known to
    /// be zero, such as a freshly allocated batch); returns how many points fell inside the raster.
    ///
    /// # Panics
    /// If `out` has the wrong length (a programming error, not an input error).
    pub fn mark_into<I: IntoIterator<Item = (f64, f64)>>(
        &self,
        points: I,
        out: &mut [u8],
    ) -> usize {
        assert_eq!(out.len(), self.pixels(), "raster buffer length");
        let mut inside = 0;
        for (x, y) in points {
            if let Some((r, c)) = self.cell(x, y) {
                out[r * self.size + c] = 1;
                inside += 1;
            }
        }
        inside
    }

    /// The metres that one pixel spans along (x, y).
    pub fn pixel_size(&self) -> (f64, f64) {
        (
            self.bbox.width() / self.size as f64,
            self.bbox.height() / self.size as f64,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn corners_edges_and_orientation() {
        let r = Raster::default();
        assert_eq!(
            r.cell(-0.5, 1.2),
            Some((0, 0)),
            "far-right corner is row 0, col 0"
        );
        assert_eq!(r.cell(0.4999, 0.2001), Some((111, 111)));
        assert_eq!(r.cell(0.5, 0.7), None, "x_max is outside");
        assert_eq!(r.cell(0.0, 0.2), None, "y_min is outside");
        assert_eq!(r.cell(0.0, 0.0), None);
        assert_eq!(r.cell(f64::NAN, 0.5), None);
        assert_eq!(r.cell(0.0, 1.0), Some((22, 56)));
        let mut img = vec![7u8; r.pixels()];
        assert_eq!(
            r.rasterize_into([(0.0, 1.0), (0.0, 1.0), (0.0, 5.0)], &mut img),
            2
        );
        assert_eq!(img.iter().map(|&p| p as usize).sum::<usize>(), 1);
        assert_eq!(img[22 * 112 + 56], 1);
    }

    proptest! {
        #[test]
        fn every_inside_point_lands_in_its_floor_cell(x in -0.5f64..0.5, y in 0.2f64..1.2) {
            let r = Raster::default();
            let (row, col) = r.cell(x, y).unwrap();
            let (x0, y0) = r.bbox.from_lattice(row as f64, col as f64, 112);
            let (px, py) = r.pixel_size();
            prop_assert!(x >= x0 - 1e-12 && x < x0 + px + 1e-12);
            prop_assert!(y <= y0 + 1e-12 && y > y0 - py - 1e-12);
        }
    }
}

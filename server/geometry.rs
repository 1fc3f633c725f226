//! Plane geometry of a map: world points, segments, the cell ↔ world conversion and cell
//! rectangles. Knows nothing of scenes or costs, so every module can use it.

use nalgebra::Vector2;

/// World position in metres.
pub type Vec2 = Vector2<f64>;

/// The point of segment ab nearest p (a when the segment is a point).
pub fn nearest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    a + ab * t
}

/// Distance from p to the segment ab.
pub fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - nearest_on_segment(p, a, b)).norm()
}

/// Map geometry: size, resolution and origin. Everything that maps cells to the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub width: usize,
    pub height: usize,
    pub resolution: f64,
    pub origin: Vec2,
}

impl Geometry {
    pub fn cells(&self) -> usize {
        self.width * self.height
    }

    /// Centre of cell (i, j) in world coordinates.
    #[inline]
    pub fn center(&self, i: usize, j: usize) -> Vec2 {
        Vec2::new(
            self.origin.x + (i as f64 + 0.5) * self.resolution,
            self.origin.y + (j as f64 + 0.5) * self.resolution,
        )
    }

    /// The cell containing a world point, if it is on the map.
    pub fn cell_at(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let fi = ((x - self.origin.x) / self.resolution).floor();
        let fj = ((y - self.origin.y) / self.resolution).floor();
        if fi < 0.0 || fj < 0.0 || fi >= self.width as f64 || fj >= self.height as f64 {
            return None;
        }
        Some((fi as usize, fj as usize))
    }

    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        i + j * self.width
    }

    #[inline]
    pub fn ij(&self, cell: usize) -> (usize, usize) {
        (cell % self.width, cell / self.width)
    }
}

/// A rectangle of cells [i0, i0+w) × [j0, j0+h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CellRect {
    pub i0: usize,
    pub j0: usize,
    pub w: usize,
    pub h: usize,
}

impl CellRect {
    pub fn cells(&self) -> usize {
        self.w * self.h
    }

    /// The cells whose centres may lie in the world box [lo, hi], padded by `pad` cells and
    /// clipped to the map.
    pub fn covering(geo: &Geometry, lo: Vec2, hi: Vec2, pad: usize) -> CellRect {
        let r = geo.resolution;
        let to_i = |x: f64, o: f64, n: usize| -> i64 {
            (((x - o) / r).floor() as i64).clamp(-1, n as i64)
        };
        let i0 = (to_i(lo.x, geo.origin.x, geo.width) - pad as i64).max(0);
        let j0 = (to_i(lo.y, geo.origin.y, geo.height) - pad as i64).max(0);
        let i1 = (to_i(hi.x, geo.origin.x, geo.width) + pad as i64).min(geo.width as i64 - 1);
        let j1 = (to_i(hi.y, geo.origin.y, geo.height) + pad as i64).min(geo.height as i64 - 1);
        if i1 < i0 || j1 < j0 {
            return CellRect::default();
        }
        CellRect {
            i0: i0 as usize,
            j0: j0 as usize,
            w: (i1 - i0 + 1) as usize,
            h: (j1 - j0 + 1) as usize,
        }
    }

    #[inline]
    pub fn local(&self, i: usize, j: usize) -> Option<usize> {
        let (li, lj) = (i.wrapping_sub(self.i0), j.wrapping_sub(self.j0));
        if li < self.w && lj < self.h {
            Some(li + lj * self.w)
        } else {
            None
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.h).flat_map(move |lj| (0..self.w).map(move |li| (self.i0 + li, self.j0 + lj)))
    }
}

//! Landmark distances of a map (ALT: A*, landmarks, triangle inequality; Goldberg & Harrelson,
//! SODA 2005): from a few far-apart cells, the cost to every cell over a lower bound of the
//! lattice's moves, so that the heuristic field's backward search toward the start is told how
//! far the start is round walls and through inflation, not just in a straight line.
//!
//! The distances are over a symmetric graph whose edge between neighbouring free cells u, v
//! costs step × min(factor(u), factor(v)): no more than a move either way costs (a move costs
//! its step × the entered cell's factor), so d(u, v) is a lower bound of the cost of any path
//! between them, on the map's static layer and on any grid that adds people (blocked cells
//! only remove moves) or social costs (only add). By the triangle inequality, for every
//! landmark L, |d(L, c) − d(L, s)| ≤ d(c, s): the max over the landmarks is a lower bound of
//! the cost between c and s, and consistent (it changes by at most d(u, v) ≤ a move's cost
//! between neighbours).

use radix_heap::RadixHeapMap;
use std::cmp::Reverse;

use crate::grid::Grid;
use crate::lattice::{DIRS, HEADINGS, MAX_NON_LETHAL, Motion, step_cells};

/// Landmarks a map gets: eight distance arrays of f32 (32 bytes a cell; a 1.68-million-cell
/// warehouse 54 MB, a 4000² floor 512 MB), fewer on larger maps (`count_for`).
pub const MAX_LANDMARKS: usize = 8;

/// How many landmarks a map of `cells` cells gets: 8 up to 4 million cells, 4 beyond (a
/// 4000² floor: 256 MB).
pub fn count_for(cells: usize) -> usize {
    if cells <= 1 << 22 { MAX_LANDMARKS } else { 4 }
}

/// The distances from `k` landmarks to every cell, interleaved by cell.
#[derive(Debug)]
pub struct Landmarks {
    k: usize,
    /// `dist[cell·k + l]`: d(landmark l, cell); infinite when they are not connected.
    dist: Vec<f32>,
    /// The landmarks' cells, in the order they were chosen.
    pub cells: Vec<usize>,
}

/// Dijkstra's scratch arrays, reused from one landmark to the next.
#[derive(Default)]
struct Scratch {
    g: Vec<f64>,
    done: Vec<bool>,
}

/// Dijkstra over the symmetric lower-bound graph from `source`, into `out` (one f32 a cell).
fn distances(grid: &Grid, motion: &Motion, source: usize, out: &mut [f32], s: &mut Scratch) {
    let geo = grid.geometry;
    let (w, h) = (geo.width, geo.height);
    let blocked = grid.blocked();
    let costs = grid.costs();
    let step: [f64; HEADINGS] = std::array::from_fn(|d| step_cells(d) * geo.resolution);
    let factor = |c: usize| 1.0 + motion.cost_travel_multiplier * costs[c] as f64 / MAX_NON_LETHAL;
    out.fill(f32::INFINITY);
    s.g.clear();
    s.g.resize(w * h, f64::INFINITY);
    s.done.clear();
    s.done.resize(w * h, false);
    let (g, done) = (&mut s.g, &mut s.done);
    let mut heap: RadixHeapMap<Reverse<u64>, u32> = RadixHeapMap::new();
    g[source] = 0.0;
    heap.push(Reverse(0.0f64.to_bits()), source as u32);
    let mut top = 0u64;
    while let Some((Reverse(k), u)) = heap.pop() {
        top = top.max(k);
        let u = u as usize;
        if done[u] {
            continue;
        }
        done[u] = true;
        // rounded down, so that f32 never lifts a distance above the f64 one
        let gu = g[u];
        out[u] = next_down(gu as f32, gu);
        let (ui, uj) = (u % w, u / w);
        let fu = factor(u);
        for (d, &(di, dj)) in DIRS.iter().enumerate() {
            let vi = ui.wrapping_add_signed(di as isize);
            let vj = uj.wrapping_add_signed(dj as isize);
            if vi >= w || vj >= h {
                continue;
            }
            let v = vi + vj * w;
            if blocked[v] || done[v] {
                continue;
            }
            let gv = gu + step[d] * fu.min(factor(v));
            if gv < g[v] {
                g[v] = gv;
                heap.push(Reverse(gv.to_bits().max(top)), v as u32);
            }
        }
    }
}

/// `x`, or the next f32 below it when rounding to f32 went above `exact`.
fn next_down(x: f32, exact: f64) -> f32 {
    if (x as f64) > exact {
        f32::from_bits(x.to_bits() - 1)
    } else {
        x
    }
}

impl Landmarks {
    /// `k` landmarks of `grid` chosen far apart (each the free cell farthest from those chosen
    /// before, the first the farthest from the grid's first free cell), with their distances
    /// for `motion`'s inflation weight. `None` when the grid has no free cell.
    pub fn build(grid: &Grid, motion: &Motion, k: usize) -> Option<Landmarks> {
        let n = grid.geometry.cells();
        let first = (0..n).find(|&c| !grid.is_blocked(c))?;
        let mut scratch = vec![0f32; n];
        let mut work = Scratch::default();
        let mut dist = vec![0f32; n * k];
        // the least distance from each cell to the landmarks so far: the next is its argmax
        let mut nearest = vec![f32::INFINITY; n];
        distances(grid, motion, first, &mut scratch, &mut work);
        let farthest = |d: &[f32]| {
            (0..n)
                .filter(|&c| d[c].is_finite())
                .max_by(|&a, &b| d[a].total_cmp(&d[b]).then(b.cmp(&a)))
        };
        let mut cells = Vec::with_capacity(k);
        let mut next = farthest(&scratch)?;
        for l in 0..k {
            distances(grid, motion, next, &mut scratch, &mut work);
            for c in 0..n {
                dist[c * k + l] = scratch[c];
                nearest[c] = nearest[c].min(scratch[c]);
            }
            cells.push(next);
            match farthest(&nearest) {
                Some(c) if !cells.contains(&c) => next = c,
                _ => break,
            }
        }
        let k_used = cells.len();
        if k_used < k {
            // fewer distinct far cells than asked (a tiny map): keep the columns filled
            dist = (0..n)
                .flat_map(|c| dist[c * k..c * k + k_used].to_vec())
                .collect();
        }
        Some(Landmarks {
            k: k_used,
            dist,
            cells,
        })
    }

    /// The distances of `cell` to every landmark.
    #[inline]
    pub fn of(&self, cell: usize) -> &[f32] {
        &self.dist[cell * self.k..(cell + 1) * self.k]
    }

    /// A lower bound of the cost between `cell` and the cell whose distances are `to`.
    #[inline]
    pub fn bound(&self, cell: usize, to: &[f32]) -> f64 {
        let mut best = 0.0f64;
        for (&a, &b) in self.of(cell).iter().zip(to) {
            // infinite on either side (not connected to this landmark) says nothing
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            // each distance was rounded down to f32, by less than one part in 2^23 of itself:
            // the true difference is at least this one less that much of the larger
            let (a, b) = (a as f64, b as f64);
            let d = (a - b).abs() - a.max(b) * (1.0 / 8_388_608.0);
            if d > best {
                best = d;
            }
        }
        best
    }

    pub fn bytes(&self) -> usize {
        self.dist.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Geometry, Vec2};

    #[test]
    fn landmark_bounds_never_exceed_the_lower_graph_distance() {
        // a room with a wall across it but for a gap: the bound between cells on either side
        // sees the way round, far above the straight line
        let (w, h) = (30, 20);
        let geo = Geometry {
            width: w,
            height: h,
            resolution: 0.1,
            origin: Vec2::zeros(),
        };
        let blocked: Vec<bool> = (0..w * h).map(|k| k % w == 15 && k / w > 2).collect();
        let grid = Grid::from_blocked(geo, blocked);
        let motion = Motion::plain(0.01);
        let lm = Landmarks::build(&grid, &motion, 4).expect("free cells");
        assert_eq!(lm.cells.len(), 4);
        let mut exact = vec![0f32; w * h];
        let (a, b) = (10 + 15 * w, 20 + 15 * w);
        distances(&grid, &motion, a, &mut exact, &mut Scratch::default());
        // the exact distances were rounded down to f32 too: within a part in 2^23 of them
        let slack = |d: f32| d as f64 * (1.0 + 1.0 / 8_388_608.0);
        let bound = lm.bound(b, lm.of(a));
        assert!(bound <= slack(exact[b]), "{bound} > {}", exact[b]);
        // the way round the wall (up to the gap and back) is about 2.6 m; the line is 1 m
        assert!(bound > 1.5, "{bound}");
        let mut checked = 0;
        for c in (0..w * h).filter(|&c| !grid.is_blocked(c)) {
            assert!(lm.bound(c, lm.of(a)) <= slack(exact[c]), "cell {c}");
            checked += 1;
        }
        assert!(checked > 500);
    }
}

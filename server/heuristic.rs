//! The search's navigation heuristic h_n: the straight-line distance, or the obstacle-aware 2-D
//! cost-to-goal over the cells the robot may occupy, computed lazily by a resumable backward A*
//! (Silver's reverse resumable A*, as in hierarchical cooperative A*) and kept for reuse.
//!
//! The field's edges are the lattice's moves with their cost (step length × the entered cell's
//! inflation factor); the lattice only adds turns (≥ 0) and reverse penalties (≥ 1), so the
//! field is a consistent heuristic for every planner, and dominates the straight line.

use dary_heap::QuaternaryHeap as BinaryHeap;
use std::cmp::Reverse;

use crate::grid::Grid;
use crate::lattice::{DIRS, HEADINGS, Motion, step_cells};

/// A navigation heuristic the search reads per state.
pub trait Heuristic {
    /// A lower bound, in metres of cost, from state (i, j, heading) to the goal; infinite
    /// when the goal cannot be reached from there.
    fn h(&mut self, i: usize, j: usize, heading: usize) -> f64;
}

/// The straight-line distance between cell centres: the heuristic of a search that knows
/// nothing of walls.
#[derive(Debug, Clone, Copy)]
pub struct Euclidean {
    pub goal: (usize, usize),
    pub resolution: f64,
}

impl Euclidean {
    #[inline]
    fn at(&self, i: usize, j: usize) -> f64 {
        let di = i as f64 - self.goal.0 as f64;
        let dj = j as f64 - self.goal.1 as f64;
        (di * di + dj * dj).sqrt() * self.resolution
    }
}

impl Heuristic for Euclidean {
    #[inline]
    fn h(&mut self, i: usize, j: usize, _heading: usize) -> f64 {
        self.at(i, j)
    }
}

/// The sign bit, which marks a closed cell's cost in `DistanceField::done`.
const CLOSED_BIT: u64 = 1 << 63;
const UNSEEN: u8 = 0;
const OPEN: u8 = 1;
const CLOSED: u8 = 2;

/// The exact 2-D cost-to-goal of one (grid, goal, motion) triple, filled as far as it has been
/// asked for. It belongs to the grid it was built on (see [`Grid::digest`]); every call passes
/// that grid again.
#[derive(Debug)]
pub struct DistanceField {
    width: usize,
    height: usize,
    goal: usize,
    /// The cell the backward search heads for (the first plan's start); others are found too.
    toward: (usize, usize),
    step: [f64; HEADINGS],
    multiplier: f64,
    /// The straight line to the goal, the field's floor.
    straight: Euclidean,
    /// A lower bound of the weighted social cost of entering each cell (w·c_s), for planners
    /// whose social cost is known per cell; empty when there is none.
    social: Vec<f32>,
    /// The best cost-to-goal found so far of every open or closed cell (read only where
    /// `state` says so).
    g: Vec<f64>,
    state: Vec<u8>,
    /// The cost-to-goal of every closed cell as its f64 bits with the sign bit set (costs are
    /// never negative), 0 for a cell not closed yet: what the search reads, one load per query.
    done: Vec<u64>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    /// Cells closed so far: what the field has cost.
    pub closed: u64,
}

impl DistanceField {
    /// An empty field for `goal` on `grid`, heading for `toward` first.
    pub fn new(grid: &Grid, motion: &Motion, goal: (usize, usize), toward: (usize, usize)) -> Self {
        DistanceField::with_social(grid, motion, goal, toward, &[])
    }

    /// A field that also charges `social` (cell index, lower bound of w·c_s of entering it),
    /// so that a search with that social cost is told of it (the oracle's zones, proxemic's
    /// Gaussians). `social` must not exceed what any move into the cell costs.
    pub fn with_social(
        grid: &Grid,
        motion: &Motion,
        goal: (usize, usize),
        toward: (usize, usize),
        social: &[(usize, f32)],
    ) -> Self {
        let geo = grid.geometry;
        let n = geo.cells();
        let mut f = DistanceField {
            width: geo.width,
            height: geo.height,
            goal: geo.index(goal.0, goal.1),
            toward,
            step: std::array::from_fn(|h| step_cells(h) * geo.resolution),
            multiplier: motion.cost_travel_multiplier,
            straight: Euclidean {
                goal,
                resolution: geo.resolution,
            },
            social: if social.is_empty() {
                Vec::new()
            } else {
                let mut v = vec![0.0f32; n];
                for &(k, c) in social {
                    v[k] = c;
                }
                v
            },
            // zeroed pages: a field costs what its search touches, not the map
            g: bytemuck::zeroed_vec(n),
            state: bytemuck::zeroed_vec(n),
            done: bytemuck::zeroed_vec(n),
            heap: BinaryHeap::new(),
            closed: 0,
        };
        if !grid.is_blocked(f.goal) {
            f.state[f.goal] = OPEN;
            f.g[f.goal] = 0.0;
            let k = f.key(0.0, goal.0, goal.1);
            f.heap.push(Reverse((k, f.goal as u32)));
        }
        f
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.g.capacity() * 8
            + self.state.capacity()
            + self.done.capacity() * 8
            + self.heap.capacity() * 16
            + self.social.capacity() * 4
    }

    #[inline]
    fn key(&self, g: f64, i: usize, j: usize) -> u64 {
        let di = i as f64 - self.toward.0 as f64;
        let dj = j as f64 - self.toward.1 as f64;
        (g + (di * di + dj * dj).sqrt() * self.step[0]).to_bits()
    }

    /// The social lower bound of entering `cell`.
    #[inline]
    fn social_at(&self, cell: usize) -> f64 {
        self.social.get(cell).map_or(0.0, |&c| c as f64)
    }

    /// The cost-to-goal of `cell`, resuming the backward search until it is closed; infinite
    /// when the goal's component does not hold it.
    #[inline]
    pub fn get(&mut self, grid: &Grid, cell: usize) -> f64 {
        let b = self.done[cell];
        if b != 0 {
            return f64::from_bits(b & !CLOSED_BIT);
        }
        self.resume(grid, cell)
    }

    /// The backward search, resumed until `cell` is closed or nothing is left open.
    #[inline(never)]
    fn resume(&mut self, grid: &Grid, cell: usize) -> f64 {
        debug_assert_eq!(grid.geometry.cells(), self.state.len());
        let blocked = grid.blocked();
        let costs = grid.costs();
        let (w, hgt) = (self.width, self.height);
        while let Some(Reverse((_, u))) = self.heap.pop() {
            let u = u as usize;
            if self.state[u] == CLOSED {
                continue;
            }
            self.state[u] = CLOSED;
            self.closed += 1;
            let gu = self.g[u];
            self.done[u] = gu.to_bits() | CLOSED_BIT;
            // a move from a neighbour into u costs its length × u's inflation factor
            let factor = 1.0 + self.multiplier * costs[u] as f64 / crate::lattice::MAX_NON_LETHAL;
            let social = self.social_at(u);
            let (ui, uj) = (u % w, u / w);
            for (d, &(di, dj)) in DIRS.iter().enumerate() {
                let vi = ui.wrapping_add_signed(di as isize);
                let vj = uj.wrapping_add_signed(dj as isize);
                if vi >= w || vj >= hgt {
                    continue;
                }
                let v = vi + vj * w;
                if blocked[v] || self.state[v] == CLOSED {
                    continue;
                }
                let gv = gu + self.step[d] * factor + social;
                if self.state[v] == UNSEEN || gv < self.g[v] {
                    self.state[v] = OPEN;
                    self.g[v] = gv;
                    let k = self.key(gv, vi, vj);
                    self.heap.push(Reverse((k, v as u32)));
                }
            }
            if u == cell {
                return gu;
            }
        }
        f64::INFINITY
    }
}

/// A field read as the search's heuristic: H = max(field, straight line), plus one turn's cost
/// where the state's heading cannot start a near-best path.
///
/// H alone knows nothing of headings, so on open floor every heading of every cell of the band
/// of equally short paths ties. The turn term: a state (c, h) gets + turn_cost when neither
/// its forward nor its reverse move along h is within turn_cost of the best, i.e. when
/// H(c) + turn_cost ≤ cost(c → c') + H(c') for both moves (c' the cell each leads to). That
/// keeps it consistent: a turn changes the term by at most turn_cost, which is what a turn
/// costs; a move that is near-best starts from a state without the term, where H's own
/// consistency holds; a move that is not near-best pays at least turn_cost more than H
/// predicted. The goal cell has no term, so the heuristic is 0 there.
pub struct FieldHeuristic<'a> {
    pub field: &'a mut DistanceField,
    pub grid: &'a Grid,
    pub motion: Motion,
}

impl FieldHeuristic<'_> {
    /// H at a cell: the field, never below the straight line (in exact arithmetic it never
    /// is; the max keeps that true to the last bit, and the max of two consistent heuristics
    /// is consistent).
    #[inline]
    fn floor(&mut self, i: usize, j: usize) -> f64 {
        let cell = i + j * self.field.width;
        self.field
            .get(self.grid, cell)
            .max(self.field.straight.at(i, j))
    }
}

impl Heuristic for FieldHeuristic<'_> {
    #[inline]
    fn h(&mut self, i: usize, j: usize, heading: usize) -> f64 {
        let base = self.floor(i, j);
        let w = self.field.width;
        let tc = self.motion.turn_cost;
        if tc <= 0.0 || !base.is_finite() || i + j * w == self.field.goal {
            return base;
        }
        let (di, dj) = DIRS[heading];
        for (sign, rev) in [(1isize, false), (-1, true)] {
            if rev && !self.motion.allow_reverse {
                continue;
            }
            let ni = i.wrapping_add_signed(di as isize * sign);
            let nj = j.wrapping_add_signed(dj as isize * sign);
            if ni >= w || nj >= self.field.height {
                continue;
            }
            let n = ni + nj * w;
            if self.grid.is_blocked(n) {
                continue;
            }
            // the move's cost, with the same arithmetic in the same order as the lattice's
            let mut cost = self.field.step[heading];
            if self.motion.cost_travel_multiplier > 0.0 {
                cost *= self.motion.cell_factor(self.grid.cost(n));
            }
            if rev {
                cost *= self.motion.reverse_penalty;
            }
            // and at least the social cost the field charges for entering the cell
            cost += self.field.social_at(n);
            let hn = self.floor(ni, nj);
            if base + tc > cost + hn {
                // this move is near-best: no turn is needed to start well
                return base;
            }
        }
        base + tc
    }
}

/// The 8-connected components of the free cells (what the lattice can reach from where: turns
/// are always possible in place, so a cell's component is every state reachable from it).
/// `label[k]` is 0 for a blocked cell.
pub fn components(grid: &Grid) -> Vec<u32> {
    let geo = grid.geometry;
    let (w, h) = (geo.width, geo.height);
    let blocked = grid.blocked();
    let mut label = vec![0u32; geo.cells()];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for s in 0..geo.cells() {
        if blocked[s] || label[s] != 0 {
            continue;
        }
        next += 1;
        label[s] = next;
        stack.push(s);
        while let Some(u) = stack.pop() {
            let (ui, uj) = (u % w, u / w);
            for &(di, dj) in &DIRS {
                let vi = ui.wrapping_add_signed(di as isize);
                let vj = uj.wrapping_add_signed(dj as isize);
                if vi >= w || vj >= h {
                    continue;
                }
                let v = vi + vj * w;
                if !blocked[v] && label[v] == 0 {
                    label[v] = next;
                    stack.push(v);
                }
            }
        }
    }
    label
}

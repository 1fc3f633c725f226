//! The search's navigation heuristic h_n: the straight-line distance, or the obstacle-aware 2-D
//! cost-to-goal over the cells the robot may occupy, computed lazily by a resumable backward A*
//! (Silver's reverse resumable A*, as in hierarchical cooperative A*) and kept for reuse.
//!
//! The field's edges are the lattice's moves with their cost (step length × the entered cell's
//! inflation factor); the lattice only adds turns (≥ 0) and reverse penalties (≥ 1), so the
//! field is a consistent heuristic for every planner, and dominates the straight line.

use radix_heap::RadixHeapMap;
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

/// The sign bit, which marks a closed cell in `DistanceField::cells` (costs are never negative).
const CLOSED_BIT: u64 = 1 << 63;

/// A cell's record: 0 unseen; else its best cost so far as f64 bits + 1 (so that a cost of 0
/// is not 0), with [`CLOSED_BIT`] once closed. One load tells the search all it needs.
#[inline]
fn encode(g: f64) -> u64 {
    g.to_bits() + 1
}

#[inline]
fn decode(r: u64) -> f64 {
    f64::from_bits((r & !CLOSED_BIT) - 1)
}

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
    /// Every cell's record ([`encode`]): 8 bytes a cell, from zeroed pages, so a field costs
    /// what its search touches.
    cells: Vec<u64>,
    /// The open cells by key (a monotone queue: with a consistent order, no key pushed is
    /// below the last popped; `push` clamps the last bit of rounding to keep it so).
    heap: RadixHeapMap<Reverse<u64>, u32>,
    /// The key of the cell closed last.
    top: u64,
    /// The map's landmarks and the start's distances to them, when known: the backward
    /// search's order then bounds the way to the start round walls (`crate::landmarks`).
    landmarks: Option<(std::sync::Arc<crate::landmarks::Landmarks>, Vec<f32>)>,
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
            cells: bytemuck::zeroed_vec(n),
            heap: RadixHeapMap::new(),
            top: 0,
            landmarks: None,
            closed: 0,
        };
        if !grid.is_blocked(f.goal) {
            f.cells[f.goal] = encode(0.0);
            let k = f.key(0.0, goal.0, goal.1);
            f.heap.push(Reverse(k), f.goal as u32);
        }
        f
    }

    /// Orders the backward search by the landmarks' bound on the way to the start as well as
    /// the octile distance (their max: both consistent lower bounds, so every closed cell's
    /// cost is still exact, and the search closes fewer cells). Only before the field is
    /// searched: afterwards its order is set.
    pub fn use_landmarks(&mut self, lm: std::sync::Arc<crate::landmarks::Landmarks>) {
        if self.closed > 0 {
            return;
        }
        let start = lm.of(self.toward.0 + self.toward.1 * self.width).to_vec();
        self.landmarks = Some((lm, start));
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.cells.capacity() * 8 + self.heap.len() * 16 + self.social.capacity() * 4
    }

    /// The backward search's order: g + the octile distance to `toward`, the exact cost of
    /// the 8-connected moves in free space (the straight line would undercut it by up to 8 %
    /// and widen the search by as much, on a building-sized map hundreds of thousands of
    /// cells), so the search runs down the corridor to the start and widens only round walls.
    #[inline]
    fn key(&self, g: f64, i: usize, j: usize) -> u64 {
        let di = (i as f64 - self.toward.0 as f64).abs();
        let dj = (j as f64 - self.toward.1 as f64).abs();
        let (lo, hi) = if di < dj { (di, dj) } else { (dj, di) };
        let mut h = (hi - lo) * self.step[0] + lo * self.step[1];
        if let Some((lm, start)) = &self.landmarks {
            h = h.max(lm.bound(i + j * self.width, start));
        }
        (g + h).to_bits()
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
        let r = self.cells[cell];
        if r & CLOSED_BIT != 0 {
            return decode(r);
        }
        self.resume(grid, cell)
    }

    /// The backward search, resumed until `cell` is closed or nothing is left open.
    #[inline(never)]
    fn resume(&mut self, grid: &Grid, cell: usize) -> f64 {
        debug_assert_eq!(grid.geometry.cells(), self.cells.len());
        let blocked = grid.blocked();
        let costs = grid.costs();
        let (w, hgt) = (self.width, self.height);
        while let Some((Reverse(k), u)) = self.heap.pop() {
            self.top = k;
            let u = u as usize;
            let ru = self.cells[u];
            if ru & CLOSED_BIT != 0 {
                continue;
            }
            self.cells[u] = ru | CLOSED_BIT;
            self.closed += 1;
            let gu = decode(ru);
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
                let rv = self.cells[v];
                if blocked[v] || rv & CLOSED_BIT != 0 {
                    continue;
                }
                let gv = gu + self.step[d] * factor + social;
                if rv == 0 || gv < decode(rv) {
                    self.cells[v] = encode(gv);
                    // never below the last key popped: in exact arithmetic it is not (the
                    // order is consistent); the clamp absorbs the last bit of rounding
                    let k = self.key(gv, vi, vj).max(self.top);
                    self.heap.push(Reverse(k), v as u32);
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

/// Half-width of the turn table's window, in cells: 129 × 129 cells round the goal, 8 headings
/// (133,128 states, 1 MB, a few milliseconds to build once per resolution and motion).
pub const TURN_TABLE_RADIUS: usize = 64;

/// The exact lattice cost-to-goal in free space from every state of a window round the goal
/// (as Smac's precomputed distance heuristic): step lengths, reverse penalties and in-place
/// turns, what the 2-D field cannot see. Read as `min(T, cap)` with `cap` = (radius + 1) ×
/// resolution, and `cap` outside the window, it is exact and consistent:
///
/// - any state outside the window is at least radius + 1 cells from the goal in Chebyshev
///   distance, so its free-space cost is at least `cap`; a path from inside the window that
///   leaves it therefore costs at least `cap`, and the window's own Dijkstra gives the exact
///   free-space cost T of every state it finds below `cap` — min(T_window, cap) = min(T, cap);
/// - T is the exact cost-to-go of the free lattice, so T(s) ≤ c(s, s') + T(s') for every
///   action; min(·, cap) keeps that (a non-decreasing 1-Lipschitz map of a consistent
///   heuristic is consistent);
/// - a map's lattice has the same actions or fewer (blocked cells) at the same cost or more
///   (inflation factors ≥ 1, social costs ≥ 0), so the table stays a consistent lower bound
///   there, and its max with the 2-D field is too.
#[derive(Debug)]
pub struct TurnTable {
    radius: usize,
    side: usize,
    cap: f64,
    /// `cost[((dj + r)·side + (di + r))·8 + h]`: T of state (goal + (di, dj), h).
    cost: Vec<f64>,
}

impl TurnTable {
    /// The table for cells of `resolution` metres, `motion`'s turn cost and reverse moves, and
    /// a goal that accepts the headings `accepts` says.
    pub fn new(resolution: f64, motion: &Motion, accepts: impl Fn(usize) -> bool) -> TurnTable {
        TurnTable::with_radius(resolution, motion, accepts, TURN_TABLE_RADIUS)
    }

    pub fn with_radius(
        resolution: f64,
        motion: &Motion,
        accepts: impl Fn(usize) -> bool,
        radius: usize,
    ) -> TurnTable {
        let side = 2 * radius + 1;
        let n = side * side * HEADINGS;
        let mut cost = vec![f64::INFINITY; n];
        let idx = |i: usize, j: usize, h: usize| (j * side + i) * HEADINGS + h;
        let mut heap: dary_heap::QuaternaryHeap<Reverse<(u64, u32)>> = Default::default();
        for h in (0..HEADINGS).filter(|&h| accepts(h)) {
            let k = idx(radius, radius, h);
            cost[k] = 0.0;
            heap.push(Reverse((0, k as u32)));
        }
        let step: [f64; HEADINGS] = std::array::from_fn(|h| step_cells(h) * resolution);
        let mut done = vec![false; n];
        while let Some(Reverse((_, k))) = heap.pop() {
            let k = k as usize;
            if done[k] {
                continue;
            }
            done[k] = true;
            let c = cost[k];
            let (cell, h) = (k / HEADINGS, k % HEADINGS);
            let (i, j) = (cell % side, cell / side);
            let (di, dj) = DIRS[h];
            // the predecessors of (i, j, h): a forward move from behind, a reverse move from
            // ahead, and a turn from either neighbouring heading
            let mut preds = [(usize::MAX, 0.0); 4];
            let back = (
                i.wrapping_add_signed(-di as isize),
                j.wrapping_add_signed(-dj as isize),
            );
            if back.0 < side && back.1 < side {
                preds[0] = (idx(back.0, back.1, h), step[h]);
            }
            if motion.allow_reverse {
                let ahead = (
                    i.wrapping_add_signed(di as isize),
                    j.wrapping_add_signed(dj as isize),
                );
                if ahead.0 < side && ahead.1 < side {
                    preds[1] = (idx(ahead.0, ahead.1, h), step[h] * motion.reverse_penalty);
                }
            }
            preds[2] = (idx(i, j, (h + HEADINGS - 1) % HEADINGS), motion.turn_cost);
            preds[3] = (idx(i, j, (h + 1) % HEADINGS), motion.turn_cost);
            for (p, w) in preds {
                if p == usize::MAX || done[p] {
                    continue;
                }
                let nc = c + w;
                if nc < cost[p] {
                    cost[p] = nc;
                    heap.push(Reverse((nc.to_bits(), p as u32)));
                }
            }
        }
        TurnTable {
            radius,
            side,
            cap: (radius + 1) as f64 * resolution,
            cost,
        }
    }

    /// min(T, cap) of the state `(di, dj)` cells from the goal in heading `h`.
    #[inline]
    pub fn get(&self, di: isize, dj: isize, h: usize) -> f64 {
        let r = self.radius as isize;
        if di.abs() > r || dj.abs() > r {
            return self.cap;
        }
        let k = (((dj + r) as usize) * self.side + (di + r) as usize) * HEADINGS + h;
        self.cost[k].min(self.cap)
    }

    pub fn bytes(&self) -> usize {
        self.cost.capacity() * 8
    }
}

/// A heuristic raised to the turn table where the table says more: max(inner, min(T, cap));
/// without a table, the inner heuristic alone.
pub struct WithTurns<'a, H> {
    pub inner: H,
    pub table: Option<&'a TurnTable>,
    pub goal: (usize, usize),
}

impl<H: Heuristic> Heuristic for WithTurns<'_, H> {
    #[inline]
    fn h(&mut self, i: usize, j: usize, heading: usize) -> f64 {
        let base = self.inner.h(i, j, heading);
        let Some(table) = self.table else {
            return base;
        };
        if !base.is_finite() {
            return base;
        }
        let di = i as isize - self.goal.0 as isize;
        let dj = j as isize - self.goal.1 as isize;
        base.max(table.get(di, dj, heading))
    }
}

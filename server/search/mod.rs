//! A* over the heading lattice, minimising f = g_n + h_n + w·(g_s + h_s), on dense per-state
//! arrays that are reused across searches (no hash map per node, no allocation per expansion).

use dary_heap::QuaternaryHeap as BinaryHeap;
use std::cmp::Reverse;
use std::time::Duration;

use crate::cancel::Cancel;
use crate::heuristic::{Euclidean, Heuristic};
use crate::lattice::{ACTIONS, Action, DIRS, HEADINGS, Lattice, MAX_NON_LETHAL, State, step_cells};

mod best_first;
mod bound;
pub use best_first::{Ended, Heap, Relaxed, Space, best_first};
pub use bound::Bound;

/// Default cap on expansions: enough for a 1000×1000 map's whole lattice.
pub const DEFAULT_MAX_EXPANSIONS: u64 = 8_000_000;
/// Default wall-clock cap on one search.
pub const DEFAULT_TIMEOUT_MS: u64 = 5_000;

/// The social part of the objective, as seen by the search: the cost c_s of a transition and
/// the heuristic h_s of the state it leads to.
pub trait TransitionCost {
    /// c_s of taking action `a` in state (i, j, h). `&mut`: a table filled on demand fills
    /// the tile it is asked about (`crate::social::lazy`).
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize) -> f32;
    /// Whether this provider adds anything at all; lets plain A* skip the social terms.
    fn is_zero(&self) -> bool {
        false
    }
    /// Whether the costs can no longer be had (their model failed, or filling them was
    /// cancelled): the search then stops with `Outcome::Cancelled` at its next check.
    fn stopped(&self) -> bool {
        false
    }
}

/// No social cost: plain A*.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoSocial;

impl TransitionCost for NoSocial {
    #[inline]
    fn cost(&mut self, _: usize, _: usize, _: usize, _: usize) -> f32 {
        0.0
    }
    fn is_zero(&self) -> bool {
        true
    }
}

/// Where the search must end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalSpec {
    pub i: usize,
    pub j: usize,
    /// `Some(h)`: only heading h (and those within `heading_slack` steps of it) counts as reached.
    pub heading: Option<usize>,
    /// With `heading`: how many 45° steps either side of it also count (the yaw tolerance).
    pub heading_slack: usize,
}

impl GoalSpec {
    /// The goal cell (i, j), in `heading` exactly when given.
    pub fn at(i: usize, j: usize, heading: Option<usize>) -> Self {
        GoalSpec {
            i,
            j,
            heading,
            heading_slack: 0,
        }
    }

    /// Whether heading h is accepted.
    #[inline]
    pub fn accepts(&self, h: usize) -> bool {
        self.heading.is_none_or(|gh| {
            let d = (h + HEADINGS - gh) % HEADINGS;
            d.min(HEADINGS - d) <= self.heading_slack
        })
    }
}

/// Search knobs.
#[derive(Debug, Clone)]
pub struct SearchParams {
    /// Weight of the social part of the objective.
    pub w: f64,
    /// h_s(s) = c_s(s) when c_s(s) > k_thresh, else 0. `None` disables the social heuristic.
    pub k_thresh: Option<f64>,
    pub max_expansions: u64,
    pub timeout: Duration,
    /// Stops the search (outcome `Cancelled`) when whoever waits for it has gone.
    pub cancel: Cancel,
    /// ε of the bounded-suboptimal search: the navigation heuristic is weighted by 1 + ε (see
    /// [`Bound`]), so that a path within (1 + ε) × the optimum is returned after far fewer
    /// expansions. 0: the optimal search.
    pub suboptimality: f64,
}

impl Default for SearchParams {
    fn default() -> Self {
        SearchParams {
            w: 0.0,
            k_thresh: None,
            max_expansions: DEFAULT_MAX_EXPANSIONS,
            timeout: Duration::from_millis(DEFAULT_TIMEOUT_MS),
            cancel: Cancel::new(),
            suboptimality: 0.0,
        }
    }
}

/// Default ε of a plan's search (`params.suboptimality`): a path at most 1 % dearer than the
/// optimum. On Nav2's warehouse the optimal search expands every state within a few turns'
/// cost of the best path (up to 250× the states of one that may be a fraction of a percent
/// dearer; docs/benchmarks.md); 1 % of a 50 m path is half a metre, 50 turns of the default
/// turn cost.
pub const DEFAULT_SUBOPTIMALITY: f64 = 0.01;

/// Why a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Reached,
    /// `max_expansions` or the timeout ran out first.
    Limit,
    /// Every reachable state was expanded without reaching the goal.
    Unreachable,
    /// The caller cancelled the search (its request timed out or went away).
    Cancelled,
}

/// What a search returns.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    pub outcome: Outcome,
    /// Lattice states from start to goal; empty unless reached.
    pub path: Vec<State>,
    /// Objective g at the goal: g_n + w·g_s.
    pub cost: f64,
    /// Accumulated navigation cost g_n (step lengths and turns).
    pub nav_cost: f64,
    /// Path length in metres: the step lengths alone.
    pub length: f64,
    /// Accumulated social cost g_s.
    pub social_cost: f64,
    pub expanded: u64,
    /// A lower bound on the optimal cost ([`Bound::lower_bound`]): `cost` at ε = 0 for an
    /// admissible objective; 0 unless reached.
    pub lower_bound: f64,
}

impl SearchResult {
    /// A search cut off by its limit before reaching the goal, after `expanded` expansions.
    pub fn cut_off(expanded: u64) -> SearchResult {
        SearchResult {
            outcome: Outcome::Limit,
            path: Vec::new(),
            cost: 0.0,
            nav_cost: 0.0,
            length: 0.0,
            social_cost: 0.0,
            expanded,
            lower_bound: 0.0,
        }
    }
}

const NO_PARENT: u32 = u32::MAX;

/// f's resolution in a heap key: 2⁻³² m (0.2 nm). Values that differ by less are the same f.
pub(crate) const F_SCALE: f64 = 4_294_967_296.0;

/// The heap key of an open node, ordered as one integer: f first, then the larger g (nodes
/// deeper along a path first), then the lower state id, so that ties break the same way on
/// every run. f is rounded to [`F_SCALE`]: with an exact heuristic, many states tie at the
/// same f, summed in different orders along g and h; unrounded, their last bits would order
/// them at random and the search would wander over the whole plateau of equally good states
/// instead of following the deepest. The rounding can cost a path at most 2⁻³² m.
#[inline]
pub(crate) fn key(f: f64, g: f64, s: u32) -> Reverse<u128> {
    let tie = u32::MAX - (g as f32).to_bits();
    let fq = (f * F_SCALE).round() as u64;
    Reverse(((fq as u128) << 64) | ((tie as u128) << 32) | s as u128)
}

/// One lattice state's search record; one cache line holds four. All zero bytes is an unseen
/// record (stamp 0 is no search's), so a context's records can come from zeroed pages.
#[derive(Debug, Clone, Copy, Default, bytemuck::Zeroable)]
#[repr(C)]
struct Slot {
    g: f64,
    parent: u32,
    /// 2·generation: seen in this search; 2·generation + 1: closed.
    stamp: u32,
}

/// Per-state records for one search at a time, reused across searches. A generation stamp marks
/// which records belong to the current search, so nothing is cleared between searches.
#[derive(Debug, Default)]
pub struct SearchContext {
    slots: Vec<Slot>,
    generation: u32,
    heap: BinaryHeap<Reverse<u128>>,
}

impl SearchContext {
    pub fn new() -> Self {
        Self::default()
    }

    /// Capacity in states.
    pub fn capacity(&self) -> usize {
        self.slots.len()
    }

    /// Bytes held: the per-state records (16 bytes per state, 8 states per cell) and the heap.
    pub fn bytes(&self) -> usize {
        self.slots.capacity() * std::mem::size_of::<Slot>()
            + self.heap.capacity() * std::mem::size_of::<Reverse<u128>>()
    }

    fn prepare(&mut self, states: usize) {
        if self.slots.len() < states {
            // zeroed pages from the allocator, not a resize that writes every record: only the
            // pages the search touches are ever written, so a large map's context costs what the
            // search visits, not the map (a 2048² map's records are 512 MB)
            self.slots = bytemuck::zeroed_vec(states);
            self.generation = 0;
        }
        // restart the stamps before they wrap
        if self.generation >= u32::MAX / 2 - 1 {
            self.slots.iter_mut().for_each(|s| s.stamp = 0);
            self.generation = 0;
        }
        self.generation += 1;
        self.heap.clear();
    }
}

/// A* from `start` to `goal` with the straight-line heuristic. With `social.is_zero()`, this is
/// plain A* on g_n + h_n.
///
/// ```
/// use hplsv::grid::{Geometry, Grid, Vec2};
/// use hplsv::lattice::{Lattice, State};
/// use hplsv::search::{GoalSpec, NoSocial, Outcome, SearchContext, SearchParams, astar};
///
/// // a free 10×10 map at 0.1 m, a wall across x = 5 but for its top cell
/// let geo = Geometry { width: 10, height: 10, resolution: 0.1, origin: Vec2::zeros() };
/// let blocked = (0..100).map(|k| k % 10 == 5 && k / 10 < 9).collect();
/// let grid = Grid::from_blocked(geo, blocked);
/// let lattice = Lattice::new(&grid, 0.01);
/// let start = State { i: 0, j: 0, h: 0 };
/// let r = astar(
///     &mut SearchContext::new(),
///     &lattice,
///     start,
///     GoalSpec::at(9, 0, None),
///     &mut NoSocial,
///     &SearchParams::default(),
/// );
/// assert_eq!(r.outcome, Outcome::Reached);
/// // round the wall through its gap: the path climbs to row 9 and comes back down
/// assert!(r.path.iter().any(|s| s.j == 9 && s.i == 5));
/// assert_eq!(r.path.last().map(|s| (s.i, s.j)), Some((9, 0)));
/// assert!(r.length > 0.9 * 2.0);
/// ```
pub fn astar<C: TransitionCost>(
    ctx: &mut SearchContext,
    lattice: &Lattice<'_>,
    start: State,
    goal: GoalSpec,
    social: &mut C,
    params: &SearchParams,
) -> SearchResult {
    let mut h = Euclidean {
        goal: (goal.i, goal.j),
        resolution: lattice.grid.geometry.resolution,
    };
    astar_with(ctx, lattice, start, goal, social, &mut h, params)
}

/// A* from `start` to `goal` with the navigation heuristic `heur` (consistent, so that every
/// state is expanded once). A state from which `heur` says the goal is out of reach is never
/// queued.
pub fn astar_with<C: TransitionCost, H: Heuristic>(
    ctx: &mut SearchContext,
    lattice: &Lattice<'_>,
    start: State,
    goal: GoalSpec,
    social: &mut C,
    heur: &mut H,
    params: &SearchParams,
) -> SearchResult {
    let geo = lattice.grid.geometry;
    let width = geo.width;
    let n_states = geo.cells() * HEADINGS;
    ctx.prepare(n_states);
    let seen = ctx.generation * 2;
    let closed = seen + 1;
    let use_social = !social.is_zero() && params.w > 0.0;
    let k_thresh = params.k_thresh.unwrap_or(f64::INFINITY);
    let mut bound = Bound::new(params.suboptimality);
    let slots = &mut ctx.slots[..n_states];
    let heap = &mut ctx.heap;

    let s0 = start.id(width);
    slots[s0] = Slot {
        g: 0.0,
        parent: NO_PARENT,
        stamp: seen,
    };
    let h0 = heur.h(start.i, start.j, start.h);
    let ended = {
        let mut space = LatticeSpace {
            slots: &mut *slots,
            seen,
            closed,
            width,
            height: geo.height,
            goal,
            social: &mut *social,
            heur: &mut *heur,
            use_social,
            w: params.w,
            k_thresh,
            blocked: lattice.grid.blocked(),
            cell_costs: lattice.grid.costs(),
            motion: lattice.motion,
            turn_cost: lattice.turn_cost,
            step_len: std::array::from_fn(|h| step_cells(h) * geo.resolution),
        };
        best_first(&mut space, heap, &mut bound, Some((s0 as u32, h0)), params)
    };
    let Ended {
        outcome,
        end,
        expanded,
        next,
    } = ended;
    let end = end.unwrap_or(NO_PARENT);

    let mut path = Vec::new();
    let (mut cost, mut nav_cost, mut length, mut social_cost) = (0.0, 0.0, 0.0, 0.0);
    let mut lower_bound = 0.0;
    if outcome == Outcome::Reached {
        let mut at = end;
        while at != NO_PARENT {
            path.push(State::from_id(at as usize, width));
            at = slots[at as usize].parent;
        }
        path.reverse();
        cost = slots[end as usize].g;
        let social_heuristic = use_social && k_thresh.is_finite();
        let slots = &*slots;
        lower_bound = bound.lower_bound(cost, social_heuristic, || {
            next.into_iter()
                .chain(heap.iter().map(|k| k.0))
                .map(|k| k as u32 as usize)
                .filter(|&sid| slots[sid].stamp == seen)
                .map(|sid| {
                    let s = State::from_id(sid, width);
                    slots[sid].g + heur.h(s.i, s.j, s.h)
                })
        });
        (nav_cost, length, social_cost) = sums(lattice, &path, social)
            .expect("consecutive path states differ by one allowed action");
    }
    SearchResult {
        outcome,
        path,
        cost,
        nav_cost,
        length,
        social_cost,
        expanded,
        lower_bound,
    }
}

/// The heading lattice as a search space: a record per (cell, heading) in the context's dense
/// slots, forward and backward moves and in-place turns, the combined cost of each.
struct LatticeSpace<'a, C, H> {
    slots: &'a mut [Slot],
    seen: u32,
    closed: u32,
    width: usize,
    height: usize,
    goal: GoalSpec,
    social: &'a mut C,
    heur: &'a mut H,
    use_social: bool,
    w: f64,
    k_thresh: f64,
    blocked: &'a [bool],
    cell_costs: &'a [u8],
    motion: crate::lattice::Motion,
    turn_cost: f64,
    step_len: [f64; HEADINGS],
}

impl<C: TransitionCost, H: Heuristic> Space for LatticeSpace<'_, C, H> {
    #[inline]
    fn is_closed(&self, id: u32) -> bool {
        self.slots[id as usize].stamp == self.closed
    }

    #[inline]
    fn close(&mut self, id: u32) {
        self.slots[id as usize].stamp = self.closed;
    }

    #[inline]
    fn is_goal(&self, id: u32) -> bool {
        let sid = id as usize;
        let cell = sid / HEADINGS;
        let (i, j) = (cell % self.width, cell / self.width);
        i == self.goal.i && j == self.goal.j && self.goal.accepts(sid % HEADINGS)
    }

    #[inline]
    fn stopped(&self) -> bool {
        self.social.stopped()
    }

    #[inline]
    fn expand<R: FnMut(Relaxed)>(&mut self, id: u32, mut relax: R) {
        let sid = id as usize;
        let (width, height) = (self.width, self.height);
        let cell = sid / HEADINGS;
        let h = sid % HEADINGS;
        let (i, j) = (cell % width, cell / width);
        let g = self.slots[sid].g;
        let (di, dj) = DIRS[h];
        let here = cell * HEADINGS;
        let motion = self.motion;
        let multiplier = motion.cost_travel_multiplier;
        // a macro rather than a closure, so the hot loop is one function for the optimiser
        macro_rules! offer {
            ($a:expr, $nid:expr, $nav:expr, $hn:expr) => {{
                let (a, nid, nav, hn): (Action, usize, f64, f64) = ($a, $nid, $nav, $hn);
                let ns = self.slots[nid];
                // a state the heuristic says cannot reach the goal is never queued
                if hn.is_finite() {
                    let (c, hs) = if self.use_social {
                        let c = self.social.cost(i, j, h, a.index()) as f64;
                        (c, if c > self.k_thresh { c } else { 0.0 })
                    } else {
                        (0.0, 0.0)
                    };
                    let ng = g + nav + self.w * c;
                    if ns.stamp == self.closed {
                        // not expanded again (the bound allows it); the optimum may pass here
                        if ng < ns.g {
                            relax(Relaxed::ClosedImproved { g: ng, h_n: hn });
                        }
                    } else if ns.stamp != self.seen || ng < ns.g {
                        self.slots[nid] = Slot {
                            g: ng,
                            parent: sid as u32,
                            stamp: self.seen,
                        };
                        relax(Relaxed::Open {
                            id: nid as u32,
                            g: ng,
                            h_n: hn,
                            w_h_s: self.w * hs,
                        });
                    }
                }
            }};
        }
        for (a, sign) in [(Action::Forward, 1), (Action::Backward, -1)] {
            if a == Action::Backward && !motion.allow_reverse {
                continue;
            }
            let ni = i.wrapping_add_signed((di * sign) as isize);
            let nj = j.wrapping_add_signed((dj * sign) as isize);
            // wrapping turns −1 into usize::MAX, so one comparison checks both ends
            if ni >= width || nj >= height || self.blocked[ni + nj * width] {
                continue;
            }
            // the same arithmetic, in the same order, as `Lattice::cost`
            let mut nav = self.step_len[h];
            if multiplier > 0.0 {
                nav *= 1.0 + multiplier * self.cell_costs[ni + nj * width] as f64 / MAX_NON_LETHAL;
            }
            if a == Action::Backward {
                nav *= motion.reverse_penalty;
            }
            let hn = self.heur.h(ni, nj, h);
            offer!(a, (ni + nj * width) * HEADINGS + h, nav, hn);
        }
        for (a, nh) in [
            (Action::TurnLeft, (h + 1) % HEADINGS),
            (Action::TurnRight, (h + HEADINGS - 1) % HEADINGS),
        ] {
            let hn = self.heur.h(i, j, nh);
            offer!(a, here + nh, self.turn_cost, hn);
        }
    }
}

/// A path's navigation cost, length in metres (the moves' own lengths) and summed
/// c_s, one action at a time; `None` when two states are not one allowed action apart or a
/// move enters a blocked cell. What a search reports of the path it found and what [`price`]
/// gives a path kept from an earlier plan, from one loop.
fn sums<C: TransitionCost>(
    lattice: &Lattice<'_>,
    path: &[State],
    social: &mut C,
) -> Option<(f64, f64, f64)> {
    let (mut nav_cost, mut length, mut social_cost) = (0.0, 0.0, 0.0);
    for win in path.windows(2) {
        let a = lattice.action_between(win[0], win[1])?;
        lattice.step(win[0], a)?;
        let nav = lattice.cost(win[0], a);
        nav_cost += nav;
        // metres: the move's own length, whatever its inflation or reverse factor
        if a.is_move() {
            length += crate::lattice::step_cells(win[0].h) * lattice.grid.geometry.resolution;
        }
        if !social.is_zero() {
            social_cost += social.cost(win[0].i, win[0].j, win[0].h, a.index()) as f64;
        }
    }
    Some((nav_cost, length, social_cost))
}

/// The cost the search would give the path `chain` on `lattice` with `social` at weight `w`:
/// g_n + w·g_s summed along it, so that a path kept from an earlier plan can be weighed against
/// a new one (`None` as for [`sums`]). The search's own g adds the same terms as it goes.
pub fn price<C: TransitionCost>(
    lattice: &Lattice<'_>,
    chain: &[State],
    social: &mut C,
    w: f64,
) -> Option<SearchResult> {
    let (nav_cost, length, social_cost) = sums(lattice, chain, social)?;
    let social_w = if social.is_zero() || w <= 0.0 { 0.0 } else { w };
    Some(SearchResult {
        outcome: Outcome::Reached,
        path: chain.to_vec(),
        cost: nav_cost + social_w * social_cost,
        nav_cost,
        length,
        social_cost,
        expanded: 0,
        lower_bound: 0.0,
    })
}

/// The number of actions, re-exported for providers that size tables by it.
pub const N_ACTIONS: usize = ACTIONS;

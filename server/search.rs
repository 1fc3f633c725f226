//! A* over the heading lattice, minimising f = g_n + h_n + w·(g_s + h_s), on dense per-state
//! arrays that are reused across searches (no hash map per node, no allocation per expansion).

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

use crate::lattice::{ACTIONS, Action, HEADINGS, Lattice, State, apply, step_cells};

/// Default cap on expansions: enough for a 1000×1000 map's whole lattice.
pub const DEFAULT_MAX_EXPANSIONS: u64 = 8_000_000;
/// Default wall-clock cap on one search.
pub const DEFAULT_TIMEOUT_MS: u64 = 5_000;

/// The social part of the objective, as seen by the search: the cost c_s of a transition and
/// the heuristic h_s of the state it leads to.
pub trait TransitionCost {
    /// c_s of taking action `a` in state (i, j, h).
    fn cost(&self, i: usize, j: usize, h: usize, a: usize) -> f32;
    /// Whether this provider adds anything at all; lets plain A* skip the social terms.
    fn is_zero(&self) -> bool {
        false
    }
}

/// No social cost: plain A*.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoSocial;

impl TransitionCost for NoSocial {
    #[inline]
    fn cost(&self, _: usize, _: usize, _: usize, _: usize) -> f32 {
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
    /// `Some(h)`: only heading h counts as reached.
    pub heading: Option<usize>,
}

impl GoalSpec {
    #[inline]
    fn reached(&self, s: State) -> bool {
        s.i == self.i && s.j == self.j && self.heading.is_none_or(|h| h == s.h)
    }
}

/// Search knobs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchParams {
    /// Weight of the social part of the objective.
    pub w: f64,
    /// h_s(s) = c_s(s) when c_s(s) > k_thresh, else 0. `None` disables the social heuristic.
    pub k_thresh: Option<f64>,
    pub max_expansions: u64,
    pub timeout: Duration,
}

impl Default for SearchParams {
    fn default() -> Self {
        SearchParams {
            w: 0.0,
            k_thresh: None,
            max_expansions: DEFAULT_MAX_EXPANSIONS,
            timeout: Duration::from_millis(DEFAULT_TIMEOUT_MS),
        }
    }
}

/// Why a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Reached,
    /// `max_expansions` or the timeout ran out first.
    Limit,
    /// Every reachable state was expanded without reaching the goal.
    Unreachable,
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
}

#[derive(Debug, Clone, Copy)]
struct Node {
    f: f64,
    g: f64,
    s: u32,
}

impl PartialEq for Node {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    /// Max-heap order: lowest f first; on ties the deeper node (larger g), then the lower state id.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.s.cmp(&self.s))
    }
}

const NO_PARENT: u32 = u32::MAX;

/// Per-state arrays for one search at a time, reused across searches. A generation stamp marks
/// which entries belong to the current search, so nothing is cleared between searches.
#[derive(Debug, Default)]
pub struct SearchContext {
    g: Vec<f64>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Node>,
}

impl SearchContext {
    pub fn new() -> Self {
        Self::default()
    }

    /// Capacity in states.
    pub fn capacity(&self) -> usize {
        self.g.len()
    }

    fn prepare(&mut self, states: usize) {
        if self.g.len() < states {
            self.g.resize(states, 0.0);
            self.parent.resize(states, NO_PARENT);
            self.stamp.resize(states, 0);
        }
        // stamps are 2·gen (seen) and 2·gen+1 (closed); restart before they wrap
        if self.generation >= u32::MAX / 2 - 1 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 0;
        }
        self.generation += 1;
        self.heap.clear();
    }
}

/// A* from `start` to `goal`. With `social.is_zero()`, this is plain A* on g_n + h_n.
pub fn astar<C: TransitionCost>(
    ctx: &mut SearchContext,
    lattice: &Lattice<'_>,
    start: State,
    goal: GoalSpec,
    social: &C,
    params: &SearchParams,
) -> SearchResult {
    let geo = lattice.grid.geometry;
    let (width, height) = (geo.width, geo.height);
    let n_states = geo.cells() * HEADINGS;
    ctx.prepare(n_states);
    let seen = ctx.generation * 2;
    let closed = seen + 1;
    let res = geo.resolution;
    let turn_cost = lattice.turn_cost;
    let use_social = !social.is_zero() && params.w > 0.0;
    let w = params.w;
    let k_thresh = params.k_thresh;
    let (gi, gj) = (goal.i as f64, goal.j as f64);
    // h_n in metres: Euclidean distance between cell centres
    let h_n = |i: usize, j: usize| -> f64 {
        let di = i as f64 - gi;
        let dj = j as f64 - gj;
        (di * di + dj * dj).sqrt() * res
    };
    let deadline = Instant::now() + params.timeout;

    let s0 = start.id(width);
    ctx.g[s0] = 0.0;
    ctx.parent[s0] = NO_PARENT;
    ctx.stamp[s0] = seen;
    ctx.heap.push(Node {
        f: h_n(start.i, start.j),
        g: 0.0,
        s: s0 as u32,
    });
    let mut expanded: u64 = 0;
    let mut outcome = Outcome::Unreachable;
    let mut end = NO_PARENT;

    while let Some(Node { g, s, .. }) = ctx.heap.pop() {
        let sid = s as usize;
        if ctx.stamp[sid] == closed || g > ctx.g[sid] {
            continue;
        }
        let st = State::from_id(sid, width);
        if goal.reached(st) {
            outcome = Outcome::Reached;
            end = s;
            break;
        }
        if expanded >= params.max_expansions
            || (expanded & 1023 == 0 && expanded > 0 && Instant::now() >= deadline)
        {
            outcome = Outcome::Limit;
            break;
        }
        ctx.stamp[sid] = closed;
        expanded += 1;
        for a in Action::ALL {
            let Some(n) = apply(st, a, width, height) else {
                continue;
            };
            let nid = n.id(width);
            if a.is_move() && lattice.grid.is_blocked(nid / HEADINGS) {
                continue;
            }
            let st_n = ctx.stamp[nid];
            if st_n == closed {
                continue;
            }
            let nav = if a.is_move() {
                step_cells(st.h) * res
            } else {
                turn_cost
            };
            let (c, hs) = if use_social {
                let c = social.cost(st.i, st.j, st.h, a.index()) as f64;
                let hs = match k_thresh {
                    Some(k) if c > k => c,
                    _ => 0.0,
                };
                (c, hs)
            } else {
                (0.0, 0.0)
            };
            let ng = g + nav + w * c;
            if st_n != seen || ng < ctx.g[nid] {
                ctx.g[nid] = ng;
                ctx.parent[nid] = s;
                ctx.stamp[nid] = seen;
                ctx.heap.push(Node {
                    f: ng + h_n(n.i, n.j) + w * hs,
                    g: ng,
                    s: nid as u32,
                });
            }
        }
    }

    let mut path = Vec::new();
    let (mut cost, mut nav_cost, mut length, mut social_cost) = (0.0, 0.0, 0.0, 0.0);
    if outcome == Outcome::Reached {
        let mut at = end;
        while at != NO_PARENT {
            path.push(State::from_id(at as usize, width));
            at = ctx.parent[at as usize];
        }
        path.reverse();
        cost = ctx.g[end as usize];
        for win in path.windows(2) {
            let a = lattice
                .action_between(win[0], win[1])
                .expect("consecutive path states differ by one action");
            nav_cost += lattice.cost(win[0], a);
            if a.is_move() {
                length += lattice.cost(win[0], a);
            }
            if !social.is_zero() {
                social_cost += social.cost(win[0].i, win[0].j, win[0].h, a.index()) as f64;
            }
        }
    }
    SearchResult {
        outcome,
        path,
        cost,
        nav_cost,
        length,
        social_cost,
        expanded,
    }
}

/// The number of actions, re-exported for providers that size tables by it.
pub const N_ACTIONS: usize = ACTIONS;

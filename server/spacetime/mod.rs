//! Space-time A*: the lattice search for scenes where people move. A search state is (cell,
//! heading, time slice); each state's arrival time follows from the actions that reach it (the
//! motion model's [`Clock`]), the robot may wait a slice where it stands, and the social cost
//! and the people in the way are those of the slice in which the robot arrives. From the last
//! slice on (the prediction horizon) time changes nothing, and the search is the lattice search.

use std::collections::HashMap;

use crate::heuristic::Heuristic;
use crate::lattice::{Action, Clock, Lattice, State, step_cells};
use crate::search::{
    Bound, Ended, GoalSpec, Heap, Outcome, SearchParams, SearchResult, best_first,
};

mod space;
use space::TimedSpace;

/// The social part of the objective when it depends on time: the cost of an action taken in
/// a slice, and where moving people stand in each slice.
pub trait TimedCost {
    /// c_s of action `a` from (i, j, h) for a robot that arrives where it leads in `slice`.
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize, slice: usize) -> f32;
    /// Whether a moving person takes cell (i, j) in `slice` (the robot cannot be there then).
    fn occupied(&self, i: usize, j: usize, slice: usize) -> bool;
    /// Whether waiting at (i, j) from `slice` can be the polite thing: someone walks near.
    /// Elsewhere a wait only delays, and the search does not try it (each wait tried is the
    /// state again one step later: allowed everywhere, they multiply the states searched by
    /// the number of steps).
    fn may_wait(&self, _i: usize, _j: usize, _slice: usize) -> bool {
        true
    }
    /// Whether the time of arrival at (i, j) in `slice` can change what happens next: someone
    /// walks near. Where it cannot, the search keeps one state per (cell, heading) whatever its
    /// time (the first, cheapest arrival), as the lattice search does; where it can, one per
    /// (cell, heading, slice).
    fn time_matters(&self, _i: usize, _j: usize, _slice: usize) -> bool {
        true
    }
    /// Whether the costs can no longer be had (see `TransitionCost::stopped`).
    fn stopped(&self) -> bool {
        false
    }
}

/// The time knobs of a space-time search.
#[derive(Debug, Clone)]
pub struct TimedParams {
    pub search: SearchParams,
    pub clock: Clock,
    /// Length of a slice, seconds; a wait lasts one slice.
    pub slice_s: f64,
    /// Number of slices (≥ 1): slice k holds for arrival times nearest k·slice_s, the last
    /// for every later time too.
    pub slices: usize,
    /// Whether the robot may stand still for a slice.
    pub allow_wait: bool,
}

impl TimedParams {
    /// The slice a time falls in.
    #[inline]
    pub fn slice_of(&self, t: f64) -> usize {
        crate::lattice::slice_of(t, self.slice_s, self.slices)
    }
}

/// What a space-time search returns: the path (a wait repeats a state), with each state's time
/// and slice.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedResult {
    pub result: SearchResult,
    /// Arrival time of each path state, seconds from the start.
    pub times: Vec<f64>,
    /// The slice of each path state.
    pub slices: Vec<usize>,
    /// How many waits the path makes.
    pub waits: usize,
}

impl TimedResult {
    /// A space-time search cut off by its limit, after `expanded` expansions.
    pub fn cut_off(expanded: u64) -> TimedResult {
        TimedResult {
            result: SearchResult::cut_off(expanded),
            times: Vec::new(),
            slices: Vec::new(),
            waits: 0,
        }
    }
}

/// One search node: a (state, slice) with the best g found for it.
#[derive(Debug, Clone, Copy)]
struct Node {
    g: f64,
    t: f64,
    nav: f64,
    length: f64,
    social: f64,
    parent: u32,
    sid: u32,
    slice: u32,
    closed: bool,
}

const NO_PARENT: u32 = u32::MAX;

/// What a wait and an in-place turn cost a space-time path, and how long a turn lasts.
struct Charges {
    wait_nav: f64,
    turn_s: f64,
    turn_nav: f64,
}

impl Charges {
    fn of(p: &TimedParams, motion: &crate::lattice::Motion, res: f64) -> Charges {
        let turn_s = p.clock.duration(Action::TurnLeft, 0, res);
        Charges {
            wait_nav: p.clock.speed * p.slice_s,
            turn_s,
            // time is charged at the metres it could have covered, a turn's as a wait's:
            // otherwise turning on the spot would be a wait at a hundredth of the price
            turn_nav: motion.turn_cost.max(p.clock.speed * turn_s),
        }
    }
}

/// The cost [`astar_timed`] would give the path `chain` from time 0 (consecutive states one
/// action apart, or equal: a wait of a slice), with its times and slices: g_n + w·g_s summed as
/// the search sums them, so that a path kept from an earlier plan can be weighed against a new
/// one. `None` when two states are not one allowed action apart, a move enters a blocked cell,
/// or a state is taken by a moving person when the robot would be there.
pub fn price_timed<C: TimedCost>(
    lattice: &Lattice<'_>,
    chain: &[State],
    costs: &mut C,
    p: &TimedParams,
) -> Option<TimedResult> {
    let res = lattice.grid.geometry.resolution;
    let motion = lattice.motion;
    let p = &TimedParams {
        slices: p.slices.max(1),
        ..p.clone()
    };
    let ch = Charges::of(p, &motion, res);
    let w = p.search.w;
    let first = chain.first()?;
    if costs.occupied(first.i, first.j, 0) {
        return None;
    }
    let (mut t, mut g, mut nav_sum, mut length, mut social) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut times, mut slices) = (vec![0.0], vec![0]);
    for win in chain.windows(2) {
        let (s, ns) = (win[0], win[1]);
        // (action for the social cost, nav cost, duration, metres)
        let (a, nav, dt, len) = if s == ns {
            (Action::TurnLeft, ch.wait_nav, p.slice_s, 0.0)
        } else {
            let a = lattice.action_between(s, ns)?;
            lattice.step(s, a)?;
            match a.is_move() {
                true => {
                    let len = step_cells(s.h) * res;
                    (a, lattice.cost(s, a), len / p.clock.speed, len)
                }
                false => (a, ch.turn_nav, ch.turn_s, 0.0),
            }
        };
        t += dt;
        let slice = p.slice_of(t);
        if costs.occupied(ns.i, ns.j, slice) {
            return None;
        }
        let c = match w > 0.0 {
            true => costs.cost(s.i, s.j, s.h, a.index(), slice) as f64,
            false => 0.0,
        };
        g += nav + w * c;
        nav_sum += nav;
        length += len;
        social += c;
        times.push(t);
        slices.push(slice);
    }
    Some(TimedResult {
        times,
        slices,
        waits: chain.windows(2).filter(|w| w[0] == w[1]).count(),
        result: SearchResult {
            outcome: Outcome::Reached,
            path: chain.to_vec(),
            cost: g,
            nav_cost: nav_sum,
            length,
            social_cost: social,
            expanded: 0,
            lower_bound: 0.0,
        },
    })
}

/// A* over (state, slice) from `start` at time 0 to `goal` at any time, minimising
/// g_n + w·g_s (+ h_n + w·h_s), where a wait costs what the robot would have covered in the
/// time (speed × slice), and so does a turn (at least its turn cost). `heur` is the time-free navigation heuristic: still a lower bound,
/// since time only adds cost.
pub fn astar_timed<C: TimedCost, H: Heuristic>(
    lattice: &Lattice<'_>,
    start: State,
    goal: GoalSpec,
    costs: &mut C,
    heur: &mut H,
    p: &TimedParams,
) -> TimedResult {
    let geo = lattice.grid.geometry;
    let width = geo.width;
    let res = geo.resolution;
    let motion = lattice.motion;
    let w = p.search.w;
    let use_social = w > 0.0;
    let k_thresh = p.search.k_thresh.unwrap_or(f64::INFINITY);
    let mut bound = Bound::new(p.search.suboptimality);
    let slices = p.slices.max(1);
    let p = &TimedParams {
        slices,
        ..p.clone()
    };
    let charges = Charges::of(p, &motion, res);
    let mut heap = Heap::new();
    let mut space = TimedSpace {
        nodes: Vec::new(),
        index: HashMap::with_hasher(foldhash::fast::FixedState::with_seed(0x7374)),
        // bucket `slices` is the time-free one of a state where time does not matter
        buckets: slices as u64 + 1,
        lattice,
        goal,
        costs: &mut *costs,
        heur: &mut *heur,
        p,
        charges,
        use_social,
        w,
        k_thresh,
    };
    let s0 = start.id(width);
    let h0 = space.heur.h(start.i, start.j, start.h);
    let start_record = if h0.is_finite() && !space.costs.occupied(start.i, start.j, 0) {
        space.nodes.push(Node {
            g: 0.0,
            t: 0.0,
            nav: 0.0,
            length: 0.0,
            social: 0.0,
            parent: NO_PARENT,
            sid: s0 as u32,
            slice: 0,
            closed: false,
        });
        space.index.insert(space.node_key(s0, 0), 0);
        Some((0, h0))
    } else {
        None
    };
    let Ended {
        outcome,
        end,
        expanded,
        next,
    } = best_first(&mut space, &mut heap, &mut bound, start_record, &p.search);
    let nodes = space.nodes;
    let end = end.unwrap_or(NO_PARENT);

    let mut chain = Vec::new();
    if outcome == Outcome::Reached {
        let mut at = end;
        while at != NO_PARENT {
            chain.push(at as usize);
            at = nodes[at as usize].parent;
        }
        chain.reverse();
    }
    let path: Vec<State> = chain
        .iter()
        .map(|&n| State::from_id(nodes[n].sid as usize, width))
        .collect();
    let waits = path.windows(2).filter(|w| w[0] == w[1]).count();
    let last = chain.last().map(|&n| nodes[n]);
    let lower_bound = last.map_or(0.0, |end| {
        bound.lower_bound(end.g, use_social && k_thresh.is_finite(), || {
            next.into_iter()
                .chain(heap.iter().map(|k| k.0))
                .map(|k| nodes[k as u32 as usize])
                .filter(|n| !n.closed)
                .map(|n| {
                    let s = State::from_id(n.sid as usize, width);
                    n.g + heur.h(s.i, s.j, s.h)
                })
                .collect::<Vec<_>>()
                .into_iter()
        })
    });
    TimedResult {
        times: chain.iter().map(|&n| nodes[n].t).collect(),
        slices: chain.iter().map(|&n| nodes[n].slice as usize).collect(),
        waits,
        result: SearchResult {
            outcome,
            path,
            cost: last.map_or(0.0, |n| n.g),
            nav_cost: last.map_or(0.0, |n| n.nav),
            length: last.map_or(0.0, |n| n.length),
            social_cost: last.map_or(0.0, |n| n.social),
            expanded,
            lower_bound,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Geometry, Grid, Vec2};
    use crate::heuristic::Euclidean;

    /// A corridor one cell wide, a person walking through one cell of it from `from` to `to`
    /// seconds; the social cost is 1 on entering the cell next to theirs while they are there.
    struct Crossing {
        cell: (usize, usize),
        from: usize,
        to: usize,
    }

    impl TimedCost for Crossing {
        fn cost(&mut self, i: usize, _: usize, h: usize, a: usize, slice: usize) -> f32 {
            let next = if a == 0 { i + 1 } else { i };
            let near = (self.from..=self.to).contains(&slice) && next + 1 == self.cell.0;
            if near && h == 0 { 1.0 } else { 0.0 }
        }
        fn occupied(&self, i: usize, j: usize, slice: usize) -> bool {
            (i, j) == self.cell && (self.from..=self.to).contains(&slice)
        }
    }

    fn corridor() -> Grid {
        let geo = Geometry {
            width: 12,
            height: 1,
            resolution: 0.1,
            origin: Vec2::zeros(),
        };
        Grid::from_blocked(geo, vec![false; 12])
    }

    fn params(allow_wait: bool) -> TimedParams {
        TimedParams {
            search: SearchParams {
                w: 10.0,
                ..Default::default()
            },
            clock: Clock {
                speed: 0.8,
                turn_rate: 1.5,
            },
            slice_s: 0.5,
            slices: 20,
            allow_wait,
        }
    }

    #[test]
    fn the_robot_waits_for_a_person_crossing_its_corridor_and_each_pose_has_its_time() {
        let grid = corridor();
        let lattice = Lattice::new(&grid, 0.01);
        // the person stands in cell 6 from 0 to 2 s (slices 0..=4)
        let mut costs = Crossing {
            cell: (6, 0),
            from: 0,
            to: 4,
        };
        let start = State { i: 0, j: 0, h: 0 };
        let goal = GoalSpec::at(11, 0, None);
        let mut h = Euclidean {
            goal: (11, 0),
            resolution: 0.1,
        };
        let r = astar_timed(&lattice, start, goal, &mut costs, &mut h, &params(true));
        assert_eq!(r.result.outcome, Outcome::Reached);
        assert!(r.waits > 0, "{r:?}");
        // nobody is ever where the person is while they are there
        for (s, &k) in r.result.path.iter().zip(&r.slices) {
            assert!(!costs.occupied(s.i, s.j, k));
        }
        // times rise, and the arrival is after the person left
        assert!(r.times.windows(2).all(|w| w[1] > w[0]));
        let cell6 = r.result.path.iter().position(|s| s.i == 6).unwrap();
        assert!(r.times[cell6] > 2.25, "{:?}", r.times);
        assert_eq!(r.times.len(), r.result.path.len());
        // without waits the robot can only pass the time turning on the spot, which costs more
        let no_wait = astar_timed(&lattice, start, goal, &mut costs, &mut h, &params(false));
        assert_eq!(no_wait.result.outcome, Outcome::Reached);
        assert_eq!(no_wait.waits, 0);
        assert!(no_wait.result.cost > r.result.cost, "{no_wait:?}");
    }

    #[test]
    fn with_nobody_moving_the_path_is_the_lattice_search_s() {
        let grid = corridor();
        let lattice = Lattice::new(&grid, 0.01);
        let mut costs = Crossing {
            cell: (0, 0),
            from: 100,
            to: 100,
        };
        let start = State { i: 0, j: 0, h: 4 };
        let goal = GoalSpec::at(11, 0, None);
        let mut h = Euclidean {
            goal: (11, 0),
            resolution: 0.1,
        };
        let r = astar_timed(&lattice, start, goal, &mut costs, &mut h, &params(true));
        let plain = crate::search::astar(
            &mut crate::search::SearchContext::new(),
            &lattice,
            start,
            goal,
            &mut crate::search::NoSocial,
            &SearchParams::default(),
        );
        assert_eq!(r.result.path, plain.path);
        assert_eq!(r.waits, 0);
        assert!((r.result.length - plain.length).abs() < 1e-9);
        // four turns of 0.524 s and eleven steps of 0.125 s
        let clock = params(true).clock;
        let want = clock.times(&plain.path, 0.1, 0.5);
        for (a, b) in r.times.iter().zip(&want) {
            assert!((a - b).abs() < 1e-9);
        }
    }
}

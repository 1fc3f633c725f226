//! Space-time as a search space for the one best-first loop (`crate::search::best_first`).

use std::collections::HashMap;

use super::{Charges, NO_PARENT, Node, TimedCost, TimedParams};
use crate::heuristic::Heuristic;
use crate::lattice::{Action, DIRS, HEADINGS, Lattice, MAX_NON_LETHAL, State, step_cells};
use crate::search::{GoalSpec, Relaxed, Space};

/// Space-time as a search space: a record per (state, slice) — or per state where time cannot
/// change what happens next — made as the search reaches it; moves, turns and waits, each
/// lasting what the clock says, priced for the slice the robot arrives in.
pub(super) struct TimedSpace<'a, 'l, C, H> {
    pub(super) nodes: Vec<Node>,
    pub(super) index: HashMap<u64, u32, foldhash::fast::FixedState>,
    pub(super) buckets: u64,
    pub(super) lattice: &'a Lattice<'l>,
    pub(super) goal: GoalSpec,
    pub(super) costs: &'a mut C,
    pub(super) heur: &'a mut H,
    pub(super) p: &'a TimedParams,
    pub(super) charges: Charges,
    pub(super) use_social: bool,
    pub(super) w: f64,
    pub(super) k_thresh: f64,
}

impl<C, H> TimedSpace<'_, '_, C, H> {
    #[inline]
    pub(super) fn node_key(&self, sid: usize, bucket: usize) -> u64 {
        (sid as u64) * self.buckets + bucket as u64
    }
}

impl<C: TimedCost, H: Heuristic> Space for TimedSpace<'_, '_, C, H> {
    fn is_closed(&self, id: u32) -> bool {
        self.nodes[id as usize].closed
    }

    fn close(&mut self, id: u32) {
        self.nodes[id as usize].closed = true;
    }

    fn is_goal(&self, id: u32) -> bool {
        let width = self.lattice.grid.geometry.width;
        let s = State::from_id(self.nodes[id as usize].sid as usize, width);
        s.i == self.goal.i && s.j == self.goal.j && self.goal.accepts(s.h)
    }

    fn stopped(&self) -> bool {
        self.costs.stopped()
    }

    fn expand<R: FnMut(Relaxed)>(&mut self, id: u32, mut relax: R) {
        let n = id as usize;
        let node = self.nodes[n];
        let geo = self.lattice.grid.geometry;
        let (width, height, res) = (geo.width, geo.height, geo.resolution);
        let motion = self.lattice.motion;
        let blocked = self.lattice.grid.blocked();
        let cell_costs = self.lattice.grid.costs();
        let p = self.p;
        let slices = p.slices;
        let Charges {
            wait_nav,
            turn_s,
            turn_nav,
        } = self.charges;
        let s = State::from_id(node.sid as usize, width);
        // (next state, action for its social cost, nav cost, duration, metres moved)
        let mut succ: [(State, Action, f64, f64, f64); 5] =
            [(s, Action::TurnLeft, 0.0, 0.0, 0.0); 5];
        let mut m = 0;
        let (di, dj) = DIRS[s.h];
        for (a, sign) in [(Action::Forward, 1isize), (Action::Backward, -1)] {
            if a == Action::Backward && !motion.allow_reverse {
                continue;
            }
            let ni = s.i.wrapping_add_signed(di as isize * sign);
            let nj = s.j.wrapping_add_signed(dj as isize * sign);
            if ni >= width || nj >= height || blocked[ni + nj * width] {
                continue;
            }
            let len = step_cells(s.h) * res;
            let mut nav = len;
            if motion.cost_travel_multiplier > 0.0 {
                nav *= 1.0
                    + motion.cost_travel_multiplier * cell_costs[ni + nj * width] as f64
                        / MAX_NON_LETHAL;
            }
            if a == Action::Backward {
                nav *= motion.reverse_penalty;
            }
            succ[m] = (
                State {
                    i: ni,
                    j: nj,
                    h: s.h,
                },
                a,
                nav,
                len / p.clock.speed,
                len,
            );
            m += 1;
        }
        for (a, nh) in [
            (Action::TurnLeft, (s.h + 1) % HEADINGS),
            (Action::TurnRight, (s.h + HEADINGS - 1) % HEADINGS),
        ] {
            succ[m] = (State { h: nh, ..s }, a, turn_nav, turn_s, 0.0);
            m += 1;
        }
        // a wait: only while time still matters (before the last slice)
        let can_wait = p.allow_wait
            && (node.slice as usize) < slices - 1
            && self.costs.may_wait(s.i, s.j, node.slice as usize);
        if can_wait {
            // its social cost is that of staying in the cell (an in-place turn's) a slice later
            succ[m] = (s, Action::TurnLeft, wait_nav, p.slice_s, 0.0);
            m += 1;
        }
        for (x, &(ns, a, nav, dt, len)) in succ[..m].iter().enumerate() {
            let is_wait = can_wait && x == m - 1;
            let t = node.t + dt;
            let slice = p.slice_of(t);
            if self.costs.occupied(ns.i, ns.j, slice) {
                continue;
            }
            let hn = self.heur.h(ns.i, ns.j, ns.h);
            if !hn.is_finite() {
                continue;
            }
            let c = if self.use_social {
                self.costs.cost(s.i, s.j, s.h, a.index(), slice) as f64
            } else {
                0.0
            };
            let hs = if c > self.k_thresh { c } else { 0.0 };
            let ng = node.g + nav + self.w * c;
            let nid = ns.id(width);
            let bucket = if self.costs.time_matters(ns.i, ns.j, slice) {
                slice
            } else {
                slices
            };
            let nk = self.node_key(nid, bucket);
            let at = match self.index.get(&nk) {
                Some(&e) => {
                    let e = e as usize;
                    if self.nodes[e].closed && ng < self.nodes[e].g {
                        // not expanded again: the optimum may pass here (see `Bound`)
                        relax(Relaxed::ClosedImproved { g: ng, h_n: hn });
                    }
                    if self.nodes[e].closed || self.nodes[e].g <= ng {
                        continue;
                    }
                    e
                }
                None => {
                    self.nodes.push(Node {
                        g: 0.0,
                        t: 0.0,
                        nav: 0.0,
                        length: 0.0,
                        social: 0.0,
                        parent: NO_PARENT,
                        sid: nid as u32,
                        slice: slice as u32,
                        closed: false,
                    });
                    let e = self.nodes.len() - 1;
                    self.index.insert(nk, e as u32);
                    e
                }
            };
            debug_assert!(!is_wait || ns == s);
            self.nodes[at] = Node {
                g: ng,
                t,
                nav: node.nav + nav,
                length: node.length + len,
                social: node.social + c,
                parent: n as u32,
                ..self.nodes[at]
            };
            relax(Relaxed::Open {
                id: at as u32,
                g: ng,
                h_n: hn,
                w_h_s: self.w * hs,
            });
        }
    }
}

//! The one best-first loop every search of the planner runs, as Smac's `AStarAlgorithm<NodeT>`
//! is Nav2's: the open list (with the best child kept out of the heap), the bounded-suboptimal
//! weighting, pathmax, the expansion limit, the deadline and the cancel. What a search is
//! *over* — its records, its motion model, the time dimension, the goal test — is a [`Space`]:
//! the lattice search (`astar_with`) and the space-time search (`crate::spacetime`) are two.

use dary_heap::QuaternaryHeap as BinaryHeap;
use std::cmp::Reverse;
use std::time::Instant;

use super::{Bound, F_SCALE, Outcome, SearchParams, key};

/// The open list: heap keys ordered as one integer (see [`key`]), the record id in the low bits.
pub type Heap = BinaryHeap<Reverse<u128>>;

/// What expanding a record found of one successor.
pub enum Relaxed {
    /// The successor's record now holds a better g (its parent set): open it with this f.
    Open {
        id: u32,
        g: f64,
        h_n: f64,
        /// w × its social heuristic h_s.
        w_h_s: f64,
    },
    /// An expanded record that this g would have improved: it is not expanded again, and the
    /// bound's lower bound takes it into account.
    ClosedImproved { g: f64, h_n: f64 },
}

/// A search space: its records by id, its goal test and its successors.
pub trait Space {
    /// Whether record `id` was expanded already (lazy deletion: an open list entry of a record
    /// expanded since is skipped).
    fn is_closed(&self, id: u32) -> bool;
    /// Marks record `id` expanded.
    fn close(&mut self, id: u32);
    /// Whether record `id` ends the search.
    fn is_goal(&self, id: u32) -> bool;
    /// Whether its costs can no longer be had (a learned table's error or cancel).
    fn stopped(&self) -> bool;
    /// Record `id`'s successors, each reported to `relax` (in a fixed order: the search is
    /// deterministic) after the space has updated its records.
    fn expand<R: FnMut(Relaxed)>(&mut self, id: u32, relax: R);
}

/// How the loop ended: why, the goal's record (`Reached`), the expansions, and the child kept
/// out of the heap (part of the open list for a lower bound).
pub struct Ended {
    pub outcome: Outcome,
    pub end: Option<u32>,
    pub expanded: u64,
    pub next: Option<u128>,
}

/// Best-first search from `start` (its record id and h_n; not queued when h_n is infinite) over
/// `space`, ordering by `bound`'s f with pathmax (a child's f is never below its parent's: with
/// a consistent heuristic this changes nothing; the social heuristic need not be consistent).
pub fn best_first<S: Space>(
    space: &mut S,
    heap: &mut Heap,
    bound: &mut Bound,
    start: Option<(u32, f64)>,
    params: &SearchParams,
) -> Ended {
    let deadline = Instant::now() + params.timeout;
    if let Some((s0, h0)) = start
        && h0.is_finite()
    {
        heap.push(key(bound.f(0.0, h0, 0.0), 0.0, s0));
    }
    let mut expanded: u64 = 0;
    let mut outcome = Outcome::Unreachable;
    let mut end = None;
    // the best child of the last expansion, kept out of the heap: when it is smaller than
    // everything in the heap (the usual case when a path runs straight on) it is the next state
    // expanded, and a push and a pop are saved. The states come out in exactly the order the
    // heap alone would give (keys are a total order), so paths and expansions are unchanged.
    let mut next: Option<u128> = None;
    loop {
        let k = match next.take() {
            Some(n) => match heap.peek_mut() {
                Some(mut top) if top.0 < n => std::mem::replace(&mut *top, Reverse(n)).0,
                _ => n,
            },
            None => match heap.pop() {
                Some(Reverse(k)) => k,
                None => break,
            },
        };
        let id = k as u32;
        // lazy deletion: a record is expanded once, with the best g known for it
        if space.is_closed(id) {
            continue;
        }
        if space.is_goal(id) {
            outcome = Outcome::Reached;
            end = Some(id);
            break;
        }
        if expanded >= params.max_expansions {
            outcome = Outcome::Limit;
            break;
        }
        // one clock read per 1024 expansions: about 0.1 ms of search between checks
        if expanded & 1023 == 0 && expanded > 0 {
            if params.cancel.is_cancelled() || space.stopped() {
                outcome = Outcome::Cancelled;
                break;
            }
            if Instant::now() >= deadline {
                outcome = Outcome::Limit;
                break;
            }
        }
        space.close(id);
        expanded += 1;
        let f_here = ((k >> 64) as u64) as f64 / F_SCALE;
        space.expand(id, |r| match r {
            Relaxed::Open { id, g, h_n, w_h_s } => {
                let Reverse(child) = key(bound.f(g, h_n, w_h_s).max(f_here), g, id);
                match next {
                    Some(n) if n <= child => heap.push(Reverse(child)),
                    Some(n) => {
                        heap.push(Reverse(n));
                        next = Some(child);
                    }
                    None => next = Some(child),
                }
            }
            Relaxed::ClosedImproved { g, h_n } => bound.improved_closed(g, h_n),
        });
    }
    Ended {
        outcome,
        end,
        expanded,
        next,
    }
}

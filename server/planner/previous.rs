//! Keeping the path a robot follows: what is left of a request's `previous_path` from its
//! start, priced as the new plan prices paths, and kept unless the new path is cheaper by
//! `params.switch_margin`, so that a robot replanning in a loop does not swap between paths
//! that differ only by noise in where people were seen.

use crate::grid::Geometry;
use crate::lattice::{HEADINGS, State, heading_of};
use crate::scene::Pose;
use crate::search::{GoalSpec, Outcome, SearchResult};

/// What is left of `path` for a robot at `start`: the start, turns in place (the shorter way)
/// to the heading the path has in the start's cell, then the rest of the path. `None` when the
/// start's cell is not on the path or the path does not end at the goal `spec` asks for.
/// `waits`: consecutive equal states are kept (a space-time path's waits); else merged.
pub(super) fn rest(
    path: &[Pose],
    geo: &Geometry,
    start: State,
    spec: &GoalSpec,
    waits: bool,
) -> Option<Vec<State>> {
    let mut states: Vec<State> = path
        .iter()
        .map(|p| {
            let (i, j) = geo.cell_at(p.x, p.y)?;
            Some(State {
                i,
                j,
                h: heading_of(p.yaw),
            })
        })
        .collect::<Option<_>>()?;
    if !waits {
        states.dedup();
    }
    // where the robot is on it: the start itself, else the first state in its cell (the path
    // turns there, or the robot's heading rounds to another of the eight)
    let k = states
        .iter()
        .position(|&s| s == start)
        .or_else(|| states.iter().position(|s| (s.i, s.j) == (start.i, start.j)))?;
    let mut out = vec![start];
    let mut h = start.h;
    while h != states[k].h {
        let left = (states[k].h + HEADINGS - h) % HEADINGS <= HEADINGS / 2;
        h = match left {
            true => (h + 1) % HEADINGS,
            false => (h + HEADINGS - 1) % HEADINGS,
        };
        out.push(State { h, ..start });
    }
    out.extend_from_slice(&states[k + 1..]);
    let end = *out.last()?;
    ((end.i, end.j) == (spec.i, spec.j) && spec.accepts(end.h)).then_some(out)
}

/// Whether to keep the previous path, priced at `old`, rather than switch to `new`: unless the
/// new one reached the goal at a cost below `(1 − margin)·old`.
pub(super) fn keeps(new: &SearchResult, old: f64, margin: f64) -> bool {
    new.outcome != Outcome::Reached || new.cost >= old * (1.0 - margin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Vec2;

    fn geo() -> Geometry {
        Geometry {
            width: 10,
            height: 10,
            resolution: 1.0,
            origin: Vec2::zeros(),
        }
    }

    fn pose(i: usize, j: usize, h: usize) -> Pose {
        Pose {
            x: i as f64 + 0.5,
            y: j as f64 + 0.5,
            yaw: crate::lattice::yaw_of(h),
        }
    }

    fn spec(i: usize, j: usize) -> GoalSpec {
        GoalSpec::at(i, j, None)
    }

    #[test]
    fn the_rest_starts_at_the_robot_and_turns_it_onto_the_path() {
        // east along row 0 from (0,0) to (4,0)
        let path: Vec<Pose> = (0..5).map(|i| pose(i, 0, 0)).collect();
        // on the path at (2,0) facing east: the rest is (2,0)…(4,0)
        let s = State { i: 2, j: 0, h: 0 };
        let r = rest(&path, &geo(), s, &spec(4, 0), false).unwrap();
        assert_eq!(r.len(), 3);
        assert_eq!(r[0], s);
        assert_eq!(*r.last().unwrap(), State { i: 4, j: 0, h: 0 });
        // facing north-west (h 3) there: three turns right first, the shorter way
        let s = State { i: 2, j: 0, h: 3 };
        let r = rest(&path, &geo(), s, &spec(4, 0), false).unwrap();
        let hs: Vec<usize> = r.iter().take(4).map(|s| s.h).collect();
        assert_eq!(hs, vec![3, 2, 1, 0]);
        // off the path, or a path to another goal: nothing to keep
        assert!(
            rest(
                &path,
                &geo(),
                State { i: 2, j: 1, h: 0 },
                &spec(4, 0),
                false
            )
            .is_none()
        );
        assert!(
            rest(
                &path,
                &geo(),
                State { i: 2, j: 0, h: 0 },
                &spec(5, 0),
                false
            )
            .is_none()
        );
    }

    #[test]
    fn a_new_path_replaces_the_kept_one_only_when_cheaper_by_the_margin() {
        let found = |cost: f64| SearchResult {
            outcome: Outcome::Reached,
            path: Vec::new(),
            cost,
            nav_cost: cost,
            length: cost,
            social_cost: 0.0,
            expanded: 1,
            lower_bound: cost,
        };
        assert!(keeps(&found(9.5), 10.0, 0.1));
        assert!(keeps(&found(9.0), 10.0, 0.1));
        assert!(!keeps(&found(8.9), 10.0, 0.1));
        // margin 0: the cheaper one
        assert!(!keeps(&found(9.99), 10.0, 0.0));
        // no new path: the old one, still free, is kept
        let none = SearchResult {
            outcome: Outcome::Unreachable,
            ..found(0.0)
        };
        assert!(keeps(&none, 10.0, 0.1));
    }
}

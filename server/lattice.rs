//! The motion model (shared by the planner, the trainer and the evaluator): an (i, j, h) pose
//! lattice with 8 headings and the paper's four actions.

use std::f64::consts::{FRAC_PI_4, PI};

use crate::grid::Grid;

/// Number of lattice headings; heading h points at h·45° from +x.
pub const HEADINGS: usize = 8;
/// Number of actions.
pub const ACTIONS: usize = 4;
/// Action names in the order used by models' `q_s` outputs.
pub const ACTION_NAMES: [&str; ACTIONS] = ["forward", "backward", "turn_left", "turn_right"];
/// Default cost of a 45° in-place turn, in metres of travel. Small, so that paths are
/// shortest first and among equally short paths the one with fewer turns wins.
pub const DEFAULT_TURN_COST: f64 = 0.01;

/// Cell step (di, dj) of each heading.
pub const DIRS: [(i32, i32); HEADINGS] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// The four actions of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Action {
    Forward = 0,
    Backward = 1,
    TurnLeft = 2,
    TurnRight = 3,
}

impl Action {
    pub const ALL: [Action; ACTIONS] = [
        Action::Forward,
        Action::Backward,
        Action::TurnLeft,
        Action::TurnRight,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        ACTION_NAMES[self as usize]
    }

    pub fn is_move(self) -> bool {
        matches!(self, Action::Forward | Action::Backward)
    }
}

/// A lattice state: cell (i, j) and heading h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct State {
    pub i: usize,
    pub j: usize,
    pub h: usize,
}

impl State {
    /// Dense index `(i + j·width)·8 + h`, used by every per-state array.
    #[inline]
    pub fn id(self, width: usize) -> usize {
        (self.i + self.j * width) * HEADINGS + self.h
    }

    #[inline]
    pub fn from_id(id: usize, width: usize) -> State {
        let cell = id / HEADINGS;
        State {
            i: cell % width,
            j: cell / width,
            h: id % HEADINGS,
        }
    }
}

/// The lattice heading nearest to a yaw.
pub fn heading_of(yaw: f64) -> usize {
    let k = (yaw / FRAC_PI_4).round() as i64;
    k.rem_euclid(HEADINGS as i64) as usize
}

/// The yaw of a lattice heading, in (−π, π].
pub fn yaw_of(h: usize) -> f64 {
    let y = h as f64 * FRAC_PI_4;
    if y > PI { y - 2.0 * PI } else { y }
}

/// Length in cells of a forward/backward step along heading h (1 or √2).
#[inline]
pub fn step_cells(h: usize) -> f64 {
    if h.is_multiple_of(2) {
        1.0
    } else {
        std::f64::consts::SQRT_2
    }
}

/// Where an action leads on a `width`×`height` lattice, ignoring obstacles; `None` off the map.
#[inline]
pub fn apply(s: State, a: Action, width: usize, height: usize) -> Option<State> {
    match a {
        Action::TurnLeft => Some(State {
            h: (s.h + 1) % HEADINGS,
            ..s
        }),
        Action::TurnRight => Some(State {
            h: (s.h + HEADINGS - 1) % HEADINGS,
            ..s
        }),
        Action::Forward | Action::Backward => {
            let (di, dj) = DIRS[s.h];
            let sign = if a == Action::Forward { 1 } else { -1 };
            let i = s.i as i64 + (di * sign) as i64;
            let j = s.j as i64 + (dj * sign) as i64;
            if i < 0 || j < 0 || i >= width as i64 || j >= height as i64 {
                None
            } else {
                Some(State {
                    i: i as usize,
                    j: j as usize,
                    h: s.h,
                })
            }
        }
    }
}

/// The navigation cost of an action from heading h: the step length in metres, or the turn cost.
#[inline]
pub fn action_cost(a: Action, h: usize, resolution: f64, turn_cost: f64) -> f64 {
    if a.is_move() {
        step_cells(h) * resolution
    } else {
        turn_cost
    }
}

/// The motion model on one grid: successors that stay on the map and out of blocked cells.
#[derive(Debug, Clone, Copy)]
pub struct Lattice<'g> {
    pub grid: &'g Grid,
    pub turn_cost: f64,
}

impl<'g> Lattice<'g> {
    pub fn new(grid: &'g Grid, turn_cost: f64) -> Self {
        Lattice { grid, turn_cost }
    }

    /// The state an action leads to, if it is on the map and not blocked.
    #[inline]
    pub fn step(&self, s: State, a: Action) -> Option<State> {
        let g = &self.grid.geometry;
        let n = apply(s, a, g.width, g.height)?;
        if a.is_move() && self.grid.is_blocked(g.index(n.i, n.j)) {
            None
        } else {
            Some(n)
        }
    }

    #[inline]
    pub fn cost(&self, s: State, a: Action) -> f64 {
        action_cost(a, s.h, self.grid.geometry.resolution, self.turn_cost)
    }

    /// The action that turns `from` into `to`, if they differ by exactly one action.
    pub fn action_between(&self, from: State, to: State) -> Option<Action> {
        let g = &self.grid.geometry;
        Action::ALL
            .into_iter()
            .find(|&a| apply(from, a, g.width, g.height) == Some(to))
    }
}

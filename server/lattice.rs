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
/// Default multiplier on a reverse move's cost for a plan (Smac's `reverse_penalty` is 2.0;
/// ours is higher since our lattice's in-place turns are nearly free, so a reverse move saves
/// only the turns of a U-turn and is taken where that is all that is gained).
pub const DEFAULT_REVERSE_PENALTY: f64 = 3.0;
/// Default weight of the inflation cost in a move's cost (Smac 2D's `cost_travel_multiplier`):
/// a move into a cell of Nav2 cost c costs its length × (1 + multiplier · c / 252).
pub const DEFAULT_COST_TRAVEL_MULTIPLIER: f64 = 2.0;
/// Nav2's highest non-lethal cost, the denominator of a normalised inflation cost.
pub const MAX_NON_LETHAL: f64 = 252.0;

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

/// How the robot may move and what each kind of move costs, beyond the step lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Cost of one 45° in-place turn, metres.
    pub turn_cost: f64,
    /// Multiplier (≥ 1) on a reverse move's cost.
    pub reverse_penalty: f64,
    /// Whether reverse moves exist at all.
    pub allow_reverse: bool,
    /// Weight of the entered cell's inflation cost (see [`DEFAULT_COST_TRAVEL_MULTIPLIER`]).
    pub cost_travel_multiplier: f64,
}

impl Motion {
    /// The paper's motion model: forward and backward alike, turns at `turn_cost`, no inflation
    /// cost. The trainer's environment and the plain lattice use it.
    pub fn plain(turn_cost: f64) -> Motion {
        Motion {
            turn_cost,
            reverse_penalty: 1.0,
            allow_reverse: true,
            cost_travel_multiplier: 0.0,
        }
    }

    /// The cost factor of moving into a cell of Nav2 cost `cell_cost` (0..=252).
    #[inline]
    pub fn cell_factor(&self, cell_cost: u8) -> f64 {
        1.0 + self.cost_travel_multiplier * cell_cost as f64 / MAX_NON_LETHAL
    }
}

/// The motion model on one grid: successors that stay on the map and out of blocked cells.
///
/// ```
/// use hplsv::grid::{Geometry, Grid, Vec2};
/// use hplsv::lattice::{Action, Lattice, State};
///
/// let geo = Geometry { width: 3, height: 3, resolution: 0.5, origin: Vec2::zeros() };
/// // the centre cell is blocked
/// let grid = Grid::from_blocked(geo, (0..9).map(|k| k == 4).collect());
/// let lattice = Lattice::new(&grid, 0.01);
/// let s = State { i: 0, j: 0, h: 0 }; // facing +x
/// // forward: one cell along +x, half a metre
/// assert_eq!(lattice.step(s, Action::Forward), Some(State { i: 1, j: 0, h: 0 }));
/// assert_eq!(lattice.cost(s, Action::Forward), 0.5);
/// // backward would leave the map; a turn stays in place for its turn cost
/// assert_eq!(lattice.step(s, Action::Backward), None);
/// assert_eq!(lattice.step(s, Action::TurnLeft), Some(State { i: 0, j: 0, h: 1 }));
/// assert_eq!(lattice.cost(s, Action::TurnLeft), 0.01);
/// // facing the diagonal (h = 1), forward would enter the blocked centre
/// assert_eq!(lattice.step(State { i: 0, j: 0, h: 1 }, Action::Forward), None);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Lattice<'g> {
    pub grid: &'g Grid,
    pub turn_cost: f64,
    pub motion: Motion,
}

impl<'g> Lattice<'g> {
    /// The paper's lattice ([`Motion::plain`]).
    pub fn new(grid: &'g Grid, turn_cost: f64) -> Self {
        Lattice::with_motion(grid, Motion::plain(turn_cost))
    }

    pub fn with_motion(grid: &'g Grid, motion: Motion) -> Self {
        Lattice {
            grid,
            turn_cost: motion.turn_cost,
            motion,
        }
    }

    /// The state an action leads to, if it is on the map, not blocked, and allowed.
    #[inline]
    pub fn step(&self, s: State, a: Action) -> Option<State> {
        if a == Action::Backward && !self.motion.allow_reverse {
            return None;
        }
        let g = &self.grid.geometry;
        let n = apply(s, a, g.width, g.height)?;
        if a.is_move() && self.grid.is_blocked(g.index(n.i, n.j)) {
            None
        } else {
            Some(n)
        }
    }

    /// The cost of action `a` in `s`: a move's length × the entered cell's inflation factor (×
    /// the reverse penalty backwards), or the turn cost.
    #[inline]
    pub fn cost(&self, s: State, a: Action) -> f64 {
        let base = action_cost(a, s.h, self.grid.geometry.resolution, self.turn_cost);
        if !a.is_move() {
            return base;
        }
        let g = &self.grid.geometry;
        let mut c = base;
        if self.motion.cost_travel_multiplier > 0.0
            && let Some(n) = apply(s, a, g.width, g.height)
        {
            c *= self.motion.cell_factor(self.grid.cost(g.index(n.i, n.j)));
        }
        if a == Action::Backward {
            c *= self.motion.reverse_penalty;
        }
        c
    }

    /// The action that turns `from` into `to`, if they differ by exactly one action.
    pub fn action_between(&self, from: State, to: State) -> Option<Action> {
        let g = &self.grid.geometry;
        Action::ALL
            .into_iter()
            .find(|&a| apply(from, a, g.width, g.height) == Some(to))
    }
}

/// Default robot speed a plan's times assume, m/s (a walking pace a little under people's).
pub const DEFAULT_ROBOT_SPEED: f64 = 0.8;
/// Default in-place turn rate, rad/s: a 45° turn in about half a second.
pub const DEFAULT_TURN_RATE: f64 = 1.5;

/// How long the robot's actions take: the motion model's clock, shared by the planner (each
/// pose's time, the space-time search) and the evaluator (where the robot is when).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Speed along a move, m/s.
    pub speed: f64,
    /// In-place turn rate, rad/s.
    pub turn_rate: f64,
}

impl Default for Clock {
    fn default() -> Self {
        Clock {
            speed: DEFAULT_ROBOT_SPEED,
            turn_rate: DEFAULT_TURN_RATE,
        }
    }
}

/// The slice of `slices` (each `slice_s` long) that time `t` falls in: slice k holds for the
/// times nearest k·slice_s, and the last for every later one. The space-time search and the
/// trainer's moving episodes read the people of the same slice at the same time.
#[inline]
pub fn slice_of(t: f64, slice_s: f64, slices: usize) -> usize {
    ((t / slice_s).round() as usize).min(slices.max(1) - 1)
}

impl Clock {
    /// Seconds action `a` takes from heading `h` on cells of `resolution` metres.
    #[inline]
    pub fn duration(&self, a: Action, h: usize, resolution: f64) -> f64 {
        if a.is_move() {
            step_cells(h) * resolution / self.speed
        } else {
            FRAC_PI_4 / self.turn_rate
        }
    }

    /// The time of each state of a path of single actions (consecutive states equal: a wait of
    /// `wait_s`), from 0 at the first.
    pub fn times(&self, path: &[State], resolution: f64, wait_s: f64) -> Vec<f64> {
        let mut t = 0.0;
        let mut out = Vec::with_capacity(path.len());
        for (k, s) in path.iter().enumerate() {
            if k > 0 {
                let p = path[k - 1];
                t += if p == *s {
                    wait_s
                } else if p.i == s.i && p.j == s.j {
                    FRAC_PI_4 / self.turn_rate
                } else {
                    step_cells(p.h) * resolution / self.speed
                };
            }
            out.push(t);
        }
        out
    }
}

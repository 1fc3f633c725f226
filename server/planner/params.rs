//! The ranges of a plan's numeric knobs, stated once: `check` refuses a value outside its
//! range with a 422 naming `params.<field>`, and the OpenAPI schema of `PlanParams` gives the
//! same range (`crate::range::document`).

use crate::range::{self, Range};
use crate::scene::SceneError;

/// The most `params.reuse_within_m` may allow: half a metre is already a person in another
/// place.
pub const MAX_REUSE_WITHIN_M: f64 = 0.5;

/// `params.switch_margin` by default: a new path must be 30 % cheaper than the rest of the one
/// being followed (what a replanning robot's plans swap on otherwise is noise in the people's
/// positions and their predicted paths). Chosen over 0.1 and 0.2 on the recordings' dev halves
/// in the closed loop: the fewest switches, with intrusions and time to the goal within the
/// rule's bounds; on the test halves it switches less and arrives later (docs/results.md).
pub const DEFAULT_SWITCH_MARGIN: f64 = 0.3;

/// Most poses a request's `previous_path` may have: a path across a 2048² map is a few
/// thousand.
pub const MAX_PREVIOUS_POSES: usize = 200_000;

/// Every bounded number of `params`, with its range.
pub const BOUNDS: &[(&str, Range)] = &[
    ("w", Range::closed(0.0, 1.0e6)),
    ("k_thresh", Range::closed(0.0, 1.0)),
    ("k_s", Range::above(0.0, 1000.0)),
    // below 1: a floor of 1 would price nothing, which `planner: "astar"` says more plainly
    ("c_floor", Range::closed(0.0, 0.9)),
    // 0: the map's own resolution; above 2 m a cell is wider than any norm's zone
    ("social_resolution", Range::closed(0.0, 2.0)),
    ("turn_cost", Range::closed(0.0, 100.0)),
    ("person_radius", Range::closed(0.0, 10.0)),
    ("robot_radius", Range::closed(0.0, 5.0)),
    ("inflation_radius", Range::closed(0.0, 10.0)),
    ("cost_scaling_factor", Range::closed(0.0, 100.0)),
    ("cost_travel_multiplier", Range::closed(0.0, 100.0)),
    ("reverse_penalty", Range::closed(1.0, 100.0)),
    ("goal_tolerance", Range::closed(0.0, 10.0)),
    ("yaw_tolerance", Range::closed(0.0, 3.15)),
    ("proxemic_amplitude", Range::above(0.0, 1.0)),
    ("proxemic_covariance", Range::above(0.0, 100.0)),
    ("proxemic_cutoff", Range::above(0.0, 1.0)),
    ("proxemic_factor", Range::closed(0.0, 100.0)),
    ("reuse_within_m", Range::closed(0.0, MAX_REUSE_WITHIN_M)),
    ("switch_margin", Range::closed(0.0, 1.0)),
    // floors that keep every time finite (Schemathesis sent 5e-324 rad/s: times of infinity)
    ("robot_speed", Range::closed(0.01, 10.0)),
    ("turn_rate", Range::closed(0.01, 100.0)),
    ("prediction_horizon_s", Range::closed(0.0, 30.0)),
    ("time_step_s", Range::closed(0.05, 5.0)),
    // beyond 1 the path may cost twice the optimum: a robot would rather wait for a better one
    ("suboptimality", Range::closed(0.0, 1.0)),
];

/// Most time steps a space-time plan may predict (horizon / step): each is one pricing of the
/// scene.
pub const MAX_TIME_STEPS: usize = 120;

/// `params.<field>` when it is in its range (or absent); else a 422 naming it.
pub(super) fn check(field: &str, v: Option<f64>) -> Result<Option<f64>, SceneError> {
    range::of(BOUNDS, field).check(&format!("params.{field}"), v)
}

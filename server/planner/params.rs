//! Bounds of a plan beyond its knobs' ranges (those are declared with the knobs, in
//! `super::knobs`): how far a reused table's people may have moved, the previous path's
//! length, the time steps of a space-time plan; and the switch margin's default, with why.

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

/// Most time steps a space-time plan may predict (horizon / step): each is one pricing of the
/// scene.
pub const MAX_TIME_STEPS: usize = 120;

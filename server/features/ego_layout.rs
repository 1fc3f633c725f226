//! The `people-ego` rows' layouts, one per version: their slots, blocks and sizes.

use super::FeatureLayout;
use crate::lattice::ACTIONS;

/// Layout name, in model cards.
pub const NAME: &str = "people-ego";
/// Person slots for the people nearest the goal, in that order.
pub const GOAL_SLOTS: usize = 5;
/// Person slots for the people nearest the agent among the others, nearest first: a queue
/// longer than `GOAL_SLOTS` is still seen where the agent meets it.
pub const AGENT_SLOTS: usize = 3;
/// All person slots.
pub const SLOTS: usize = GOAL_SLOTS + AGENT_SLOTS;
/// Values before the slots (see [`PeopleEgo::write`]): the goal block, then the nearest block.
pub const HEAD: usize = GOAL_BLOCK + NEAREST_BLOCK;
/// The goal block: the agent, the goal and the goal frame.
pub const GOAL_BLOCK: usize = 16;
/// The nearest block: for the agent and each landing point, the nearest segment
/// person–predecessor over everybody (its distance, gap and rank) and the nearest person's
/// distance. The nearest of several segments is a minimum a small network can only approximate,
/// and whether a move enters the space between people turns on it to the centimetre.
pub const NEAREST_BLOCK: usize = 12;
/// Values per person slot (see [`write`]).
pub const PER_SLOT: usize = 14;
/// Distances to people and segments are clipped here (metres): a model needs them near people,
/// and raw tens of metres on a large map only make its inputs larger than anything it saw.
pub const CLIP_M: f64 = 8.0;
/// Distances from the agent and its landing points to segments between people are clipped
/// here (metres): where a move lands relative to the space between people matters to the
/// centimetre up close, and not at all a few metres away, so these are stretched for training
/// and a far value would swamp them.
pub const NEAR_M: f64 = 2.0;
/// The goal-frame coordinates of the agent and its landing points are clamped to ±this (metres),
/// for the same reason.
pub const FRAME_M: f64 = 3.0;

/// Two distances within this (metres) are a tie, broken by the order of the people (nearer the
/// goal first). Ties are common — a point nearest a person is as near every segment that ends
/// at them — and without a tolerance the last bits of rounding would pick between them, so the
/// features of a rotated scene would not be those of the scene.
pub(super) const TIE_M: f64 = 1e-9;

/// The layout this module writes.
pub const LAYOUT: FeatureLayout = FeatureLayout {
    name: NAME,
    version: 1,
    dim: HEAD + SLOTS * PER_SLOT,
    slots: SLOTS,
    outputs: ACTIONS,
};

/// v2 values per person slot, after the whole v1 row (see [`PeopleEgo::write_v2`]).
pub const PER_SLOT_V2: usize = 9;

/// `people-ego` v2: v1, then each slot's velocity and where the agent stands in that person's
/// own frame. For people walking by and talking groups: both norms lie ahead of a person (their
/// path, the o-space they face), and "ahead of whom" is a rotation by each person's heading that
/// a small network only approximates from the ego-frame positions and facings.
pub const LAYOUT_V2: FeatureLayout = FeatureLayout {
    name: NAME,
    version: 2,
    dim: HEAD + SLOTS * PER_SLOT + SLOTS * PER_SLOT_V2,
    slots: SLOTS,
    outputs: ACTIONS,
};

/// v3's motion block after the v2 row (see [`PeopleEgo::write_v3`]).
pub const MOTION_BLOCK: usize = 9;

/// `people-ego` v3: v2, then a motion block — for the agent and its landing points, the walker
/// whose forward ray (where they head, unbounded) passes nearest: that distance, how many
/// seconds ahead of the walker the point lies, and the walker's speed. Generic kinematics (a
/// velocity obstacle's terms), no horizon or width of any zone; like v1's nearest block, it
/// gives a small network the minimum over people it cannot build itself.
pub const LAYOUT_V3: FeatureLayout = FeatureLayout {
    name: NAME,
    version: 3,
    dim: HEAD + SLOTS * PER_SLOT + SLOTS * PER_SLOT_V2 + MOTION_BLOCK,
    slots: SLOTS,
    outputs: ACTIONS,
};

/// `people-ego` v4: v3's blocks, read without any walking threshold. v3 decides who walks with
/// [`crate::scene::WALKING_MIN_SPEED`], the very threshold the walkers' zone and the other norms'
/// membership use, so a v3 model knows the oracle's rule to the centimetre per second. v4's
/// person frames follow each person's facing, and its motion block measures every person's swept
/// path — the segment from where they are to where they will be in [`AHEAD_S`] — so a standing
/// person's is a point and every value is continuous in the velocity.
pub const LAYOUT_V4: FeatureLayout = FeatureLayout {
    name: NAME,
    version: 4,
    dim: LAYOUT_V3.dim,
    slots: SLOTS,
    outputs: ACTIONS,
};

//! The `people-cell` row: one row per *cell* rather than per (cell, heading), whose network gives
//! the Q-values of all 8 headings × 4 actions at once — v4's blocks, measured at the cell and its
//! 8 neighbouring cell centres, written in a frame that does not turn with the agent.
//!
//! A state row (`people_ego`) is written in the agent's heading frame, so a cell costs 8 rows
//! and 8 inferences; most of each row (the people, the goal, the nearest segments) is the same
//! for every heading, only rotated. A cell row writes it once. The frame is the scene's goal
//! frame snapped to a quarter turn: its x axis is the world axis (±x, ±y) nearest to
//! unit(p1 − goal), p1 the person nearest the goal. A quarter turn maps the lattice onto itself
//! (heading h to h + 2), so a scene turned by one gives the same rows with the outputs' headings
//! shifted: output block j is the heading `(j + 2k) mod 8` of the world for a frame turned k
//! quarters ([`PeopleEgo::quarter`], [`world_heading`]). Nothing here reads a zone, a threshold
//! or a norm's parameters, as for every `people-ego` version.

use super::people_ego::{POSE, PointView, Version, landing, rank_feature};
use super::{FeatureLayout, PeopleEgo, SLOTS};
use crate::grid::Vec2;
use crate::lattice::{ACTIONS, HEADINGS};

/// Layout name, in model cards.
pub const CELL_NAME: &str = "people-cell";
/// Values before the points: `[r, goal x, goal y (frame, from the cell), the goal frame's axis
/// u in the frame (x, y), 0.1 × the number of people]`.
pub const CELL_HEAD: usize = 6;
/// Points a cell row measures: the cell's centre, then the 8 neighbouring centres in the order
/// of the frame's headings.
pub const POINTS: usize = 1 + HEADINGS;
/// Values per point: its goal-frame (u, v), its distance to the goal, v1's nearest block
/// (segment distance, gap, rank, nearest person) and v4's motion block (swept-path distance,
/// seconds, speed).
pub const PER_POINT: usize = 10;
/// Values per person slot that do not depend on the point: `[present, x, y, d, facing x, y,
/// cos(facing, to predecessor), gap, predecessor x, y, 0.1 × rank, vx, vy, speed]`.
pub const PER_SLOT_CELL: usize = 14;
/// Values per person slot and point: the distance to that person's segment to their
/// predecessor and the point in the person's own frame (x along their facing).
pub const PER_SLOT_POINT: usize = 3;
/// Values per slot in all.
pub const SLOT_BLOCK: usize = PER_SLOT_CELL + POINTS * PER_SLOT_POINT;

/// The layout this module writes.
pub const LAYOUT_CELL: FeatureLayout = FeatureLayout {
    name: CELL_NAME,
    version: 1,
    dim: CELL_HEAD + POINTS * PER_POINT + SLOTS * SLOT_BLOCK,
    slots: SLOTS,
    outputs: HEADINGS * ACTIONS,
};

/// The world heading of a cell row's output block `j` in a frame turned `quarter` quarters.
#[inline]
pub fn world_heading(j: usize, quarter: usize) -> usize {
    (j + 2 * quarter) % HEADINGS
}

/// The output block of world heading `h` in a frame turned `quarter` quarters.
#[inline]
pub fn frame_heading(h: usize, quarter: usize) -> usize {
    (h + HEADINGS - 2 * (quarter % 4)) % HEADINGS
}

/// A world vector in the frame turned `quarter` quarters (exact: a quarter turn only swaps and
/// negates, so a turned scene's rows are bit-identical).
#[inline]
fn to_frame(w: Vec2, quarter: usize) -> Vec2 {
    match quarter % 4 {
        0 => w,
        1 => Vec2::new(w.y, -w.x),
        2 => Vec2::new(-w.x, -w.y),
        _ => Vec2::new(-w.y, w.x),
    }
}

impl PeopleEgo {
    /// How many quarter turns (0–3) the cell rows' frame is turned from the world's: the
    /// quarter nearest the direction from the goal to the person nearest it (0 with nobody).
    pub fn quarter(&self) -> usize {
        if self.seen.is_empty() {
            return 0;
        }
        let a = self.u.y.atan2(self.u.x);
        ((a / std::f64::consts::FRAC_PI_2).round() as i64).rem_euclid(4) as usize
    }

    /// Writes the cell row of the cell centred at `pos` on a map of `resolution` into `out`
    /// (`out.len() == LAYOUT_CELL.dim`): the head, then per point (the cell, then the
    /// neighbouring centre of each frame heading j = 0..8, the world heading
    /// [`world_heading`]`(j, quarter)`) `[u, v, goal distance, nearest segment distance, its gap,
    /// 0.1 × its rank, nearest person, swept-path distance, seconds, speed]`, then per slot (the
    /// slots of v1 to v4 for an agent at `pos`) `[present, x, y, d, facing x, y, cos(facing, to
    /// predecessor), gap, predecessor x, y, 0.1 × rank, vx, vy, speed]` followed by, per point,
    /// `[segment distance, x, y in the person's frame]`. Positions and vectors are in the frame,
    /// from the cell's centre; clips are v4's. Absent slots are all zero; with nobody there only
    /// the head's first three values and the points' goal distances are non-zero.
    pub fn write_cell_row(&self, pos: Vec2, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT_CELL.dim);
        out.fill(0.0);
        let quarter = self.quarter();
        let frame = |w: Vec2| to_frame(w, quarter);
        let slots = self.slots_at(pos);
        let views: [PointView; POINTS] = std::array::from_fn(|p| {
            let q = if p == 0 {
                pos
            } else {
                landing(pos, world_heading(p - 1, quarter), resolution)
            };
            self.view(q, &slots, Version::V4)
        });
        let g = frame(self.goal - pos);
        out[0] = resolution as f32;
        out[1] = g.x as f32;
        out[2] = g.y as f32;
        if self.has_people() {
            let u = frame(self.u);
            out[3] = u.x as f32;
            out[4] = u.y as f32;
        }
        out[5] = 0.1 * self.seen.len() as f32;
        for (p, v) in views.iter().enumerate() {
            let o = CELL_HEAD + p * PER_POINT;
            out[o] = v.frame[0];
            out[o + 1] = v.frame[1];
            out[o + 2] = v.goal_dist;
            out[o + 3..o + 7].copy_from_slice(&v.nearest);
            out[o + 7..o + 10].copy_from_slice(&v.motion);
        }
        let slots_at = CELL_HEAD + POINTS * PER_POINT;
        for (slot, k) in slots.iter().enumerate() {
            let Some(s) = k.map(|k| &self.seen[k]) else {
                continue;
            };
            let o = slots_at + slot * SLOT_BLOCK;
            s.write_pose(pos, &frame, &mut out[o..o + POSE]);
            let vel = frame(s.vel);
            out[o + 10] = rank_feature(s.rank);
            out[o + 11] = vel.x as f32;
            out[o + 12] = vel.y as f32;
            out[o + 13] = s.speed as f32;
            for (p, v) in views.iter().enumerate() {
                let q = o + PER_SLOT_CELL + p * PER_SLOT_POINT;
                out[q] = v.slot_near[slot];
                out[q + 1] = v.person_frame[slot][0];
                out[q + 2] = v.person_frame[slot][1];
            }
        }
    }
}

/// The training scale of the cell layout, the same kinds of values scaled as v4's are: far
/// positions × 0.25; the points' goal-frame coordinates × 3, their segment and swept-path
/// distances × 6 (centimetres decide a move there); gaps × 0.5; person-frame positions × 0.5;
/// seconds × 0.5.
pub fn feature_scale_cell() -> Vec<f32> {
    let mut s = vec![1.0f32; LAYOUT_CELL.dim];
    s[1] = 0.25;
    s[2] = 0.25;
    for p in 0..POINTS {
        let o = CELL_HEAD + p * PER_POINT;
        s[o] = 3.0;
        s[o + 1] = 3.0;
        s[o + 2] = 0.25;
        s[o + 3] = 6.0;
        s[o + 4] = 0.5;
        s[o + 7] = 6.0;
        s[o + 8] = 0.5;
    }
    let slots_at = CELL_HEAD + POINTS * PER_POINT;
    for slot in 0..SLOTS {
        let o = slots_at + slot * SLOT_BLOCK;
        for k in [1, 2, 3, 7, 8, 9] {
            s[o + k] = 0.25;
        }
        for p in 0..POINTS {
            let q = o + PER_SLOT_CELL + p * PER_SLOT_POINT;
            s[q] = 6.0;
            s[q + 1] = 0.5;
            s[q + 2] = 0.5;
        }
    }
    s
}

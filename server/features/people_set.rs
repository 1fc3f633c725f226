//! The `people-set` row: v4's head (the agent, the goal, the nearest and motion blocks), then one
//! block per person for up to [`SET_PEOPLE`] people nearest the agent, each written as v4 writes
//! a slot. A set encoder ([`crate::nn::SetShape`]) reads every block alike and pools them, so
//! the people have no slots to fill: who stands nearest the goal is one more person's block
//! (their rank, their predecessor), not a reserved place a bystander can take.
//!
//! Which people fill the blocks is the only ordering, by distance from the agent (ties by rank),
//! and their order in the row does not change what a set network computes; nothing here reads a
//! zone, a threshold or a norm's parameters, as for every `people-ego` version.

use super::ego_scale::feature_scale_v4;
use super::people_ego::{
    GOAL_BLOCK, HEAD, LAYOUT, LAYOUT_V2, LAYOUT_V4, MOTION_BLOCK, NEAREST_BLOCK, PER_SLOT,
    PER_SLOT_V2, PointView, SLOTS, Version, landing,
};
use super::{FeatureLayout, PeopleEgo};
use crate::grid::Vec2;
use crate::lattice::{ACTIONS, HEADINGS, heading_of, yaw_of};

/// Layout name, in model cards.
pub const SET_NAME: &str = "people-set";
/// Values before the people: v4's goal and nearest blocks, then its motion block.
pub const SET_HEAD: usize = HEAD + MOTION_BLOCK;
/// Values per person: a v4 slot's (its v1 part, then its v2 part).
pub const PER_PERSON: usize = PER_SLOT + PER_SLOT_V2;
/// People a row holds, nearest the agent first. Beyond 8 m every distance is clipped
/// ([`super::CLIP_M`]), and a crowd's sixteen nearest are what the agent's next moves meet.
pub const SET_PEOPLE: usize = 16;

/// The layout this module writes.
pub const LAYOUT_SET: FeatureLayout = FeatureLayout {
    name: SET_NAME,
    version: 1,
    dim: SET_HEAD + SET_PEOPLE * PER_PERSON,
    slots: SET_PEOPLE,
    outputs: ACTIONS,
};

const _: () = assert!(GOAL_BLOCK + NEAREST_BLOCK == HEAD);

impl PeopleEgo {
    /// Writes the `people-set` row of an agent at `pos` facing `yaw` (a lattice heading) on a
    /// map of `resolution` (`out.len() == LAYOUT_SET.dim`): v4's head `[0, HEAD)` and motion
    /// block (the v4 row's values, so the same formulas), then per person, nearest the agent
    /// first, v4's slot values `[present, x, y, d, facing x, y, cos(facing, to predecessor),
    /// gap, predecessor x, y, segment distance from the agent, the forward and the backward
    /// landing point, 0.1 × rank, vx, vy, speed, the three points in the person's own frame]`;
    /// blocks past the last person all zero.
    pub fn write_set(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT_SET.dim);
        let h = heading_of(yaw);
        let back = (h + HEADINGS / 2) % HEADINGS;
        let points = [
            pos,
            landing(pos, h, resolution),
            landing(pos, back, resolution),
        ];
        let cell = SetCell::measure(self, points.to_vec());
        self.assemble_set(&cell, [0, 1, 2], pos, yaw, resolution, out);
    }

    /// The 8 headings' `people-set` rows of an agent at `pos` (heading h's at `out[h·D..]`):
    /// the rows of 8 [`PeopleEgo::write_set`] calls, bit for bit, but the people nearest the
    /// cell are found once and each of its 9 points (the centre and the 8 neighbouring
    /// centres, each one heading's forward and the opposite's backward landing point) is
    /// measured once rather than in three rows.
    pub fn write_set_cell(&self, pos: Vec2, resolution: f64, out: &mut [f32]) {
        let d = LAYOUT_SET.dim;
        debug_assert_eq!(out.len(), HEADINGS * d);
        let mut points = vec![pos];
        points.extend((0..HEADINGS).map(|h| landing(pos, h, resolution)));
        let cell = SetCell::measure(self, points);
        for (h, row) in out.chunks_exact_mut(d).enumerate() {
            let back = (h + HEADINGS / 2) % HEADINGS;
            self.assemble_set(&cell, [0, 1 + h, 1 + back], pos, yaw_of(h), resolution, row);
        }
    }

    /// One row from `cell`'s measures of its points `at` (the agent's, the forward and the
    /// backward landing point's indices into `cell.views`).
    fn assemble_set(
        &self,
        cell: &SetCell,
        at: [usize; 3],
        pos: Vec2,
        yaw: f64,
        resolution: f64,
        out: &mut [f32],
    ) {
        let none = [None; SLOTS];
        let views = at.map(|k| &cell.views[k]);
        let mut v4 = [0.0f32; LAYOUT_V4.dim];
        self.assemble(Version::V4, pos, yaw, resolution, &none, views, &mut v4);
        out.fill(0.0);
        out[..HEAD].copy_from_slice(&v4[..HEAD]);
        out[HEAD..SET_HEAD].copy_from_slice(&v4[LAYOUT_V2.dim..LAYOUT_V2.dim + MOTION_BLOCK]);
        let (s, c) = yaw.sin_cos();
        let to_ego = |w: Vec2| Vec2::new(c * w.x + s * w.y, -s * w.x + c * w.y);
        for (j, (&k, m)) in cell.people.iter().zip(&cell.measures).enumerate() {
            let o = SET_HEAD + j * PER_PERSON;
            let (slot, v2) = out[o..o + PER_PERSON].split_at_mut(PER_SLOT);
            let near = at.map(|q| m[q].0);
            let frames = at.map(|q| m[q].1);
            self.seen[k].write_slot(pos, &to_ego, near, frames, slot, Some(v2));
        }
    }

    /// Up to `n` people (indices into `seen`) nearest `pos`, nearest first, ties to the one
    /// nearer the goal.
    fn nearest_people(&self, pos: Vec2, n: usize) -> Vec<usize> {
        let mut order: Vec<(f64, usize)> = self
            .seen
            .iter()
            .enumerate()
            .map(|(k, p)| ((p.pos - pos).norm(), k))
            .collect();
        let key = |&(d, k): &(f64, usize)| ((d / super::people_ego::TIE_M).round() as i64, k);
        if order.len() > n {
            order.select_nth_unstable_by_key(n - 1, key);
            order.truncate(n);
        }
        order.sort_by_key(key);
        order.into_iter().map(|(_, k)| k).collect()
    }
}

/// What a cell's set rows need of its points, measured once: v4's view of each point, the
/// people nearest the agent, and per person and point the segment distance and the point in
/// their own frame (as v4's view measures a slot's person: no walking threshold).
struct SetCell {
    views: Vec<PointView>,
    people: Vec<usize>,
    measures: Vec<Vec<(f32, [f32; 2])>>,
}

impl SetCell {
    /// `points[0]` is the agent's position.
    fn measure(e: &PeopleEgo, points: Vec<Vec2>) -> SetCell {
        let none = [None; SLOTS];
        let views = points
            .iter()
            .map(|&q| e.view(q, &none, Version::V4))
            .collect();
        let people = e.nearest_people(points[0], SET_PEOPLE);
        let measures = people
            .iter()
            .map(|&k| {
                let p = &e.seen[k];
                points
                    .iter()
                    .map(|&q| (p.segment_near(q), p.own_frame(q, false)))
                    .collect()
            })
            .collect();
        SetCell {
            views,
            people,
            measures,
        }
    }
}

/// The training scale of the set layout: v4's, the head's from its head and motion block, each
/// person's from its first slot.
pub fn feature_scale_set() -> Vec<f32> {
    let v4 = feature_scale_v4();
    let mut s = Vec::with_capacity(LAYOUT_SET.dim);
    s.extend_from_slice(&v4[..HEAD]);
    s.extend_from_slice(&v4[LAYOUT_V2.dim..LAYOUT_V2.dim + MOTION_BLOCK]);
    for _ in 0..SET_PEOPLE {
        s.extend_from_slice(&v4[HEAD..HEAD + PER_SLOT]);
        s.extend_from_slice(&v4[LAYOUT.dim..LAYOUT.dim + PER_SLOT_V2]);
    }
    s
}

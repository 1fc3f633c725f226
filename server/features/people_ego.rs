//! The `people-ego` rows, versions 1 to 4: what a robot can see of a scene — its own pose, the
//! map resolution, the goal and the people's poses (v2 on: their velocities; v3: the nearest
//! walker's ray; v4: the same without a walking threshold) — written as one ego-centric row per
//! state. See `super` for what they must not know.

use super::FeatureLayout;
use crate::grid::{Vec2, dist_to_segment};
use crate::lattice::{DIRS, HEADINGS, heading_of, yaw_of};
use crate::scene::Person;

pub use super::ego_layout::*;

/// Ray distances are clipped here (metres), times ahead to ±this many seconds (v4: the swept
/// path's length in seconds).
const RAY_M: f64 = 2.0;
const AHEAD_S: f64 = 5.0;

/// One person as the features see them: ordered by distance from the goal, with the nearest
/// point among the goal and the people before them in that order (their predecessor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Seen {
    pub(super) pos: Vec2,
    /// Unit vector of the direction they face.
    pub(super) facing: Vec2,
    pub(super) pred: Vec2,
    /// Distance to `pred`.
    pub(super) gap: f64,
    /// Position in the order by distance from the goal (0 = nearest the goal).
    pub(super) rank: usize,
    /// Velocity, m/s, world frame.
    pub(super) vel: Vec2,
    /// Its norm, measured once per scene rather than once per point and row.
    pub(super) speed: f64,
    /// Unit vector of the person's own frame's x axis in v2 and v3: their velocity's direction
    /// when they walk, else their facing (v4's is always `facing`).
    pub(super) heading: Vec2,
    /// Whether they walk (`Person::is_walking`): v2's and v3's reading only.
    pub(super) walking: bool,
}

/// Values of a person's pose block (see [`Seen::write_pose`]).
pub(super) const POSE: usize = 10;

impl Seen {
    /// Writes their pose as seen from `pos` in the frame `turn` maps world vectors into:
    /// `[present, x, y, d, facing x, y, cos(facing, direction to the predecessor), gap, the
    /// predecessor's x, y]`, distances clipped at [`CLIP_M`]. The state rows' frame is the
    /// agent's heading, the cell rows' the snapped goal frame.
    pub(super) fn write_pose(&self, pos: Vec2, turn: &impl Fn(Vec2) -> Vec2, out: &mut [f32]) {
        let clip = |d: f64| d.min(CLIP_M) as f32;
        let e = turn(self.pos - pos);
        let facing = turn(self.facing);
        let to_pred = self.pred - self.pos;
        out[0] = 1.0;
        out[1] = e.x as f32;
        out[2] = e.y as f32;
        out[3] = clip(e.norm());
        out[4] = facing.x as f32;
        out[5] = facing.y as f32;
        out[6] = if self.gap > 0.0 {
            (self.facing.dot(&to_pred) / self.gap) as f32
        } else {
            0.0
        };
        out[7] = clip(self.gap);
        let pe = turn(self.pred - pos);
        out[8] = pe.x as f32;
        out[9] = pe.y as f32;
    }
}

impl Seen {
    /// The distance from `q` to the segment from this person to their predecessor, clipped at
    /// [`NEAR_M`].
    pub(super) fn segment_near(&self, q: Vec2) -> f32 {
        dist_to_segment(q, self.pred, self.pos).min(NEAR_M) as f32
    }

    /// `q` in this person's own frame (x along their velocity when `threshold` says they walk,
    /// else along their facing; y to their left), each clamped to ±[`CLIP_M`].
    pub(super) fn own_frame(&self, q: Vec2, threshold: bool) -> [f32; 2] {
        let clamp = |x: f64| x.clamp(-CLIP_M, CLIP_M) as f32;
        let d = q - self.pos;
        let heading = if threshold { self.heading } else { self.facing };
        let (hx, hy) = (heading.x, heading.y);
        [clamp(hx * d.x + hy * d.y), clamp(-hy * d.x + hx * d.y)]
    }

    /// Writes this person's slot as seen from an agent at `pos` (`to_ego` its frame): the
    /// [`PER_SLOT`] values into `slot` and, when given, the [`PER_SLOT_V2`] values into `v2`,
    /// from the three points' segment distances `near` and own-frame positions `frames`.
    pub(super) fn write_slot(
        &self,
        pos: Vec2,
        to_ego: &impl Fn(Vec2) -> Vec2,
        near: [f32; 3],
        frames: [[f32; 2]; 3],
        slot: &mut [f32],
        v2: Option<&mut [f32]>,
    ) {
        self.write_pose(pos, to_ego, &mut slot[..POSE]);
        slot[10..13].copy_from_slice(&near);
        slot[13] = rank_feature(self.rank);
        if let Some(o) = v2 {
            let vel = to_ego(self.vel);
            o[0] = vel.x as f32;
            o[1] = vel.y as f32;
            o[2] = self.speed as f32;
            for (k, f) in frames.iter().enumerate() {
                o[3 + 2 * k..5 + 2 * k].copy_from_slice(f);
            }
        }
    }
}

/// What a row needs of one point — the agent, or one of its landing points — that does not
/// depend on the agent's heading; all zero but `goal_dist` with nobody there.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct PointView {
    /// Its (u, v) in the goal frame, clamped to ±FRAME_M.
    pub(super) frame: [f32; 2],
    /// Its distance to the goal, clipped.
    pub(super) goal_dist: f32,
    /// The nearest block: segment distance, gap, rank, nearest person.
    pub(super) nearest: [f32; 4],
    /// Per slot: its distance to that person's segment to their predecessor.
    pub(super) slot_near: [f32; SLOTS],
    /// Per slot (v2): its position in that person's own frame.
    pub(super) person_frame: [[f32; 2]; SLOTS],
    /// v3: the nearest walker's ray distance, seconds ahead, speed.
    pub(super) motion: [f32; 3],
}

/// The forward landing point of heading `h` from `pos`: the neighbouring cell's centre, as the
/// agent's position plus the lattice step (so heading h's backward point is exactly
/// heading h + 4's forward one).
#[inline]
pub(super) fn landing(pos: Vec2, h: usize, resolution: f64) -> Vec2 {
    let (di, dj) = DIRS[h];
    pos + Vec2::new(di as f64 * resolution, dj as f64 * resolution)
}

/// A `people-ego` version: which blocks its rows hold after v1's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Version {
    /// The agent, the resolution, the goal and the people's poses.
    V1,
    /// v1, then each slot's velocity and the agent in that person's own frame.
    V2,
    /// v2, then the motion block (the nearest walker's ray).
    V3,
    /// v3's blocks without a walking threshold: person frames along the facing, the motion
    /// block of the nearest swept path over everybody.
    V4,
}

impl Version {
    /// Its layout (name, version, width).
    pub fn layout(self) -> FeatureLayout {
        match self {
            Version::V1 => LAYOUT,
            Version::V2 => LAYOUT_V2,
            Version::V3 => LAYOUT_V3,
            Version::V4 => LAYOUT_V4,
        }
    }

    /// Whether rows hold the people's velocities and person frames (v2 on).
    pub fn velocities(self) -> bool {
        self != Version::V1
    }

    /// Whether rows hold the motion block (v3 on).
    fn motion(self) -> bool {
        matches!(self, Version::V3 | Version::V4)
    }

    /// Whether who walks is decided by [`crate::scene::WALKING_MIN_SPEED`] (v2, v3), rather
    /// than read from the velocity as it is (v1 has no velocities; v4).
    fn thresholded(self) -> bool {
        matches!(self, Version::V2 | Version::V3)
    }
}

/// A scene read for features: the goal and the people, prepared once per scene so that each row
/// costs only what depends on the agent. Built from the goal and the people alone.
#[derive(Debug, Clone, PartialEq)]
pub struct PeopleEgo {
    pub(super) goal: Vec2,
    /// People ordered by distance from the goal (ties by their index in the scene).
    pub(super) seen: Vec<Seen>,
    /// unit(p1 − goal) for the person p1 nearest the goal (x̂ when nobody is there, and then
    /// unused).
    pub(super) u: Vec2,
}

impl PeopleEgo {
    /// Reads the goal and the people. This is everything the features depend on besides the
    /// agent's pose and the resolution.
    pub fn new(goal: Vec2, people: &[Person]) -> PeopleEgo {
        let mut order: Vec<(f64, usize, Vec2, f64)> = people
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let pos = Vec2::new(p.x, p.y);
                ((pos - goal).norm(), k, pos, p.yaw)
            })
            .collect();
        // by distance from the goal in steps of TIE_M (a total order), ties by the index in the
        // scene
        order.sort_by_key(|&(d, k, _, _)| ((d / TIE_M).round() as i64, k));
        let mut seen: Vec<Seen> = Vec::with_capacity(order.len());
        for (rank, &(d_goal, k, pos, yaw)) in order.iter().enumerate() {
            let vel = people[k].velocity();
            let facing = Vec2::new(yaw.cos(), yaw.sin());
            let walking = people[k].is_walking();
            let heading = if walking { vel.normalize() } else { facing };
            // the nearest of the goal and everybody nearer the goal; ties to the goal, then to
            // the person nearer the goal, so the result does not depend on the scene's order
            let (mut pred, mut gap) = (goal, d_goal);
            for s in &seen {
                let d = (pos - s.pos).norm();
                if d < gap - TIE_M {
                    (pred, gap) = (s.pos, d);
                }
            }
            seen.push(Seen {
                pos,
                facing,
                pred,
                gap,
                rank,
                vel,
                speed: vel.norm(),
                heading,
                walking,
            });
        }
        let u = match seen.first() {
            Some(s) if s.gap > 0.0 => (s.pos - goal) / s.gap,
            _ => Vec2::new(1.0, 0.0),
        };
        PeopleEgo { goal, seen, u }
    }

    /// Writes the row of an agent at `pos` facing `yaw` (a lattice heading) on a map of
    /// `resolution` into `out` (`out.len() == LAYOUT.dim`):
    ///
    /// head: `[r, step, d_g, x_g, y_g, sin θ_g, cos θ_g, then in the goal frame (u = unit(p1 −
    /// goal), v = u turned +90°; all zero with nobody there) the agent's (u, v), the forward landing point's (u, v) and the
    /// backward one's (u, v), then the landing points' distances to the goal, then 0.1 × the
    /// number of people, then for the agent, the forward and the backward landing point: the
    /// distance to the nearest segment person–predecessor over everybody, that segment's gap,
    /// 0.1 × its person's rank (capped at 1), and the distance to the nearest person]` (the nearest block is
    /// all zero when nobody is there);
    ///
    /// per slot: `[present, x, y, d, cos and sin of their facing relative to the agent's heading,
    /// cos of the angle between their facing and the direction to their predecessor, gap to the
    /// predecessor, the predecessor's x and y, the distance from the agent to the segment
    /// person–predecessor, the same from the forward and from the backward landing point,
    /// 0.1 × rank, capped at 1]`.
    ///
    /// Positions are in the agent's frame (x ahead, y to the left), metres; distances are clipped
    /// at [`CLIP_M`]; absent slots are all zero. A forward move lands `step` ahead: the
    /// neighbouring cell's centre, r on an axis heading and r√2 on a diagonal (computed as the
    /// agent's position plus the lattice step, so that a backward landing point is exactly the
    /// forward one of the opposite heading and [`PeopleEgo::write_cell`] computes each point once).
    pub fn write(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT.dim);
        self.write_row(Version::V1, pos, yaw, resolution, out);
    }

    /// Writes the `people-ego` v2 row: the v1 row, then per slot (the same people in the same
    /// slots) `[vx, vy in the agent's frame, speed, then the agent's, the forward landing
    /// point's and the backward one's position in the person's own frame (x along their
    /// velocity when they walk, else along their facing; y to their left), each clamped to
    /// ±CLIP_M]`; absent slots all zero.
    pub fn write_v2(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT_V2.dim);
        self.write_row(Version::V2, pos, yaw, resolution, out);
    }

    /// Writes the `people-ego` v3 row: the v2 row, then for the agent, the forward and the
    /// backward landing point `[distance to the nearest forward ray of a walking person (m,
    /// clipped at 2), how far ahead of that person the point is in seconds of their walking
    /// (clamped to ±5), their speed]`; all zero with nobody walking.
    pub fn write_v3(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT_V3.dim);
        self.write_row(Version::V3, pos, yaw, resolution, out);
    }

    /// Writes the `people-ego` v4 row: v3's blocks with each person's own frame along their
    /// facing, and for the agent, the forward and the backward landing point `[distance to the
    /// nearest person's swept path (where they will be within 5 s at their velocity; a
    /// standing person's is their position), clipped at 2 m, when they are nearest it (s, in
    /// [0, 5]; 0 for a standing person), their speed]` over everybody; all zero with nobody
    /// there.
    pub fn write_v4(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        debug_assert_eq!(out.len(), LAYOUT_V4.dim);
        self.write_row(Version::V4, pos, yaw, resolution, out);
    }

    /// Writes the rows of all 8 lattice headings of an agent at `pos` (heading h's row at
    /// `out[h·D..(h+1)·D]`, D the width of `version`): the same values as 8 calls of
    /// `write`/`write_v2`/`write_v3` with `yaw_of(h)`, but every point (the agent and its 8
    /// neighbouring cell centres, each the forward landing point of one heading and the backward
    /// one of the opposite) is measured against the people once instead of three times a row.
    pub fn write_cell(&self, version: Version, pos: Vec2, resolution: f64, out: &mut [f32]) {
        let dim = version.layout().dim;
        debug_assert_eq!(out.len(), HEADINGS * dim);
        let slots = self.slots_at(pos);
        let here = self.view(pos, &slots, version);
        let around: [PointView; HEADINGS] =
            std::array::from_fn(|h| self.view(landing(pos, h, resolution), &slots, version));
        for (h, row) in out.chunks_exact_mut(dim).enumerate() {
            let views = [&here, &around[h], &around[(h + HEADINGS / 2) % HEADINGS]];
            self.assemble(version, pos, yaw_of(h), resolution, &slots, views, row);
        }
    }

    /// One row of `version`: its three points measured, then assembled.
    fn write_row(&self, version: Version, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        let h = heading_of(yaw);
        let slots = self.slots_at(pos);
        let views = [
            self.view(pos, &slots, version),
            self.view(landing(pos, h, resolution), &slots, version),
            self.view(
                landing(pos, (h + HEADINGS / 2) % HEADINGS, resolution),
                &slots,
                version,
            ),
        ];
        self.assemble(
            version,
            pos,
            yaw,
            resolution,
            &slots,
            [&views[0], &views[1], &views[2]],
            out,
        );
    }

    /// Which person (index into `seen`) is in each slot for an agent at `pos`: the people
    /// nearest the goal, then the agent-nearest of the rest, nearest first (ties to the one
    /// nearer the goal).
    pub(super) fn slots_at(&self, pos: Vec2) -> [Option<usize>; SLOTS] {
        let mut slots = [None; SLOTS];
        for (slot, s) in slots.iter_mut().zip(0..self.seen.len().min(GOAL_SLOTS)) {
            *slot = Some(s);
        }
        let rest = self.seen.get(GOAL_SLOTS..).unwrap_or(&[]);
        let mut near: [(f64, usize); AGENT_SLOTS] = [(f64::INFINITY, usize::MAX); AGENT_SLOTS];
        for (k, p) in rest.iter().enumerate() {
            let d = (p.pos - pos).norm();
            if d < near[AGENT_SLOTS - 1].0 - TIE_M {
                let mut at = AGENT_SLOTS - 1;
                while at > 0 && d < near[at - 1].0 - TIE_M {
                    near[at] = near[at - 1];
                    at -= 1;
                }
                near[at] = (d, k);
            }
        }
        for (slot, &(_, k)) in near.iter().enumerate() {
            if k < rest.len() {
                slots[GOAL_SLOTS + slot] = Some(GOAL_SLOTS + k);
            }
        }
        slots
    }

    /// What a row needs of one point (the agent or a landing point), whatever the heading.
    pub(super) fn view(
        &self,
        q: Vec2,
        slots: &[Option<usize>; SLOTS],
        version: Version,
    ) -> PointView {
        let (v2, threshold) = (version.velocities(), version.thresholded());
        let mut v = PointView {
            goal_dist: (q - self.goal).norm().min(CLIP_M) as f32,
            ..PointView::default()
        };
        if self.seen.is_empty() {
            // with nobody there the goal frame has no axis and the nearest block no people
            return v;
        }
        let d = q - self.goal;
        let axis_v = Vec2::new(-self.u.y, self.u.x);
        v.frame = [
            d.dot(&self.u).clamp(-FRAME_M, FRAME_M) as f32,
            d.dot(&axis_v).clamp(-FRAME_M, FRAME_M) as f32,
        ];
        // (segment distance, gap, rank) of the nearest segment, and the nearest person
        let mut seg = (f64::INFINITY, 0.0, 0usize);
        let mut person = f64::INFINITY;
        for p in &self.seen {
            let d = dist_to_segment(q, p.pred, p.pos);
            if d < seg.0 - TIE_M {
                seg = (d, p.gap, p.rank);
            }
            person = person.min((q - p.pos).norm());
        }
        v.nearest = [
            seg.0.min(NEAR_M) as f32,
            seg.1.min(CLIP_M) as f32,
            rank_feature(seg.2),
            person.min(CLIP_M) as f32,
        ];
        for (slot, k) in slots.iter().enumerate() {
            let Some(p) = k.map(|k| &self.seen[k]) else {
                continue;
            };
            v.slot_near[slot] = p.segment_near(q);
            if v2 {
                v.person_frame[slot] = p.own_frame(q, threshold);
            }
        }
        if version == Version::V4 {
            // (distance, seconds ahead, speed) of the person whose swept path passes nearest:
            // the closest point of where they will be within AHEAD_S, and when they are there
            let mut best: Option<(f64, f64, f64)> = None;
            for p in &self.seen {
                let speed = p.speed;
                let d = q - p.pos;
                let t = if speed > 0.0 {
                    (d.dot(&p.vel) / (speed * speed)).clamp(0.0, AHEAD_S)
                } else {
                    0.0
                };
                let gap = (d - p.vel * t).norm();
                if best.is_none_or(|b| gap < b.0 - TIE_M) {
                    best = Some((gap, t, speed));
                }
            }
            if let Some((gap, t, speed)) = best {
                v.motion = [gap.min(RAY_M) as f32, t as f32, speed as f32];
            }
        } else if version.motion() {
            // (ray distance, seconds ahead, speed) of the walker whose ray passes nearest
            let mut best: Option<(f64, f64, f64)> = None;
            for p in self.seen.iter().filter(|p| p.walking) {
                let speed = p.speed;
                let d = q - p.pos;
                let along = d.dot(&p.heading);
                let across = (d - p.heading * along).norm();
                let ray = if along >= 0.0 { across } else { d.norm() };
                if best.is_none_or(|b| ray < b.0 - TIE_M) {
                    best = Some((ray, along / speed, speed));
                }
            }
            if let Some((ray, t, speed)) = best {
                v.motion = [
                    ray.min(RAY_M) as f32,
                    t.clamp(-AHEAD_S, AHEAD_S) as f32,
                    speed as f32,
                ];
            }
        }
        v
    }

    /// Assembles the row of `version` of an agent at `pos` facing `yaw` from its three points'
    /// views (the agent, the forward and the backward landing point).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn assemble(
        &self,
        version: Version,
        pos: Vec2,
        yaw: f64,
        resolution: f64,
        slots: &[Option<usize>; SLOTS],
        views: [&PointView; 3],
        out: &mut [f32],
    ) {
        out.fill(0.0);
        let (s, c) = yaw.sin_cos();
        let to_ego = |w: Vec2| Vec2::new(c * w.x + s * w.y, -s * w.x + c * w.y);
        let step = resolution / c.abs().max(s.abs());
        let clip = |d: f64| d.min(CLIP_M) as f32;

        let g = to_ego(self.goal - pos);
        let dg = g.norm();
        out[0] = resolution as f32;
        out[1] = step as f32;
        out[2] = clip(dg);
        out[3] = g.x as f32;
        out[4] = g.y as f32;
        let (sg, cg) = if dg > 0.0 {
            (g.y / dg, g.x / dg)
        } else {
            (0.0, 1.0)
        };
        out[5] = sg as f32;
        out[6] = cg as f32;
        for (k, v) in views.iter().enumerate() {
            out[7 + 2 * k] = v.frame[0];
            out[8 + 2 * k] = v.frame[1];
            out[GOAL_BLOCK + 4 * k..GOAL_BLOCK + 4 * k + 4].copy_from_slice(&v.nearest);
        }
        out[13] = views[1].goal_dist;
        out[14] = views[2].goal_dist;
        out[15] = 0.1 * self.seen.len() as f32;

        for (slot, k) in slots.iter().enumerate() {
            let Some(p) = k.map(|k| &self.seen[k]) else {
                continue;
            };
            let near = views.map(|v| v.slot_near[slot]);
            let frames = views.map(|v| v.person_frame[slot]);
            let (head, rest) = out.split_at_mut(LAYOUT.dim);
            let o = HEAD + slot * PER_SLOT;
            let v2 = version.velocities().then(|| {
                let o = slot * PER_SLOT_V2;
                &mut rest[o..o + PER_SLOT_V2]
            });
            p.write_slot(pos, &to_ego, near, frames, &mut head[o..o + PER_SLOT], v2);
        }
        if version.motion() {
            for (k, v) in views.iter().enumerate() {
                let o = LAYOUT_V2.dim + 3 * k;
                out[o..o + 3].copy_from_slice(&v.motion);
            }
        }
    }

    /// Whether anybody is in the scene.
    pub fn has_people(&self) -> bool {
        !self.seen.is_empty()
    }
}

/// 0.1 × a rank in the order by distance from the goal, capped at 1: past the tenth person
/// the exact place in the order says little, and a longer queue than training had must not
/// give inputs larger than any it saw.
pub(super) fn rank_feature(rank: usize) -> f32 {
    0.1 * rank.min(10) as f32
}

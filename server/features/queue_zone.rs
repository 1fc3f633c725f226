//! The `queue-ego` v5 features of the zone-reading ablation: they contain the queue zone's own
//! edges, so a model on them reads the answer. Kept to measure that upper bound; never the input
//! of a learned model (that is `people-ego`, `super`). Written from the zone's geometry (the
//! goal, the members in order, the margin and the entry slot), so nothing here knows the queue's
//! rules.

use std::f64::consts::PI;

use super::FeatureLayout;
use crate::grid::{Vec2, dist_to_segment, nearest_on_segment};
use crate::lattice::ACTIONS;

/// Number of person slots in the feature vector (queues of up to this many people are seen whole).
pub const SLOTS: usize = 5;
/// Features before the person slots: resolution, then the goal's distance, sin and cos of its
/// bearing, and its ego-frame x (ahead) and y (left).
pub const HEAD: usize = 6;
/// Values per person slot: presence, distance, sin and cos of the bearing, ego-frame x and y.
pub const PER_SLOT: usize = 6;
/// Values of the queue-line block after the slots: presence, then the nearest point of the
/// polyline goal–p1–…–pn (distance, ego x, ego y), the queue axis u = unit(p1 − goal) and the
/// direction of the nearest segment, each as ego-frame (cos, sin).
pub const LINE: usize = 8;
/// Values of the queue-frame block after the line block: the length of a forward move, the
/// agent's position relative to the goal along u and v, the forward move's displacement along
/// u and v, and where the agent is relative to the zone's edges: the distance to the polyline
/// minus the margin (≤ 0 within the band), and max(u, |v| − slot half width) (≤ 0 in the
/// entry slot). In this frame the entry slot is a box, and where a forward (or backward) move
/// lands is a sum (or difference) of inputs.
pub const QFRAME: usize = 7;
/// Values of the moves block after the queue-frame block: the same two edge distances (band,
/// slot) at the point a forward move lands on, then at the point a backward move lands on, each
/// as tanh(d / `MOVES_EDGE_M`).
pub const MOVES: usize = 4;
/// The length scale of the moves block: tanh is steep within a few centimetres of an edge, where
/// a cell centre is in or out of the zone by a hair, and flat a few cells away, where the exact
/// distance says nothing about the move (a linear feature that is steep enough at the edge is
/// metres large at 1 m cells and swamps a small network).
pub const MOVES_EDGE_M: f64 = 0.1;
/// v2 added the ego-frame Cartesian coordinates: the same information as the polar pair, but a
/// small ReLU network needs them to tell where a step lands relative to the queue.
/// v3 added the queue-line block: the distance to a polyline is a min over segments of a
/// piecewise function of both endpoints, which a small network learns only roughly from the
/// endpoints alone, and roughly is not enough at 0.1–0.2 m cells; and the queue-frame block,
/// with the length of a move, which the ego-centric features cannot tell apart on a diagonal.
/// v4 added the two edge distances: the zone's edges at the entry slot are 0.25 m from the
/// goal, and a cell centre a few centimetres inside them was priced like one outside.
/// v5 added the moves block: Q_s(s, a) turns on where the move lands, and the edge distances of
/// a landing point are a min over segments and a max of |v|, which the network had to rebuild
/// from the agent's own distances and the step; it did so to within a cell, and at 0.2 m cells
/// next to the slot that blur cost 2–7 % of path length.
pub const LAYOUT: FeatureLayout = FeatureLayout {
    name: "queue-ego",
    version: 5,
    dim: HEAD + SLOTS * PER_SLOT + LINE + QFRAME + MOVES,
    slots: SLOTS,
    outputs: ACTIONS,
};

fn wrap(a: f64) -> f64 {
    let mut a = (a + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// Distance, sin and cos of the bearing, and ego-frame x (ahead), y (left) of `target` seen
/// from `pos` facing `yaw`.
fn ego(pos: Vec2, yaw: f64, target: Vec2, out: &mut [f32]) {
    let d = target - pos;
    let dist = d.norm();
    let (s, c) = if dist == 0.0 {
        (0.0, 1.0)
    } else {
        wrap(d.y.atan2(d.x) - yaw).sin_cos()
    };
    out[0] = dist as f32;
    out[1] = s as f32;
    out[2] = c as f32;
    out[3] = (dist * c) as f32;
    out[4] = (dist * s) as f32;
}

/// A per-feature scale that brings the metre-valued features (distances, x, y) near unit size
/// for training; trainers fold it into the first layer on export, so models take raw features.
pub fn feature_scale() -> Vec<f32> {
    let mut s = vec![1.0f32; LAYOUT.dim];
    let metres = |o: usize, s: &mut Vec<f32>| {
        for k in [o, o + 3, o + 4] {
            s[k] = 0.25;
        }
    };
    metres(1, &mut s);
    for k in 0..SLOTS {
        metres(HEAD + k * PER_SLOT + 1, &mut s);
    }
    // the line block's distance, x and y are metres next to each other
    let o = HEAD + SLOTS * PER_SLOT;
    s[o + 1..o + 4].fill(0.25);
    let o = o + LINE;
    for k in [o + 1, o + 2] {
        s[k] = 0.25;
    }
    // the edge distances matter at centimetres: stretch them
    s[o + 5] = 4.0;
    s[o + 6] = 4.0;
    s
}

/// Writes the `queue-ego` v5 features (see `docs/model-contract.md`):
/// `[r, d_g, sin θ_g, cos θ_g, x_g, y_g, then per slot k < 5: present, d_k, sin θ_k, cos θ_k,
/// x_k, y_k, then the line block: present, d_l, x_l, y_l, cos θ_u, sin θ_u, cos θ_seg,
/// sin θ_seg, then the queue-frame block: step, u, v, step_u, step_v, band, slot, then the
/// moves block: band and slot where a forward move lands, then a backward one, squashed]`,
/// distances in metres, bearings relative to the agent's heading, x ahead and y to the left of the agent,
/// slots in queue order, absent slots all zero, the line and queue-frame blocks all zero when
/// nobody queues. The line block reads the whole queue, beyond the first five. `zone` is the
/// zone's (margin, entry slot half width).
pub fn write_features(
    pos: Vec2,
    yaw: f64,
    resolution: f64,
    goal: Vec2,
    members: &[Vec2],
    zone: (f64, f64),
    out: &mut [f32],
) {
    debug_assert_eq!(out.len(), LAYOUT.dim);
    out.fill(0.0);
    out[0] = resolution as f32;
    ego(pos, yaw, goal, &mut out[1..HEAD]);
    for (k, &m) in members.iter().take(SLOTS).enumerate() {
        let o = HEAD + k * PER_SLOT;
        out[o] = 1.0;
        ego(pos, yaw, m, &mut out[o + 1..o + PER_SLOT]);
    }
    let Some(&p1) = members.first() else {
        return;
    };
    // nearest point of the polyline, and the segment it lies on
    let mut best = (f64::INFINITY, goal, goal, p1);
    let mut a = goal;
    for &b in members {
        let n = nearest_on_segment(pos, a, b);
        let d = (pos - n).norm();
        if d < best.0 {
            best = (d, n, a, b);
        }
        a = b;
    }
    let (dist, n, a, b) = best;
    let polyline_dist = |p: Vec2| {
        let mut a = goal;
        let mut d = f64::INFINITY;
        for &b in members {
            d = d.min(dist_to_segment(p, a, b));
            a = b;
        }
        d
    };
    let (s, c) = yaw.sin_cos();
    let to_ego = |w: Vec2| Vec2::new(c * w.x + s * w.y, -s * w.x + c * w.y);
    let unit = |w: Vec2| {
        if w.norm() > 0.0 {
            w.normalize()
        } else {
            Vec2::new(1.0, 0.0)
        }
    };
    let o = HEAD + SLOTS * PER_SLOT;
    let rel = to_ego(n - pos);
    let axis = to_ego(unit(p1 - goal));
    let seg = to_ego(unit(b - a));
    out[o] = 1.0;
    out[o + 1] = dist as f32;
    out[o + 2] = rel.x as f32;
    out[o + 3] = rel.y as f32;
    out[o + 4] = axis.x as f32;
    out[o + 5] = axis.y as f32;
    out[o + 6] = seg.x as f32;
    out[o + 7] = seg.y as f32;
    let o = o + LINE;
    let u = unit(p1 - goal);
    let v = Vec2::new(-u.y, u.x);
    let d = pos - goal;
    // a lattice move goes to the neighbouring cell: r along an axis, r√2 on a diagonal
    let step = resolution / c.abs().max(s.abs());
    let fwd = Vec2::new(c, s) * step;
    out[o] = step as f32;
    out[o + 1] = d.dot(&u) as f32;
    out[o + 2] = d.dot(&v) as f32;
    out[o + 3] = fwd.dot(&u) as f32;
    out[o + 4] = fwd.dot(&v) as f32;
    // the zone's own edges, so that a model follows a request's `margin` and `entry_half_width`
    let (margin, half) = zone;
    let slot = |d: Vec2| d.dot(&u).max(d.dot(&v).abs() - half);
    out[o + 5] = (dist - margin) as f32;
    out[o + 6] = slot(d) as f32;
    let o = o + QFRAME;
    let squash = |d: f64| (d / MOVES_EDGE_M).tanh() as f32;
    for (k, land) in [pos + fwd, pos - fwd].into_iter().enumerate() {
        out[o + 2 * k] = squash(polyline_dist(land) - margin);
        out[o + 2 * k + 1] = squash(slot(land - goal));
    }
}

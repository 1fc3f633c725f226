//! The `people-ego` rows' per-feature training scales, one per version: trainers fold them into
//! the first layer on export, so models take raw features.

use super::ego_layout::{GOAL_BLOCK, HEAD, LAYOUT, LAYOUT_V2, PER_SLOT, PER_SLOT_V2, SLOTS};

/// A per-feature scale that brings the inputs near unit size for training (trainers fold it into
/// the first layer on export, so models take raw features): far distances and positions × 0.25;
/// everything near the agent — the goal-frame coordinates of the agent and its landing points,
/// and the segment distances — stretched × 2, where centimetres matter.
pub fn feature_scale() -> Vec<f32> {
    let mut s = vec![1.0f32; LAYOUT.dim];
    for k in [2, 3, 4, 13, 14] {
        s[k] = 0.25;
    }
    // the goal frame of the agent and its landing points, and the nearest segments' distances,
    // decide a move to the centimetre: stretched, so that a sharp edge needs no huge weights
    s[7..13].fill(3.0);
    for k in 0..3 {
        s[GOAL_BLOCK + 4 * k] = 6.0;
        s[GOAL_BLOCK + 4 * k + 1] = 0.5;
    }
    for slot in 0..SLOTS {
        let o = HEAD + slot * PER_SLOT;
        for k in [1, 2, 3, 7, 8, 9] {
            s[o + k] = 0.25;
        }
        for k in [10, 11, 12] {
            s[o + k] = 6.0;
        }
    }
    s
}

/// The training scale of the v2 layout: v1's, then the velocities as they are and the
/// person-frame positions × 0.5 (metres near a person matter, far ones are clamped).
pub fn feature_scale_v2() -> Vec<f32> {
    let mut s = feature_scale();
    s.resize(LAYOUT_V2.dim, 1.0);
    for slot in 0..SLOTS {
        let o = LAYOUT.dim + slot * PER_SLOT_V2;
        s[o + 3..o + 9].fill(0.5);
    }
    s
}

/// The training scale of the v4 layout: v3's (its blocks hold the same kinds of values).
pub fn feature_scale_v4() -> Vec<f32> {
    feature_scale_v3()
}

/// The training scale of the v3 layout: v2's, then the ray distances stretched × 6 (they decide
/// a move to the centimetre, like the segment distances), the times × 0.5, the speeds as they are.
pub fn feature_scale_v3() -> Vec<f32> {
    let mut s = feature_scale_v2();
    for _ in 0..3 {
        s.extend_from_slice(&[6.0, 0.5, 1.0]);
    }
    s
}

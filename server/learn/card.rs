//! A finished run as a model: its card (features, planner defaults, training record,
//! evaluation) and the atomic write of card and ONNX file into a models directory.

use super::config::TrainConfig;
use super::train::{CurvePoint, Trained};
use crate::model::{FeatureSpec, ModelCard};
use crate::nn::Mlp;

/// The model card of a finished run.
pub fn card(cfg: &TrainConfig, t: &Trained, evaluation: serde_json::Value) -> ModelCard {
    let summary: Vec<&CurvePoint> = t
        .curve
        .iter()
        .step_by((t.curve.len() / 20).max(1))
        .chain(t.curve.last())
        .collect();
    ModelCard {
        id: cfg.id.clone(),
        scenario: cfg.scenarios.join("+"),
        description: cfg.description.clone(),
        onnx: format!("{}.onnx", cfg.id),
        // set by write_model from the bytes it writes
        onnx_sha256: None,
        features: FeatureSpec::of(cfg.features),
        actions: crate::lattice::ACTION_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        k_s: cfg.rewards.k_s as f64,
        w: cfg.card.w,
        k_thresh: cfg.card.k_thresh,
        c_floor: cfg.card.c_floor,
        gamma: cfg.dqn.gamma as f64,
        horizon_m: cfg.card.horizon_m,
        training: serde_json::json!({
            "algorithm": "DQN (double-DQN targets); Q_s learned on r_s with Q_T's greedy bootstrap",
            "config": cfg,
            "seed": cfg.seed,
            "ensemble": {
                "members": t.q_s_members.len(),
                "seeds": (0..t.q_s_members.len() as u64)
                    .map(|k| cfg.seed.wrapping_add(k))
                    .collect::<Vec<_>>(),
                "export": "elementwise minimum of the members' Q_s",
            },
            "steps": t.steps,
            "episodes": t.episodes,
            "updates": t.updates,
            "wall_time_s": (t.wall_s * 10.0).round() / 10.0,
            "env_steps_per_s": t.steps_per_s.round(),
            "updates_per_s": t.updates_per_s.round(),
            "learning_curve": summary,
        }),
        evaluation,
    }
}

/// A card for `cfg` before training figures exist (for evaluating a model in memory).
pub fn placeholder_card(cfg: &TrainConfig) -> ModelCard {
    let t = Trained {
        q_s_members: Vec::new(),
        q_t: Mlp {
            layers: Vec::new(),
            set: None,
        },
        q_n: None,
        curve: Vec::new(),
        steps: 0,
        episodes: 0,
        updates: 0,
        wall_s: 0.0,
        steps_per_s: 0.0,
        updates_per_s: 0.0,
    };
    card(cfg, &t, serde_json::json!({}))
}

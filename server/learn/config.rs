//! A training run's config (TOML): the run, its rewards, DQN and scene knobs, the card's
//! planner defaults, and the checks that refuse a bad one before anything runs.

use serde::{Deserialize, Serialize};

use super::dqn::DqnConfig;
use super::env::Rewards;
use crate::features::Layout;
use crate::scenario::queue::NAME;
use crate::scenes::SceneConfig;

/// The range of `card.horizon_m`, metres: how far round people a learned cost is evaluated.
const HORIZON_M: crate::range::Range = crate::range::Range::above(0.0, 100.0);

/// Longest model description, bytes (it is shown in listings and cards).
pub const MAX_DESCRIPTION_BYTES: usize = 4096;

/// Planner defaults written into the model card.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct CardDefaults {
    pub w: f64,
    pub k_thresh: f64,
    pub horizon_m: f64,
    pub c_floor: f64,
}

crate::strict::objects_only!(CardDefaults, "a card defaults table", serialize);

impl Default for CardDefaults {
    fn default() -> Self {
        CardDefaults {
            w: 5.0,
            k_thresh: 0.5,
            horizon_m: 2.0,
            c_floor: 0.0,
        }
    }
}

/// Everything a training run depends on. The same config and seed give the same model bytes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Id of the model to write.
    pub id: String,
    pub description: String,
    pub seed: u64,
    /// The scenarios trained on: each episode draws one of them (equally often) for its
    /// scene, and the reward's virtual obstacle is the union of all their zones. One name for
    /// a per-scenario model; several for one model of several norms.
    pub scenarios: Vec<String>,
    /// The feature layout the networks read: `people-ego` (the goal and the people; every
    /// learned model) or `queue-ego` (reads the zone: only for the ablation that measures what
    /// reading the answer gives).
    pub features: Layout,
    /// Networks trained, member k with seed `seed + k`, each on its own thread; the exported
    /// Q_s is their elementwise minimum (a move is cheap only when every member says so).
    pub ensemble: usize,
    /// Environment steps (of each member).
    pub steps: usize,
    /// Step limit of one episode (a truncation, which bootstraps).
    pub max_episode_steps: usize,
    pub rewards: Rewards,
    pub scenes: SceneConfig,
    pub dqn: DqnConfig,
    pub card: CardDefaults,
}

crate::strict::objects_only!(TrainConfig, "a training configuration", serialize);

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            id: "queue-model".into(),
            description:
                "Q_s of a DQN that sees the goal and the people, trained on the queue scenario"
                    .into(),
            seed: 1,
            scenarios: vec![NAME.to_string()],
            features: Layout::PeopleEgo,
            // one by default, so that a training job leaves the other core to planning
            ensemble: 1,
            steps: 1_200_000,
            max_episode_steps: 150,
            rewards: Rewards::default(),
            scenes: SceneConfig::default(),
            dqn: DqnConfig::default(),
            card: CardDefaults::default(),
        }
    }
}

/// Why a config is refused.
#[derive(Debug, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ConfigError {
    pub field: String,
    pub message: String,
}

impl TrainConfig {
    pub fn from_toml(text: &str) -> Result<TrainConfig, String> {
        toml::from_str(text).map_err(|e| e.to_string().replace('\n', " "))
    }

    /// The registered names of `scenarios` (validated configs name only registered ones).
    pub fn scenario_names(&self) -> Vec<&'static str> {
        self.scenarios
            .iter()
            .filter_map(|s| crate::scenario::by_name(s).map(|s| s.name()))
            .collect()
    }

    /// Checks ranges, so that a bad config fails before any training.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.check_run()?;
        self.check_dqn()?;
        self.check_scenes()?;
        self.check_rewards_and_card()
    }

    /// The run: its scenarios, id, members and lengths.
    fn check_run(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        if self.scenarios.is_empty() {
            return bad("scenarios", "must name at least one scenario");
        }
        for (k, s) in self.scenarios.iter().enumerate() {
            if crate::scenario::by_name(s).is_none() {
                return bad(
                    &format!("scenarios[{k}]"),
                    &format!(
                        "unknown scenario {s:?}; there are {}",
                        crate::scenario::names().join(", ")
                    ),
                );
            }
            if self.scenarios[..k].contains(s) {
                return bad(&format!("scenarios[{k}]"), "is named twice");
            }
        }
        if !crate::model::card::is_model_id(&self.id) || self.id.len() > 64 {
            return bad("id", "must be 1 to 64 of [A-Za-z0-9._-]");
        }
        if self.id == "default" {
            return bad(
                "id",
                "\"default\" is reserved: it names the default model in the API",
            );
        }
        if self.description.len() > MAX_DESCRIPTION_BYTES {
            return bad(
                "description",
                &format!("must be at most {MAX_DESCRIPTION_BYTES} bytes"),
            );
        }
        if self.ensemble == 0 || self.ensemble > 4 {
            return bad("ensemble", "must be in 1..=4");
        }
        if self.steps == 0 || self.steps > 50_000_000 {
            return bad("steps", "must be in 1..=50,000,000");
        }
        if self.max_episode_steps == 0 {
            return bad("max_episode_steps", "must be ≥ 1");
        }
        if self.max_episode_steps > 100_000 {
            return bad("max_episode_steps", "must be ≤ 100,000");
        }
        Ok(())
    }

    /// The learner: network, rates, buffer, exploration.
    fn check_dqn(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        let d = &self.dqn;
        if d.hidden.is_empty() || d.hidden.iter().any(|&h| h == 0 || h > 1024) {
            return bad(
                "dqn.hidden",
                "needs 1..=1024 units per layer and at least one layer",
            );
        }
        if !(d.lr > 0.0 && d.lr < 1.0) {
            return bad("dqn.lr", "must be in (0, 1)");
        }
        if !(0.0..1.0).contains(&d.gamma) {
            return bad("dqn.gamma", "must be in [0, 1)");
        }
        if d.batch == 0 || d.batch > 4096 {
            return bad("dqn.batch", "must be in 1..=4096");
        }
        if d.buffer < d.batch || d.buffer > 5_000_000 {
            return bad("dqn.buffer", "must be ≥ batch and ≤ 5,000,000");
        }
        for (field, v) in [
            ("dqn.train_every", d.train_every),
            ("dqn.target_every", d.target_every),
        ] {
            if !(1..=1_000_000).contains(&v) {
                return bad(field, "must be in 1..=1,000,000");
            }
        }
        for (field, v) in [
            ("dqn.warmup", d.warmup),
            ("dqn.eps_decay_steps", d.eps_decay_steps),
        ] {
            if v > 50_000_000 {
                return bad(field, "must be ≤ 50,000,000");
            }
        }
        if !(0.0..1.0).contains(&d.polyak) {
            return bad("dqn.polyak", "must be in [0, 1)");
        }
        for (field, v) in [("dqn.eps_start", d.eps_start), ("dqn.eps_end", d.eps_end)] {
            if !(0.0..=1.0).contains(&v) {
                return bad(field, "must be in [0, 1]");
            }
        }
        let in_range =
            d.huber > 0.0 && d.huber <= 1000.0 && d.clip_norm > 0.0 && d.clip_norm <= 1e6;
        if !in_range {
            return bad(
                "dqn.huber",
                "huber must be in (0, 1000] and clip_norm in (0, 1e6]",
            );
        }
        Ok(())
    }

    /// The scene generator's knobs.
    fn check_scenes(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        let s = &self.scenes;
        if s.resolutions.is_empty() || s.resolutions.iter().any(|&r| !(0.01..=5.0).contains(&r)) {
            return bad("scenes.resolutions", "needs values in 0.01..=5 m");
        }
        for (name, n) in [("groups", &s.groups), ("walkers", &s.walkers)] {
            if n.resolutions.is_empty() || n.resolutions.iter().any(|&r| !(0.01..=5.0).contains(&r))
            {
                return bad(
                    &format!("scenes.{name}.resolutions"),
                    "needs values in 0.01..=5 m",
                );
            }
            if n.cells[0] < 4 || n.cells[1] < n.cells[0] || n.cells[1] > 512 {
                return bad(
                    &format!("scenes.{name}.cells"),
                    "must be [min, max] with 4 ≤ min ≤ max ≤ 512",
                );
            }
        }
        if s.cells[0] < 4 || s.cells[1] < s.cells[0] || s.cells[1] > 512 {
            return bad(
                "scenes.cells",
                "must be [min, max] with 4 ≤ min ≤ max ≤ 512",
            );
        }
        if s.queue_len[0] < 1 || s.queue_len[1] < s.queue_len[0] || s.queue_len[1] > 64 {
            return bad(
                "scenes.queue_len",
                "must be [min, max] with 1 ≤ min ≤ max ≤ 64",
            );
        }
        if s.bystanders[1] < s.bystanders[0] || s.bystanders[1] > 32 {
            return bad(
                "scenes.bystanders",
                "must be [min, max] with min ≤ max ≤ 32",
            );
        }
        for (field, p) in [
            ("scenes.demo_fraction", s.demo_fraction),
            ("scenes.wall_prob", s.wall_prob),
            ("scenes.near_start_prob", s.near_start_prob),
            ("scenes.no_queue_prob", s.no_queue_prob),
            ("scenes.facing_random_prob", s.facing_random_prob),
            ("scenes.facing_goal_prob", s.facing_goal_prob),
            ("scenes.corridor_prob", s.corridor_prob),
            ("scenes.other_norms", s.other_norms),
            ("scenes.moving.share", s.moving.share),
            ("scenes.moving.crowd_share", s.moving.crowd_share),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return bad(field, "is a probability: must be in [0, 1]");
            }
        }
        for (field, r, lo, hi) in [
            ("scenes.window_m", s.window_m, 1.0, 200.0),
            ("scenes.spacing_m", s.spacing_m, 0.1, 10.0),
            ("scenes.bystander_m", s.bystander_m, 0.0, 50.0),
        ] {
            if !(r[0] >= lo && r[1] >= r[0] && r[1] <= hi) {
                return bad(
                    field,
                    &format!("must be [min, max] with {lo} ≤ min ≤ max ≤ {hi}"),
                );
            }
        }
        let m = &s.moving;
        // the agent's clock has the plan's own ranges
        let knob = |name: &str| crate::range::of(crate::planner::PARAM_BOUNDS, name);
        for (field, name, v) in [
            ("scenes.moving.robot_speed", "robot_speed", m.robot_speed),
            ("scenes.moving.turn_rate", "turn_rate", m.turn_rate),
            ("scenes.moving.slice_s", "time_step_s", m.slice_s),
            (
                "scenes.moving.horizon_s",
                "prediction_horizon_s",
                m.horizon_s,
            ),
        ] {
            if !knob(name).contains(v) {
                return bad(field, &format!("must be {}", knob(name).describe()));
            }
        }
        if !(1..=64).contains(&m.crowds) {
            return bad("scenes.moving.crowds", "must be in 1..=64");
        }
        if m.crowd_resolutions.is_empty()
            || m.crowd_resolutions
                .iter()
                .any(|&r| !(0.05..=1.0).contains(&r))
        {
            return bad(
                "scenes.moving.crowd_resolutions",
                "needs values in 0.05..=1 m",
            );
        }
        for (field, v, hi) in [
            ("scenes.lateral_jitter_m", s.lateral_jitter_m, 5.0),
            ("scenes.bend_deg", s.bend_deg, 180.0),
            ("scenes.origin_m", s.origin_m, 1000.0),
            ("scenes.near_m", s.near_m, 100.0),
        ] {
            if !(0.0..=hi).contains(&v) {
                return bad(field, &format!("must be in [0, {hi}]"));
            }
        }
        Ok(())
    }

    /// The rewards, and the planner defaults the card records.
    fn check_rewards_and_card(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        if self.rewards.k_s.is_nan() || self.rewards.k_s <= 0.0 {
            return bad("rewards.k_s", "must be > 0");
        }
        for (field, v) in [
            ("rewards.k_g", self.rewards.k_g),
            ("rewards.k_r", self.rewards.k_r),
        ] {
            if !(v.is_finite() && v.abs() <= 1000.0) {
                return bad(field, "must be a number in [−1000, 1000]");
            }
        }
        if self.rewards.k_s > 1000.0 {
            return bad("rewards.k_s", "must be ≤ 1000");
        }
        // the card's planner defaults have the ranges of the plan's own knobs
        let knob = |name: &str| crate::range::of(crate::planner::PARAM_BOUNDS, name);
        if !knob("w").contains(self.card.w) {
            return bad("card.w", &format!("must be {}", knob("w").describe()));
        }
        if !knob("k_thresh").contains(self.card.k_thresh) {
            return bad(
                "card.k_thresh",
                &format!("must be {}", knob("k_thresh").describe()),
            );
        }
        if !knob("c_floor").contains(self.card.c_floor) {
            return bad(
                "card.c_floor",
                &format!("must be {}", knob("c_floor").describe()),
            );
        }
        if !HORIZON_M.contains(self.card.horizon_m) {
            return bad(
                "card.horizon_m",
                &format!("must be {}", HORIZON_M.describe()),
            );
        }
        Ok(())
    }
}

/// What a training request over HTTP may ask for, beyond what any config may (`validate`): a
/// job shares the machine with planning, so its size is the operator's to bound. The CLI has
/// no caps: whoever runs it owns the machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainCaps {
    pub max_steps: usize,
    pub max_hidden_units: usize,
    pub max_layers: usize,
    pub max_buffer: usize,
    pub max_batch: usize,
    pub max_episode_steps: usize,
    pub max_ensemble: usize,
}

impl Default for TrainCaps {
    fn default() -> Self {
        TrainCaps {
            // the shipped recipe (1.2M steps, 128×128, buffer 300k) fits with room to spare
            max_steps: 2_000_000,
            max_hidden_units: 256,
            max_layers: 3,
            max_buffer: 1_000_000,
            max_batch: 512,
            max_episode_steps: 1_000,
            max_ensemble: 2,
        }
    }
}

impl TrainCaps {
    /// The first field over a cap, named as in the config.
    pub fn check(&self, cfg: &TrainConfig) -> Result<(), ConfigError> {
        let over = |field: &str, cap: usize| {
            Err(ConfigError {
                field: field.into(),
                message: format!("is over this server's cap of {cap}"),
            })
        };
        if cfg.steps > self.max_steps {
            return over("steps", self.max_steps);
        }
        if cfg.ensemble > self.max_ensemble {
            return over("ensemble", self.max_ensemble);
        }
        if cfg.max_episode_steps > self.max_episode_steps {
            return over("max_episode_steps", self.max_episode_steps);
        }
        let d = &cfg.dqn;
        if d.hidden.len() > self.max_layers {
            return over("dqn.hidden", self.max_layers);
        }
        if let Some(k) = d.hidden.iter().position(|&h| h > self.max_hidden_units) {
            return over(&format!("dqn.hidden[{k}]"), self.max_hidden_units);
        }
        if d.buffer > self.max_buffer {
            return over("dqn.buffer", self.max_buffer);
        }
        if d.batch > self.max_batch {
            return over("dqn.batch", self.max_batch);
        }
        Ok(())
    }
}

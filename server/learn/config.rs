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
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        self.check_run()?;
        // every number against its stated range (the schema's minimum and maximum)
        let value = serde_json::to_value(self).expect("a config serialises");
        if let Some((field, message)) = crate::range::first_out_of(&value, &bounds()) {
            return bad(&field, &message);
        }
        for path in non_empty() {
            if value
                .pointer(&format!("/{}", path.replace('.', "/")))
                .and_then(|v| v.as_array())
                .is_some_and(|a| a.is_empty())
            {
                return bad(&path, "needs at least one value");
            }
        }
        self.check_relations()
    }

    /// The run: its scenarios, id and description.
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
        Ok(())
    }

    /// What ties one number to another: each `[min, max]` range in order, a buffer that holds
    /// a batch.
    fn check_relations(&self) -> Result<(), ConfigError> {
        let bad = |field: &str, message: &str| {
            Err(ConfigError {
                field: field.into(),
                message: message.into(),
            })
        };
        if self.dqn.buffer < self.dqn.batch {
            return bad("dqn.buffer", "must be ≥ dqn.batch");
        }
        let s = &self.scenes;
        // each norm's own scene knobs, as its data module keeps them
        for d in crate::scenes::all() {
            if let Some((section, own)) = d.own_scenes(s)
                && let Err((field, message)) = own.check_relations()
            {
                return bad(&format!("scenes.{section}.{field}"), message);
            }
        }
        for (field, lo, hi) in [
            ("scenes.cells", s.cells[0] as f64, s.cells[1] as f64),
            (
                "scenes.queue_len",
                s.queue_len[0] as f64,
                s.queue_len[1] as f64,
            ),
            (
                "scenes.bystanders",
                s.bystanders[0] as f64,
                s.bystanders[1] as f64,
            ),
            ("scenes.window_m", s.window_m[0], s.window_m[1]),
            ("scenes.spacing_m", s.spacing_m[0], s.spacing_m[1]),
            ("scenes.bystander_m", s.bystander_m[0], s.bystander_m[1]),
        ] {
            if lo > hi {
                return bad(field, "must be [min, max] with min ≤ max");
            }
        }
        Ok(())
    }
}

/// Lists that need at least one value (`minItems: 1` in the schema): the config's own, and
/// each norm's own scene knobs' (`scenes.<section>.…`, from its data module).
pub fn non_empty() -> Vec<String> {
    let mut out: Vec<String> = ["dqn.hidden", "dqn.encoder", "scenes.resolutions"]
        .map(String::from)
        .to_vec();
    out.extend(norm_sections().into_iter().flat_map(|s| {
        crate::scenes::config::NormScenes::NON_EMPTY
            .iter()
            .map(move |f| format!("scenes.{s}.{f}"))
    }));
    out.push("scenes.moving.crowd_resolutions".into());
    out
}

/// The sections of `scenes` that the norms' data modules keep their own knobs in.
fn norm_sections() -> Vec<&'static str> {
    let defaults = crate::scenes::SceneConfig::default();
    crate::scenes::all()
        .into_iter()
        .filter_map(|d| d.own_scenes(&defaults).map(|(s, _)| s))
        .collect()
}

/// The range of every number of a config, by dotted path (`[]`: each item of a list): stated
/// once, read by `validate` and written into the OpenAPI schema. The agent's clock and the
/// card's planner defaults have the plan's own ranges.
///
/// The learner's and the reward's numbers are f32: their ranges are closed, with ends that an
/// f32 holds exactly, so a number the schema allows stays allowed once rounded to f32 (a
/// 5e-324 that the schema's "> 0" allows would round to 0; 0.99999999 to 1).
pub fn bounds() -> Vec<(String, crate::range::Range)> {
    use crate::range::Range;
    // 2^-20 and 2^-30: "above zero" as f32 can hold it; 1 - 2^-14: "below one"
    const TINY: f64 = 1.0 / 1_048_576.0;
    const TINIER: f64 = 1.0 / 1_073_741_824.0;
    const BELOW_ONE: f64 = 1.0 - 1.0 / 16_384.0;
    let knob = |name: &str| crate::range::of(&crate::planner::param_bounds(), name);
    let probability = Range::closed(0.0, 1.0);
    let resolution = Range::closed(0.01, 5.0);
    let table = vec![
        ("ensemble", Range::closed(1.0, 4.0)),
        ("steps", Range::closed(1.0, 50_000_000.0)),
        ("max_episode_steps", Range::closed(1.0, 100_000.0)),
        ("dqn.hidden[]", Range::closed(1.0, 1024.0)),
        ("dqn.encoder[]", Range::closed(1.0, 1024.0)),
        ("dqn.lr", Range::closed(TINIER, BELOW_ONE)),
        ("dqn.gamma", Range::closed(0.0, BELOW_ONE)),
        ("dqn.batch", Range::closed(1.0, 4096.0)),
        ("dqn.buffer", Range::closed(1.0, 5_000_000.0)),
        ("dqn.train_every", Range::closed(1.0, 1_000_000.0)),
        ("dqn.target_every", Range::closed(1.0, 1_000_000.0)),
        ("dqn.warmup", Range::closed(0.0, 50_000_000.0)),
        ("dqn.eps_decay_steps", Range::closed(0.0, 50_000_000.0)),
        ("dqn.polyak", Range::closed(0.0, BELOW_ONE)),
        ("dqn.eps_start", probability),
        ("dqn.eps_end", probability),
        ("dqn.huber", Range::closed(TINY, 1000.0)),
        ("dqn.clip_norm", Range::closed(TINY, 1e6)),
        ("scenes.resolutions[]", resolution),
        ("scenes.cells[]", Range::closed(4.0, 512.0)),
        ("scenes.queue_len[]", Range::closed(1.0, 64.0)),
        ("scenes.bystanders[]", Range::closed(0.0, 32.0)),
        ("scenes.demo_fraction", probability),
        ("scenes.demo_fixed_start_episodes", Range::closed(0.0, 1e9)),
        ("scenes.wall_prob", probability),
        ("scenes.near_start_prob", probability),
        ("scenes.no_queue_prob", probability),
        ("scenes.facing_random_prob", probability),
        ("scenes.facing_goal_prob", probability),
        ("scenes.corridor_prob", probability),
        ("scenes.other_norms", probability),
        ("scenes.moving.share", probability),
        ("scenes.moving.crowd_share", probability),
        ("scenes.window_m[]", Range::closed(1.0, 200.0)),
        ("scenes.spacing_m[]", Range::closed(0.1, 10.0)),
        ("scenes.bystander_m[]", Range::closed(0.0, 50.0)),
        ("scenes.moving.robot_speed", knob("robot_speed")),
        ("scenes.moving.turn_rate", knob("turn_rate")),
        ("scenes.moving.slice_s", knob("time_step_s")),
        ("scenes.moving.horizon_s", knob("prediction_horizon_s")),
        ("scenes.moving.crowds", Range::closed(1.0, 64.0)),
        (
            "scenes.moving.crowd_resolutions[]",
            Range::closed(0.05, 1.0),
        ),
        ("scenes.lateral_jitter_m", Range::closed(0.0, 5.0)),
        ("scenes.bend_deg", Range::closed(0.0, 180.0)),
        ("scenes.origin_m", Range::closed(0.0, 1000.0)),
        ("scenes.near_m", Range::closed(0.0, 100.0)),
        ("rewards.k_g", Range::closed(-1000.0, 1000.0)),
        ("rewards.k_r", Range::closed(-1000.0, 1000.0)),
        ("rewards.k_s", Range::closed(TINY, 1000.0)),
        ("card.w", knob("w")),
        ("card.k_thresh", knob("k_thresh")),
        ("card.c_floor", knob("c_floor")),
        ("card.horizon_m", HORIZON_M),
    ];
    let mut out: Vec<(String, Range)> = table
        .into_iter()
        .map(|(path, r)| (path.to_string(), r))
        .collect();
    // each norm's own scene knobs, in the section its data module names
    for section in norm_sections() {
        for (field, r) in crate::scenes::config::NormScenes::BOUNDS {
            out.push((format!("scenes.{section}.{field}"), *r));
        }
    }
    out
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
        for (name, widths) in [("dqn.hidden", &d.hidden), ("dqn.encoder", &d.encoder)] {
            if widths.len() > self.max_layers {
                return over(name, self.max_layers);
            }
            if let Some(k) = widths.iter().position(|&h| h > self.max_hidden_units) {
                return over(&format!("{name}[{k}]"), self.max_hidden_units);
            }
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

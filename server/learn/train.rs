//! A training run: config (TOML), the episode loop with progress and cancellation, and the
//! export of Q_s as an ONNX model with its card, written atomically into a models directory.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rand::{SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::dqn::{Dqn, DqnConfig, Losses, Replay};
use super::env::{Env, Rewards, Step};
use super::sampler::SceneSampler;
use crate::features::Layout;
use crate::lattice::Action;
use crate::model::{FeatureSpec, ModelCard};
use crate::nn::Mlp;
use crate::scenario::queue::NAME;
use crate::scenes::SceneConfig;

/// Planner defaults written into the model card.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct CardDefaults {
    pub w: f64,
    pub k_thresh: f64,
    pub horizon_m: f64,
}

crate::strict::objects_only!(CardDefaults, "a card defaults table", serialize);

impl Default for CardDefaults {
    fn default() -> Self {
        CardDefaults {
            w: 5.0,
            k_thresh: 0.5,
            horizon_m: 2.0,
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
        if self.id.is_empty()
            || !self
                .id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return bad("id", "must be non-empty [A-Za-z0-9._-]");
        }
        if self.id == "default" {
            return bad(
                "id",
                "\"default\" is reserved: it names the default model in the API",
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
        if d.train_every == 0 || d.target_every == 0 {
            return bad(
                "dqn.train_every",
                "train_every and target_every must be ≥ 1",
            );
        }
        if !(0.0..1.0).contains(&d.polyak) {
            return bad("dqn.polyak", "must be in [0, 1)");
        }
        if self.rewards.k_s.is_nan() || self.rewards.k_s <= 0.0 {
            return bad("rewards.k_s", "must be > 0");
        }
        let s = &self.scenes;
        if s.resolutions.is_empty() || s.resolutions.iter().any(|&r| !(0.01..=5.0).contains(&r)) {
            return bad("scenes.resolutions", "needs values in 0.01..=5 m");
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
            ("scenes.facing_head_prob", s.facing_head_prob),
            ("scenes.corridor_prob", s.corridor_prob),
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
        if self.max_episode_steps > 100_000 {
            return bad("max_episode_steps", "must be ≤ 100,000");
        }
        if !(self.card.w >= 0.0
            && (0.0..=1.0).contains(&self.card.k_thresh)
            && self.card.horizon_m > 0.0)
        {
            return bad("card", "needs w ≥ 0, k_thresh in [0, 1] and horizon_m > 0");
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

/// Live progress of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"step": 5000, "total_steps": 100000, "episodes": 80, "epsilon": 0.9, "mean_return": 3.2, "social_penalty": 0.4, "loss": 0.05, "loss_s": 0.01, "elapsed_s": 4.1, "eta_s": 78.0, "steps_per_s": 1220.0}))]
pub struct Progress {
    /// Environment steps done.
    #[schema(example = 5000)]
    pub step: usize,
    /// Environment steps in the run.
    #[schema(example = 100000)]
    pub total_steps: usize,
    /// Episodes finished.
    #[schema(example = 80)]
    pub episodes: usize,
    /// Current exploration rate.
    #[schema(example = 0.9)]
    pub epsilon: f32,
    /// Mean return (r_n + r_s) of the last 50 episodes.
    #[schema(example = 3.2)]
    pub mean_return: f32,
    /// Mean social penalty per episode (number of zone steps) of the last 50 episodes.
    #[schema(example = 0.4)]
    pub social_penalty: f32,
    /// Mean Huber loss of Q_T over the last updates.
    #[schema(example = 0.05)]
    pub loss: f32,
    /// Mean Huber loss of Q_s over the last updates.
    #[schema(example = 0.01)]
    pub loss_s: f32,
    /// Seconds since the start.
    #[schema(example = 4.1)]
    pub elapsed_s: f64,
    /// Estimated seconds to the end.
    #[schema(example = 78.0)]
    pub eta_s: f64,
    /// Environment steps per second so far.
    #[schema(example = 1220.0)]
    pub steps_per_s: f64,
}

/// One point of the learning curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"step": 5000, "episodes": 80, "mean_return": 3.2, "social_penalty": 0.4}))]
pub struct CurvePoint {
    /// Environment step.
    #[schema(example = 5000)]
    pub step: usize,
    /// Episodes finished.
    #[schema(example = 80)]
    pub episodes: usize,
    /// Mean return of the last 50 episodes.
    #[schema(example = 3.2)]
    pub mean_return: f32,
    /// Mean zone steps per episode of the last 50 episodes.
    #[schema(example = 0.4)]
    pub social_penalty: f32,
}

/// What a finished run produced.
pub struct Trained {
    /// Q_s of every member, the first first: what [`Trained::onnx`] exports.
    pub q_s_members: Vec<Mlp>,
    pub q_t: Mlp,
    pub q_n: Option<Mlp>,
    pub curve: Vec<CurvePoint>,
    pub steps: usize,
    pub episodes: usize,
    pub updates: u64,
    pub wall_s: f64,
    pub steps_per_s: f64,
    pub updates_per_s: f64,
}

impl Trained {
    /// Q_s of the first member (the only one without an ensemble).
    pub fn q_s(&self) -> &Mlp {
        &self.q_s_members[0]
    }

    /// The exported model: the members' Q_s and their elementwise minimum, as one ONNX graph
    /// (a single network when there is one member).
    pub fn onnx(&self, producer: &str) -> Vec<u8> {
        crate::nn::min_ensemble_onnx(&self.q_s_members, producer)
    }
}

/// Why a run ended without a model.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error("invalid config: {0}")]
    Config(#[from] ConfigError),
    #[error("cancelled")]
    Cancelled,
    #[error("a training member failed: {0}")]
    Panicked(String),
}

/// The message of a panic payload (what `panic!` was given, when it was a string).
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panicked".into())
}

/// The training scale of a layout's features (folded into the first layer on export).
pub fn feature_scale(layout: Layout) -> Vec<f32> {
    match layout {
        Layout::PeopleEgo => crate::features::feature_scale(),
        Layout::PeopleEgoV2 => crate::features::feature_scale_v2(),
        Layout::PeopleEgoV3 => crate::features::feature_scale_v3(),
        Layout::QueueZone => crate::features::queue_zone::feature_scale(),
    }
}

fn scale_features(v: &mut [f32], scale: &[f32]) {
    v.iter_mut().zip(scale).for_each(|(x, s)| *x *= s);
}

/// Takes action `a` in `env` and stores its transition from `obs` (scaled features) in the
/// replay; with `all_actions`, first stores what each other action would have given from the
/// same state. Leaves the scaled features of the new state in `next` and returns the step.
#[allow(clippy::too_many_arguments)]
pub fn record_step(
    replay: &mut Replay,
    env: &mut Env<'_>,
    obs: &[f32],
    a: usize,
    discount: f32,
    all_actions: bool,
    scale: &[f32],
    next: &mut [f32],
) -> Step {
    if all_actions {
        for (b, &act) in Action::ALL.iter().enumerate() {
            if b == a {
                continue;
            }
            let st = env.peek(act);
            env.scene.features(env.layout, st.state, next);
            scale_features(next, scale);
            replay.push(obs, b, st.r_n, st.r_s, next, st.terminal, discount);
        }
    }
    let st = env.step(Action::ALL[a]);
    env.observe(next);
    scale_features(next, scale);
    replay.push(obs, a, st.r_n, st.r_s, next, st.terminal, discount);
    st
}

/// Trains on the config: `cfg.ensemble` members, member k with seed `cfg.seed + k` on a thread of
/// its own. Calls `on_progress` with the first member's progress about every `cfg.steps / 200`
/// steps and at the end; stops with `Cancelled` soon after `cancel` is set. The Q_T, Q_n and
/// learning curve returned are the first member's; episodes, updates and rates count all.
pub fn train(
    cfg: &TrainConfig,
    cancel: &AtomicBool,
    on_progress: &mut dyn FnMut(&Progress),
) -> Result<Trained, TrainError> {
    cfg.validate()?;
    let t0 = Instant::now();
    // a member that panics stops the others (through `stop`) and fails the run with its
    // message, rather than unwinding through the job and leaving it "running" for ever
    let stop = AtomicBool::new(false);
    let stopper = |k: usize, payload: Box<dyn std::any::Any + Send>| {
        stop.store(true, Ordering::Relaxed);
        format!("member {k}: {}", panic_message(payload.as_ref()))
    };
    let watched = &stop;
    let either = move || cancel.load(Ordering::Relaxed) || watched.load(Ordering::Relaxed);
    let (first, rest) = std::thread::scope(|s| {
        let others: Vec<_> = (1..cfg.ensemble)
            .map(|k| {
                let member = TrainConfig {
                    seed: cfg.seed.wrapping_add(k as u64),
                    ..cfg.clone()
                };
                let stopper = &stopper;
                let either = &either;
                s.spawn(move || {
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        train_member(&member, &either, &mut |_| {})
                    }))
                    .map_err(|p| stopper(k, p))
                })
            })
            .collect();
        let first = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            train_member(cfg, &either, on_progress)
        }))
        .map_err(|p| stopper(0, p));
        let rest: Vec<_> = others
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|p| Err(stopper(usize::MAX, p))))
            .collect();
        (first, rest)
    });
    if let Some(msg) = std::iter::once(&first)
        .chain(&rest)
        .find_map(|r| r.as_ref().err())
    {
        return Err(TrainError::Panicked(msg.clone()));
    }
    let mut t = first.expect("checked above")?;
    for other in rest {
        let o = other.expect("checked above")?;
        t.episodes += o.episodes;
        t.updates += o.updates;
        t.q_s_members.extend(o.q_s_members);
    }
    if cfg.ensemble > 1 {
        t.wall_s = t0.elapsed().as_secs_f64();
        t.steps_per_s = (t.steps * cfg.ensemble) as f64 / t.wall_s;
        t.updates_per_s = t.updates as f64 / t.wall_s;
    }
    Ok(t)
}

fn train_member(
    cfg: &TrainConfig,
    cancel: &dyn Fn() -> bool,
    on_progress: &mut dyn FnMut(&Progress),
) -> Result<Trained, TrainError> {
    let t0 = Instant::now();
    let mut rng = StdRng::seed_from_u64(cfg.seed);
    let mut sampler = SceneSampler::for_scenarios(cfg.scenes.clone(), &cfg.scenario_names());
    let layout = cfg.features.spec();
    let mut dqn = Dqn::new(layout.dim, cfg.dqn.clone(), cfg.seed);
    let dim = layout.dim;
    let scale = feature_scale(cfg.features);
    let (mut obs, mut next) = (vec![0.0f32; dim], vec![0.0f32; dim]);
    let scaled = |v: &mut [f32]| scale_features(v, &scale);
    let report_every = (cfg.steps / 200).max(100);
    let mut recent: std::collections::VecDeque<(f32, f32)> = Default::default();
    let mut curve = Vec::new();
    let mut losses = (0.0f32, 0.0f32, 0u32);
    let mut step = 0usize;
    let mut episodes = 0usize;
    let mut last = Progress::default();
    let mut emit = |step: usize,
                    episodes: usize,
                    eps: f32,
                    recent: &std::collections::VecDeque<(f32, f32)>,
                    losses: &mut (f32, f32, u32),
                    curve: &mut Vec<CurvePoint>| {
        let n = recent.len().max(1) as f32;
        let mean_return = recent.iter().map(|r| r.0).sum::<f32>() / n;
        let social_penalty = recent.iter().map(|r| r.1).sum::<f32>() / n;
        let elapsed = t0.elapsed().as_secs_f64();
        let sps = step as f64 / elapsed.max(1e-9);
        let p = Progress {
            step,
            total_steps: cfg.steps,
            episodes,
            epsilon: eps,
            mean_return,
            social_penalty,
            loss: if losses.2 > 0 {
                losses.0 / losses.2 as f32
            } else {
                0.0
            },
            loss_s: if losses.2 > 0 {
                losses.1 / losses.2 as f32
            } else {
                0.0
            },
            elapsed_s: elapsed,
            eta_s: (cfg.steps - step) as f64 / sps.max(1e-9),
            steps_per_s: sps,
        };
        *losses = (0.0, 0.0, 0);
        curve.push(CurvePoint {
            step,
            episodes,
            mean_return,
            social_penalty,
        });
        on_progress(&p);
        p
    };
    'run: while step < cfg.steps {
        let (scene, start) = sampler.sample(&mut rng);
        let mut env = Env::new(
            &scene,
            start,
            cfg.max_episode_steps,
            cfg.rewards,
            cfg.features,
        );
        env.observe(&mut obs);
        scaled(&mut obs);
        let (mut ret, mut pen) = (0.0f32, 0.0f32);
        loop {
            if cancel() {
                return Err(TrainError::Cancelled);
            }
            let eps = dqn.epsilon(step);
            let a = dqn.act(&obs, eps);
            let discount = if cfg.dqn.discount_per_metre {
                cfg.dqn.gamma.powf(scene.grid.geometry.resolution as f32)
            } else {
                cfg.dqn.gamma
            };
            let st = record_step(
                &mut dqn.replay,
                &mut env,
                &obs,
                a,
                discount,
                cfg.dqn.all_actions,
                &scale,
                &mut next,
            );
            ret += st.r_n + st.r_s;
            if st.r_s < 0.0 {
                pen += 1.0;
            }
            step += 1;
            if step > cfg.dqn.warmup && step.is_multiple_of(cfg.dqn.train_every) {
                let Losses { q_t, q_s, .. } = dqn.update();
                losses.0 += q_t;
                losses.1 += q_s;
                losses.2 += 1;
            }
            if step.is_multiple_of(report_every) {
                last = emit(step, episodes, eps, &recent, &mut losses, &mut curve);
            }
            if st.terminal || st.truncated {
                break;
            }
            if step >= cfg.steps {
                break 'run;
            }
            std::mem::swap(&mut obs, &mut next);
        }
        episodes += 1;
        recent.push_back((ret, pen));
        if recent.len() > 50 {
            recent.pop_front();
        }
    }
    if last.step != step {
        emit(
            step,
            episodes,
            dqn.epsilon(step),
            &recent,
            &mut losses,
            &mut curve,
        );
    }
    let wall = t0.elapsed().as_secs_f64();
    // the networks learned on scaled features; the exported ones take raw features
    Ok(Trained {
        q_s_members: vec![dqn.q_s.result().fold_input_scale(&scale)],
        q_t: dqn.q_t.result().fold_input_scale(&scale),
        q_n: dqn
            .q_n
            .as_ref()
            .map(|n| n.result().fold_input_scale(&scale)),
        curve,
        steps: step,
        episodes,
        updates: dqn.updates,
        wall_s: wall,
        steps_per_s: step as f64 / wall,
        updates_per_s: dqn.updates as f64 / wall,
    })
}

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
        features: {
            let l = cfg.features.spec();
            FeatureSpec {
                layout: l.name.into(),
                version: l.version,
                dim: l.dim,
                slots: l.slots,
            }
        },
        actions: crate::lattice::ACTION_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        k_s: cfg.rewards.k_s as f64,
        w: cfg.card.w,
        k_thresh: cfg.card.k_thresh,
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

/// Writes `<id>.onnx` and `<id>.json` into `dir` atomically: each goes to a temporary file that
/// is renamed into place, the card last, so a reader sees either no model or a whole one.
pub fn write_model(dir: &Path, card: &ModelCard, onnx: &[u8]) -> std::io::Result<()> {
    let mut card = card.clone();
    card.onnx_sha256 = Some(crate::model::sha256_hex(onnx));
    let card = &card;
    std::fs::create_dir_all(dir)?;
    let put = |name: &str, bytes: &[u8]| -> std::io::Result<()> {
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        std::fs::write(&tmp, bytes)?;
        std::fs::File::open(&tmp)?.sync_all()?;
        std::fs::rename(&tmp, dir.join(name))
    };
    put(&card.onnx, onnx)?;
    let mut text = serde_json::to_vec_pretty(card).expect("a card serialises");
    text.push(b'\n');
    put(&format!("{}.json", card.id), &text)
}

/// A card for `cfg` before training figures exist (for evaluating a model in memory).
pub fn placeholder_card(cfg: &TrainConfig) -> ModelCard {
    let t = Trained {
        q_s_members: Vec::new(),
        q_t: Mlp { layers: Vec::new() },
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

/// How the greedy Q_T policy does on `n` fresh episodes: (share reaching the goal, mean zone
/// steps per episode, mean return).
pub fn greedy_rollouts(q_t: &Mlp, cfg: &TrainConfig, n: usize, seed: u64) -> (f64, f64, f64) {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut sampler = SceneSampler::for_scenarios(
        SceneConfig {
            demo_fixed_start_episodes: 0,
            ..cfg.scenes.clone()
        },
        &cfg.scenario_names(),
    );
    let mut obs = vec![0.0f32; cfg.features.spec().dim];
    let (mut reached, mut zone, mut ret) = (0usize, 0usize, 0.0f64);
    for _ in 0..n {
        let (scene, start) = sampler.sample(&mut rng);
        let mut env = Env::new(
            &scene,
            start,
            cfg.max_episode_steps,
            cfg.rewards,
            cfg.features,
        );
        loop {
            env.observe(&mut obs);
            let q = q_t.forward(&obs, 1);
            let a = (0..4).fold(0, |b, k| if q[k] > q[b] { k } else { b });
            let st = env.step(Action::ALL[a]);
            ret += (st.r_n + st.r_s) as f64;
            if st.r_s < 0.0 {
                zone += 1;
            }
            if st.terminal {
                reached += 1;
            }
            if st.terminal || st.truncated {
                break;
            }
        }
    }
    (
        reached as f64 / n as f64,
        zone as f64 / n as f64,
        ret / n as f64,
    )
}

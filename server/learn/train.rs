//! A training run: the episode loop with progress and cancellation, an ensemble of members on
//! their own threads, and greedy rollouts of the result. Its config is `super::config`'s, its
//! card and model files `super::card`'s.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rand::{SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

pub use super::config::{CardDefaults, ConfigError, TrainCaps, TrainConfig};
use super::dqn::{Dqn, Losses, Replay};
use super::env::{Env, Step};
use super::sampler::SceneSampler;
use crate::features::Layout;
use crate::lattice::{ACTIONS, Action};
pub use crate::model::write_model;
use crate::nn::Mlp;
use crate::scenes::SceneConfig;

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
        Layout::PeopleEgoV4 => crate::features::feature_scale_v4(),
        Layout::PeopleCell => crate::features::feature_scale_cell(),
        Layout::PeopleSet => crate::features::feature_scale_set(),
        Layout::QueueZone => crate::features::queue_zone::feature_scale(),
    }
}

fn scale_features(v: &mut [f32], scale: &[f32]) {
    v.iter_mut().zip(scale).for_each(|(x, s)| *x *= s);
}

/// How a step's transitions go into the replay: their discount, whether every action's
/// transition from the state is stored (`all_actions`), and the training scale of the features.
pub struct Recorder<'a> {
    pub discount: f32,
    pub all_actions: bool,
    pub scale: &'a [f32],
}

impl Recorder<'_> {
    /// Takes action `a` in `env` and stores its transition from `obs` (scaled features) in the
    /// replay; with `all_actions`, first stores what each other action would have given from
    /// the same state. Leaves the scaled features of the new state in `next` and returns the
    /// step. A cell row's transitions are read from the block of the state's heading, and
    /// bootstrap on the next state's ([`Env::head`]).
    pub fn step(
        &self,
        replay: &mut Replay,
        env: &mut Env<'_>,
        obs: &[f32],
        a: usize,
        next: &mut [f32],
    ) -> Step {
        let head = env.head() * ACTIONS;
        if self.all_actions {
            for (b, &act) in Action::ALL.iter().enumerate() {
                if b == a {
                    continue;
                }
                // the features where and when that action would have left the agent
                let mut other = env.clone();
                let st = other.step(act);
                other.observe(next);
                scale_features(next, self.scale);
                let (r_n, r_s, done, gamma) = (st.r_n, st.r_s, st.terminal, self.discount);
                replay.push_at(obs, head + b, r_n, r_s, next, other.head(), done, gamma);
            }
        }
        let st = env.step(Action::ALL[a]);
        env.observe(next);
        scale_features(next, self.scale);
        let (r_n, r_s, done, gamma) = (st.r_n, st.r_s, st.terminal, self.discount);
        replay.push_at(obs, head + a, r_n, r_s, next, env.head(), done, gamma);
        st
    }
}

/// A member's progress as it trains: the last 50 episodes' returns and zone steps, the losses
/// since the last report, and the learning curve, turned into a [`Progress`] every report.
struct Meter<'c> {
    t0: Instant,
    total_steps: usize,
    recent: std::collections::VecDeque<(f32, f32)>,
    /// Sums of the Q_T and Q_s losses since the last report, and how many updates they are of.
    losses: (f32, f32, u32),
    curve: Vec<CurvePoint>,
    on_progress: &'c mut dyn FnMut(&Progress),
}

impl Meter<'_> {
    fn episode(&mut self, ret: f32, zone_steps: f32) {
        self.recent.push_back((ret, zone_steps));
        if self.recent.len() > 50 {
            self.recent.pop_front();
        }
    }

    fn update(&mut self, l: &Losses) {
        self.losses.0 += l.q_t;
        self.losses.1 += l.q_s;
        self.losses.2 += 1;
    }

    /// Reports the progress at `step`: to the callback, and as a point of the curve.
    fn report(&mut self, step: usize, episodes: usize, eps: f32) -> Progress {
        let n = self.recent.len().max(1) as f32;
        let mean_return = self.recent.iter().map(|r| r.0).sum::<f32>() / n;
        let social_penalty = self.recent.iter().map(|r| r.1).sum::<f32>() / n;
        let elapsed = self.t0.elapsed().as_secs_f64();
        let sps = step as f64 / elapsed.max(1e-9);
        let mean = |sum: f32| {
            if self.losses.2 > 0 {
                sum / self.losses.2 as f32
            } else {
                0.0
            }
        };
        let p = Progress {
            step,
            total_steps: self.total_steps,
            episodes,
            epsilon: eps,
            mean_return,
            social_penalty,
            loss: mean(self.losses.0),
            loss_s: mean(self.losses.1),
            elapsed_s: elapsed,
            eta_s: (self.total_steps - step) as f64 / sps.max(1e-9),
            steps_per_s: sps,
        };
        self.losses = (0.0, 0.0, 0);
        self.curve.push(CurvePoint {
            step,
            episodes,
            mean_return,
            social_penalty,
        });
        (self.on_progress)(&p);
        p
    }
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
    let mut dqn = Dqn::for_layout(cfg.features, cfg.dqn.clone(), cfg.seed);
    let dim = layout.dim;
    let scale = feature_scale(cfg.features);
    let (mut obs, mut next) = (vec![0.0f32; dim], vec![0.0f32; dim]);
    let scaled = |v: &mut [f32]| scale_features(v, &scale);
    let report_every = (cfg.steps / 200).max(100);
    let mut meter = Meter {
        t0,
        total_steps: cfg.steps,
        recent: Default::default(),
        losses: (0.0, 0.0, 0),
        curve: Vec::new(),
        on_progress,
    };
    let mut step = 0usize;
    let mut episodes = 0usize;
    let mut last = Progress::default();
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
            let a = dqn.act_at(&obs, env.head(), eps);
            let discount = if cfg.dqn.discount_per_metre {
                cfg.dqn.gamma.powf(scene.grid.geometry.resolution as f32)
            } else {
                cfg.dqn.gamma
            };
            let recorder = Recorder {
                discount,
                all_actions: cfg.dqn.all_actions,
                scale: &scale,
            };
            let st = recorder.step(&mut dqn.replay, &mut env, &obs, a, &mut next);
            ret += st.r_n + st.r_s;
            if st.r_s < 0.0 {
                pen += 1.0;
            }
            step += 1;
            if step > cfg.dqn.warmup && step.is_multiple_of(cfg.dqn.train_every) {
                meter.update(&dqn.update());
            }
            if step.is_multiple_of(report_every) {
                last = meter.report(step, episodes, eps);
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
        meter.episode(ret, pen);
    }
    if last.step != step {
        meter.report(step, episodes, dqn.epsilon(step));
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
        curve: meter.curve,
        steps: step,
        episodes,
        updates: dqn.updates,
        wall_s: wall,
        steps_per_s: step as f64 / wall,
        updates_per_s: dqn.updates as f64 / wall,
    })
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
            let q = &q[env.head() * ACTIONS..(env.head() + 1) * ACTIONS];
            let a = (0..ACTIONS).fold(0, |b, k| if q[k] > q[b] { k } else { b });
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

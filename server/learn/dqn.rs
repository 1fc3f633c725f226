//! DQN (replay buffer, target networks, Adam, Huber loss, ε-greedy on Q_T) that learns Q_T on
//! r_n + r_s and, as a side effect, Q_s on r_s alone — bootstrapped with Q_T's greedy action.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};

use crate::lattice::ACTIONS;
use crate::nn::{Adam, Mlp};

/// Learner settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct DqnConfig {
    /// Hidden layer widths of every network (of its trunk, after a set encoder).
    pub hidden: Vec<usize>,
    /// With a `people-set` layout: the set encoder's layer widths, applied alike to every
    /// person's block, the last the width of the pooled embedding. Other layouts ignore it.
    pub encoder: Vec<usize>,
    pub lr: f32,
    pub gamma: f32,
    pub batch: usize,
    pub buffer: usize,
    /// Steps of pure exploration before learning starts.
    pub warmup: usize,
    /// Environment steps per gradient update.
    pub train_every: usize,
    /// Gradient updates between target network copies.
    pub target_every: usize,
    pub eps_start: f32,
    pub eps_end: f32,
    /// Steps over which ε decays linearly.
    pub eps_decay_steps: usize,
    /// Huber loss threshold.
    pub huber: f32,
    /// Global gradient-norm clip.
    pub clip_norm: f32,
    /// Also learn Q_n on r_n the same way (a sanity check: Q_n + Q_s ≈ Q_T).
    pub learn_q_n: bool,
    /// Read `gamma` as a discount per metre travelled: a step at resolution r is discounted by
    /// gamma^r, so the horizon is the same distance at every resolution.
    pub discount_per_metre: bool,
    /// Store the transitions of every action from each visited state, not only the taken one
    /// (the environment is deterministic and known): the planner queries Q_s for every action
    /// near the queue, and the moves that would enter the zone are the ones a policy avoids.
    pub all_actions: bool,
    /// Step size of a Polyak average of each network's weights, updated after every gradient
    /// step; the average, not the last iterate, is what training returns. 0 turns it off.
    /// The last iterate carries the noise of its last few hundred minibatches, and the planner
    /// reads the cost map's edges, where that noise shows.
    pub polyak: f32,
}

crate::strict::objects_only!(DqnConfig, "a DQN configuration table", serialize);

impl Default for DqnConfig {
    fn default() -> Self {
        DqnConfig {
            // the shipped model's settings (models/queue-v8.toml, where the why is)
            hidden: vec![128, 128],
            encoder: vec![32, 32],
            lr: 1e-3,
            gamma: 0.2,
            batch: 64,
            buffer: 300_000,
            warmup: 1_000,
            train_every: 2,
            target_every: 500,
            eps_start: 1.0,
            eps_end: 0.1,
            eps_decay_steps: 300_000,
            huber: 1.0,
            clip_norm: 10.0,
            learn_q_n: false,
            discount_per_metre: false,
            all_actions: true,
            polyak: 0.002,
        }
    }
}

/// Experience replay: a ring buffer of transitions, stored column-wise.
#[derive(Debug, Clone)]
pub struct Replay {
    dim: usize,
    cap: usize,
    len: usize,
    next: usize,
    obs: Vec<f32>,
    next_obs: Vec<f32>,
    /// The output the transition's Q-value is read from: the action, or for a cell layout's
    /// networks (8 headings × 4 actions a row) the state's heading block × 4 + the action.
    action: Vec<u8>,
    /// The block of the next state's Q-values among the next row's outputs (0 for a state row).
    next_head: Vec<u8>,
    r_n: Vec<f32>,
    r_s: Vec<f32>,
    /// 1 for a terminal transition (goal reached), 0 otherwise (time-limit truncations bootstrap).
    done: Vec<f32>,
    /// The discount of each transition.
    discount: Vec<f32>,
}

/// A sampled minibatch, one column per transition.
#[derive(Debug, Clone)]
pub struct Batch {
    pub obs: DMatrix<f32>,
    pub next_obs: DMatrix<f32>,
    /// The output each transition's Q-value is read from.
    pub action: Vec<usize>,
    /// The block of 4 outputs of each next state's Q-values.
    pub next_head: Vec<usize>,
    pub r_n: Vec<f32>,
    pub r_s: Vec<f32>,
    pub done: Vec<f32>,
    pub discount: Vec<f32>,
}

impl Replay {
    pub fn new(dim: usize, cap: usize) -> Self {
        Replay {
            dim,
            cap,
            len: 0,
            next: 0,
            obs: vec![0.0; dim * cap],
            next_obs: vec![0.0; dim * cap],
            action: vec![0; cap],
            next_head: vec![0; cap],
            r_n: vec![0.0; cap],
            r_s: vec![0.0; cap],
            done: vec![0.0; cap],
            discount: vec![0.0; cap],
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Stores a transition of a state row (its 4 outputs are the state's).
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        obs: &[f32],
        action: usize,
        r_n: f32,
        r_s: f32,
        next_obs: &[f32],
        terminal: bool,
        discount: f32,
    ) {
        self.push_at(obs, action, r_n, r_s, next_obs, 0, terminal, discount)
    }

    /// Stores a transition whose Q-value is output `output` of `obs`'s row and whose next
    /// state's Q-values are block `next_head` (outputs `4·next_head..4·next_head + 4`) of
    /// `next_obs`'s: a cell row's networks give every heading's Q-values at once.
    #[allow(clippy::too_many_arguments)]
    pub fn push_at(
        &mut self,
        obs: &[f32],
        output: usize,
        r_n: f32,
        r_s: f32,
        next_obs: &[f32],
        next_head: usize,
        terminal: bool,
        discount: f32,
    ) {
        let k = self.next;
        let d = self.dim;
        self.obs[k * d..(k + 1) * d].copy_from_slice(obs);
        self.next_obs[k * d..(k + 1) * d].copy_from_slice(next_obs);
        self.action[k] = output as u8;
        self.next_head[k] = next_head as u8;
        self.r_n[k] = r_n;
        self.r_s[k] = r_s;
        self.done[k] = if terminal { 1.0 } else { 0.0 };
        self.discount[k] = discount;
        self.next = (self.next + 1) % self.cap;
        self.len = (self.len + 1).min(self.cap);
    }

    /// `n` transitions drawn uniformly with replacement.
    pub fn sample(&self, rng: &mut StdRng, n: usize) -> Batch {
        let d = self.dim;
        let idx: Vec<usize> = (0..n).map(|_| rng.random_range(0..self.len)).collect();
        let mut obs = DMatrix::zeros(d, n);
        let mut next_obs = DMatrix::zeros(d, n);
        for (c, &k) in idx.iter().enumerate() {
            obs.column_mut(c)
                .copy_from_slice(&self.obs[k * d..(k + 1) * d]);
            next_obs
                .column_mut(c)
                .copy_from_slice(&self.next_obs[k * d..(k + 1) * d]);
        }
        Batch {
            obs,
            next_obs,
            action: idx.iter().map(|&k| self.action[k] as usize).collect(),
            next_head: idx.iter().map(|&k| self.next_head[k] as usize).collect(),
            r_n: idx.iter().map(|&k| self.r_n[k]).collect(),
            r_s: idx.iter().map(|&k| self.r_s[k]).collect(),
            done: idx.iter().map(|&k| self.done[k]).collect(),
            discount: idx.iter().map(|&k| self.discount[k]).collect(),
        }
    }
}

/// Index of the largest of the 4 values of block `heads[c]` of each column `c`.
pub fn argmax_blocks(q: &DMatrix<f32>, heads: &[usize]) -> Vec<usize> {
    q.column_iter()
        .zip(heads)
        .map(|(c, &h)| best_of(&c.as_slice()[h * ACTIONS..(h + 1) * ACTIONS]))
        .collect()
}

/// Index of the largest value (the first of ties).
fn best_of(q: &[f32]) -> usize {
    let mut best = 0;
    for a in 1..q.len() {
        if q[a] > q[best] {
            best = a;
        }
    }
    best
}

/// The bootstrap targets of one batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Targets {
    pub q_t: Vec<f32>,
    pub q_s: Vec<f32>,
    pub q_n: Vec<f32>,
    /// Q_T's greedy action in each next state (0–3, within its block): the one every value
    /// bootstraps on.
    pub greedy: Vec<usize>,
}

/// y_T = r_n + r_s + γ(1−done)·Q_T⁻(s′, a*), y_s = r_s + γ(1−done)·Q_s⁻(s′, a*) and
/// y_n = r_n + γ(1−done)·Q_n⁻(s′, a*), with a* = argmax_a Q_T(s′, a) of the online Q_T and γ
/// each transition's discount; s′'s values are the 4 of its block (`b.next_head`).
/// Q_s bootstraps on Q_T's choice, not its own max: it must estimate the social cost of the
/// navigation policy, not of a policy that only avoids people.
pub fn targets(
    b: &Batch,
    qt_online_next: &DMatrix<f32>,
    qt_target_next: &DMatrix<f32>,
    qs_target_next: &DMatrix<f32>,
    qn_target_next: Option<&DMatrix<f32>>,
) -> Targets {
    let greedy = argmax_blocks(qt_online_next, &b.next_head);
    let n = greedy.len();
    let mut t = Targets {
        q_t: Vec::with_capacity(n),
        q_s: Vec::with_capacity(n),
        q_n: Vec::with_capacity(n),
        greedy,
    };
    for c in 0..n {
        let a = b.next_head[c] * ACTIONS + t.greedy[c];
        let keep = b.discount[c] * (1.0 - b.done[c]);
        t.q_t
            .push(b.r_n[c] + b.r_s[c] + keep * qt_target_next[(a, c)]);
        t.q_s.push(b.r_s[c] + keep * qs_target_next[(a, c)]);
        if let Some(qn) = qn_target_next {
            t.q_n.push(b.r_n[c] + keep * qn[(a, c)]);
        }
    }
    t
}

/// One network with its target copy and optimiser.
#[derive(Debug, Clone)]
pub struct Learned {
    pub online: Mlp,
    pub target: Mlp,
    /// The Polyak average of `online`, when `polyak` > 0.
    pub average: Option<Mlp>,
    polyak: f32,
    opt: Adam,
}

impl Learned {
    fn new(net: Mlp, cfg: &DqnConfig) -> Self {
        Learned {
            target: net.clone(),
            average: (cfg.polyak > 0.0).then(|| net.clone()),
            polyak: cfg.polyak,
            opt: Adam::new(&net, cfg.lr, Some(cfg.clip_norm)),
            online: net,
        }
    }

    /// The network training hands out: the Polyak average when there is one.
    pub fn result(&self) -> &Mlp {
        self.average.as_ref().unwrap_or(&self.online)
    }

    /// One Huber-loss gradient step on Q(s, a) (output `actions[c]` of row `c`) towards `y`;
    /// returns the mean loss.
    fn fit(&mut self, obs: &DMatrix<f32>, actions: &[usize], y: &[f32], huber: f32) -> f32 {
        let n = actions.len();
        let (q, cache) = self.online.forward_train(obs.clone());
        let mut grad = DMatrix::zeros(q.nrows(), n);
        let mut loss = 0.0;
        for c in 0..n {
            let d = q[(actions[c], c)] - y[c];
            loss += if d.abs() <= huber {
                0.5 * d * d
            } else {
                huber * (d.abs() - 0.5 * huber)
            };
            grad[(actions[c], c)] = d.clamp(-huber, huber) / n as f32;
        }
        let g = self.online.backward(&cache, grad);
        self.opt.step(&mut self.online, &g);
        if let Some(avg) = &mut self.average {
            avg.ema_toward(&self.online, self.polyak);
        }
        loss / n as f32
    }

    fn sync(&mut self) {
        self.target = self.online.clone();
    }
}

/// Losses of one update.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Losses {
    pub q_t: f32,
    pub q_s: f32,
    pub q_n: f32,
}

/// The agent: Q_T picks every action; Q_s (and optionally Q_n) learn alongside in separate
/// networks, so nothing of Q_s shapes Q_T.
pub struct Dqn {
    pub cfg: DqnConfig,
    pub q_t: Learned,
    pub q_s: Learned,
    pub q_n: Option<Learned>,
    pub replay: Replay,
    pub updates: u64,
    rng: StdRng,
}

impl Dqn {
    /// An agent of state rows (4 outputs a row).
    pub fn new(dim: usize, cfg: DqnConfig, seed: u64) -> Self {
        Dqn::with_outputs(dim, ACTIONS, cfg, seed)
    }

    /// An agent whose networks give `outputs` Q-values a row: 4, or a cell row's 8 headings × 4.
    pub fn with_outputs(dim: usize, outputs: usize, cfg: DqnConfig, seed: u64) -> Self {
        Dqn::build(dim, outputs, None, cfg, seed)
    }

    /// An agent of `layout`'s rows: set networks ([`DqnConfig::encoder`]) for a set layout,
    /// plain ones otherwise.
    pub fn for_layout(layout: crate::features::Layout, cfg: DqnConfig, seed: u64) -> Self {
        let spec = layout.spec();
        let set = layout.set_shape(cfg.encoder.len());
        Dqn::build(spec.dim, spec.outputs, set, cfg, seed)
    }

    fn build(
        dim: usize,
        outputs: usize,
        set: Option<crate::nn::SetShape>,
        cfg: DqnConfig,
        seed: u64,
    ) -> Self {
        let mut widths = vec![dim];
        widths.extend(&cfg.hidden);
        widths.push(outputs);
        let net = |seed: u64| match set {
            Some(shape) => Mlp::seeded_set(shape, &cfg.encoder, &cfg.hidden, outputs, seed),
            None => Mlp::seeded(&widths, seed),
        };
        let q_t = Learned::new(net(seed ^ 0x51), &cfg);
        let q_s = Learned::new(net(seed ^ 0x52), &cfg);
        let q_n = cfg.learn_q_n.then(|| Learned::new(net(seed ^ 0x53), &cfg));
        Dqn {
            replay: Replay::new(dim, cfg.buffer),
            cfg,
            q_t,
            q_s,
            q_n,
            updates: 0,
            rng: StdRng::seed_from_u64(seed ^ 0xd9),
        }
    }

    /// ε-greedy on Q_T.
    pub fn act(&mut self, obs: &[f32], eps: f32) -> usize {
        self.act_at(obs, 0, eps)
    }

    /// ε-greedy on Q_T's block `head` of the row (the state's heading in a cell row).
    pub fn act_at(&mut self, obs: &[f32], head: usize, eps: f32) -> usize {
        if self.rng.random::<f32>() < eps {
            return self.rng.random_range(0..ACTIONS);
        }
        let q = self.q_t.online.forward(obs, 1);
        best_of(&q[head * ACTIONS..(head + 1) * ACTIONS])
    }

    pub fn epsilon(&self, step: usize) -> f32 {
        let c = &self.cfg;
        let frac = (step as f32 / c.eps_decay_steps.max(1) as f32).min(1.0);
        c.eps_start + (c.eps_end - c.eps_start) * frac
    }

    /// One gradient update of every network from a replay batch.
    pub fn update(&mut self) -> Losses {
        let b = self.replay.sample(&mut self.rng, self.cfg.batch);
        let qt_on = self.q_t.online.forward_cols(&b.next_obs);
        let qt_tg = self.q_t.target.forward_cols(&b.next_obs);
        let qs_tg = self.q_s.target.forward_cols(&b.next_obs);
        let qn_tg = self
            .q_n
            .as_ref()
            .map(|n| n.target.forward_cols(&b.next_obs));
        let y = targets(&b, &qt_on, &qt_tg, &qs_tg, qn_tg.as_ref());
        let h = self.cfg.huber;
        let mut l = Losses {
            q_t: self.q_t.fit(&b.obs, &b.action, &y.q_t, h),
            q_s: self.q_s.fit(&b.obs, &b.action, &y.q_s, h),
            q_n: 0.0,
        };
        if let Some(n) = &mut self.q_n {
            l.q_n = n.fit(&b.obs, &b.action, &y.q_n, h);
        }
        self.updates += 1;
        if self.updates.is_multiple_of(self.cfg.target_every as u64) {
            self.q_t.sync();
            self.q_s.sync();
            if let Some(n) = &mut self.q_n {
                n.sync();
            }
        }
        l
    }
}

//! The episodic gridmap environment: the shared motion model, queue zone and features, with the
//! paper's rewards r_n = k_g at the goal, else d_{t−1} − d_t − k_r (d in cells), and r_s = −k_s
//! in the zone. The zone is the reward's virtual obstacle; the agent observes only the goal and
//! the people (`crate::features`).

use serde::{Deserialize, Serialize};

use crate::features::{Layout, PeopleEgo, ZoneReader};
use crate::lattice::{Action, Lattice, State, yaw_of};
use crate::scenario::Zone;
use crate::scene::{Scene, SceneError};
use crate::scenes::Judged;

/// Reward constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct Rewards {
    /// Reward for reaching the goal.
    pub k_g: f32,
    /// Cost per step, so that shorter episodes pay more.
    pub k_r: f32,
    /// Social penalty per step whose destination lies in the queue zone.
    pub k_s: f32,
}

crate::strict::objects_only!(Rewards, "a rewards table", serialize);

impl Default for Rewards {
    fn default() -> Self {
        Rewards {
            // small next to k_s: with a large goal reward a discounted Q_T prefers cutting a short
            // stretch of zone to a detour, and that policy's Q_s marks the whole queue's surroundings
            k_g: 2.0,
            k_r: 0.05,
            k_s: 2.0,
        }
    }
}

/// A scene made ready for episodes: the scene judged by the layers its reward reads
/// ([`Judged`], read through `Deref`), and the goal and the people as the features read them.
#[derive(Clone)]
pub struct EnvScene {
    pub judged: Judged,
    /// The goal and the people as the features read them.
    pub people: PeopleEgo,
    /// What the zone-reading ablation's features read (the queue layer's zone), if any.
    pub zone_reader: Option<std::sync::Arc<dyn ZoneReader>>,
}

impl std::ops::Deref for EnvScene {
    type Target = Judged;

    fn deref(&self) -> &Judged {
        &self.judged
    }
}

impl std::fmt::Debug for EnvScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvScene")
            .field("scene", &self.scene)
            .field("layers", &self.layer_names())
            .finish_non_exhaustive()
    }
}

impl EnvScene {
    /// The scene with the queue's layer alone (the paper's scenario).
    pub fn new(scene: Scene) -> Result<EnvScene, SceneError> {
        EnvScene::with_layers(scene, &[crate::scenario::queue::NAME])
    }

    /// The scene with the named scenarios' layers, each at its defaults.
    pub fn with_layers(scene: Scene, layers: &[&str]) -> Result<EnvScene, SceneError> {
        let judged = Judged::new(scene, layers)?;
        Ok(EnvScene {
            zone_reader: judged.layers.zone_reader(),
            people: PeopleEgo::new(judged.goal, &judged.scene.people),
            judged,
        })
    }

    /// The features of a state in `layout`: the planner's own, from the goal and the people
    /// (or, for the zone-reading ablation only, from the queue zone).
    pub fn features(&self, layout: Layout, s: State, out: &mut [f32]) {
        let geo = &self.grid.geometry;
        let (pos, yaw) = (geo.center(s.i, s.j), yaw_of(s.h));
        match layout {
            Layout::PeopleEgo => self.people.write(pos, yaw, geo.resolution, out),
            Layout::PeopleEgoV2 => self.people.write_v2(pos, yaw, geo.resolution, out),
            Layout::PeopleEgoV3 => self.people.write_v3(pos, yaw, geo.resolution, out),
            Layout::QueueZone => match &self.zone_reader {
                Some(q) => q.write(pos, yaw, geo.resolution, out),
                None => out.fill(0.0),
            },
        }
    }

    /// Distance to the goal in cells (metres over the resolution), so that a step's progress,
    /// and with it every reward, has the same scale at every resolution.
    fn goal_distance(&self, s: State) -> f32 {
        let g = &self.grid.geometry;
        ((g.center(s.i, s.j) - self.goal).norm() / g.resolution) as f32
    }
}

/// What one step gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub state: State,
    /// Navigation reward r_n.
    pub r_n: f32,
    /// Social reward r_s (0 or −k_s).
    pub r_s: f32,
    /// The goal was reached: the episode ends and nothing is bootstrapped.
    pub terminal: bool,
    /// The step limit was reached: the episode ends, but the value is bootstrapped.
    pub truncated: bool,
}

/// One episode in one scene.
#[derive(Debug, Clone)]
pub struct Env<'s> {
    pub scene: &'s EnvScene,
    pub state: State,
    pub t: usize,
    pub max_steps: usize,
    pub rewards: Rewards,
    /// The features `observe` writes.
    pub layout: Layout,
    lattice: Lattice<'s>,
}

impl<'s> Env<'s> {
    pub fn new(
        scene: &'s EnvScene,
        start: State,
        max_steps: usize,
        rewards: Rewards,
        layout: Layout,
    ) -> Self {
        Env {
            scene,
            state: start,
            t: 0,
            max_steps,
            rewards,
            layout,
            lattice: Lattice::new(&scene.grid, 0.0),
        }
    }

    pub fn observe(&self, out: &mut [f32]) {
        debug_assert_eq!(out.len(), self.layout.spec().dim);
        self.scene.features(self.layout, self.state, out);
    }

    /// What taking `a` would give, without taking it.
    pub fn peek(&self, a: Action) -> Step {
        self.clone().step(a)
    }

    /// Takes an action. A move into a blocked cell or off the map leaves the pose unchanged
    /// and still counts as a step.
    pub fn step(&mut self, a: Action) -> Step {
        let d_prev = self.scene.goal_distance(self.state);
        let next = self.lattice.step(self.state, a).unwrap_or(self.state);
        self.state = next;
        self.t += 1;
        let reached = (next.i, next.j) == self.scene.goal_cell;
        let r_n = if reached {
            self.rewards.k_g
        } else {
            d_prev - self.scene.goal_distance(next) - self.rewards.k_r
        };
        let r_s = if self.scene.in_zone(next) {
            -self.rewards.k_s
        } else {
            0.0
        };
        Step {
            state: next,
            r_n,
            r_s,
            terminal: reached,
            truncated: !reached && self.t >= self.max_steps,
        }
    }
}

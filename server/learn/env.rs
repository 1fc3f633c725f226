//! The episodic gridmap environment: the shared motion model, queue zone and features, with the
//! paper's rewards r_n = k_g at the goal, else d_{t−1} − d_t − k_r (d in cells), and r_s = −k_s
//! in the zone. The zone is the reward's virtual obstacle; the agent observes only the goal and
//! the people (`crate::features`).

use serde::{Deserialize, Serialize};

use crate::features::{Layout, PeopleEgo, ZoneReader};
use crate::grid::{Grid, Vec2};
use crate::lattice::{Action, Lattice, State, heading_of, yaw_of};
use crate::scenario::violates_at;
use crate::scenario::{Layers, SceneInput, Zone};
use crate::scene::{DEFAULT_PERSON_RADIUS, Scene, SceneError};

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

/// A scene made ready for episodes: its grid, the layers its reward reads and their zone cells.
#[derive(Clone)]
pub struct EnvScene {
    pub scene: Scene,
    pub grid: Grid,
    /// The scenarios whose zones are the reward's virtual obstacles.
    pub layers: std::sync::Arc<Layers>,
    /// The goal and the people as the features read them.
    pub people: PeopleEgo,
    pub goal: Vec2,
    pub goal_cell: (usize, usize),
    /// Per cell: whether a state there violates the zone (the goal cell never does).
    pub zone: Vec<bool>,
    /// What the zone-reading ablation's features read (the queue layer's zone), if any.
    pub zone_reader: Option<std::sync::Arc<dyn ZoneReader>>,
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
        scene.validate_numbers()?;
        let grid = Grid::build(scene.view(), DEFAULT_PERSON_RADIUS)?;
        let geo = grid.geometry;
        let goal = Vec2::new(scene.goal.x, scene.goal.y);
        let goal_cell = geo.cell_at(goal.x, goal.y).expect("checked by Grid::build");
        let layers = Layers::only(
            &SceneInput {
                goal,
                people: &scene.people,
                geometry: &geo,
            },
            layers,
        );
        let mut zone = vec![false; geo.cells()];
        if let Some((lo, hi)) = layers.bounds() {
            for (i, j) in crate::grid::CellRect::covering(&geo, lo, hi, 1).iter() {
                zone[geo.index(i, j)] = violates_at(&geo, &layers, goal_cell, i, j);
            }
        }
        Ok(EnvScene {
            zone_reader: layers.zone_reader(),
            people: PeopleEgo::new(goal, &scene.people),
            scene,
            grid,
            layers: std::sync::Arc::new(layers),
            goal,
            goal_cell,
            zone,
        })
    }

    /// The names of the layers the reward reads.
    pub fn layer_names(&self) -> Vec<&'static str> {
        self.layers.layers.iter().map(|l| l.scenario()).collect()
    }

    pub fn in_zone(&self, s: State) -> bool {
        self.zone[self.grid.geometry.index(s.i, s.j)]
    }

    pub fn is_free(&self, i: usize, j: usize) -> bool {
        !self.grid.is_blocked(self.grid.geometry.index(i, j))
    }

    /// The lattice state of the scene's start pose.
    pub fn start_state(&self) -> State {
        let g = self.grid.geometry;
        let (i, j) = g
            .cell_at(self.scene.start.x, self.scene.start.y)
            .expect("checked by Grid::build");
        State {
            i,
            j,
            h: heading_of(self.scene.start.yaw),
        }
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

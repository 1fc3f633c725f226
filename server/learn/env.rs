//! The episodic gridmap environment: the shared motion model, queue zone and features, with the
//! paper's rewards r_n = k_g at the goal, else d_{t−1} − d_t − k_r (d in cells), and r_s = −k_s
//! in the zone. The zone is the reward's virtual obstacle; the agent observes only the goal and
//! the people (`crate::features`). In an episode whose people move ([`Timeline`]) the agent's
//! clock runs as the planner's does, and the zone and the features are those of the people
//! where they are when the agent is where it is.

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use crate::features::{Layout, PeopleEgo, ZoneReader};
use crate::lattice::{Action, Clock, Lattice, State, slice_of, yaw_of};
use crate::predict::Predictor;
use crate::scenario::{Layers, SceneInput, Zone, violates_at};
use crate::scene::{Person, Scene, SceneError};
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
    pub zone_reader: Option<Arc<dyn ZoneReader>>,
    /// Where the people are as time passes, in an episode whose people move.
    pub timeline: Option<Arc<Timeline>>,
}

/// People who move through an episode: the scene's people every `slice_s` seconds as `future`
/// has them (the planner's predictor, or a simulated crowd's truth), each slice with its own
/// reading by the reward's layers and the features' reading of its people. The agent's time is
/// the planner's [`Clock`] over the actions it took, and a state is judged, and seen, in the
/// slice its arrival time falls in ([`slice_of`], as the space-time search does); after the
/// last slice the people stay where they are.
pub struct Timeline {
    pub clock: Clock,
    pub slice_s: f64,
    slices: Vec<Slice>,
}

struct Slice {
    people: PeopleEgo,
    layers: Layers,
    /// The people of the slice (for tests and figures).
    seen: Vec<Person>,
}

impl Timeline {
    /// The scene's people every `slice_s` seconds up to `horizon_s`, read by `layers` (at their
    /// defaults, as the static reward is). Someone `future` cannot place has left the scene.
    pub fn new(
        judged: &Judged,
        future: &dyn Predictor,
        clock: Clock,
        slice_s: f64,
        horizon_s: f64,
    ) -> Timeline {
        let n = (horizon_s / slice_s).round().max(0.0) as usize + 1;
        let layers = judged.layer_names();
        let slices = (0..n)
            .map(|k| {
                let seen: Vec<Person> = future
                    .predict(&judged.scene.people, k as f64 * slice_s)
                    .into_iter()
                    .flatten()
                    .collect();
                let input = SceneInput {
                    goal: judged.goal,
                    people: &seen,
                    geometry: &judged.grid.geometry,
                    // the truth of the episode, not a prediction of it
                    ahead_s: 0.0,
                };
                Slice {
                    people: PeopleEgo::new(judged.goal, &seen),
                    layers: Layers::only(&input, &layers),
                    seen,
                }
            })
            .collect();
        Timeline {
            clock,
            slice_s,
            slices,
        }
    }

    /// How many slices there are (≥ 1).
    pub fn len(&self) -> usize {
        self.slices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slices.is_empty()
    }

    /// The slice of a time.
    pub fn slice_at(&self, t: f64) -> usize {
        slice_of(t, self.slice_s, self.slices.len())
    }

    /// The people in a slice.
    pub fn people(&self, slice: usize) -> &[Person] {
        &self.slices[slice].seen
    }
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
        Ok(EnvScene::of(judged))
    }

    fn of(judged: Judged) -> EnvScene {
        EnvScene {
            zone_reader: judged.layers.zone_reader(),
            people: PeopleEgo::new(judged.goal, &judged.scene.people),
            judged,
            timeline: None,
        }
    }

    /// The scene with the named scenarios' layers, its people moving as `future` has them for
    /// `horizon_s` seconds, timed by `clock` and read every `slice_s` seconds ([`Timeline`]).
    pub fn moving(
        scene: Scene,
        layers: &[&str],
        future: &dyn Predictor,
        clock: Clock,
        slice_s: f64,
        horizon_s: f64,
    ) -> Result<EnvScene, SceneError> {
        let judged = Judged::moving(scene, layers)?;
        let timeline = Timeline::new(&judged, future, clock, slice_s, horizon_s);
        let mut env = EnvScene::of(judged);
        env.timeline = Some(Arc::new(timeline));
        Ok(env)
    }

    /// Whether a state arriving in `slice` is in the reward's zone (the static zone without a
    /// timeline).
    pub fn in_zone_at(&self, s: State, slice: usize) -> bool {
        match &self.timeline {
            Some(tl) => violates_at(
                &self.grid.geometry,
                &tl.slices[slice].layers,
                self.goal_cell,
                s.i,
                s.j,
            ),
            None => self.in_zone(s),
        }
    }

    /// The features of a state in `layout`: the planner's own, from the goal and the people
    /// (or, for the zone-reading ablation only, from the queue zone).
    pub fn features(&self, layout: Layout, s: State, out: &mut [f32]) {
        self.features_at(layout, s, 0, out)
    }

    /// The features of a state the agent reaches in `slice`: the people where they are then.
    pub fn features_at(&self, layout: Layout, s: State, slice: usize, out: &mut [f32]) {
        let geo = &self.grid.geometry;
        let (pos, yaw) = (geo.center(s.i, s.j), yaw_of(s.h));
        let people = match &self.timeline {
            Some(tl) => &tl.slices[slice].people,
            None => &self.people,
        };
        match layout {
            Layout::PeopleEgo => people.write(pos, yaw, geo.resolution, out),
            Layout::PeopleEgoV2 => people.write_v2(pos, yaw, geo.resolution, out),
            Layout::PeopleEgoV3 => people.write_v3(pos, yaw, geo.resolution, out),
            Layout::PeopleEgoV4 => people.write_v4(pos, yaw, geo.resolution, out),
            Layout::PeopleCell => people.write_cell_row(pos, geo.resolution, out),
            Layout::PeopleSet => people.write_set(pos, yaw, geo.resolution, out),
            Layout::QueueZone => match &self.zone_reader {
                Some(q) => q.write(pos, yaw, geo.resolution, out),
                None => out.fill(0.0),
            },
        }
    }

    /// Which block of a row's outputs holds a state's Q-values: its heading's in the frame of
    /// a cell row ([`crate::features::frame_heading`]), 0 for a state row (its 4 outputs are
    /// the state's).
    pub fn head_at(&self, layout: Layout, s: State, slice: usize) -> usize {
        if !layout.per_cell() {
            return 0;
        }
        let people = match &self.timeline {
            Some(tl) => &tl.slices[slice].people,
            None => &self.people,
        };
        crate::features::frame_heading(s.h, people.quarter())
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
    /// Seconds since the episode began, by the timeline's clock (0 in a static scene).
    pub time_s: f64,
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
            time_s: 0.0,
            max_steps,
            rewards,
            layout,
            lattice: Lattice::new(&scene.grid, 0.0),
        }
    }

    pub fn observe(&self, out: &mut [f32]) {
        debug_assert_eq!(out.len(), self.layout.spec().dim);
        self.scene
            .features_at(self.layout, self.state, self.slice(), out);
    }

    /// Which block of the row's outputs holds the agent's Q-values now ([`EnvScene::head_at`]).
    pub fn head(&self) -> usize {
        self.scene.head_at(self.layout, self.state, self.slice())
    }

    /// The timeline's slice the agent is in now (0 in a static scene).
    pub fn slice(&self) -> usize {
        self.scene
            .timeline
            .as_ref()
            .map_or(0, |tl| tl.slice_at(self.time_s))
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
        if let Some(tl) = &self.scene.timeline {
            // a blocked move takes the time of the move: the agent stood still meanwhile
            self.time_s += tl
                .clock
                .duration(a, self.state.h, self.scene.grid.geometry.resolution);
        }
        self.state = next;
        self.t += 1;
        let reached = (next.i, next.j) == self.scene.goal_cell;
        let r_n = if reached {
            self.rewards.k_g
        } else {
            d_prev - self.scene.goal_distance(next) - self.rewards.k_r
        };
        let r_s = if self.scene.in_zone_at(next, self.slice()) {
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

//! What the training scenes look like: the knobs every norm's generator shares (window, walls,
//! origin, starts), the queue's own beside them (resolutions, cells, lengths, spacing, …: they
//! came first, and cards record them there), and a section for each other norm.

use serde::{Deserialize, Serialize};

/// What scenes training episodes see. Since a model sees only the goal and the people, the
/// scenes hold everything evaluation holds: bystanders near the queue, queues longer than the
/// feature slots, people facing any way, nobody queueing, tight and loose spacing, walls and
/// corridors, 0.05–1 m cells and maps whose origin is not 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct SceneConfig {
    /// Share of episodes on the paper's 30×30 demo; the rest are random queues.
    pub demo_fraction: f64,
    /// The first this many demo episodes start at the bottom left, as in the paper.
    pub demo_fixed_start_episodes: u64,
    /// Resolutions (m/cell) for random scenes, each entry drawn equally often (so a value
    /// listed twice comes up twice as often).
    pub resolutions: Vec<f64>,
    /// Side of a random scene's window, metres (uniform in [min, max]).
    pub window_m: [f64; 2],
    /// Cells per side are clamped to this range.
    pub cells: [usize; 2],
    /// Queue length range (people).
    pub queue_len: [usize; 2],
    /// Spacing between consecutive people, metres.
    pub spacing_m: [f64; 2],
    /// Lateral jitter of each person, metres.
    pub lateral_jitter_m: f64,
    /// Largest bend between consecutive queue links, degrees.
    pub bend_deg: f64,
    /// Probability that nobody queues: people stand about, none near the goal.
    pub no_queue_prob: f64,
    /// Bystanders (people not in the queue, facing anywhere) next to a queue, [min, max].
    pub bystanders: [usize; 2],
    /// How far from the queue (its members, the goal or its end) bystanders stand, metres.
    pub bystander_m: [f64; 2],
    /// Probability that the queue's people face random directions.
    pub facing_random_prob: f64,
    /// Probability that they turn round to face the goal, the back of the queue, with jitter;
    /// else they face the queue's head, away from the goal, as in the paper's demo and the
    /// presets. Cards trained before it was named for what it does call it `facing_head_prob`.
    #[serde(alias = "facing_head_prob")]
    pub facing_goal_prob: f64,
    /// Probability that a random scene has a wall with a gap.
    pub wall_prob: f64,
    /// Probability that the queue stands in a corridor (two walls along it, each with a door).
    pub corridor_prob: f64,
    /// The map's origin is drawn in [−origin_m, origin_m]² (0 keeps it at 0).
    pub origin_m: f64,
    /// Probability that a start is drawn within `near_m` of the queue zone (or, with nobody
    /// queueing, of the people).
    pub near_start_prob: f64,
    pub near_m: f64,
    /// People standing about near the norm's people who are not of it (a few, within 3 m).
    pub clutter: super::clutter::Clutter,
    /// A standing crowd round the norm's people (many, farther out), drawn after `clutter`.
    pub crowd: super::clutter::Clutter,
    /// The talking groups' own knobs.
    pub groups: NormScenes,
    /// The walkers' own knobs.
    pub walkers: NormScenes,
    /// Episodes whose people move (none by default: every scene stands still, as the models
    /// shipped before it were trained).
    pub moving: MovingScenes,
    /// Share of episodes whose scene comes from a registered norm the run does not train on
    /// (each of them equally often), judged by the trained norms' zones alone: where its norm
    /// is absent — a queue's head for a walkers model, a walker for a queue model — a network
    /// then learns a cost near 0, so that hplsv can price every norm everywhere with no zone
    /// analysis choosing where a network runs. 0 by default (draws nothing: the models shipped
    /// before it train to the same bytes).
    pub other_norms: f64,
}

/// Episodes whose people move: the walkers' scenes with everyone at constant velocity (the
/// planner's own predictor), and crowds from the social force simulator
/// (`crate::scenes::crowd`) whose walkers cross, overtake and walk in groups. The agent's clock
/// runs at the robot's speed and turn rate, and its reward and features are the people's where
/// they are when it arrives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct MovingScenes {
    /// Share of episodes drawn from the walkers' scenes whose people move (0: none).
    pub share: f64,
    /// Share of those that are a simulated crowd's frame instead of the walkers' generator's.
    pub crowd_share: f64,
    /// How many crowds are simulated (once, at the first crowd episode) to cut frames from.
    pub crowds: usize,
    /// The robot's speed, m/s, and in-place turn rate, rad/s, that time the agent's actions.
    pub robot_speed: f64,
    pub turn_rate: f64,
    /// Seconds between the people's positions the episode reads (the plan's `time_step_s`).
    pub slice_s: f64,
    /// Seconds of their futures; after it they stand where they are.
    pub horizon_s: f64,
    /// Resolutions (m/cell) of the crowds' frames, each entry drawn equally often.
    pub crowd_resolutions: Vec<f64>,
}

crate::strict::objects_only!(MovingScenes, "the moving scenes' knobs", serialize);

impl MovingScenes {
    /// The clock the agent's actions are timed by.
    pub fn clock(&self) -> crate::lattice::Clock {
        crate::lattice::Clock {
            speed: self.robot_speed,
            turn_rate: self.turn_rate,
        }
    }
}

impl Default for MovingScenes {
    fn default() -> Self {
        MovingScenes {
            share: 0.0,
            crowd_share: 0.5,
            crowds: 6,
            robot_speed: crate::lattice::DEFAULT_ROBOT_SPEED,
            turn_rate: crate::lattice::DEFAULT_TURN_RATE,
            slice_s: 0.5,
            horizon_s: 12.0,
            crowd_resolutions: vec![0.1, 0.2],
        }
    }
}

/// A norm's own scene knobs (the groups', the walkers'): the resolutions its generator draws
/// from and the range its cells per side are clamped to. (The queue's are the top level's.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct NormScenes {
    /// Resolutions (m/cell), each entry drawn equally often: o-spaces and a walker's strip are
    /// about a metre across, so cells coarser than 0.5 m cannot tell them from the people.
    pub resolutions: Vec<f64>,
    /// Cells per side are clamped to this range.
    pub cells: [u32; 2],
}

crate::strict::objects_only!(NormScenes, "a norm's scene knobs", serialize);

impl NormScenes {
    /// The range of each of its numbers, by dotted path within its section (`[]`: each item
    /// of a list); the training config's check and schema read them for every norm's section.
    pub const BOUNDS: &[(&str, crate::range::Range)] = &[
        ("resolutions[]", crate::range::Range::closed(0.01, 5.0)),
        ("cells[]", crate::range::Range::closed(4.0, 512.0)),
    ];
    /// Its lists that need at least one value.
    pub const NON_EMPTY: &[&str] = &["resolutions"];

    /// What ties one of its numbers to another: `cells` is [min, max].
    pub fn check_relations(&self) -> Result<(), (&'static str, &'static str)> {
        if self.cells[0] > self.cells[1] {
            return Err(("cells", "must be [min, max] with min ≤ max"));
        }
        Ok(())
    }

    /// A resolution drawn from the list, each entry equally often.
    pub fn resolution(&self, rng: &mut rand::rngs::StdRng) -> f64 {
        use rand::Rng;
        self.resolutions[rng.random_range(0..self.resolutions.len())]
    }
}

impl Default for NormScenes {
    fn default() -> Self {
        NormScenes {
            resolutions: vec![0.05, 0.1, 0.1, 0.2, 0.25, 0.5],
            cells: [16, 256],
        }
    }
}

crate::strict::objects_only!(SceneConfig, "a scene generator table", serialize);

impl SceneConfig {
    /// Plain queues, as the first evaluation sets have them: 2–5 people 0.6–1.2 m apart facing
    /// their queue's head, away from the goal, nobody else, no walls, origin 0.
    pub fn plain() -> SceneConfig {
        SceneConfig {
            queue_len: [2, 5],
            spacing_m: [0.6, 1.2],
            no_queue_prob: 0.0,
            bystanders: [0, 0],
            facing_random_prob: 0.0,
            facing_goal_prob: 0.0,
            wall_prob: 0.0,
            corridor_prob: 0.0,
            origin_m: 0.0,
            ..SceneConfig::default()
        }
    }
}

impl Default for SceneConfig {
    fn default() -> Self {
        SceneConfig {
            demo_fraction: 0.1,
            demo_fixed_start_episodes: 20,
            // coarse scenes have few cells, so their episodes are short and give few
            // transitions: at uniform odds 0.75–1 m models cut 2–6 % of coarse paths
            resolutions: vec![
                0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.5, 0.75, 0.75, 0.75, 1.0, 1.0, 1.0,
            ],
            window_m: [6.0, 12.0],
            cells: [16, 128],
            queue_len: [1, 12],
            spacing_m: [0.5, 2.2],
            lateral_jitter_m: 0.15,
            bend_deg: 20.0,
            no_queue_prob: 0.1,
            bystanders: [0, 4],
            bystander_m: [1.0, 3.5],
            facing_random_prob: 0.25,
            facing_goal_prob: 0.4,
            wall_prob: 0.15,
            corridor_prob: 0.1,
            origin_m: 30.0,
            near_start_prob: 0.8,
            near_m: 2.0,
            clutter: super::clutter::Clutter::default(),
            crowd: super::clutter::Clutter::default(),
            groups: NormScenes::default(),
            walkers: NormScenes::default(),
            moving: MovingScenes::default(),
            other_norms: 0.0,
        }
    }
}

//! Scene data, one module per norm beside its runtime rule (`crate::scenario`): the generator
//! training episodes are drawn from, the seeded evaluation sets and the example scenes; and the
//! builders and start samplers they share. A norm's data implements [`NormData`]; [`all`] is the
//! registry the trainer, the evaluator and `GET /v1/scenes` read.

pub mod clutter;
pub mod config;
pub mod crowd;
pub mod groups;
pub mod presets;
pub mod queue;
mod queue_presets;
pub mod recorded;
pub mod walkers;

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use rand::{Rng, rngs::StdRng};

pub use config::SceneConfig;

use crate::grid::{CellRect, Grid, Vec2};
use crate::lattice::{HEADINGS, State, heading_of, yaw_of};
use crate::scenario::{Layers, Scenario, SceneInput, Zone, violates_at};
use crate::scene::{DEFAULT_PERSON_RADIUS, Goal, MapSpec, Origin, Person, Pose, Scene, SceneError};

/// Every built-in norm's scene data, in the rules' layer order (`crate::scenario::builtin`).
/// The one registration line of a new norm's data.
pub fn builtin() -> &'static [&'static dyn NormData] {
    &[&queue::QueueData, &groups::GroupData, &walkers::WalkerData]
}

/// The built-in norms' scene data, then those registered at run time beside their rules
/// (`crate::scenario::register`).
static REGISTRY: crate::registry::Registry<dyn NormData> = crate::registry::Registry::new(builtin);

/// Registers a norm's scene data after the built-in ones; its rule must be registered, and
/// have no data yet.
pub fn register(data: &'static dyn NormData) -> Result<(), String> {
    let name = data.rule().name();
    if crate::scenario::by_name(name).is_none() {
        return Err(format!(
            "no scenario {name:?} is registered: register its rule first"
        ));
    }
    REGISTRY
        .add(data, |x| x.rule().name())
        .map_err(|e| format!("the scene data of {e}"))
}

/// Every norm's scene data, in the rules' layer order (`crate::scenario::all`).
pub fn all() -> Vec<&'static dyn NormData> {
    REGISTRY.all()
}

/// The scene data of a norm, by the rule's name.
pub fn by_name(name: &str) -> Option<&'static dyn NormData> {
    REGISTRY.find(|d| d.rule().name() == name)
}

/// A norm's scene data: what training, evaluation and the page's presets draw from.
pub trait NormData: Send + Sync {
    /// The runtime rule this data is for.
    fn rule(&self) -> &'static dyn Scenario;
    /// A random training scene of this norm (start to be drawn by the sampler). `cfg` holds the
    /// knobs every generator shares (resolutions, window, walls, origin) and the queue's own.
    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene;
    /// The evaluation sets of this norm, drawn from `seed`, about `per` scenes each.
    fn eval_sets(&self, seed: u64, per: usize) -> Vec<EvalSet>;
    /// The held-out cluttered sets of this norm (`hplsv eval --cluttered`): its scenes with
    /// people standing about who are not of it, drawn from `seed`, about `per` starts each.
    /// Never tuned on. None by default.
    fn cluttered_sets(&self, _seed: u64, _per: usize) -> Vec<EvalSet> {
        Vec::new()
    }
    /// Example scenes.
    fn presets(&self) -> Vec<Preset>;
    /// This norm's own training-scene knobs, when it has any beside the shared ones: the
    /// section of the training config's `scenes` they are in (`scenes.<section>`) and where
    /// `cfg` keeps them. Their ranges and checks are `NormScenes`'s, read for every norm that
    /// has a section (`crate::learn::config`). None by default.
    fn own_scenes<'c>(
        &self,
        _cfg: &'c SceneConfig,
    ) -> Option<(&'static str, &'c config::NormScenes)> {
        None
    }
    /// A fixed scene training also draws (`demo_fraction` of the episodes, the first
    /// `demo_fixed_start_episodes` from its own start): the queue's is the paper's demo.
    fn fixed_scene(&self) -> Option<Scene> {
        None
    }
}

/// An example scene a norm offers (the page's presets, `GET /v1/scenes`).
#[derive(Debug, Clone)]
pub struct Preset {
    pub name: &'static str,
    pub title: &'static str,
    pub description: &'static str,
    pub build: fn() -> Scene,
}

/// A named list of scenes, each with its start, and the scenarios that judge it.
#[derive(Debug, Clone)]
pub struct EvalSet {
    pub name: String,
    /// The layers whose zones count as violations on this set (and that the planners apply).
    pub layers: Vec<&'static str>,
    pub scenes: Vec<Scene>,
}

/// The sets `of` gives for every norm in layer order, or for the one named `only`.
fn norms_sets(only: Option<&str>, of: impl Fn(&dyn NormData) -> Vec<EvalSet>) -> Vec<EvalSet> {
    all()
        .iter()
        .filter(|d| only.is_none_or(|o| o == d.rule().name()))
        .flat_map(|d| of(*d))
        .collect()
}

/// Every norm's evaluation sets, `per` starts (or scenes × starts) each, all seeded by `seed`,
/// norm by norm in layer order; `only` keeps those of one norm.
pub fn sets_of(seed: u64, per: usize, only: Option<&str>) -> Vec<EvalSet> {
    norms_sets(only, |d| d.eval_sets(seed, per))
}

/// Every norm's held-out cluttered sets ([`NormData::cluttered_sets`]), as [`sets_of`] orders
/// and filters the norm sets.
pub fn cluttered_sets_of(seed: u64, per: usize, only: Option<&str>) -> Vec<EvalSet> {
    norms_sets(only, |d| d.cluttered_sets(seed, per))
}

/// Every norm's evaluation sets.
pub fn sets(seed: u64, per: usize) -> Vec<EvalSet> {
    sets_of(seed, per, None)
}

/// A scene judged by norms: its grid (the point robot's, as the trainer's episodes have it), the
/// layers that judge it and the cells where their zone lies. What drawing starts, an episode's
/// reward and an evaluation's violation count read; one implementation for all three.
#[derive(Clone)]
pub struct Judged {
    pub scene: Scene,
    pub grid: Grid,
    /// The scenarios whose zones judge the scene.
    pub layers: Arc<Layers>,
    pub goal: Vec2,
    pub goal_cell: (usize, usize),
    /// Per cell: whether a state there violates the zone (the goal cell never does).
    pub zone: Vec<bool>,
}

impl Judged {
    /// The scene with the named scenarios' layers, each at its defaults.
    pub fn new(scene: Scene, layers: &[&str]) -> Result<Judged, SceneError> {
        scene.validate_numbers()?;
        let grid = Grid::build(scene.view(), DEFAULT_PERSON_RADIUS)?;
        Judged::with_grid(scene, grid, layers)
    }

    /// The scene as an episode whose people move sees it at its start: the walkers are not
    /// obstacles (they will not stay where they are; a space-time plan's static grid leaves
    /// them out too), and the zone is the scene's at time 0.
    pub fn moving(scene: Scene, layers: &[&str]) -> Result<Judged, SceneError> {
        scene.validate_numbers()?;
        let mut standing = scene.clone();
        standing.people.retain(|p| !p.is_walking());
        let grid = Grid::build(standing.view(), DEFAULT_PERSON_RADIUS)?;
        Judged::with_grid(scene, grid, layers)
    }

    fn with_grid(scene: Scene, grid: Grid, layers: &[&str]) -> Result<Judged, SceneError> {
        let geo = grid.geometry;
        let goal = Vec2::new(scene.goal.x, scene.goal.y);
        let goal_cell = geo.cell_at(goal.x, goal.y).expect("checked by Grid::build");
        let layers = Layers::only(
            &SceneInput {
                goal,
                people: &scene.people,
                geometry: &geo,
                ahead_s: 0.0,
            },
            layers,
        );
        let mut zone = vec![false; geo.cells()];
        if let Some((lo, hi)) = layers.bounds() {
            for (i, j) in CellRect::covering(&geo, lo, hi, 1).iter() {
                zone[geo.index(i, j)] = violates_at(&geo, &layers, goal_cell, i, j);
            }
        }
        Ok(Judged {
            scene,
            grid,
            layers: Arc::new(layers),
            goal,
            goal_cell,
            zone,
        })
    }

    /// The names of the layers that judge the scene.
    pub fn layer_names(&self) -> Vec<&'static str> {
        self.layers.layers.iter().map(|l| l.scenario()).collect()
    }

    pub fn in_zone(&self, s: State) -> bool {
        self.zone[self.grid.geometry.index(s.i, s.j)]
    }

    pub fn is_free(&self, i: usize, j: usize) -> bool {
        !self.grid.is_blocked(self.grid.geometry.index(i, j))
    }

    /// The box round the goal and the people; `None` with nobody there.
    pub fn people_bounds(&self) -> Option<(Vec2, Vec2)> {
        if self.scene.people.is_empty() {
            return None;
        }
        Some(
            self.scene
                .people
                .iter()
                .fold((self.goal, self.goal), |(lo, hi), p| {
                    let q = p.position();
                    (lo.inf(&q), hi.sup(&q))
                }),
        )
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
}

/// The paper's demo: 30×30 at 1 m, goal at the centre, two people above it with one free cell
/// between each, facing the head of the queue (+y); start at the bottom left.
pub fn demo_scene() -> Scene {
    let person = |y: f64| Person::at(15.5, y, FRAC_PI_2);
    Scene {
        map: MapSpec {
            width: 30,
            height: 30,
            resolution: 1.0,
            origin: Origin::at(0.0, 0.0),
            data: None,
        },
        start: Pose {
            x: 1.5,
            y: 1.5,
            yaw: 0.0,
        },
        goal: Goal {
            x: 15.5,
            y: 15.5,
            yaw: None,
        },
        people: vec![person(17.5), person(19.5)],
        allow_unknown: true,
    }
}

pub fn uniform(rng: &mut StdRng, r: [f64; 2]) -> f64 {
    if r[1] > r[0] {
        rng.random_range(r[0]..r[1])
    } else {
        r[0]
    }
}

/// People of a queue that ends at the origin, heading along `dir` with bends and jitter, each
/// facing along the queue, away from the goal towards its head (as in the paper's demo), with
/// ±0.3 rad of jitter.
pub fn queue_people(
    rng: &mut StdRng,
    n: usize,
    dir: f64,
    spacing: [f64; 2],
    jitter: f64,
    bend_deg: f64,
) -> Vec<(Vec2, f64)> {
    let mut at = Vec2::zeros();
    let mut heading = dir;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let s = uniform(rng, spacing);
        at += Vec2::new(heading.cos(), heading.sin()) * s;
        let side = Vec2::new(-heading.sin(), heading.cos()) * rng.random_range(-jitter..=jitter);
        out.push((at + side, heading + rng.random_range(-0.3..=0.3)));
        heading += rng.random_range(-bend_deg..=bend_deg).to_radians();
    }
    out
}

/// People standing about near `around` (offsets from the goal), each `dist` metres (uniform)
/// from a random one of them and at least 0.6 m from every person already placed and from the
/// goal, facing anywhere. Fewer than `n` when there is no room.
pub fn bystanders(
    rng: &mut StdRng,
    n: usize,
    around: &[Vec2],
    dist: [f64; 2],
    placed: &[(Vec2, f64)],
) -> Vec<(Vec2, f64)> {
    let mut out: Vec<(Vec2, f64)> = Vec::with_capacity(n);
    for _ in 0..n {
        for _ in 0..50 {
            let base = around[rng.random_range(0..around.len())];
            let th = rng.random_range(0.0..2.0 * PI);
            let p = base + Vec2::new(th.cos(), th.sin()) * uniform(rng, dist);
            let clear = p.norm() >= 0.6
                && placed
                    .iter()
                    .chain(&out)
                    .all(|(q, _)| (p - q).norm() >= 0.6);
            if clear {
                out.push((p, rng.random_range(-PI..PI)));
                break;
            }
        }
    }
    out
}

/// The same scene with its map's origin, and everything on it, moved by `o`.
pub fn shift(mut scene: Scene, o: Vec2) -> Scene {
    scene.map.origin.x += o.x;
    scene.map.origin.y += o.y;
    scene.start.x += o.x;
    scene.start.y += o.y;
    scene.goal.x += o.x;
    scene.goal.y += o.y;
    for p in &mut scene.people {
        p.x += o.x;
        p.y += o.y;
    }
    scene
}

/// A queue of `people` (offsets from the goal, and yaws) at `goal` on a `w`×`h` map at `res`,
/// its start a placeholder on the goal (never blocked) for samplers to replace.
pub fn queue_scene(
    w: u32,
    h: u32,
    res: f64,
    goal: Vec2,
    people: &[(Vec2, f64)],
    data: Option<Vec<i8>>,
) -> Scene {
    Scene {
        map: MapSpec {
            width: w,
            height: h,
            resolution: res,
            origin: Origin::at(0.0, 0.0),
            data,
        },
        start: Pose {
            x: goal.x,
            y: goal.y,
            yaw: 0.0,
        },
        goal: Goal {
            x: goal.x,
            y: goal.y,
            yaw: None,
        },
        people: people
            .iter()
            .map(|(p, yaw)| Person {
                x: goal.x + p.x,
                y: goal.y + p.y,
                yaw: *yaw,
                vx: 0.0,
                vy: 0.0,
                id: None,
            })
            .collect(),
        allow_unknown: true,
    }
}

/// A straight wall across the map with a 1.5 m gap, kept 1 m clear of the goal and the people.
pub fn wall(
    rng: &mut StdRng,
    w: usize,
    h: usize,
    res: f64,
    goal: Vec2,
    people: &[Person],
) -> Vec<i8> {
    let mut data = vec![0i8; w * h];
    let vertical = rng.random_bool(0.5);
    let (len, across) = if vertical { (h, w) } else { (w, h) };
    let at = rng.random_range(0..across);
    let gap = ((1.5 / res).ceil() as usize).max(2);
    let gap_at = rng.random_range(0..len.saturating_sub(gap).max(1));
    let keep_clear: Vec<Vec2> = std::iter::once(goal)
        .chain(people.iter().map(|p| Vec2::new(p.x, p.y)))
        .collect();
    for k in 0..len {
        if (gap_at..gap_at + gap).contains(&k) {
            continue;
        }
        let (i, j) = if vertical { (at, k) } else { (k, at) };
        let c = Vec2::new((i as f64 + 0.5) * res, (j as f64 + 0.5) * res);
        if keep_clear.iter().any(|p| (p - c).norm() < 1.0) {
            continue;
        }
        data[i + j * w] = 100;
    }
    data
}

/// An 8×6 m room at 0.2 m cells, walled, with a door on the left wall and a queue of three
/// along the bottom wall (the evaluation's walled room, and a page preset). The start is the
/// goal; callers set their own.
pub fn walled_room() -> Scene {
    let (w, h, res) = (40usize, 30usize, 0.2);
    let mut data = vec![0i8; w * h];
    for i in 0..w {
        data[i] = 100;
        data[i + (h - 1) * w] = 100;
    }
    for j in 0..h {
        data[j * w] = 100;
        data[w - 1 + j * w] = 100;
    }
    for j in 12..18 {
        data[j * w] = 0; // the door on the left wall
    }
    let people: Vec<(Vec2, f64)> = (1..=3)
        .map(|n| (Vec2::new(0.9 * n as f64, 0.0), 0.0))
        .collect();
    queue_scene(
        w as u32,
        h as u32,
        res,
        Vec2::new(2.5, 1.1),
        &people,
        Some(data),
    )
}

/// A random free start outside the zone: near the zone with probability `near_prob`.
pub fn random_start(
    rng: &mut StdRng,
    scene: &Judged,
    near_prob: f64,
    near_m: f64,
) -> Option<State> {
    let geo = scene.grid.geometry;
    let near = rng.random_bool(near_prob);
    let bounds = scene.layers.bounds().or_else(|| scene.people_bounds());
    for _ in 0..200 {
        let (i, j) = match (near, bounds) {
            (true, Some((lo, hi))) => {
                let p = Vec2::new(
                    rng.random_range(lo.x - near_m..hi.x + near_m),
                    rng.random_range(lo.y - near_m..hi.y + near_m),
                );
                match geo.cell_at(p.x, p.y) {
                    Some(c) => c,
                    None => continue,
                }
            }
            _ => (
                rng.random_range(0..geo.width),
                rng.random_range(0..geo.height),
            ),
        };
        let s = State {
            i,
            j,
            h: rng.random_range(0..HEADINGS),
        };
        if scene.is_free(i, j) && !scene.in_zone(s) && (i, j) != scene.goal_cell {
            return Some(s);
        }
    }
    None
}

/// Sets a scene's start to a lattice state.
pub fn with_start(mut scene: Scene, s: State) -> Scene {
    let r = scene.map.resolution;
    scene.start = Pose {
        x: scene.map.origin.x + (s.i as f64 + 0.5) * r,
        y: scene.map.origin.y + (s.j as f64 + 0.5) * r,
        yaw: yaw_of(s.h),
    };
    scene
}

/// Up to `n` starts for the judged scene at the points `draw` gives (20 tries each on average),
/// each free, off the goal cell and outside its zone, with a random lattice heading.
pub fn starts_at(
    rng: &mut StdRng,
    judged: &Judged,
    n: usize,
    mut draw: impl FnMut(&mut StdRng) -> Vec2,
) -> Vec<Scene> {
    let geo = judged.grid.geometry;
    let mut out = Vec::new();
    for _ in 0..n * 20 {
        if out.len() == n {
            break;
        }
        let p = draw(rng);
        let Some((i, j)) = geo.cell_at(p.x, p.y) else {
            continue;
        };
        let st = State {
            i,
            j,
            h: rng.random_range(0..HEADINGS),
        };
        if judged.is_free(i, j) && !judged.in_zone(st) && (i, j) != judged.goal_cell {
            out.push(with_start(judged.scene.clone(), st));
        }
    }
    out
}

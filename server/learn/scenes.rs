//! Seeded scene generators for training and evaluation: the paper's demo, and random
//! continuous queue scenes (any direction, jitter and bends, bystanders, people facing any way,
//! nobody queueing, walls and corridors, 0.05–1 m cells, any map origin).

use std::f64::consts::{FRAC_PI_2, PI};

use rand::{Rng, rngs::StdRng};
use serde::{Deserialize, Serialize};

use super::env::EnvScene;
use crate::grid::Vec2;
use crate::lattice::{HEADINGS, State, yaw_of};
use crate::scenario::Zone;
use crate::scene::{Goal, MapSpec, Origin, Person, Pose, Scene};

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
    /// presets. (The name is kept from cards already trained: the "head" it meant is the goal.)
    pub facing_head_prob: f64,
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
            facing_head_prob: 0.0,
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
            facing_head_prob: 0.4,
            wall_prob: 0.15,
            corridor_prob: 0.1,
            origin_m: 30.0,
            near_start_prob: 0.8,
            near_m: 2.0,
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

/// The queue, bystanders and facings of one random scene, as offsets from the goal.
fn random_people(rng: &mut StdRng, cfg: &SceneConfig, dir: f64) -> Vec<(Vec2, f64)> {
    if rng.random_bool(cfg.no_queue_prob) {
        // nobody queues: everybody stands clear of the goal, beyond any link a queue would have
        let n = rng.random_range(1..=4);
        let far = [
            crate::scenario::queue::DEFAULT_LINK_DISTANCE + 0.3,
            crate::scenario::queue::DEFAULT_LINK_DISTANCE + 3.5,
        ];
        return bystanders(rng, n, &[Vec2::zeros()], far, &[]);
    }
    let n = rng.random_range(cfg.queue_len[0]..=cfg.queue_len[1]);
    let mut people = queue_people(
        rng,
        n,
        dir,
        cfg.spacing_m,
        cfg.lateral_jitter_m,
        cfg.bend_deg,
    );
    match rng.random_range(0.0..1.0) {
        x if x < cfg.facing_random_prob => people
            .iter_mut()
            .for_each(|p| p.1 = rng.random_range(-PI..PI)),
        x if x < cfg.facing_random_prob + cfg.facing_head_prob => {
            people.iter_mut().for_each(|p| p.1 += PI)
        }
        _ => {}
    }
    let k = rng.random_range(cfg.bystanders[0]..=cfg.bystanders[1]);
    if k > 0 {
        let mut around: Vec<Vec2> = people.iter().map(|p| p.0).collect();
        around.push(Vec2::zeros());
        // the end of the queue, where a newcomer joins, is where a bystander confuses most
        if let (Some(a), Some(b)) = (people.last(), people.len().checked_sub(2)) {
            let prev = people[b].0;
            around.push(a.0 + (a.0 - prev).normalize() * 1.0);
        }
        let extra = bystanders(rng, k, &around, cfg.bystander_m, &people);
        people.extend(extra);
    }
    people
}

/// A random queue scene on a `cells.0`×`cells.1` map at `res`, with an optional wall or
/// corridor, bystanders, and an origin anywhere.
pub fn random_scene(rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
    let res = cfg.resolutions[rng.random_range(0..cfg.resolutions.len())];
    let side = |rng: &mut StdRng| {
        ((uniform(rng, cfg.window_m) / res).round() as usize).clamp(cfg.cells[0], cfg.cells[1])
    };
    let (w, h) = (side(rng), side(rng));
    let (wm, hm) = (w as f64 * res, h as f64 * res);
    let corridor = rng.random_bool(cfg.corridor_prob);
    // a corridor runs along a map axis, and so does its queue (give or take a bend)
    let dir = if corridor {
        rng.random_range(0..4) as f64 * FRAC_PI_2
    } else {
        rng.random_range(0.0..2.0 * PI)
    };
    let margin = 0.6f64.max(res * 1.5);
    let mut people = random_people(rng, cfg, dir);
    // place the scene so all of it fits; drop people from its end until it does
    let goal = loop {
        let (mut lo, mut hi) = (Vec2::zeros(), Vec2::zeros());
        for (p, _) in &people {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let (x0, x1) = (margin - lo.x, wm - margin - hi.x);
        let (y0, y1) = (margin - lo.y, hm - margin - hi.y);
        if x1 > x0 && y1 > y0 {
            break Vec2::new(rng.random_range(x0..x1), rng.random_range(y0..y1));
        }
        if people.len() <= 1 {
            break Vec2::new(wm / 2.0, hm / 2.0);
        }
        people.pop();
    };
    let mut scene = queue_scene(w as u32, h as u32, res, goal, &people, None);
    if corridor {
        scene.map.data = Some(corridor_walls(rng, w, h, res, goal, dir));
    } else if rng.random_bool(cfg.wall_prob) {
        scene.map.data = Some(wall(rng, w, h, res, goal, &scene.people));
    }
    let o = Vec2::new(
        rng.random_range(-cfg.origin_m..=cfg.origin_m),
        rng.random_range(-cfg.origin_m..=cfg.origin_m),
    );
    shift(scene, o)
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

/// Two walls along a map axis through the goal (`dir` a multiple of 90°), 0.8–1.3 m either side
/// of the queue's line, each with a 1.2 m door somewhere, on a map at origin 0.
fn corridor_walls(rng: &mut StdRng, w: usize, h: usize, res: f64, goal: Vec2, dir: f64) -> Vec<i8> {
    let mut data = vec![0i8; w * h];
    let along_x = dir.cos().abs() > 0.5;
    let (len, across, centre) = if along_x {
        (w, h, goal.y)
    } else {
        (h, w, goal.x)
    };
    let door = ((1.2 / res).ceil() as usize).max(2);
    for side in [-1.0, 1.0] {
        let off = centre + side * rng.random_range(0.8..1.3);
        let at = (off / res).floor();
        if at < 0.0 || at >= across as f64 {
            continue;
        }
        let at = at as usize;
        let door_at = rng.random_range(0..len.saturating_sub(door).max(1));
        for k in (0..len).filter(|k| !(door_at..door_at + door).contains(k)) {
            let (i, j) = if along_x { (k, at) } else { (at, k) };
            data[i + j * w] = 100;
        }
    }
    data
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
    scene: &EnvScene,
    near_prob: f64,
    near_m: f64,
) -> Option<State> {
    let geo = scene.grid.geometry;
    let near = rng.random_bool(near_prob);
    let bounds = scene
        .layers
        .bounds()
        .or_else(|| scene.people.has_people().then(|| scene.people.bounds()));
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

/// Draws training episodes: a scene and a start. Each episode's scene comes from one of the
/// trained scenarios' generators (equally often); its reward reads every trained scenario's zone.
pub struct SceneSampler {
    pub cfg: SceneConfig,
    scenarios: Vec<&'static dyn crate::scenario::Scenario>,
    layers: Vec<&'static str>,
    demo: EnvScene,
    demo_episodes: u64,
}

impl SceneSampler {
    /// The queue's sampler (the paper's scenario).
    pub fn new(cfg: SceneConfig) -> Self {
        SceneSampler::for_scenarios(cfg, &[crate::scenario::queue::NAME])
    }

    /// A sampler over the named scenarios (registered ones; unknown names are skipped).
    pub fn for_scenarios(cfg: SceneConfig, names: &[&str]) -> Self {
        let scenarios: Vec<&'static dyn crate::scenario::Scenario> = names
            .iter()
            .filter_map(|n| crate::scenario::by_name(n))
            .collect();
        let layers: Vec<&'static str> = scenarios.iter().map(|s| s.name()).collect();
        SceneSampler {
            cfg,
            demo: EnvScene::with_layers(demo_scene(), &layers).expect("the demo scene is valid"),
            scenarios,
            layers,
            demo_episodes: 0,
        }
    }

    /// The next episode's scene and start.
    pub fn sample(&mut self, rng: &mut StdRng) -> (EnvScene, State) {
        // the paper's demo is a queue scene: drawn only when the queue is trained on
        let queue = self.layers.contains(&crate::scenario::queue::NAME);
        if queue && rng.random_bool(self.cfg.demo_fraction / self.scenarios.len() as f64) {
            self.demo_episodes += 1;
            let start = if self.demo_episodes <= self.cfg.demo_fixed_start_episodes {
                self.demo.start_state()
            } else {
                random_start(rng, &self.demo, self.cfg.near_start_prob, self.cfg.near_m)
                    .unwrap_or_else(|| self.demo.start_state())
            };
            return (self.demo.clone(), start);
        }
        loop {
            // one scenario draws nothing here, so a queue run's random stream is what it was
            // before scenarios were plugins (the shipped model's bytes are reproducible)
            let scenario = match self.scenarios.len() {
                1 => self.scenarios[0],
                n => self.scenarios[rng.random_range(0..n)],
            };
            let scene = scenario.random_scene(rng, &self.cfg);
            let Ok(env) = EnvScene::with_layers(scene, &self.layers) else {
                continue;
            };
            if let Some(start) = random_start(rng, &env, self.cfg.near_start_prob, self.cfg.near_m)
            {
                return (env, start);
            }
        }
    }
}

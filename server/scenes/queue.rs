//! The queue's scene data: random queues for training (any direction, jitter and bends,
//! bystanders, people facing any way, nobody queueing, walls and corridors, 0.05–1 m cells, any
//! map origin), its seventeen evaluation sets and its example scenes.

use std::f64::consts::{FRAC_PI_2, PI};

use rand::{Rng, SeedableRng, rngs::StdRng};

use super::clutter::cluttered;
use super::queue_presets::queue_presets;
use super::{
    EvalSet, Judged, NormData, Preset, SceneConfig, bystanders, demo_scene, queue_people,
    queue_scene, random_start, shift, uniform, wall, walled_room, with_start,
};
use crate::grid::Vec2;
use crate::scenario::Scenario;
use crate::scene::Scene;

/// The queue's scene data.
#[derive(Debug, Clone, Copy, Default)]
pub struct QueueData;

impl NormData for QueueData {
    fn rule(&self) -> &'static dyn Scenario {
        &crate::scenario::queue::QueueScenario
    }

    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
        random_scene(rng, cfg)
    }

    fn eval_sets(&self, seed: u64, per: usize) -> Vec<EvalSet> {
        queue_sets(seed, per)
    }

    fn cluttered_sets(&self, seed: u64, per: usize) -> Vec<EvalSet> {
        cluttered_queue_sets(seed, per)
    }

    fn presets(&self) -> Vec<Preset> {
        queue_presets()
    }

    fn fixed_scene(&self) -> Option<Scene> {
        Some(demo_scene())
    }
}

/// The layer every queue set is judged by.
const QUEUE: &str = crate::scenario::queue::NAME;

/// The name of the evaluation set where nobody queues (hplsv is held to astar's lengths there).
pub const NO_QUEUE_SET: &str = "nobody queueing";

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
        x if x < cfg.facing_random_prob + cfg.facing_goal_prob => {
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

fn starts_for(rng: &mut StdRng, scene: Scene, n: usize, near: f64) -> Vec<Scene> {
    let Ok(env) = Judged::new(scene.clone(), &[QUEUE]) else {
        return Vec::new();
    };
    (0..n)
        .filter_map(|_| random_start(rng, &env, near, 3.0))
        .map(|s| with_start(scene.clone(), s))
        .collect()
}

/// Random scenes of `cfg` (slightly bent queues) at `resolutions`, five starts each.
fn scene_set(
    rng: &mut StdRng,
    name: &str,
    cfg: SceneConfig,
    resolutions: Vec<f64>,
    window_m: [f64; 2],
    per: usize,
) -> EvalSet {
    let cfg = SceneConfig {
        resolutions,
        window_m,
        bend_deg: 10.0,
        ..cfg
    };
    let mut scenes = Vec::new();
    for _ in 0..per.div_ceil(5) {
        let sc = random_scene(rng, &cfg);
        scenes.extend(starts_for(rng, sc, 5, 0.7));
    }
    EvalSet {
        name: name.into(),
        layers: vec![QUEUE],
        scenes,
    }
}

/// Random continuous plain queues (no walls, nobody else) at `resolutions`, five starts each.
fn continuous_set(
    rng: &mut StdRng,
    name: &str,
    resolutions: Vec<f64>,
    window_m: [f64; 2],
    per: usize,
) -> EvalSet {
    scene_set(rng, name, SceneConfig::plain(), resolutions, window_m, per)
}

/// The queue's evaluation sets, `per` starts (or scenes × starts) each, all seeded by `seed`.
pub fn queue_sets(seed: u64, per: usize) -> Vec<EvalSet> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();

    // the paper's demo from many starts
    out.push(EvalSet {
        name: "demo 30×30".into(),
        layers: vec![QUEUE],
        scenes: starts_for(&mut rng, demo_scene(), per, 0.6),
    });

    // the paper's generalisation map: the same queue on a 100×100 map at 1 m
    let up = std::f64::consts::FRAC_PI_2;
    let demo_people = [(Vec2::new(0.0, 2.0), up), (Vec2::new(0.0, 4.0), up)];
    let big = queue_scene(100, 100, 1.0, Vec2::new(50.5, 50.5), &demo_people, None);
    out.push(EvalSet {
        name: "100×100".into(),
        layers: vec![QUEUE],
        scenes: starts_for(&mut rng, big, per, 0.3),
    });

    // 0.2 m continuous scenes, ~6×6 m
    out.push(continuous_set(
        &mut rng,
        "continuous 0.2 m",
        vec![0.2],
        [6.0, 7.0],
        per,
    ));

    // the demo queue rotated, at 0.25 m
    let mut scenes = Vec::new();
    for k in 0..8 {
        let th = k as f64 * std::f64::consts::FRAC_PI_4 + 0.3;
        let people: Vec<(Vec2, f64)> = (1..=3)
            .map(|n| (Vec2::new(th.cos(), th.sin()) * (0.9 * n as f64), th))
            .collect();
        let s = queue_scene(32, 32, 0.25, Vec2::new(4.1, 3.9), &people, None);
        scenes.extend(starts_for(&mut rng, s, per.div_ceil(8), 0.7));
    }
    out.push(EvalSet {
        name: "rotated queues".into(),
        layers: vec![QUEUE],
        scenes,
    });

    // bent queues, 4–5 people
    let mut scenes = Vec::new();
    for _ in 0..per.div_ceil(5) {
        let dir = rng.random_range(0.0..std::f64::consts::TAU);
        let n = rng.random_range(4..=5);
        let people = queue_people(&mut rng, n, dir, [0.7, 1.0], 0.1, 35.0);
        let s = queue_scene(50, 50, 0.2, Vec2::new(5.0, 5.0), &people, None);
        scenes.extend(starts_for(&mut rng, s, 5, 0.7));
    }
    out.push(EvalSet {
        name: "bent queues".into(),
        layers: vec![QUEUE],
        scenes,
    });

    // a walled room with a door, the queue along one wall
    let room = walled_room();
    out.push(EvalSet {
        name: "walled room".into(),
        layers: vec![QUEUE],
        scenes: starts_for(&mut rng, room, per, 0.6),
    });

    // the ends of the resolution range one model serves: 0.1 m cells, and 0.5–1 m cells
    out.push(continuous_set(
        &mut rng,
        "continuous 0.1 m",
        vec![0.1],
        [5.0, 6.0],
        per,
    ));
    out.push(continuous_set(
        &mut rng,
        "continuous 0.5–1 m",
        vec![0.5, 0.75, 1.0],
        [12.0, 20.0],
        per,
    ));

    // what a model that sees only people has to tell apart: who queues and who does not
    let plain = SceneConfig::plain();
    out.push(scene_set(
        &mut rng,
        "bystanders",
        SceneConfig {
            bystanders: [2, 4],
            bystander_m: [1.0, 3.0],
            ..plain.clone()
        },
        vec![0.1, 0.2, 0.5],
        [7.0, 9.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "long queues",
        SceneConfig {
            queue_len: [8, 12],
            spacing_m: [0.6, 1.0],
            ..plain.clone()
        },
        vec![0.2, 0.25],
        [11.0, 14.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "any facing",
        SceneConfig {
            facing_random_prob: 1.0,
            ..plain.clone()
        },
        vec![0.2],
        [6.0, 7.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        NO_QUEUE_SET,
        SceneConfig {
            no_queue_prob: 1.0,
            ..plain.clone()
        },
        vec![0.1, 0.2, 0.5],
        [7.0, 9.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "tight spacing 0.5 m",
        SceneConfig {
            spacing_m: [0.5, 0.55],
            lateral_jitter_m: 0.05,
            ..plain.clone()
        },
        vec![0.1],
        [5.0, 6.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "loose spacing",
        SceneConfig {
            spacing_m: [1.4, 2.0],
            ..plain.clone()
        },
        vec![0.2],
        [8.0, 10.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "corridor 0.1 m",
        SceneConfig {
            corridor_prob: 1.0,
            ..plain.clone()
        },
        vec![0.1],
        [6.0, 7.0],
        per,
    ));
    out.push(continuous_set(
        &mut rng,
        "continuous 0.05 m",
        vec![0.05],
        [4.0, 5.0],
        per,
    ));
    out.push(scene_set(
        &mut rng,
        "origin far from 0",
        SceneConfig {
            origin_m: 200.0,
            ..plain
        },
        vec![0.2],
        [6.0, 7.0],
        per,
    ));
    out
}

/// Random scenes of `cfg` at `resolutions` with `standers` people standing about, each within
/// `within_m` of the queue (or the goal) and at least `apart_m` from everyone, none of them read
/// as a member; five starts a scene and about `per` starts in all.
#[allow(clippy::too_many_arguments)]
fn cluttered_set(
    rng: &mut StdRng,
    name: &str,
    cfg: SceneConfig,
    resolutions: Vec<f64>,
    window_m: [f64; 2],
    standers: [usize; 2],
    [within_m, apart_m]: [f64; 2],
    per: usize,
) -> EvalSet {
    let cfg = SceneConfig {
        resolutions,
        window_m,
        bend_deg: 10.0,
        ..cfg
    };
    let want = per.div_ceil(5) * 5;
    let mut scenes = Vec::new();
    for _ in 0..per * 4 {
        if scenes.len() >= want {
            break;
        }
        let sc = random_scene(rng, &cfg);
        if let Some(sc) = cluttered(rng, sc, &[QUEUE], standers, within_m, apart_m) {
            scenes.extend(starts_for(rng, sc, 5, 0.7));
        }
    }
    EvalSet {
        name: name.into(),
        layers: vec![QUEUE],
        scenes,
    }
}

/// The queue's held-out cluttered sets (`hplsv eval --cluttered`): queues with at least
/// [`super::clutter::CLUTTER_MIN`] people standing about within 3 m who are not in them. Built
/// to check the learned layer in clutter; never tuned on (docs/results.md says which seeds).
pub fn cluttered_queue_sets(seed: u64, per: usize) -> Vec<EvalSet> {
    // a stream of its own: the same seed's norm sets are not these
    let mut rng = StdRng::seed_from_u64(seed ^ 0x0063_6c75_7474_6572);
    let plain = SceneConfig::plain();
    let about = [3.0, 1.2];
    vec![
        cluttered_set(
            &mut rng,
            "cluttered: a queue of 3, 3 standing about 0.1 m",
            SceneConfig {
                queue_len: [3, 3],
                spacing_m: [0.6, 1.0],
                ..plain.clone()
            },
            vec![0.1],
            [8.0, 9.0],
            [3, 3],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: queues of 2–6, 3–6 standing about 0.2 m",
            SceneConfig {
                queue_len: [2, 6],
                ..plain.clone()
            },
            vec![0.2],
            [9.0, 11.0],
            [3, 6],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: long queues of 8–12, 4–6 standing about 0.2 m",
            SceneConfig {
                queue_len: [8, 12],
                spacing_m: [0.6, 1.0],
                ..plain.clone()
            },
            vec![0.2],
            [13.0, 15.0],
            [4, 6],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: tight queues 0.5 m apart, 3–5 standing about 0.1 m",
            SceneConfig {
                spacing_m: [0.5, 0.55],
                lateral_jitter_m: 0.05,
                ..plain.clone()
            },
            vec![0.1],
            [7.0, 8.0],
            [3, 5],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: any facing, 3–5 standing about 0.2 m",
            SceneConfig {
                facing_random_prob: 1.0,
                ..plain.clone()
            },
            vec![0.2],
            [8.0, 10.0],
            [3, 5],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: 3–5 standing about 0.05 m",
            plain.clone(),
            vec![0.05],
            [6.0, 7.0],
            [3, 5],
            about,
            per,
        ),
        cluttered_set(
            &mut rng,
            "cluttered: a crowd of 10–40 standing about 0.2 m",
            plain,
            vec![0.2],
            [14.0, 16.0],
            [10, 40],
            [6.0, 0.9],
            per,
        ),
    ]
}

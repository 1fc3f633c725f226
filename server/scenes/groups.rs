//! The talking groups' scene data: formations (vis-à-vis, L, side by side, circles) between the
//! start and the goal, with bystanders, queues and walls; their evaluation sets and examples.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rand::{Rng, SeedableRng, rngs::StdRng};

use super::clutter::cluttered;
use super::config::NormScenes;
use super::{
    EvalSet, Judged, NormData, Preset, SceneConfig, queue_people, queue_scene, shift, starts_at,
    uniform, wall,
};
use crate::grid::Vec2;
use crate::scenario::Scenario;
use crate::scenario::groups::{DEFAULT_STRIDE, GroupParams, Groups, NAME};
use crate::scene::{Person, Pose, Scene};

/// The groups' scene data.
#[derive(Debug, Clone, Copy, Default)]
pub struct GroupData;

impl NormData for GroupData {
    fn rule(&self) -> &'static dyn Scenario {
        &crate::scenario::groups::GroupScenario
    }

    fn own_scenes<'c>(&self, cfg: &'c SceneConfig) -> Option<(&'static str, &'c NormScenes)> {
        Some(("groups", &cfg.groups))
    }

    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
        let g = GroupScene {
            res: cfg.groups.resolution(rng),
            cells: cfg.groups.cells,
            window_m: uniform(rng, cfg.window_m).max(10.0),
            formation: None,
            bystanders: rng.random_range(0..=3),
            queue: if rng.random_bool(0.2) {
                rng.random_range(1..=4)
            } else {
                0
            },
            wall: rng.random_bool(cfg.wall_prob),
            origin_m: cfg.origin_m,
        };
        group_scene(rng, g)
    }

    fn eval_sets(&self, seed: u64, per: usize) -> Vec<EvalSet> {
        // a different stream from the queue's sets, from the same seed
        let mut rng = StdRng::seed_from_u64(seed ^ 0x6772_6f75_7073);
        let set = |rng: &mut StdRng,
                   name: &str,
                   layers: Vec<&'static str>,
                   g: &dyn Fn(&mut StdRng) -> GroupScene| {
            let mut scenes = Vec::new();
            for _ in 0..per.div_ceil(5) {
                let knobs = g(rng);
                let s = group_scene(rng, knobs);
                scenes.extend(crossing_starts(rng, s, 5, &layers));
            }
            EvalSet {
                name: name.into(),
                layers,
                scenes,
            }
        };
        let base = |res: f64, formation: Option<Formation>| GroupScene {
            // the evaluation sets keep the default clamp whatever a training config says
            cells: super::config::NormScenes::default().cells,
            res,
            window_m: 11.0,
            formation,
            bystanders: 0,
            queue: 0,
            wall: false,
            origin_m: 0.0,
        };
        vec![
            set(
                &mut rng,
                "groups: vis-à-vis and L 0.1 m",
                vec![NAME],
                &|rng| {
                    let f = if rng.random_bool(0.5) {
                        Formation::VisAVis
                    } else {
                        Formation::LShape
                    };
                    base(0.1, Some(f))
                },
            ),
            set(
                &mut rng,
                "groups: circles of 3–5 0.2 m",
                vec![NAME],
                &|_| base(0.2, Some(Formation::Circle)),
            ),
            set(&mut rng, "groups: side by side 0.1 m", vec![NAME], &|_| {
                base(0.1, Some(Formation::SideBySide))
            }),
            set(
                &mut rng,
                "groups with bystanders 0.2 m",
                vec![NAME],
                &|_| GroupScene {
                    bystanders: 3,
                    ..base(0.2, None)
                },
            ),
            set(
                &mut rng,
                "groups beside queues 0.2 m",
                vec![crate::scenario::queue::NAME, NAME],
                &|rng| GroupScene {
                    queue: rng.random_range(2..=4),
                    ..base(0.2, None)
                },
            ),
            set(&mut rng, "groups: 0.5 m cells", vec![NAME], &|_| {
                GroupScene {
                    window_m: 14.0,
                    ..base(0.5, None)
                }
            }),
        ]
    }

    fn cluttered_sets(&self, seed: u64, per: usize) -> Vec<EvalSet> {
        // a stream of its own: neither the queue's cluttered sets nor the groups' norm sets
        let mut rng = StdRng::seed_from_u64(seed ^ 0x0063_6c75_7467_7270);
        let base = |res: f64, window_m: f64, queue: usize| GroupScene {
            cells: super::config::NormScenes::default().cells,
            res,
            window_m,
            formation: None,
            bystanders: 0,
            queue,
            wall: false,
            origin_m: 0.0,
        };
        let mut set = |name: &str,
                       layers: Vec<&'static str>,
                       g: &dyn Fn(&mut StdRng) -> GroupScene,
                       standers: [usize; 2],
                       [within_m, apart_m]: [f64; 2]| {
            let want = per.div_ceil(5) * 5;
            let mut scenes = Vec::new();
            for _ in 0..per * 4 {
                if scenes.len() >= want {
                    break;
                }
                let knobs = g(&mut rng);
                let s = group_scene(&mut rng, knobs);
                if let Some(s) = cluttered(&mut rng, s, &layers, standers, within_m, apart_m) {
                    scenes.extend(crossing_starts(&mut rng, s, 5, &layers));
                }
            }
            EvalSet {
                name: name.into(),
                layers,
                scenes,
            }
        };
        let about = [3.0, 1.2];
        vec![
            set(
                "cluttered groups: 3–5 standing about 0.1 m",
                vec![NAME],
                &|_| base(0.1, 11.0, 0),
                [3, 5],
                about,
            ),
            set(
                "cluttered groups: 3–5 standing about 0.2 m",
                vec![NAME],
                &|_| base(0.2, 11.0, 0),
                [3, 5],
                about,
            ),
            set(
                "cluttered groups: a crowd of 10–30 standing about 0.2 m",
                vec![NAME],
                &|_| base(0.2, 14.0, 0),
                [10, 30],
                [6.0, 0.9],
            ),
            set(
                "cluttered: a group beside a queue, 3–5 standing about 0.2 m",
                vec![crate::scenario::queue::NAME, NAME],
                &|rng| base(0.2, 11.0, rng.random_range(2..=4)),
                [3, 5],
                about,
            ),
        ]
    }

    fn presets(&self) -> Vec<Preset> {
        vec![
            Preset {
                name: "group-circle",
                title: "A talking group",
                description: "Four people talking in a circle between the start and the goal at 0.1 m cells: the shortest path walks through their o-space.",
                build: circle_preset,
            },
            Preset {
                name: "lobby",
                title: "Lobby: a queue and a group",
                description: "A queue of three at a counter and a pair talking beside it, at 0.1 m cells: both norms at once.",
                build: lobby_preset,
            },
        ]
    }
}

/// The kinds of formation the generator stands people in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formation {
    VisAVis,
    LShape,
    SideBySide,
    Circle,
}

/// People of one formation around `centre` (world), members facing its o-space, with jitter.
pub fn formation(rng: &mut StdRng, kind: Formation, centre: Vec2, n: usize) -> Vec<Person> {
    let th = rng.random_range(0.0..TAU);
    let r = rng.random_range(0.6..0.95);
    let jitter =
        |rng: &mut StdRng| Vec2::new(rng.random_range(-0.08..0.08), rng.random_range(-0.08..0.08));
    let facing_c = |rng: &mut StdRng, p: Vec2| {
        let d = centre - p;
        d.y.atan2(d.x) + rng.random_range(-0.25..0.25)
    };
    let around = |rng: &mut StdRng, angles: &[f64]| -> Vec<Person> {
        angles
            .iter()
            .map(|&a| {
                let p = centre + Vec2::new(a.cos(), a.sin()) * r + jitter(rng);
                Person::at(p.x, p.y, facing_c(rng, p))
            })
            .collect()
    };
    match kind {
        Formation::VisAVis => around(rng, &[th, th + PI]),
        Formation::LShape => around(rng, &[th, th + FRAC_PI_2]),
        Formation::Circle => {
            let n = n.clamp(3, 5);
            let angles: Vec<f64> = (0..n)
                .map(|k| th + TAU * k as f64 / n as f64 + rng.random_range(-0.2..0.2))
                .collect();
            around(rng, &angles)
        }
        Formation::SideBySide => {
            // facing the same way (a poster, a window): the o-space lies in front of them
            let n = n.clamp(2, 3);
            let f = Vec2::new(th.cos(), th.sin());
            let side = Vec2::new(-f.y, f.x);
            let gap = rng.random_range(0.6..0.85);
            (0..n)
                .map(|k| {
                    let off = (k as f64 - (n - 1) as f64 / 2.0) * gap;
                    let p = centre - f * DEFAULT_STRIDE + side * off + jitter(rng);
                    Person::at(p.x, p.y, th + rng.random_range(-0.2..0.2))
                })
                .collect()
        }
    }
}

fn random_formation(rng: &mut StdRng) -> Formation {
    match rng.random_range(0..4) {
        0 => Formation::VisAVis,
        1 => Formation::LShape,
        2 => Formation::SideBySide,
        _ => Formation::Circle,
    }
}

/// Knobs of one generated group scene.
#[derive(Debug, Clone, Copy)]
struct GroupScene {
    res: f64,
    /// Cells per side are clamped to this range.
    cells: [u32; 2],
    window_m: f64,
    formation: Option<Formation>,
    bystanders: usize,
    /// A queue of this many at the goal, with the group beside it.
    queue: usize,
    wall: bool,
    origin_m: f64,
}

/// A group between where the robot is and its goal: the formation near the middle of a
/// `window_m` square, the goal 3.6–5 m from its centre, optional bystanders, a queue at the
/// goal and a wall.
fn group_scene(rng: &mut StdRng, g: GroupScene) -> Scene {
    let side = ((g.window_m / g.res).round() as u32).clamp(g.cells[0], g.cells[1]);
    let wm = side as f64 * g.res;
    let c = Vec2::new(wm / 2.0, wm / 2.0)
        + Vec2::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
    let kind = g.formation.unwrap_or_else(|| random_formation(rng));
    let n = rng.random_range(2..=5);
    let mut people = formation(rng, kind, c, n);
    let a = rng.random_range(0.0..TAU);
    // far enough that no member is within a queue's link of the goal (2.5 m)
    let d = rng.random_range(3.6..5.0_f64.min(wm / 2.0 - 0.6).max(3.7));
    let goal = (c + Vec2::new(a.cos(), a.sin()) * d)
        .sup(&Vec2::new(0.6, 0.6))
        .inf(&Vec2::new(wm - 0.6, wm - 0.6));
    if g.queue > 0 {
        // the queue leads away from the group: people behind the goal on the far side
        let dir = (goal - c).y.atan2((goal - c).x) + rng.random_range(-0.6..0.6);
        for (p, yaw) in queue_people(rng, g.queue, dir, [0.6, 1.0], 0.1, 15.0) {
            let q = goal + p;
            people.push(Person::at(q.x, q.y, yaw + PI));
        }
    }
    for _ in 0..g.bystanders {
        for _ in 0..40 {
            let a = rng.random_range(0.0..TAU);
            let p = c + Vec2::new(a.cos(), a.sin()) * rng.random_range(1.8..3.5);
            let clear =
                (p - goal).norm() > 1.0 && people.iter().all(|q| (q.position() - p).norm() > 0.8);
            if clear {
                people.push(Person::at(p.x, p.y, rng.random_range(-PI..PI)));
                break;
            }
        }
    }
    let offsets: Vec<(Vec2, f64)> = people
        .iter()
        .map(|p| (p.position() - goal, p.yaw))
        .collect();
    let mut scene = queue_scene(side, side, g.res, goal, &offsets, None);
    scene
        .people
        .retain(|p| p.x > 0.3 && p.y > 0.3 && p.x < wm - 0.3 && p.y < wm - 0.3);
    if g.wall {
        scene.map.data = Some(wall(
            rng,
            side as usize,
            side as usize,
            g.res,
            goal,
            &scene.people,
        ));
    }
    let o = Vec2::new(
        rng.random_range(-g.origin_m..=g.origin_m),
        rng.random_range(-g.origin_m..=g.origin_m),
    );
    shift(scene, o)
}

/// `n` starts beyond the scene's first group as seen from the goal (1.5–3.5 m past its centre,
/// up to 1.2 m to either side), free and outside the zone of `layers`: the straight way to the
/// goal runs through the group, so each case asks whether a planner walks round it.
pub fn crossing_starts(rng: &mut StdRng, scene: Scene, n: usize, layers: &[&str]) -> Vec<Scene> {
    let Ok(env) = Judged::new(scene.clone(), layers) else {
        return Vec::new();
    };
    // the groups rule at its defaults, as the env's layer reads them
    let groups = Groups::new(&scene.people, &GroupParams::default());
    let Some(g) = groups.groups.first() else {
        return Vec::new();
    };
    let goal = Vec2::new(scene.goal.x, scene.goal.y);
    let away = (g.centre - goal).normalize();
    let side = Vec2::new(-away.y, away.x);
    let centre = g.centre;
    starts_at(rng, &env, n, |rng| {
        centre + away * rng.random_range(1.5..3.5) + side * rng.random_range(-1.2..1.2)
    })
}

fn circle_preset() -> Scene {
    let c = Vec2::new(4.0, 3.0);
    let people: Vec<(Vec2, f64)> = (0..4)
        .map(|k| {
            let a = 0.4 + k as f64 * FRAC_PI_2;
            let p = Vec2::new(a.cos(), a.sin()) * 0.75;
            (c + p - Vec2::new(7.0, 3.0), a + PI)
        })
        .collect();
    let goal = Vec2::new(7.6, 3.0);
    let people: Vec<(Vec2, f64)> = people
        .into_iter()
        .map(|(p, a)| (p + Vec2::new(7.0, 3.0) - goal, a))
        .collect();
    let mut s = queue_scene(85, 60, 0.1, goal, &people, None);
    s.start = Pose {
        x: 0.8,
        y: 3.1,
        yaw: 0.0,
    };
    s
}

pub fn lobby_preset() -> Scene {
    let goal = Vec2::new(5.0, 1.0);
    // the queue faces its head, away from the goal (the slot at its end), as in the paper's demo
    let mut people: Vec<(Vec2, f64)> = (1..=3)
        .map(|k| (Vec2::new(0.0, 0.9 * k as f64), FRAC_PI_2))
        .collect();
    // a pair vis-à-vis across the way from the start, beyond a queue's link of the goal
    people.push((Vec2::new(-3.2, -0.5), FRAC_PI_2));
    people.push((Vec2::new(-3.2, 0.9), -FRAC_PI_2));
    let mut s = queue_scene(90, 60, 0.1, goal, &people, None);
    s.start = Pose {
        x: 0.5,
        y: 1.2,
        yaw: 0.0,
    };
    s
}

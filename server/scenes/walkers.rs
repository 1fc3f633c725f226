//! The walkers' scene data: people crossing the way from the start to the goal at 0.3–1.8 m/s,
//! among standing people, queues and groups; their evaluation sets and examples.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rand::{Rng, SeedableRng, rngs::StdRng};

use super::config::NormScenes;
use super::{
    EvalSet, Judged, NormData, Preset, SceneConfig, queue_people, queue_scene, shift, starts_at,
    uniform, wall,
};
use crate::grid::Vec2;
use crate::scenario::Scenario;
use crate::scenario::walkers::NAME;
use crate::scene::{Person, Pose, Scene};

/// The walkers' scene data.
#[derive(Debug, Clone, Copy, Default)]
pub struct WalkerData;

impl NormData for WalkerData {
    fn rule(&self) -> &'static dyn Scenario {
        &crate::scenario::walkers::WalkerScenario
    }

    fn own_scenes<'c>(&self, cfg: &'c SceneConfig) -> Option<(&'static str, &'c NormScenes)> {
        Some(("walkers", &cfg.walkers))
    }

    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
        let g = WalkerScene {
            res: cfg.walkers.resolution(rng),
            cells: cfg.walkers.cells,
            window_m: uniform(rng, cfg.window_m).max(8.0),
            walkers: rng.random_range(1..=3),
            speed: [0.3, 1.8],
            bystanders: rng.random_range(0..=2),
            queue: if rng.random_bool(0.15) {
                rng.random_range(1..=3)
            } else {
                0
            },
            group: rng.random_bool(0.15),
            wall: rng.random_bool(cfg.wall_prob),
            origin_m: cfg.origin_m,
        };
        walker_scene(rng, g).0
    }

    fn eval_sets(&self, seed: u64, per: usize) -> Vec<EvalSet> {
        // a different stream from the other scenarios' sets, from the same seed
        let mut rng = StdRng::seed_from_u64(seed ^ 0x7761_6c6b_6572);
        let set = |rng: &mut StdRng, name: &str, layers: Vec<&'static str>, g: WalkerScene| {
            let mut scenes = Vec::new();
            for _ in 0..per.div_ceil(5) {
                let (s, from) = walker_scene(rng, g);
                scenes.extend(starts_near(rng, s, from, 5, &layers));
            }
            EvalSet {
                name: name.into(),
                layers,
                scenes,
            }
        };
        let base = WalkerScene {
            // the evaluation sets keep the default clamp whatever a training config says
            cells: super::config::NormScenes::default().cells,
            res: 0.1,
            window_m: 9.0,
            walkers: 1,
            speed: [0.6, 1.4],
            bystanders: 0,
            queue: 0,
            group: false,
            wall: false,
            origin_m: 0.0,
        };
        vec![
            set(&mut rng, "walkers: one crossing 0.1 m", vec![NAME], base),
            set(
                &mut rng,
                "walkers: two or three crossing 0.2 m",
                vec![NAME],
                WalkerScene {
                    res: 0.2,
                    walkers: 3,
                    ..base
                },
            ),
            set(
                &mut rng,
                "walkers: slow and fast 0.2 m",
                vec![NAME],
                WalkerScene {
                    res: 0.2,
                    speed: [0.3, 1.8],
                    ..base
                },
            ),
            set(
                &mut rng,
                "walkers among standing people 0.2 m",
                vec![NAME],
                WalkerScene {
                    res: 0.2,
                    bystanders: 3,
                    ..base
                },
            ),
            set(
                &mut rng,
                "walkers by queues and groups 0.2 m",
                vec![
                    crate::scenario::queue::NAME,
                    crate::scenario::groups::NAME,
                    NAME,
                ],
                WalkerScene {
                    res: 0.2,
                    queue: 3,
                    group: true,
                    ..base
                },
            ),
            set(
                &mut rng,
                "walkers: 0.5 m cells",
                vec![NAME],
                WalkerScene {
                    res: 0.5,
                    window_m: 12.0,
                    ..base
                },
            ),
        ]
    }

    fn presets(&self) -> Vec<Preset> {
        vec![
            Preset {
                name: "crossing",
                title: "Someone walking by",
                description: "A person walks across the way at 1 m/s while another stands aside, 0.1 m cells: the shortest path crosses in front of the walker; passing behind is fine.",
                build: crossing_preset,
            },
            Preset {
                name: "lobby-rush",
                title: "Lobby: queue, group and a walker",
                description: "The lobby's queue and talking pair, and someone hurrying across: three norms at once.",
                build: rush_preset,
            },
        ]
    }
}

/// Knobs of one generated walker scene.
#[derive(Debug, Clone, Copy)]
struct WalkerScene {
    res: f64,
    /// Cells per side are clamped to this range.
    cells: [u32; 2],
    window_m: f64,
    walkers: usize,
    speed: [f64; 2],
    bystanders: usize,
    /// A queue of this many at the goal.
    queue: usize,
    /// A talking pair beside the way.
    group: bool,
    wall: bool,
    origin_m: f64,
}

/// A way from a start side to the goal across a `window_m` square, with walkers crossing it:
/// each walker's next seconds cover a point of the straight way. Returns the scene (start a
/// placeholder) and the start side's centre.
fn walker_scene(rng: &mut StdRng, g: WalkerScene) -> (Scene, Vec2) {
    let side = ((g.window_m / g.res).round() as u32).clamp(g.cells[0], g.cells[1]);
    let wm = side as f64 * g.res;
    let mid = Vec2::new(wm / 2.0, wm / 2.0);
    let a = rng.random_range(0.0..TAU);
    let along = Vec2::new(a.cos(), a.sin());
    let half = (wm / 2.0 - 0.8).clamp(1.5, 3.5);
    let goal = mid + along * half;
    let from = mid - along * half;
    let mut people = Vec::new();
    for k in 0..g.walkers {
        // where the walker meets the way, and the angle they cross it at
        let t = if g.walkers == 1 {
            rng.random_range(0.3..0.7)
        } else {
            0.2 + 0.6 * (k as f64 + rng.random_range(0.2..0.8)) / g.walkers as f64
        };
        let meet = from + (goal - from) * t;
        let cross = a
            + FRAC_PI_2 * if rng.random_bool(0.5) { 1.0 } else { -1.0 }
            + rng.random_range(-0.5..0.5);
        let speed = uniform(rng, g.speed);
        let dir = Vec2::new(cross.cos(), cross.sin());
        // they reach the way within the next 0.3–1.5 s
        let before = rng.random_range(0.3..1.5) * speed;
        let at = meet - dir * before;
        let mut p = Person::at(at.x, at.y, cross);
        p.vx = dir.x * speed;
        p.vy = dir.y * speed;
        people.push(p);
    }
    let clear = |q: Vec2, people: &[Person]| {
        (q - goal).norm() > 1.0
            && (q - from).norm() > 1.2
            && people.iter().all(|p| (p.position() - q).norm() > 0.8)
    };
    if g.queue > 0 {
        let dir = a + rng.random_range(-0.8..0.8);
        for (p, yaw) in queue_people(rng, g.queue, dir, [0.6, 1.0], 0.1, 15.0) {
            let q = goal + p;
            people.push(Person::at(q.x, q.y, yaw + PI));
        }
    }
    if g.group {
        // a pair talking beside the way, clear of it
        let off = Vec2::new(-along.y, along.x)
            * rng.random_range(1.6..2.4)
            * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let c = from + (goal - from) * rng.random_range(0.3..0.7) + off;
        let th = rng.random_range(0.0..TAU);
        let u = Vec2::new(th.cos(), th.sin()) * 0.7;
        for (p, yaw) in [(c + u, th + PI), (c - u, th)] {
            if clear(p, &people) {
                people.push(Person::at(p.x, p.y, yaw));
            }
        }
    }
    for _ in 0..g.bystanders {
        for _ in 0..40 {
            let q = mid + Vec2::new(rng.random_range(-half..half), rng.random_range(-half..half));
            if clear(q, &people) {
                people.push(Person::at(q.x, q.y, rng.random_range(-PI..PI)));
                break;
            }
        }
    }
    let offsets: Vec<(Vec2, f64)> = people
        .iter()
        .map(|p| (p.position() - goal, p.yaw))
        .collect();
    let mut scene = queue_scene(side, side, g.res, goal, &offsets, None);
    for (s, p) in scene.people.iter_mut().zip(&people) {
        s.vx = p.vx;
        s.vy = p.vy;
    }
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
    (shift(scene, o), from + o)
}

/// `n` starts within 1 m of `from`, free and outside the zone of `layers`.
fn starts_near(
    rng: &mut StdRng,
    scene: Scene,
    from: Vec2,
    n: usize,
    layers: &[&str],
) -> Vec<Scene> {
    let Ok(env) = Judged::new(scene.clone(), layers) else {
        return Vec::new();
    };
    starts_at(rng, &env, n, |rng| {
        from + Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
    })
}

fn crossing_preset() -> Scene {
    let goal = Vec2::new(7.5, 3.0);
    // the walker, who reaches the robot's line as the robot does (at 0.8 m/s, 1.5 s in), and
    // someone standing at the side reading their phone
    let people = [
        (Vec2::new(-5.5, -1.5), FRAC_PI_2),
        (Vec2::new(-5.0, 2.2), 0.3),
    ];
    let mut s = queue_scene(90, 60, 0.1, goal, &people, None);
    s.people[0].vy = 1.0;
    s.start = Pose {
        x: 0.8,
        y: 3.0,
        yaw: 0.0,
    };
    s
}

fn rush_preset() -> Scene {
    let mut s = super::groups::lobby_preset();
    // someone hurrying down across the way, between the pair and the queue
    let mut p = Person::at(4.0, 2.6, -FRAC_PI_2);
    p.vy = -1.2;
    s.people.push(p);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Zone;
    use crate::scenario::walkers::{WalkerParams, Walkers};

    #[test]
    fn the_generator_puts_a_walker_across_the_way_and_starts_clear_of_their_zone() {
        let mut rng = StdRng::seed_from_u64(5);
        let sets = WalkerData.eval_sets(5, 10);
        assert_eq!(sets.len(), 6);
        for set in &sets {
            assert!(set.scenes.len() >= 5, "{}", set.name);
            for s in &set.scenes {
                let w = Walkers::new(&s.people, &WalkerParams::default());
                assert!(!w.walkers.is_empty(), "{}", set.name);
                assert!(!w.violates(Vec2::new(s.start.x, s.start.y)), "{}", set.name);
            }
        }
        let s = WalkerData.random_scene(&mut rng, &SceneConfig::default());
        assert!(s.people.iter().any(|p| p.speed() > 0.2));
    }
}

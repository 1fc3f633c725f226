//! People walking by: a person with a velocity (`vx`, `vy`) over walking pace owns the strip
//! they will cover in the next `horizon_s` seconds plus their personal space. Crossing in front
//! of a walker is the violation; passing behind them is fine (behind is only their personal
//! space). One implementation for the oracle, the trainer's reward and the evaluator.
//!
//! The proxemic baseline reads the same velocity as ROS social_navigation_layers does (its
//! front Gaussian stretched by 1 + |v|·factor, `crate::social::proxemic`).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rand::{Rng, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{EvalSet, Preset, Scenario, SceneInput, Zone, param, parse_params};
use crate::grid::{Vec2, dist_to_segment};
use crate::learn::env::EnvScene;
use crate::learn::scenes::{SceneConfig, queue_people, queue_scene, shift, uniform, wall};
use crate::scene::{Person, Pose, Scene, SceneError};

pub const NAME: &str = "walkers";
/// Default look-ahead: the strip a walker covers in this many seconds, s.
pub const DEFAULT_HORIZON_S: f64 = 2.0;
/// Default half width of that strip, metres (a walker's shoulders and some room).
pub const DEFAULT_HALF_WIDTH: f64 = 0.45;
/// Default radius of a walker's personal space, metres (all round, behind included).
pub const DEFAULT_PERSONAL: f64 = 0.5;

/// The walkers' knobs, `params.walkers` in a plan request; `None` means the documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"horizon_s": 2.0}))]
pub struct WalkerParams {
    /// Seconds of walking ahead of a walker that are theirs. Default 2.
    #[schema(example = 2.0, minimum = 0.0, maximum = 30.0)]
    pub horizon_s: Option<f64>,
    /// Half width of the strip ahead, metres. Default 0.45.
    #[schema(example = 0.45, minimum = 0.0, maximum = 10.0)]
    pub half_width: Option<f64>,
    /// Radius of a walker's personal space, metres. Default 0.5.
    #[schema(example = 0.5, minimum = 0.0, maximum = 10.0)]
    pub personal: Option<f64>,
}

crate::strict::objects_only!(WalkerParams, "the walkers layer's parameters", serialize);

/// One walker's zone: where they are, where they will be after the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walker {
    /// Index into the scene's people.
    pub person: usize,
    pub at: Vec2,
    pub ahead: Vec2,
}

/// A scene read for people walking by.
#[derive(Debug, Clone, PartialEq)]
pub struct Walkers {
    pub walkers: Vec<Walker>,
    pub horizon_s: f64,
    pub half_width: f64,
    pub personal: f64,
}

impl Walkers {
    pub fn new(people: &[Person], p: &WalkerParams) -> Walkers {
        let horizon_s = p.horizon_s.unwrap_or(DEFAULT_HORIZON_S);
        let walkers = people
            .iter()
            .enumerate()
            .filter(|(_, q)| q.is_walking())
            .map(|(k, q)| Walker {
                person: k,
                at: q.position(),
                ahead: q.position() + q.velocity() * horizon_s,
            })
            .collect();
        Walkers {
            walkers,
            horizon_s,
            half_width: p.half_width.unwrap_or(DEFAULT_HALF_WIDTH),
            personal: p.personal.unwrap_or(DEFAULT_PERSONAL),
        }
    }
}

impl Zone for Walkers {
    fn scenario(&self) -> &'static str {
        NAME
    }

    fn violates(&self, p: Vec2) -> bool {
        self.walkers.iter().any(|w| {
            (p - w.at).norm() <= self.personal
                || dist_to_segment(p, w.at, w.ahead) <= self.half_width
        })
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let r = self.personal.max(self.half_width);
        let pad = Vec2::new(r, r);
        self.walkers
            .iter()
            .map(|w| (w.at.inf(&w.ahead) - pad, w.at.sup(&w.ahead) + pad))
            .reduce(|(lo, hi), (l, h)| (lo.inf(&l), hi.sup(&h)))
    }

    fn members(&self) -> Vec<usize> {
        self.walkers.iter().map(|w| w.person).collect()
    }

    fn params_used(&self) -> serde_json::Value {
        serde_json::json!({
            "horizon_s": self.horizon_s,
            "half_width": self.half_width,
            "personal": self.personal,
        })
    }
}

/// Knobs of one generated walker scene.
#[derive(Debug, Clone, Copy)]
struct WalkerScene {
    res: f64,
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
    let side = ((g.window_m / g.res).round() as u32).clamp(16, 256);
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
    let Ok(env) = EnvScene::with_layers(scene.clone(), layers) else {
        return Vec::new();
    };
    crate::learn::eval::starts_at(rng, &env, &scene, n, |rng| {
        from + Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
    })
}

/// The walker scenario.
#[derive(Debug, Clone, Copy, Default)]
pub struct WalkerScenario;

/// Resolutions the walker generator draws from.
const RESOLUTIONS: [f64; 6] = [0.05, 0.1, 0.1, 0.2, 0.25, 0.5];

impl Scenario for WalkerScenario {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "Do not cross in front of someone walking by: the strip they cover in the next seconds, and their personal space; passing behind is fine"
    }

    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        <WalkerParams as utoipa::PartialSchema>::schema()
    }

    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, SceneError> {
        let p: WalkerParams = parse_params(NAME, params)?;
        let p = WalkerParams {
            horizon_s: param(NAME, "horizon_s", p.horizon_s, 30.0)?,
            half_width: param(NAME, "half_width", p.half_width, 10.0)?,
            personal: param(NAME, "personal", p.personal, 10.0)?,
        };
        Ok(Box::new(Walkers::new(input.people, &p)))
    }

    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
        let g = WalkerScene {
            res: RESOLUTIONS[rng.random_range(0..RESOLUTIONS.len())],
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
                vec![super::queue::NAME, super::groups::NAME, NAME],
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

fn crossing_preset() -> Scene {
    let goal = Vec2::new(7.5, 3.0);
    // the walker, and someone standing at the side reading their phone
    let people = [
        (Vec2::new(-3.5, -1.2), FRAC_PI_2),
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

    fn walker(x: f64, y: f64, vx: f64, vy: f64) -> Person {
        let mut p = Person::at(x, y, vy.atan2(vx));
        p.vx = vx;
        p.vy = vy;
        p
    }

    #[test]
    fn the_strip_ahead_is_theirs_and_behind_them_is_not() {
        let w = Walkers::new(&[walker(0.0, 0.0, 1.0, 0.0)], &WalkerParams::default());
        assert_eq!(w.members(), vec![0]);
        // (point, in the zone): ahead within the 2 s strip, beside it, behind, beyond the horizon
        let cases = [
            (Vec2::new(1.0, 0.0), true),
            (Vec2::new(1.9, 0.3), true),
            (Vec2::new(1.0, 0.6), false),
            (Vec2::new(-0.4, 0.0), true),
            (Vec2::new(-0.8, 0.0), false),
            (Vec2::new(2.6, 0.0), false),
        ];
        for (p, expect) in cases {
            assert_eq!(w.violates(p), expect, "{p:?}");
        }
        let (lo, hi) = w.bounds().unwrap();
        assert!(lo.x <= -0.5 && hi.x >= 2.45 && lo.y <= -0.45 && hi.y >= 0.45);
    }

    #[test]
    fn people_standing_or_shuffling_are_no_walkers_and_the_horizon_is_a_knob() {
        let slow = walker(0.0, 0.0, 0.1, 0.1);
        let standing = Person::at(1.0, 1.0, 0.0);
        let w = Walkers::new(&[slow, standing], &WalkerParams::default());
        assert!(w.walkers.is_empty() && w.bounds().is_none());
        let fast = [walker(0.0, 0.0, 0.0, 1.5)];
        let short = Walkers::new(
            &fast,
            &WalkerParams {
                horizon_s: Some(0.5),
                ..Default::default()
            },
        );
        assert!(!short.violates(Vec2::new(0.0, 2.0)));
        assert!(Walkers::new(&fast, &WalkerParams::default()).violates(Vec2::new(0.0, 2.0)));
    }

    #[test]
    fn the_generator_puts_a_walker_across_the_way_and_starts_clear_of_their_zone() {
        let mut rng = StdRng::seed_from_u64(5);
        let sets = WalkerScenario.eval_sets(5, 10);
        assert_eq!(sets.len(), 6);
        for set in &sets {
            assert!(set.scenes.len() >= 5, "{}", set.name);
            for s in &set.scenes {
                let w = Walkers::new(&s.people, &WalkerParams::default());
                assert!(!w.walkers.is_empty(), "{}", set.name);
                assert!(!w.violates(Vec2::new(s.start.x, s.start.y)), "{}", set.name);
            }
        }
        let s = WalkerScenario.random_scene(&mut rng, &SceneConfig::default());
        assert!(s.people.iter().any(|p| p.speed() > 0.2));
    }
}

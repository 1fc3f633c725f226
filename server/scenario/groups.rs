//! Talking groups (F-formations, Kendon): two to five people standing vis-à-vis, L-shaped,
//! side by side or in a circle, facing a shared space between them, the o-space. Walking
//! through the o-space, or between two members standing close, breaks the conversation.
//!
//! Who forms a group is read from positions and facings alone, the way F-formation detectors
//! vote: each standing person casts a vote a stride ahead of them, votes that fall together
//! make a group, and the group's o-space centre is the mean of its votes. The zone is the
//! o-space disc plus the space between any two members closer than `pair_distance`. One
//! implementation for the oracle, the trainer's reward and the evaluator.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rand::{Rng, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{EvalSet, Preset, Scenario, SceneInput, Zone, param, parse_params};
use crate::grid::{Vec2, dist_to_segment};
use crate::learn::scenes::{SceneConfig, queue_people, queue_scene, shift, uniform, wall};
use crate::scene::{Person, Pose, Scene, SceneError};

pub const NAME: &str = "groups";
/// Default distance ahead of a person where their vote for an o-space centre falls, metres.
pub const DEFAULT_STRIDE: f64 = 0.75;
/// Default distance within which votes fall together, metres.
pub const DEFAULT_JOIN: f64 = 0.9;
/// Default: members closer than this (metres) also own the space between them.
pub const DEFAULT_PAIR_DISTANCE: f64 = 1.8;
/// Default half width of the space between two close members, metres.
pub const DEFAULT_PAIR_HALF_WIDTH: f64 = 0.3;
/// A member stands this close to (or far from) the o-space centre, metres.
const MEMBER_RADIUS: [f64; 2] = [0.3, 1.6];
/// A member faces the centre within this angle.
const MAX_FACING_OFF: f64 = 75.0 * PI / 180.0;

/// The groups' knobs, `params.groups` in a plan request; `None` means the documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"pair_distance": 1.8}))]
pub struct GroupParams {
    /// How far ahead of a person their o-space vote falls, metres. Default 0.75.
    #[schema(example = 0.75, minimum = 0.0, maximum = 10.0)]
    pub stride: Option<f64>,
    /// Votes closer than this fall together, metres. Default 0.9.
    #[schema(example = 0.9, minimum = 0.0, maximum = 10.0)]
    pub join: Option<f64>,
    /// Members closer than this also own the space between them, metres. Default 1.8.
    #[schema(example = 1.8, minimum = 0.0, maximum = 10.0)]
    pub pair_distance: Option<f64>,
    /// Half width of the space between two close members, metres. Default 0.3.
    #[schema(example = 0.3, minimum = 0.0, maximum = 10.0)]
    pub pair_half_width: Option<f64>,
}

crate::strict::objects_only!(GroupParams, "the groups layer's parameters", serialize);

/// One group: its members and its o-space.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Indices into the scene's people.
    pub members: Vec<usize>,
    pub centre: Vec2,
    /// The o-space disc's radius.
    pub radius: f64,
    /// Pairs of member positions closer than the pair distance.
    pub pairs: Vec<(Vec2, Vec2)>,
}

/// A scene read for talking groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Groups {
    pub groups: Vec<Group>,
    pub params: [f64; 4],
    pair_half_width: f64,
}

impl Groups {
    pub fn new(people: &[Person], p: &GroupParams) -> Groups {
        let stride = p.stride.unwrap_or(DEFAULT_STRIDE);
        let join = p.join.unwrap_or(DEFAULT_JOIN);
        let pair_distance = p.pair_distance.unwrap_or(DEFAULT_PAIR_DISTANCE);
        let pair_half_width = p.pair_half_width.unwrap_or(DEFAULT_PAIR_HALF_WIDTH);
        let standing: Vec<usize> = (0..people.len())
            .filter(|&k| !people[k].is_walking())
            .collect();
        let vote = |k: usize| {
            let q = &people[k];
            q.position() + Vec2::new(q.yaw.cos(), q.yaw.sin()) * stride
        };
        // single-link clusters of the votes (union–find over the standing people)
        let mut root: Vec<usize> = (0..standing.len()).collect();
        fn find(root: &mut [usize], mut a: usize) -> usize {
            while root[a] != a {
                root[a] = root[root[a]];
                a = root[a];
            }
            a
        }
        for a in 0..standing.len() {
            for b in a + 1..standing.len() {
                if (vote(standing[a]) - vote(standing[b])).norm() <= join {
                    let (ra, rb) = (find(&mut root, a), find(&mut root, b));
                    root[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut clusters: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for (a, &person) in standing.iter().enumerate() {
            let r = find(&mut root, a);
            clusters.entry(r).or_default().push(person);
        }
        let mut groups = Vec::new();
        for (_, mut members) in clusters {
            // a member stands around the centre, facing it; drop those who do not, twice (the
            // centre moves when someone is dropped)
            for _ in 0..2 {
                if members.len() < 2 {
                    break;
                }
                let c = mean(members.iter().map(|&k| vote(k)));
                // members stand around the centre at about the same distance: two people one
                // behind the other, facing the same way (a queue), vote together too, but the
                // front one stands almost on the centre
                let r = |k: usize| (people[k].position() - c).norm();
                let mean_r = members.iter().map(|&k| r(k)).sum::<f64>() / members.len() as f64;
                members.retain(|&k| faces(&people[k], c) && r(k) >= 0.5 * mean_r);
            }
            if members.len() < 2 {
                continue;
            }
            let centre = mean(members.iter().map(|&k| vote(k)));
            let radius = members
                .iter()
                .map(|&k| (people[k].position() - centre).norm())
                .sum::<f64>()
                / members.len() as f64;
            let mut pairs = Vec::new();
            for (x, &a) in members.iter().enumerate() {
                for &b in &members[x + 1..] {
                    let (pa, pb) = (people[a].position(), people[b].position());
                    if (pa - pb).norm() <= pair_distance {
                        pairs.push((pa, pb));
                    }
                }
            }
            groups.push(Group {
                members,
                centre,
                // inside the ring of members, short of the people themselves
                radius: (radius - 0.1).max(0.3),
                pairs,
            });
        }
        Groups {
            groups,
            params: [stride, join, pair_distance, pair_half_width],
            pair_half_width,
        }
    }
}

fn mean(it: impl Iterator<Item = Vec2>) -> Vec2 {
    let (mut s, mut n) = (Vec2::zeros(), 0.0f64);
    for v in it {
        s += v;
        n += 1.0;
    }
    s / n.max(1.0)
}

/// Whether a person stands at a member's distance from `c` and faces it.
fn faces(p: &Person, c: Vec2) -> bool {
    let d = c - p.position();
    let r = d.norm();
    if !(MEMBER_RADIUS[0]..=MEMBER_RADIUS[1]).contains(&r) {
        return false;
    }
    let f = Vec2::new(p.yaw.cos(), p.yaw.sin());
    f.dot(&d) / r >= MAX_FACING_OFF.cos()
}

impl Zone for Groups {
    fn scenario(&self) -> &'static str {
        NAME
    }

    fn violates(&self, p: Vec2) -> bool {
        self.groups.iter().any(|g| {
            (p - g.centre).norm() <= g.radius
                || g.pairs
                    .iter()
                    .any(|&(a, b)| dist_to_segment(p, a, b) <= self.pair_half_width)
        })
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let pad = Vec2::new(self.pair_half_width, self.pair_half_width);
        self.groups
            .iter()
            .map(|g| {
                let r = Vec2::new(g.radius, g.radius);
                let (mut lo, mut hi) = (g.centre - r, g.centre + r);
                for &(a, b) in &g.pairs {
                    lo = lo.inf(&(a.inf(&b) - pad));
                    hi = hi.sup(&(a.sup(&b) + pad));
                }
                (lo, hi)
            })
            .reduce(|(lo, hi), (l, h)| (lo.inf(&l), hi.sup(&h)))
    }

    fn members(&self) -> Vec<usize> {
        let mut m: Vec<usize> = self
            .groups
            .iter()
            .flat_map(|g| g.members.iter().copied())
            .collect();
        m.sort_unstable();
        m
    }

    fn params_used(&self) -> serde_json::Value {
        let [stride, join, pair_distance, pair_half_width] = self.params;
        serde_json::json!({
            "stride": stride,
            "join": join,
            "pair_distance": pair_distance,
            "pair_half_width": pair_half_width,
            "groups": self.groups.iter().map(|g| serde_json::json!({
                "members": g.members,
                "centre": [g.centre.x, g.centre.y],
                "radius": g.radius,
            })).collect::<Vec<_>>(),
        })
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
    let side = ((g.window_m / g.res).round() as u32).clamp(16, 256);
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
    let Ok(env) = crate::learn::env::EnvScene::with_layers(scene.clone(), layers) else {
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
    crate::learn::eval::starts_at(rng, &env, &scene, n, |rng| {
        centre + away * rng.random_range(1.5..3.5) + side * rng.random_range(-1.2..1.2)
    })
}

/// The group scenario.
#[derive(Debug, Clone, Copy, Default)]
pub struct GroupScenario;

/// Resolutions the group generator draws from: o-spaces are about a metre across, so cells
/// coarser than 0.5 m cannot tell the space between members from the members.
const RESOLUTIONS: [f64; 6] = [0.05, 0.1, 0.1, 0.2, 0.25, 0.5];

impl Scenario for GroupScenario {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "Do not walk through a talking group: the o-space its members face, and the space between two members standing close"
    }

    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        <GroupParams as utoipa::PartialSchema>::schema()
    }

    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, SceneError> {
        let p: GroupParams = parse_params(NAME, params)?;
        let p = GroupParams {
            stride: param(NAME, "stride", p.stride, 10.0)?,
            join: param(NAME, "join", p.join, 10.0)?,
            pair_distance: param(NAME, "pair_distance", p.pair_distance, 10.0)?,
            pair_half_width: param(NAME, "pair_half_width", p.pair_half_width, 10.0)?,
        };
        Ok(Box::new(Groups::new(input.people, &p)))
    }

    fn random_scene(&self, rng: &mut StdRng, cfg: &SceneConfig) -> Scene {
        let g = GroupScene {
            res: RESOLUTIONS[rng.random_range(0..RESOLUTIONS.len())],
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
                vec![super::queue::NAME, NAME],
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

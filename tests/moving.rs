//! Training among people who move: the episode's clock, the reward's zone and the features of
//! the people where they are when the agent is there, and the crowds the sampler cuts.

use std::sync::atomic::AtomicBool;

use hplsv::features::Layout;
use hplsv::lattice::{Action, Clock, State};
use hplsv::learn::env::{Env, EnvScene, Rewards};
use hplsv::learn::sampler::SceneSampler;
use hplsv::learn::train::{TrainConfig, train};
use hplsv::predict::ConstantVelocity;
use hplsv::scene::{Goal, MapSpec, Origin, Person, Pose, Scene};
use hplsv::scenes::SceneConfig;
use hplsv::scenes::config::MovingScenes;
use rand::{SeedableRng, rngs::StdRng};

const WALKERS: &[&str] = &["walkers"];

/// A 12 × 10 m room at 0.1 m; a walker at (1, 5) heading +x at 1 m/s; the goal up at (8, 9).
fn walker_scene() -> Scene {
    Scene {
        map: MapSpec {
            width: 120,
            height: 100,
            resolution: 0.1,
            origin: Origin::at(0.0, 0.0),
            data: None,
        },
        start: Pose {
            x: 8.05,
            y: 5.05,
            yaw: 0.0,
        },
        goal: Goal {
            x: 8.05,
            y: 9.05,
            yaw: None,
        },
        people: vec![Person {
            x: 1.0,
            y: 5.0,
            yaw: 0.0,
            vx: 1.0,
            vy: 0.0,
            id: None,
        }],
        allow_unknown: false,
    }
}

fn moving(scene: Scene) -> EnvScene {
    EnvScene::moving(
        scene,
        WALKERS,
        &ConstantVelocity,
        Clock::default(),
        0.5,
        12.0,
    )
    .unwrap()
}

/// The agent stands at (8, 5) turning in place; the social reward of each turn.
fn turns(scene: &EnvScene, n: usize) -> Vec<(f64, f32)> {
    let start = State { i: 80, j: 50, h: 0 };
    let mut env = Env::new(scene, start, 1000, Rewards::default(), Layout::PeopleEgoV3);
    (0..n)
        .map(|_| {
            let st = env.step(Action::TurnLeft);
            (env.time_s, st.r_s)
        })
        .collect()
}

#[test]
fn a_moving_episode_judges_the_agent_where_the_walker_is_when_it_is_there() {
    let frozen = EnvScene::with_layers(walker_scene(), WALKERS).unwrap();
    let live = moving(walker_scene());
    let still = turns(&frozen, 24);
    assert!(
        still.iter().all(|&(t, r)| t == 0.0 && r == 0.0),
        "a frozen walker 7 m away never reaches the agent, and no time passes: {still:?}"
    );
    let timed = turns(&live, 24);
    // each turn takes the planner's clock's time: π/4 at 1.5 rad/s
    let turn_s = std::f64::consts::FRAC_PI_4 / hplsv::lattice::DEFAULT_TURN_RATE;
    for (k, &(t, _)) in timed.iter().enumerate() {
        assert!(
            (t - (k + 1) as f64 * turn_s).abs() < 1e-9,
            "turn {k} at {t} s"
        );
    }
    let hit: Vec<f64> = timed.iter().filter(|x| x.1 < 0.0).map(|x| x.0).collect();
    assert!(
        !hit.is_empty(),
        "the walker's zone reaches the agent: {timed:?}"
    );
    // its strip (2 s ahead at 1 m/s, plus personal space) arrives once the walker is within
    // 2.5 m, at about 4.5 s; it has passed (personal space only) after about 7.5 s
    assert!(
        hit[0] > 3.5 && hit[0] < 5.5,
        "first in the zone at {} s",
        hit[0]
    );
    assert!(
        *hit.last().unwrap() < 8.5,
        "out of it once the walker passed: {timed:?}"
    );
    assert_eq!(
        timed.last().unwrap().1,
        0.0,
        "behind the walker is no violation"
    );
}

#[test]
fn a_moving_scene_leaves_walkers_off_the_grid_and_shows_them_where_they_are_then() {
    let frozen = EnvScene::with_layers(walker_scene(), WALKERS).unwrap();
    let live = moving(walker_scene());
    assert!(!frozen.is_free(10, 50), "a frozen walker is an obstacle");
    assert!(
        live.is_free(10, 50),
        "a moving walker is not one where they started"
    );
    let tl = live.timeline.as_ref().unwrap();
    assert_eq!(tl.len(), 25, "12 s in 0.5 s slices, and time 0");
    assert!(
        (tl.people(8)[0].x - 5.0).abs() < 1e-9,
        "at 4 s the walker is at x = 5"
    );
    let s = State { i: 80, j: 50, h: 0 };
    let dim = Layout::PeopleEgoV3.spec().dim;
    let (mut a, mut b, mut c) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    live.features_at(Layout::PeopleEgoV3, s, 0, &mut a);
    live.features_at(Layout::PeopleEgoV3, s, 8, &mut b);
    frozen.features(Layout::PeopleEgoV3, s, &mut c);
    assert_ne!(
        a, b,
        "the same state reads the walker where they are at its time"
    );
    assert_eq!(a, c, "at time 0 the moving scene is the frozen one");
}

fn crowd_config() -> SceneConfig {
    SceneConfig {
        moving: MovingScenes {
            share: 1.0,
            crowd_share: 1.0,
            crowds: 2,
            ..MovingScenes::default()
        },
        ..SceneConfig::default()
    }
}

#[test]
fn crowd_episodes_move_people_as_the_social_force_simulation_does() {
    let mut sampler = SceneSampler::for_scenarios(crowd_config(), WALKERS);
    let mut rng = StdRng::seed_from_u64(4);
    let mut bent = 0usize;
    let mut episodes = 0usize;
    for _ in 0..6 {
        let (env, start) = sampler.sample(&mut rng);
        episodes += 1;
        let tl = env
            .timeline
            .as_ref()
            .expect("a crowd episode has a timeline");
        assert!(env.scene.people.len() >= 3, "a crowd frame has ≥ 3 people");
        assert!(env.is_free(start.i, start.j) && !env.in_zone(start));
        // compare each person still in view 3 s on with where constant velocity puts them
        let now = &env.scene.people;
        let later = tl.people(6);
        for p in now {
            let Some(q) = later.iter().find(|q| q.id == p.id) else {
                continue;
            };
            let straight = (p.x + 3.0 * p.vx, p.y + 3.0 * p.vy);
            if (q.x - straight.0).hypot(q.y - straight.1) > 0.1 {
                bent += 1;
            }
        }
    }
    assert_eq!(episodes, 6);
    assert!(
        bent > 0,
        "somebody in the crowds leaves a straight line within 3 s"
    );
}

#[test]
fn a_frozen_config_draws_frozen_scenes() {
    let mut sampler = SceneSampler::for_scenarios(SceneConfig::default(), WALKERS);
    let mut rng = StdRng::seed_from_u64(4);
    for _ in 0..20 {
        assert!(sampler.sample(&mut rng).0.timeline.is_none());
    }
}

#[test]
fn a_model_trained_among_moving_people_is_not_the_frozen_one() {
    let cfg = |moving: MovingScenes| TrainConfig {
        id: "tiny".into(),
        seed: 3,
        steps: 3_000,
        scenarios: vec!["walkers".into()],
        features: Layout::PeopleEgoV3,
        scenes: SceneConfig {
            moving,
            walkers: hplsv::scenes::config::NormScenes {
                resolutions: vec![0.2],
                cells: [12, 40],
            },
            ..SceneConfig::default()
        },
        dqn: hplsv::learn::dqn::DqnConfig {
            hidden: vec![16],
            warmup: 200,
            buffer: 2_000,
            ..Default::default()
        },
        ..TrainConfig::default()
    };
    let cancel = AtomicBool::new(false);
    let frozen = train(&cfg(MovingScenes::default()), &cancel, &mut |_| {}).unwrap();
    let live = train(
        &cfg(MovingScenes {
            share: 1.0,
            crowd_share: 0.5,
            crowds: 1,
            ..MovingScenes::default()
        }),
        &cancel,
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(live.steps, 3_000);
    assert_ne!(frozen.q_s().to_onnx("t"), live.q_s().to_onnx("t"));
}

//! Planning among people who move: space-time plans keep clear of where walkers will be when
//! the robot is there, every pose has its time, the predictor is pluggable, and bad time knobs
//! are refused by name over HTTP.

mod common;

use std::sync::Arc;

use hplsv::cancel::Cancel;
use hplsv::geometry::Vec2;
use hplsv::http::HttpConfig;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::{Limits, PlanRequest, PlanResponse, PlanService, PlannerKind};
use hplsv::predict::Predictor;
use hplsv::scene::{Goal, MapSpec, Origin, Person, Pose, Scene};
use serde_json::json;

fn service() -> PlanService {
    PlanService::new(
        Arc::new(ModelRegistry::empty(Runtime::Unavailable(
            "not needed".into(),
        ))),
        Limits::default(),
    )
}

/// A 10×6 m room at 0.1 m; the robot crosses it along y = 3 at 0.8 m/s while a walker comes
/// up x = 2.5 at 1 m/s, reaching the robot's line at 2.5 s — when the robot gets there too.
fn crossing() -> Scene {
    let mut walker = Person::at(2.5, 0.5, std::f64::consts::FRAC_PI_2);
    walker.vy = 1.0;
    Scene {
        map: MapSpec {
            width: 100,
            height: 60,
            resolution: 0.1,
            origin: Origin::at(0.0, 0.0),
            data: None,
        },
        start: Pose {
            x: 0.55,
            y: 3.05,
            yaw: 0.0,
        },
        goal: Goal {
            x: 9.55,
            y: 3.05,
            yaw: None,
        },
        people: vec![walker],
        allow_unknown: true,
    }
}

fn plan(planner: PlannerKind, edit: impl Fn(&mut PlanRequest)) -> PlanResponse {
    let mut req = PlanRequest::from_scene(crossing(), planner);
    req.params = req.params.or_point_robot();
    edit(&mut req);
    let r = service().plan(&req).unwrap();
    assert!(r.found, "{planner:?}: {:?}", r.reason);
    r
}

/// Where the robot is at time t on its poses' times.
fn robot_at(r: &PlanResponse, t: f64) -> Vec2 {
    hplsv::learn::people::robot_at(&r.path, &r.times, t)
}

/// The closest the robot comes to the walker, who really keeps walking at 1 m/s.
fn closest(r: &PlanResponse) -> f64 {
    let end = *r.times.last().unwrap();
    (0..=(end * 20.0) as usize)
        .map(|k| {
            let t = k as f64 * 0.05;
            (robot_at(r, t) - Vec2::new(2.5, 0.5 + t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_space_time_plan_keeps_clear_of_where_the_walker_will_be_and_a_frozen_one_does_not() {
    for planner in [PlannerKind::Oracle, PlannerKind::Proxemic] {
        let frozen = plan(planner, |r| r.params.time_aware = Some(false));
        let timed = plan(planner, |_| {});
        assert!(!frozen.params.time_aware && timed.params.time_aware);
        // the frozen plan walks into the walker's path; the space-time one does not
        assert!(
            closest(&frozen) < 0.3,
            "{planner:?} frozen: {}",
            closest(&frozen)
        );
        assert!(
            closest(&timed) >= 0.5,
            "{planner:?} timed: {}",
            closest(&timed)
        );
        // every pose has its time, rising (a wait too)
        assert_eq!(timed.times.len(), timed.path.len());
        assert_eq!(timed.times[0], 0.0);
        assert!(timed.times.windows(2).all(|w| w[1] > w[0]));
        // and the people's predictions, one per time step to the horizon: the walker on its line
        let used = timed.params.time.clone().unwrap();
        assert_eq!(used.predictor, "constant_velocity");
        let n = (used.prediction_horizon_s / used.time_step_s).round() as usize + 1;
        assert_eq!(timed.predictions.len(), n);
        let last = timed.predictions.last().unwrap();
        let p = last.people[0].unwrap();
        assert!((p.x - 2.5).abs() < 1e-9 && (p.y - (0.5 + last.t)).abs() < 1e-9);
    }
}

#[test]
fn waiting_is_the_polite_thing_when_there_is_no_room_to_go_round() {
    // a corridor 0.5 m wide: the robot cannot go round the walker crossing it, only wait
    let mut scene = crossing();
    let (w, h) = (scene.map.width as usize, scene.map.height as usize);
    scene.map.data = Some(
        (0..w * h)
            .map(|k| {
                let y = (k / w) as f64 * 0.1 + 0.05;
                let x = (k % w) as f64 * 0.1 + 0.05;
                // walls either side of y = 3, but for the walker's crossing at x = 2.5
                let wall = !(2.8..=3.3).contains(&y) && (x - 2.5).abs() > 0.5;
                if wall { 100 } else { 0 }
            })
            .collect(),
    );
    let mut req = PlanRequest::from_scene(scene, PlannerKind::Oracle);
    req.params = req.params.or_point_robot();
    let waits = service().plan(&req).unwrap();
    assert!(waits.found && waits.waits > 0, "{waits:?}");
    assert!(closest(&waits) >= 0.5, "{}", closest(&waits));
    // consecutive equal poses are the waits
    let same = waits.path.windows(2).filter(|p| p[0] == p[1]).count();
    assert_eq!(same, waits.waits);
    req.params.allow_wait = Some(false);
    let no_wait = service().plan(&req).unwrap();
    assert_eq!(no_wait.waits, 0);
    assert!(no_wait.path.windows(2).all(|p| p[0] != p[1]));
}

#[test]
fn times_follow_the_robots_speed_and_turn_rate() {
    let mut scene = crossing();
    scene.people.clear();
    let at = |speed: f64, turn: f64| {
        let mut req = PlanRequest::from_scene(scene.clone(), PlannerKind::Astar);
        req.params.robot_speed = Some(speed);
        req.params.turn_rate = Some(turn);
        service().plan(&req).unwrap()
    };
    let slow = at(0.5, 1.0);
    let fast = at(1.0, 1.0);
    assert_eq!(slow.path, fast.path);
    assert!(!slow.params.time_aware && slow.predictions.is_empty() && slow.waits == 0);
    let end = |r: &PlanResponse| *r.times.last().unwrap();
    // a straight 9 m: 18 s at 0.5 m/s, 9 s at 1 m/s
    assert!((end(&slow) - 18.0).abs() < 1e-6, "{}", end(&slow));
    assert!((end(&fast) - 9.0).abs() < 1e-6);
    // a start facing away: four 45° turns first, each π/4 s at 1 rad/s
    scene.start.yaw = std::f64::consts::PI;
    let mut req = PlanRequest::from_scene(scene, PlannerKind::Astar);
    req.params.robot_speed = Some(1.0);
    req.params.turn_rate = Some(1.0);
    req.params.allow_reverse = Some(false);
    let turned = service().plan(&req).unwrap();
    let turns = turned
        .path
        .windows(2)
        .filter(|p| p[0].x == p[1].x && p[0].y == p[1].y)
        .count();
    assert_eq!(turns, 4);
    let want = 9.0 + 4.0 * std::f64::consts::FRAC_PI_4;
    assert!((end(&turned) - want).abs() < 1e-6, "{}", end(&turned));
}

/// A predictor that says everyone stops where they are.
struct Stops;

impl Predictor for Stops {
    fn predict(&self, people: &[Person], _t: f64) -> Vec<Option<Person>> {
        people.iter().cloned().map(Some).collect()
    }
    fn name(&self) -> &'static str {
        "stops"
    }
}

#[test]
fn the_predictor_is_pluggable_and_decides_where_people_will_be() {
    let mut req = PlanRequest::from_scene(crossing(), PlannerKind::Oracle);
    req.params = req.params.or_point_robot();
    let svc = service();
    let cv = svc.plan(&req).unwrap();
    let stops = svc.plan_predicted(&req, &Cancel::new(), &Stops).unwrap();
    assert_eq!(stops.params.time.as_ref().unwrap().predictor, "stops");
    // told the walker stays at (2.5, 0.5), the plan goes straight on through their real path
    assert!(closest(&stops) < 0.3, "{}", closest(&stops));
    assert!(closest(&cv) >= 0.5);
    assert!(
        stops
            .predictions
            .iter()
            .all(|p| p.people[0].unwrap().y == 0.5)
    );
}

#[tokio::test]
async fn bad_time_knobs_are_refused_by_name() {
    let app = common::local_app(common::state_with(
        ModelRegistry::empty(Runtime::Unavailable("not needed".into())),
        Limits::default(),
        HttpConfig::default(),
    ));
    let base =
        serde_json::to_value(PlanRequest::from_scene(crossing(), PlannerKind::Oracle)).unwrap();
    let cases = [
        (json!({"robot_speed": 0.0}), "params.robot_speed"),
        (json!({"robot_speed": 11.0}), "params.robot_speed"),
        (json!({"turn_rate": -1.0}), "params.turn_rate"),
        // a rate so small that a turn would take for ever
        (json!({"turn_rate": 5e-324}), "params.turn_rate"),
        (json!({"robot_speed": 1e-300}), "params.robot_speed"),
        (json!({"time_step_s": 0.01}), "params.time_step_s"),
        (
            json!({"time_step_s": 0.1, "prediction_horizon_s": 30.0}),
            "params.time_step_s",
        ),
        (
            json!({"prediction_horizon_s": 31.0}),
            "params.prediction_horizon_s",
        ),
        (
            json!({"walkers": {"spread": -0.1}}),
            "params.walkers.spread",
        ),
        (json!({"time_aware": "yes"}), "params.time_aware"),
    ];
    for (params, field) in cases {
        let mut body = base.clone();
        body["params"] = params.clone();
        let (status, _, bytes) = common::send(&app, "POST", "/v1/plan", Some(&body), None).await;
        let problem: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
        assert_eq!(status, 422, "{params}: {problem}");
        assert_eq!(problem["field"], field, "{params}: {problem}");
    }
    // and good ones plan, with each pose's time in the response
    let mut body = base.clone();
    body["params"] = json!({"robot_speed": 1.2, "time_step_s": 0.25, "walkers": {"spread": 0.1}});
    let (status, _, bytes) = common::send(&app, "POST", "/v1/plan", Some(&body), None).await;
    assert_eq!(status, 200);
    let r: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(
        r["times"].as_array().unwrap().len(),
        r["path"].as_array().unwrap().len()
    );
    assert_eq!(r["params"]["time"]["time_step_s"], 0.25);
    assert_eq!(r["params"]["robot_speed"], 1.2);
}

/// The cell index (`i + j·width`) of a point of the crossing room.
fn cell_of(x: f64, y: f64) -> u32 {
    let (i, j) = ((x / 0.1).floor() as u32, (y / 0.1).floor() as u32);
    i + j * 100
}

#[test]
fn each_time_step_carries_the_zones_and_cost_map_the_plan_read_then() {
    let timed = plan(PlannerKind::Oracle, |r| r.include_cost_map = true);
    assert!(timed.predictions.len() > 2);
    let step = timed.params.time.clone().unwrap().time_step_s;
    let mut moved = 0;
    for (k, p) in timed.predictions.iter().enumerate() {
        // the zones of step k are those of the scene as predicted then, read by a plan of that
        // frozen scene: the walker where the predictor puts them
        let mut then = crossing();
        then.people[0].x = 2.5;
        then.people[0].y = 0.5 + k as f64 * step;
        let mut req = PlanRequest::from_scene(then, PlannerKind::Oracle);
        req.params = req.params.or_point_robot();
        req.params.time_aware = Some(false);
        let frozen = service().plan(&req).unwrap();
        let names: Vec<&str> = p.zones.iter().map(|z| z.scenario.as_str()).collect();
        let want: Vec<&str> = frozen.layers.iter().map(|l| l.scenario.as_str()).collect();
        assert_eq!(names, want, "step {k}: the plan's layers, in order");
        let walkers = p.zones.iter().find(|z| z.scenario == "walkers").unwrap();
        let frozen_walkers = frozen
            .layers
            .iter()
            .find(|l| l.scenario == "walkers")
            .unwrap();
        assert_eq!(
            walkers.zone_cells, frozen_walkers.zone_cells,
            "step {k}'s walkers zone"
        );
        // (the walker leaves the room at 5.5 s, and their zone with them)
        assert!(k > 0 || !walkers.zone_cells.is_empty());
        if walkers.zone_cells != timed.predictions[0].zones[0].zone_cells {
            moved += 1;
        }
        // the first step's cost map is the response's own; every later one is that step's
        match (k, &p.cost_map) {
            (0, None) => {}
            (0, Some(_)) => panic!("step 0's cost map is `cost_map`"),
            (_, None) => panic!("step {k} has no cost map"),
            (_, Some(c)) => {
                assert_eq!(c.len(), 100 * 60);
                // where the walker's zone is then, the cost is; where it is only at t = 0, not
                let at_k = walkers
                    .zone_cells
                    .iter()
                    .filter(|&&i| c[i as usize] > 0.0)
                    .count();
                assert!(
                    walkers.zone_cells.is_empty() || at_k > 0,
                    "step {k}: no cost in its own zone"
                );
            }
        }
    }
    assert!(moved > 0, "the walker's zone moves with the walker");
    let first = timed.cost_map.as_ref().unwrap();
    let later = timed.predictions.last().unwrap().cost_map.as_ref().unwrap();
    assert_ne!(
        &first.data, later,
        "the last step's cost is not the first's"
    );
    // without cost maps asked for, no step carries one
    let plain = plan(PlannerKind::Oracle, |_| {});
    assert!(plain.predictions.iter().all(|p| p.cost_map.is_none()));
    assert!(plain.predictions.iter().all(|p| !p.zones.is_empty()));
}

#[test]
fn the_poses_that_break_a_norm_are_named_each_against_its_time_steps_zone() {
    // astar prices nothing social: its path crosses the walker's zone somewhere
    let mut checked = 0;
    for time_aware in [true, false] {
        let r = plan(PlannerKind::Astar, |r| {
            r.params.time_aware = Some(time_aware)
        });
        let goal = cell_of(9.55, 3.05);
        let step = r.params.time.as_ref().map(|t| t.time_step_s);
        for (l, layer) in r.layers.iter().enumerate() {
            assert_eq!(layer.violation_poses.len(), layer.violations);
            for (n, pose) in r.path.iter().enumerate() {
                let zone = match step {
                    // the zone of the time step the pose falls in
                    Some(s) => {
                        let k = hplsv::lattice::slice_of(r.times[n], s, r.predictions.len());
                        &r.predictions[k].zones[l].zone_cells
                    }
                    None => &layer.zone_cells,
                };
                let c = cell_of(pose.x, pose.y);
                let inside = c != goal && zone.contains(&c);
                assert_eq!(
                    layer.violation_poses.contains(&(n as u32)),
                    inside,
                    "time_aware {time_aware}, {} pose {n}",
                    layer.scenario
                );
                checked += usize::from(inside);
            }
        }
        assert_eq!(
            r.violations,
            (0..r.path.len() as u32)
                .filter(|n| r.layers.iter().any(|l| l.violation_poses.contains(n)))
                .count()
        );
    }
    assert!(
        checked > 0,
        "some pose breaks a norm, so the marks are tested"
    );
}

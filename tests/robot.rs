//! A plan for a robot on Nav2's own maps, through `PlanService`: the footprint keeps every pose
//! clear of occupied cells, reversing is rare, the goal tolerance finds a goal the robot fits
//! in, and work outlives a failure (a retried plan reuses the heuristic field and the learned
//! tiles of the plan that hit its limit or was cancelled).

mod common;

use std::sync::Arc;

use hplsv::cancel::Cancel;
use hplsv::grid::map_obstacles;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::{Limits, PlanError, PlanRequest, PlanService, PlannerKind, Reason};
use hplsv::scene::{Goal, MapSpec, Pose, Scene};

fn nav2_map(name: &str) -> MapSpec {
    let yaml = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("examples/maps/nav2/{name}.yaml"));
    hplsv::mapio::load(&yaml, 1 << 24).expect("the nav2 map loads")
}

fn plain_service() -> PlanService {
    PlanService::new(
        Arc::new(ModelRegistry::empty(Runtime::Unavailable(
            "not needed".into(),
        ))),
        Limits::default(),
    )
}

fn shipped_service() -> Option<PlanService> {
    let rt = common::ort();
    if !rt.is_ready() {
        return None;
    }
    let reg = ModelRegistry::open(concat!(env!("CARGO_MANIFEST_DIR"), "/models"), rt);
    Some(PlanService::new(Arc::new(reg), Limits::default()))
}

fn tb3(start: (f64, f64, f64), goal: (f64, f64)) -> Scene {
    Scene {
        map: nav2_map("tb3_sandbox"),
        start: Pose {
            x: start.0,
            y: start.1,
            yaw: start.2,
        },
        goal: Goal {
            x: goal.0,
            y: goal.1,
            yaw: None,
        },
        people: Vec::new(),
        allow_unknown: false,
    }
}

/// Poses of a path whose cell centre is within `r` of an occupied cell's centre, by brute force.
fn poses_too_close(req: &PlanRequest, path: &[Pose], r: f64) -> usize {
    let m = &req.scene.map;
    let obstacles = map_obstacles(req.view());
    let (w, h) = (m.width as usize, m.height as usize);
    let centre = |k: usize| {
        (
            m.origin.x + ((k % w) as f64 + 0.5) * m.resolution,
            m.origin.y + ((k / w) as f64 + 0.5) * m.resolution,
        )
    };
    let occupied: Vec<(f64, f64)> = (0..w * h).filter(|&k| obstacles[k]).map(centre).collect();
    assert!(!occupied.is_empty());
    path.iter()
        .filter(|p| occupied.iter().any(|&(x, y)| (x - p.x).hypot(y - p.y) <= r))
        .count()
}

/// On tb3_sandbox, the default robot keeps every pose more than its radius from every occupied
/// cell, while the point robot (the former behaviour) passes closer; reversing is rare.
#[test]
fn the_robot_keeps_clear_of_walls_and_drives_forward() {
    let svc = plain_service();
    let scene = tb3((-2.0, -0.5, std::f64::consts::PI), (1.5, 0.5));
    let mut robot = PlanRequest::from_scene(scene.clone(), PlannerKind::Astar);
    let r = svc.plan(&robot).expect("plans");
    assert!(r.found, "{:?}", r.reason);
    assert_eq!(r.params.robot_radius, 0.22);
    assert_eq!(poses_too_close(&robot, &r.path, 0.22), 0);
    // the start faces away from the goal: a point robot reverses, the robot turns round
    let moves = r
        .path
        .windows(2)
        .filter(|w| (w[0].x, w[0].y) != (w[1].x, w[1].y))
        .count();
    let reverse = r
        .path
        .windows(2)
        .filter(|w| {
            let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
            dx * w[0].yaw.cos() + dy * w[0].yaw.sin() < -1e-9
        })
        .count();
    assert!(moves > 20);
    assert!(reverse * 20 <= moves, "{reverse} reverse of {moves}");
    robot.params = hplsv::planner::PlanParams::point_robot();
    let p = svc.plan(&robot).unwrap();
    assert!(p.found);
    assert!(
        poses_too_close(&robot, &p.path, 0.22) > 0,
        "the point robot hugs the walls (the footprint is what keeps the robot clear)"
    );
    let point_reverse = p
        .path
        .windows(2)
        .filter(|w| {
            let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
            dx * w[0].yaw.cos() + dy * w[0].yaw.sin() < -1e-9
        })
        .count();
    assert!(point_reverse > reverse, "{point_reverse} vs {reverse}");
}

/// A goal next to a wall, where the robot does not fit: a 422 without tolerance, the nearest
/// cell it fits in within the tolerance, reported by `goal_moved_m`.
#[test]
fn the_goal_tolerance_finds_a_cell_the_robot_fits_in() {
    let svc = plain_service();
    let map = nav2_map("tb3_sandbox");
    // a free cell within 0.1 m of an occupied one: lethal for the 0.22 m robot
    let obstacles = {
        let s = tb3((0.0, 0.0, 0.0), (0.0, 0.0));
        map_obstacles(s.view())
    };
    let (w, h) = (map.width as usize, map.height as usize);
    let goal = (0..w * h)
        .find(|&k| {
            let (i, j) = (k % w, k / w);
            map.data.as_ref().unwrap()[k] == 0
                && i > 1
                && j > 1
                && i + 2 < w
                && j + 2 < h
                && obstacles[k - 1]
                && !obstacles[k + 1]
                && !obstacles[k + 2]
        })
        .expect("a free cell beside a wall");
    let gx = map.origin.x + ((goal % w) as f64 + 0.5) * map.resolution;
    let gy = map.origin.y + ((goal / w) as f64 + 0.5) * map.resolution;
    let mut req = PlanRequest::from_scene(tb3((-2.0, -0.5, 0.0), (gx, gy)), PlannerKind::Astar);
    req.params.goal_tolerance = Some(0.0);
    match svc.plan(&req) {
        Err(PlanError::Scene(e)) => assert_eq!(e.field, "goal"),
        other => panic!("a goal the robot cannot stand on is a 422: {other:?}"),
    }
    req.params.goal_tolerance = Some(0.5);
    let r = svc.plan(&req).expect("plans within the tolerance");
    assert!(r.found);
    let moved = r.goal_moved_m.expect("the goal moved");
    assert!(moved > 0.0 && moved <= 0.5, "{moved}");
    let end = r.path.last().unwrap();
    assert!(((end.x - gx).hypot(end.y - gy) - moved).abs() < 1e-9);
    assert_eq!(poses_too_close(&req, &r.path, 0.22), 0);
}

/// The heuristic field is the map's and goal's: the same plan again adds no cell to it, a plan
/// from elsewhere to the same goal adds fewer than the first did.
#[test]
fn a_repeated_plan_reuses_the_heuristic_field() {
    let svc = plain_service();
    let req = PlanRequest::from_scene(tb3((-2.0, -0.5, 0.0), (1.5, 0.5)), PlannerKind::Astar);
    let first = svc.plan(&req).unwrap();
    assert!(first.found && first.heuristic_cells > 0);
    let again = svc.plan(&req).unwrap();
    assert_eq!(again.heuristic_cells, 0);
    assert_eq!(
        (again.path.clone(), again.expanded),
        (first.path, first.expanded)
    );
    let mut near = req.clone();
    near.scene.start.x += 0.3;
    let n = svc.plan(&near).unwrap();
    assert!(n.found);
    assert!(
        n.heuristic_cells < first.heuristic_cells,
        "{} vs {}",
        n.heuristic_cells,
        first.heuristic_cells
    );
}

/// A learned plan that hits its expansion limit keeps the tiles it filled: the retry evaluates
/// fewer rows than a cold plan does, and plans the same path. (A plan cancelled mid-way keeps
/// them by the same code, `keep_costs`; when exactly a cancel lands is not something a test can
/// fix without timing, so only a cancel before the start is tested here.)
#[test]
fn a_retry_after_a_limit_or_a_cancel_is_not_cold() {
    let Some(svc) = shipped_service() else {
        eprintln!("skipped: no ONNX Runtime");
        return;
    };
    let mut scene = tb3((-2.0, -0.5, 0.0), (1.5, 0.5));
    scene.people = (1..=3)
        .map(|k| hplsv::scene::Person::at(1.5, 0.5 + 0.8 * k as f64, std::f64::consts::FRAC_PI_2))
        .collect();
    let mut req = PlanRequest::from_scene(scene, PlannerKind::Hplsv);
    // the cold cost, on a service of its own
    let cold = shipped_service().unwrap().plan(&req).unwrap();
    assert!(cold.found && cold.rows_evaluated > 0);
    // a plan that runs out of expansions: what it filled is kept
    // (fewer than the path's poses: at the default ε the search expands about one a pose)
    req.params.max_expansions = Some(20);
    let limited = svc.plan(&req).unwrap();
    assert!(!limited.found);
    assert!(limited.rows_evaluated > 0);
    req.params.max_expansions = None;
    let retry = svc.plan(&req).unwrap();
    assert!(retry.found);
    assert!(
        retry.rows_evaluated < cold.rows_evaluated,
        "{} vs cold {}",
        retry.rows_evaluated,
        cold.rows_evaluated
    );
    assert_eq!(retry.path, cold.path);
    // a plan whose caller has gone before it starts fills nothing and keeps nothing wrong
    let svc2 = shipped_service().unwrap();
    let gone = Cancel::new();
    gone.cancel();
    assert!(matches!(
        svc2.plan_with(&req, &gone),
        Err(PlanError::Cancelled)
    ));
    let after = svc2.plan(&req).unwrap();
    assert_eq!(
        (after.path, after.rows_evaluated),
        (cold.path, cold.rows_evaluated)
    );
}

/// A person who steps within the robot's reach of its start does not leave it without a plan:
/// every planner plans from there (no 422), the path's first moves lead away from the person,
/// and no pose is nearer them than the start was. A start in a wall's reach is still a 422.
#[test]
fn a_robot_approached_by_a_person_plans_its_way_out() {
    let svc = plain_service();
    let free = |x: f64, y: f64| {
        let s = tb3((x, y, 0.0), (x, y));
        let g = hplsv::grid::Geometry::of(&s.map);
        let (i, j) = g.cell_at(x, y).unwrap();
        !map_obstacles(s.view())[g.index(i, j)]
    };
    let (sx, sy) = (-2.0, -0.5);
    assert!(free(sx, sy), "the start is on free floor");
    // 0.3 m away: within person_radius 0.25 + robot_radius 0.22 of the start
    let person = hplsv::scene::Person::at(sx + 0.3, sy, std::f64::consts::PI);
    let mut scene = tb3((sx, sy, 0.0), (0.0, -0.5));
    scene.people.push(person.clone());
    let mut looped = 0;
    for planner in [PlannerKind::Astar, PlannerKind::Proxemic] {
        let req = PlanRequest::from_scene(scene.clone(), planner);
        let r = svc
            .plan(&req)
            .unwrap_or_else(|e| panic!("{planner:?} plans from beside a person: {e}"));
        assert!(r.found, "{planner:?}");
        let d = |p: &Pose| (p.x - person.x).hypot(p.y - person.y);
        let d0 = d(&r.path[0]);
        assert!(d0 < 0.47, "the start is within the person's reach ({d0})");
        for p in &r.path {
            looped += 1;
            assert!(
                d(p) >= d0 - 1e-6,
                "{planner:?}: a pose {p:?} nearer the person ({}) than the start ({d0})",
                d(p)
            );
        }
        // it leaves the person's reach on the way (the goal lies beyond them)
        assert!(r.path.iter().any(|p| d(p) > 0.47), "{planner:?}");
    }
    assert!(looped > 0);
    // a wall is not a person: a start within robot_radius of one is still refused
    let m = nav2_map("tb3_sandbox");
    let g = hplsv::grid::Geometry::of(&m);
    let obstacles = map_obstacles(tb3((0.0, 0.0, 0.0), (0.0, 0.0)).view());
    let k = (0..g.cells())
        .find(|&k| obstacles[k] && !obstacles[k + 1] && (k % g.width) + 1 < g.width)
        .unwrap();
    let (wx, wy) = (
        g.center((k % g.width) + 1, k / g.width).x,
        g.center((k % g.width) + 1, k / g.width).y,
    );
    let req = PlanRequest::from_scene(tb3((wx, wy, 0.0), (sx, sy)), PlannerKind::Astar);
    match svc.plan(&req) {
        Err(PlanError::Scene(e)) => assert_eq!(e.field, "start"),
        other => panic!("a start beside a wall is a 422: {other:?}"),
    }
}

/// A person standing where the robot would stand at its goal: a person a little off the goal
/// (0.35 m) leaves a free cell within the tolerance, and the plan ends there; one nearer
/// (0.1–0.22 m) leaves none, and the answer says the goal is occupied, not that no path exists.
#[test]
fn a_goal_a_person_stands_on_is_occupied_not_unreachable() {
    let svc = plain_service();
    let (gx, gy) = (0.0, -0.5);
    let mut tried = 0;
    for (off, want) in [
        (0.1, Reason::GoalOccupied),
        (0.22, Reason::GoalOccupied),
        (0.35, Reason::Reached),
    ] {
        let mut scene = tb3((-2.0, -0.5, 0.0), (gx, gy));
        scene
            .people
            .push(hplsv::scene::Person::at(gx + off, gy, std::f64::consts::PI));
        for planner in [
            PlannerKind::Astar,
            PlannerKind::Proxemic,
            PlannerKind::Oracle,
        ] {
            tried += 1;
            let req = PlanRequest::from_scene(scene.clone(), planner);
            let r = svc.plan(&req).expect("a plan, not an error");
            assert_eq!(
                r.reason, want,
                "{planner:?}, a person {off} m from the goal"
            );
            assert_eq!(r.found, want == Reason::Reached);
            if r.found {
                // the goal moved within the tolerance, away from the person
                let moved = r.goal_moved_m.expect("the goal moved off the person");
                assert!(moved <= 0.25 + 1e-9, "{moved}");
                let end = r.path.last().unwrap();
                assert!((end.x - (gx + off)).hypot(end.y - gy) > 0.47);
            }
        }
    }
    assert_eq!(tried, 9);
}

/// A robot replanning with the path it follows (`previous_path`): with people where they were,
/// the rest of that path is kept (`kept_previous`, the same poses from where the robot is, its
/// cost priced as the new plan's); with a person now standing on it, it cannot be kept and the
/// new path goes round; with the person who made it detour gone, the new straight path is
/// cheaper by more than the margin and replaces it. A previous pose off the map is a 422.
#[test]
fn a_replan_keeps_the_path_it_follows_unless_a_new_one_is_cheaper_by_the_margin() {
    let svc = plain_service();
    let (start, goal) = ((-2.0, -0.5, 0.0), (1.0, -0.5));
    // a person on the straight line: the first plan detours round them
    let blocker = hplsv::scene::Person::at(-0.5, -0.5, 0.0);
    let mut scene = tb3(start, goal);
    scene.people.push(blocker.clone());
    let first = svc
        .plan(&PlanRequest::from_scene(
            scene.clone(),
            PlannerKind::Proxemic,
        ))
        .unwrap();
    assert!(first.found && !first.kept_previous && first.previous_cost.is_none());
    assert!(first.cost > 0.0);
    // the robot has driven a few poses along it; the person shifted by 3 cm
    let k = 6.min(first.path.len() - 2);
    let at = first.path[k];
    let replan = |people: Vec<hplsv::scene::Person>, margin: Option<f64>| {
        let mut s = tb3((at.x, at.y, at.yaw), goal);
        s.people = people;
        let mut req = PlanRequest::from_scene(s, PlannerKind::Proxemic);
        req.previous_path = first.path.clone();
        req.params.switch_margin = margin;
        svc.plan(&req).unwrap()
    };
    let moved = hplsv::scene::Person::at(blocker.x + 0.03, blocker.y, 0.0);
    let kept = replan(vec![moved.clone()], None);
    assert!(kept.found && kept.kept_previous, "{:?}", kept.reason);
    assert_eq!(kept.path.len(), first.path.len() - k);
    for (a, b) in kept.path.iter().zip(&first.path[k..]) {
        assert!((a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9);
    }
    assert_eq!(kept.previous_cost, Some(kept.cost));
    // margin 0 still keeps a path no dearer than the new one's
    let mut from_scratch = tb3((at.x, at.y, at.yaw), goal);
    from_scratch.people = vec![moved];
    let fresh = svc
        .plan(&PlanRequest::from_scene(
            from_scratch,
            PlannerKind::Proxemic,
        ))
        .unwrap();
    assert!(kept.cost <= fresh.cost * 1.1 + 1e-9);

    // somebody now stands on the rest of the path: it is not kept
    let ahead = first.path[(k + first.path.len()) / 2];
    let on_it = replan(
        vec![
            blocker.clone(),
            hplsv::scene::Person::at(ahead.x, ahead.y, 0.0),
        ],
        None,
    );
    assert!(on_it.found && !on_it.kept_previous && on_it.previous_cost.is_none());

    // the person who made the detour is gone: the straight path is much cheaper and wins
    let clear = replan(Vec::new(), Some(0.05));
    let old = clear
        .previous_cost
        .expect("the old path is still free, and priced");
    assert!(!clear.kept_previous, "new {} vs old {old}", clear.cost);
    assert!(clear.cost < old * 0.95);

    // a space-time plan (somebody walks, far off) keeps its path the same way
    let mut walker = hplsv::scene::Person::at(1.5, 1.5, 0.0);
    walker.vx = 0.3;
    let timed_first = {
        let mut s = tb3(start, goal);
        s.people = vec![blocker.clone(), walker.clone()];
        svc.plan(&PlanRequest::from_scene(s, PlannerKind::Proxemic))
            .unwrap()
    };
    assert!(timed_first.found && !timed_first.predictions.is_empty());
    let at = timed_first.path[k.min(timed_first.path.len() - 2)];
    let mut s = tb3((at.x, at.y, at.yaw), goal);
    s.people = vec![blocker.clone(), walker];
    let mut req = PlanRequest::from_scene(s, PlannerKind::Proxemic);
    req.previous_path = timed_first.path.clone();
    let timed_kept = svc.plan(&req).unwrap();
    assert!(timed_kept.kept_previous, "{:?}", timed_kept.previous_cost);
    assert!(!timed_kept.predictions.is_empty());
    assert_eq!(timed_kept.times.len(), timed_kept.path.len());

    // a previous pose off the map
    let mut req = PlanRequest::from_scene(tb3(start, goal), PlannerKind::Astar);
    req.previous_path = vec![Pose {
        x: 1e4,
        y: 0.0,
        yaw: 0.0,
    }];
    match svc.plan(&req) {
        Err(PlanError::Scene(e)) => assert_eq!(e.field, "previous_path[0]"),
        other => panic!("a previous pose off the map is a 422: {other:?}"),
    }

    // a previous pose on the map whose heading is beyond the schema's bound (what the OpenAPI
    // document promises: Schemathesis found it accepted)
    let mut req = PlanRequest::from_scene(tb3(start, goal), PlannerKind::Astar);
    req.previous_path = vec![
        Pose {
            x: start.0,
            y: start.1,
            yaw: 0.0,
        },
        Pose {
            x: start.0,
            y: start.1,
            yaw: -1e3,
        },
    ];
    match svc.plan(&req) {
        Err(PlanError::Scene(e)) => assert_eq!(e.field, "previous_path[1].yaw"),
        other => panic!("a previous heading beyond the bound is a 422: {other:?}"),
    }
}

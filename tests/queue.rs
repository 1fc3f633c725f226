//! The queue scenario on the paper's demo: zone membership, and oracle vs plain A* from every start.

mod common;

use std::sync::Arc;

use common::{HALF_PI, demo_scene};
use hplsv::features::queue_zone;
use hplsv::grid::{Geometry, Vec2};
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scenario::Zone;
use hplsv::scenario::queue::QueueParams as ScenarioParams;
use hplsv::scenario::queue::{Queue, QueueZone, queue_chain};
use hplsv::scene::Person;

fn service() -> PlanService {
    PlanService::new(
        Arc::new(ModelRegistry::empty(Runtime::Unavailable(
            "not needed".into(),
        ))),
        Limits::default(),
    )
}

fn demo_queue() -> Queue {
    let s = demo_scene((2.5, 2.5));
    Queue::new(
        Vec2::new(s.goal.x, s.goal.y),
        &s.people,
        1.0,
        &ScenarioParams::default(),
    )
}

#[test]
fn demo_zone_membership() {
    let q = demo_queue();
    let geo = Geometry {
        width: 30,
        height: 30,
        resolution: 1.0,
        origin: Vec2::zeros(),
    };
    // (i, j, in zone): the paper's box around goal (15,15) and people (15,17), (15,19)
    let table = [
        (15, 14, false), // the entry slot: the only way in, from below
        (15, 13, false),
        (14, 14, false),
        (16, 14, false),
        (14, 15, true),
        (16, 15, true),
        (15, 16, true),
        (14, 16, true),
        (16, 18, true),
        (14, 19, true),
        (16, 19, true),
        (15, 20, true),
        (14, 20, false),
        (16, 20, false),
        (15, 21, false),
        (13, 17, false),
        (17, 17, false),
        (0, 0, false),
    ];
    for (i, j, inside) in table {
        assert_eq!(q.violates(geo.center(i, j)), inside, "cell ({i}, {j})");
    }
    let count = (0..30)
        .flat_map(|j| (0..30).map(move |i| (i, j)))
        .filter(|&(i, j)| q.violates(geo.center(i, j)))
        .count();
    // 3 columns × rows 15..19, plus (15, 20); the goal cell itself is in the polygon
    assert_eq!(count, 16);
    assert_eq!(q.member_ids, vec![0, 1]);
}

#[test]
fn chain_follows_nearest_neighbours_and_stops_at_link_distance() {
    let g = Vec2::new(0.0, 0.0);
    let people = [
        Vec2::new(3.0, 0.0),  // 2: third
        Vec2::new(1.0, 0.0),  // 0: first
        Vec2::new(2.0, 0.2),  // 1: second
        Vec2::new(9.0, 0.0),  // too far from the last member: bystander
        Vec2::new(-0.5, 5.0), // bystander
    ];
    assert_eq!(queue_chain(g, &people, 2.5), vec![1, 2, 0]);
    assert_eq!(queue_chain(g, &people, 0.5), Vec::<usize>::new());
    assert_eq!(queue_chain(g, &[], 2.5), Vec::<usize>::new());
}

#[test]
fn zone_has_an_entry_slot_only_behind_the_goal() {
    let z = QueueZone::new(Vec2::new(0.0, 0.0), &[Vec2::new(1.0, 1.0)], 0.5, 0.25);
    let u = Vec2::new(1.0, 1.0).normalize();
    let v = Vec2::new(-u.y, u.x);
    assert!(!z.contains(-u * 0.3)); // right behind the goal: the slot
    assert!(z.contains(v * 0.4)); // beside the goal
    assert!(z.contains(-u * 0.3 + v * 0.4)); // behind but outside the slot's width
    assert!(z.contains(u * 0.7));
    assert!(!z.contains(u * 2.5));
    assert!(
        QueueZone::new(Vec2::zeros(), &[], 0.5, 0.25)
            .bounds()
            .is_none()
    );
}

fn plan(
    svc: &PlanService,
    start: (f64, f64),
    planner: PlannerKind,
) -> hplsv::planner::PlanResponse {
    svc.plan(&PlanRequest::from_scene(demo_scene(start), planner))
        .unwrap()
}

#[test]
fn oracle_never_enters_the_zone_from_any_free_start_on_the_demo() {
    let svc = service();
    let q = demo_queue();
    let geo = Geometry {
        width: 30,
        height: 30,
        resolution: 1.0,
        origin: Vec2::zeros(),
    };
    let people: Vec<Vec2> = q.members.clone();
    let mut starts = 0;
    for j in 0..30 {
        for i in 0..30 {
            let c = geo.center(i, j);
            if (i, j) == (15, 15) || q.violates(c) || people.iter().any(|p| (p - c).norm() < 0.5) {
                continue;
            }
            let r = plan(&svc, (c.x, c.y), PlannerKind::Oracle);
            assert!(r.found, "no path from ({i}, {j})");
            assert_eq!(r.violations, 0, "oracle cut the queue from ({i}, {j})");
            let last = r.path.last().unwrap();
            assert_eq!((last.x, last.y), (15.5, 15.5));
            starts += 1;
        }
    }
    assert_eq!(starts, 900 - 16);
}

#[test]
fn astar_cuts_the_queue_from_above_and_beside() {
    let svc = service();
    for start in [
        (15.5, 27.5),
        (15.5, 22.5),
        (10.5, 17.5),
        (20.5, 17.5),
        (12.5, 19.5),
    ] {
        let r = plan(&svc, start, PlannerKind::Astar);
        assert!(r.found);
        assert!(
            r.violations > 0,
            "astar from {start:?} did not cut: {:?}",
            r.path
        );
        let o = plan(&svc, start, PlannerKind::Oracle);
        assert_eq!(o.violations, 0);
        assert!(o.length_m > r.length_m, "the detour is longer than the cut");
    }
    // from below, everyone walks straight in through the slot
    let r = plan(&svc, (15.5, 5.5), PlannerKind::Astar);
    assert_eq!(r.violations, 0);
}

#[test]
fn features_are_ego_centric() {
    let people = [
        Person {
            x: 2.0,
            y: 1.0,
            yaw: HALF_PI,
            vx: 0.0,
            vy: 0.0,
            id: None,
        },
        Person {
            x: 2.0,
            y: 2.0,
            yaw: HALF_PI,
            vx: 0.0,
            vy: 0.0,
            id: None,
        },
    ];
    let goal = Vec2::new(2.0, 0.0);
    let q = Queue::new(goal, &people, 0.5, &ScenarioParams::default());
    let mut a = vec![0.0f32; queue_zone::LAYOUT.dim];
    q.zone_features(Vec2::new(0.0, 0.0), 0.0, 0.5, &mut a);
    assert_eq!(a[0], 0.5);
    assert!((a[1] - 2.0).abs() < 1e-6); // goal 2 m ahead
    assert!(a[2].abs() < 1e-6 && (a[3] - 1.0).abs() < 1e-6);
    assert!((a[4] - 2.0).abs() < 1e-6 && a[5].abs() < 1e-6); // ego x ahead, y left
    assert_eq!(a[6], 1.0);
    assert!((a[7] - 5f32.sqrt()).abs() < 1e-6);
    assert!((a[10] - 2.0).abs() < 1e-6 && (a[11] - 1.0).abs() < 1e-6); // p1 2 m ahead, 1 m left
    assert_eq!(&a[18..36], &[0.0; 18]); // empty slots
    // the line block: the polyline's nearest point is the goal, 2 m ahead; the queue axis and
    // the nearest segment both point to the agent's left
    let line = &a[36..44];
    let want = [1.0, 2.0, 2.0, 0.0, 0.0, 1.0, 0.0, 1.0];
    for (x, y) in line.iter().zip(want) {
        assert!((x - y).abs() < 1e-6, "line block {line:?}");
    }
    // the queue frame: step 0.5 m; the agent is 2 m along v (= −x) from the goal; a forward
    // move goes −0.5 m along v; 2 − 0.5 m outside the band, 2 − 0.25 m beside the slot
    let qf = &a[44..51];
    let want = [0.5, 0.0, 2.0, 0.0, -0.5, 1.5, 1.75];
    for (x, y) in qf.iter().zip(want) {
        assert!((x - y).abs() < 1e-6, "queue-frame block {qf:?}");
    }
    // the moves block: the same edge distances where a forward and a backward move land,
    // squashed by tanh(d / 0.1 m). Beside the queue, a forward move lands 0.2 m inside the band
    // and 0.05 m beside the slot; a backward one lands far outside.
    let moves = |pos: Vec2, yaw: f64| {
        let mut f = vec![0.0f32; queue_zone::LAYOUT.dim];
        q.zone_features(pos, yaw, 0.5, &mut f);
        f[51..55].to_vec()
    };
    let t = |d: f64| (d / queue_zone::MOVES_EDGE_M).tanh() as f32;
    let cases = [
        (
            Vec2::new(1.2, 0.0),
            0.0,
            [t(-0.2), t(0.05), t(0.8), t(1.05)],
        ),
        // from below the goal, facing it: forward lands on the band's edge inside the slot
        (
            Vec2::new(2.0, -1.0),
            HALF_PI,
            [t(0.0), t(-0.25), t(1.0), t(-0.25)],
        ),
    ];
    for (pos, yaw, want) in cases {
        let got = moves(pos, yaw);
        for (x, y) in got.iter().zip(want) {
            assert!(
                (x - y).abs() < 1e-5,
                "moves block at {pos:?}: {got:?} vs {want:?}"
            );
        }
    }
    assert_eq!(queue_zone::LAYOUT.dim, 55);
    let mut diag = vec![0.0f32; queue_zone::LAYOUT.dim];
    q.zone_features(
        Vec2::new(0.0, 0.0),
        std::f64::consts::FRAC_PI_4,
        0.5,
        &mut diag,
    );
    assert!(
        (diag[44] - 0.5 * 2f32.sqrt()).abs() < 1e-6,
        "a diagonal move is r√2 long"
    );

    // the same scene rotated by 90° and moved: identical features
    let rot = |p: Vec2| Vec2::new(-p.y + 10.0, p.x - 3.0);
    let people_r: Vec<Person> = people
        .iter()
        .map(|p| {
            let r = rot(Vec2::new(p.x, p.y));
            Person {
                x: r.x,
                y: r.y,
                yaw: p.yaw + HALF_PI,
                vx: 0.0,
                vy: 0.0,
                id: None,
            }
        })
        .collect();
    let qr = Queue::new(rot(goal), &people_r, 0.5, &ScenarioParams::default());
    let mut b = vec![0.0f32; queue_zone::LAYOUT.dim];
    qr.zone_features(rot(Vec2::zeros()), HALF_PI, 0.5, &mut b);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-5, "{a:?} vs {b:?}");
    }
}

//! The bounded-suboptimal search as a plan uses it: on random maps with walls and people, for
//! every planner, each ε's path costs at most (1 + ε) × the optimal one (the same request at
//! ε = 0) where the bound is promised (astar, proxemic, the oracle), and the reported lower
//! bound never exceeds the optimum (for hplsv too, whose ε = 0 plan bounds it from above).

mod common;

use std::sync::Arc;

use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scene::{Goal, MapSpec, Origin, Person, Pose, Scene};
use rand::{Rng, SeedableRng, rngs::StdRng};

fn service() -> PlanService {
    let reg = ModelRegistry::open(
        concat!(env!("CARGO_MANIFEST_DIR"), "/models"),
        common::ort(),
    );
    PlanService::new(Arc::new(reg), Limits::default())
}

/// A 60 × 45 map at 0.1 m with a few random walls, a start and goal 2 m or more apart, and a
/// queue or a talking group at the goal (one case in four, a person walking across).
fn scene(rng: &mut StdRng) -> Scene {
    let (w, h) = (60usize, 45usize);
    let mut data = vec![0i8; w * h];
    for _ in 0..rng.random_range(1..5) {
        let (i, j) = (rng.random_range(5..w - 5), rng.random_range(5..h - 5));
        let len = rng.random_range(5..30);
        let vertical = rng.random_bool(0.5);
        for k in 0..len {
            let (x, y) = if vertical { (i, j + k) } else { (i + k, j) };
            if x < w && y < h {
                data[x + y * w] = 100;
            }
        }
    }
    let free = |x: f64, y: f64, d: &[i8]| {
        let (i, j) = ((x / 0.1) as i64, (y / 0.1) as i64);
        (-6..=6).all(|di: i64| {
            (-6..=6).all(|dj: i64| {
                let (a, b) = (i + di, j + dj);
                a >= 0
                    && b >= 0
                    && (a as usize) < w
                    && (b as usize) < h
                    && d[a as usize + b as usize * w] == 0
            })
        })
    };
    let pick = |rng: &mut StdRng| loop {
        let (x, y) = (rng.random_range(0.5..5.5), rng.random_range(0.5..4.0));
        if free(x, y, &data) {
            break (x, y);
        }
    };
    let (s, g) = loop {
        let (s, g) = (pick(rng), pick(rng));
        if ((s.0 - g.0).powi(2) + (s.1 - g.1).powi(2)).sqrt() >= 2.0 {
            break (s, g);
        }
    };
    let a = rng.random_range(0.0..std::f64::consts::TAU);
    let mut people: Vec<Person> = match rng.random_range(0..2) {
        0 => (1..=3)
            .map(|k| {
                Person::at(
                    g.0 + a.cos() * 0.8 * k as f64,
                    g.1 + a.sin() * 0.8 * k as f64,
                    a,
                )
            })
            .collect(),
        _ => (0..3)
            .map(|k| {
                let t = a + k as f64 * std::f64::consts::TAU / 3.0;
                let c = (g.0 + 1.6 * a.cos(), g.1 + 1.6 * a.sin());
                let (x, y) = (c.0 + 0.6 * t.cos(), c.1 + 0.6 * t.sin());
                Person::at(x, y, (c.1 - y).atan2(c.0 - x))
            })
            .collect(),
    };
    if rng.random_bool(0.25) {
        let mut p = Person::at((s.0 + g.0) / 2.0, (s.1 + g.1) / 2.0 - 1.0, 1.57);
        p.vy = 0.8;
        people.push(p);
    }
    people.retain(|p| p.x > 0.3 && p.y > 0.3 && p.x < 5.7 && p.y < 4.2);
    Scene {
        map: MapSpec {
            width: w as u32,
            height: h as u32,
            resolution: 0.1,
            origin: Origin::at(0.0, 0.0),
            data: Some(data),
        },
        start: Pose {
            x: s.0,
            y: s.1,
            yaw: rng.random_range(-3.1..3.1),
        },
        goal: Goal {
            x: g.0,
            y: g.1,
            yaw: None,
        },
        people,
        allow_unknown: false,
    }
}

#[test]
fn every_planner_keeps_the_bound_it_states() {
    let svc = service();
    let mut rng = StdRng::seed_from_u64(38);
    let (mut checked, mut dearer, mut timed) = (0, 0, 0);
    let planners = [
        PlannerKind::Astar,
        PlannerKind::Proxemic,
        PlannerKind::Oracle,
        PlannerKind::Hplsv,
    ];
    for case in 0..24 {
        let scene = scene(&mut rng);
        let planner = planners[case % planners.len()];
        let plan = |eps: Option<f64>| {
            let mut req = PlanRequest::from_scene(scene.clone(), planner);
            req.params.suboptimality = eps;
            svc.plan(&req).expect("a valid request")
        };
        let opt = plan(Some(0.0));
        if !opt.found {
            continue;
        }
        let promised = planner != PlannerKind::Hplsv;
        if promised {
            assert!(
                (opt.lower_bound - opt.cost).abs() <= 1e-9 * opt.cost.max(1.0),
                "case {case} {planner:?}: at ε = 0 the lower bound {} is the cost {}",
                opt.lower_bound,
                opt.cost
            );
        }
        timed += opt.params.time_aware as usize;
        for eps in [None, Some(0.1), Some(0.5)] {
            let r = plan(eps);
            assert!(
                r.found,
                "case {case} {planner:?} ε {eps:?}: found at 0, not here"
            );
            let e = r.params.suboptimality;
            assert_eq!(e, eps.unwrap_or(hplsv::search::DEFAULT_SUBOPTIMALITY));
            assert!(r.lower_bound <= r.cost + 1e-9);
            // the optimum is at most the ε = 0 plan's cost (its cost, for the promised ones)
            assert!(
                r.lower_bound <= opt.cost + 1e-9,
                "case {case} {planner:?} ε {e}: lower bound {} above {}",
                r.lower_bound,
                opt.cost
            );
            if promised {
                assert!(
                    r.cost <= (1.0 + e) * opt.cost + 1e-9,
                    "case {case} {planner:?} ε {e}: cost {} above (1 + ε) × {}",
                    r.cost,
                    opt.cost
                );
                assert!(r.cost / r.lower_bound.max(1e-12) <= 1.0 + e + 1e-9);
            }
            dearer += (r.cost > opt.cost + 1e-9) as usize;
            checked += 1;
        }
    }
    assert!(checked >= 40, "only {checked} plans were checked");
    // some plans trade cost for speed, and some cases plan in space-time
    assert!(
        dearer > 0 && timed > 0,
        "{dearer} dearer, {timed} space-time"
    );
}

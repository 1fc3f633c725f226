//! Planning benchmarks, run with `cargo bench --bench plan`: each pair of planners is timed
//! alternately in one run (A, B, A, B, …) and compared by the ratio of medians, because
//! absolute times on a shared machine are noisy.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use hplsv::features::LAYOUT;
use hplsv::grid::{Geometry, Grid, Vec2};
use hplsv::lattice::{Action, Lattice, State};
use hplsv::model::{ModelCard, ModelRegistry, Runtime, runtime};
use hplsv::nn::Mlp;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scene::{Pose, Scene};
use hplsv::search::{GoalSpec, NoSocial, Outcome, SearchContext, SearchParams, astar};
use ordered_float::OrderedFloat;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// Timing of one case: per-run wall times.
struct Samples(Vec<f64>);

impl Samples {
    fn median(&self) -> f64 {
        let mut v = self.0.clone();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    }
}

/// Runs `a` and `b` alternately until `budget` is spent (at least `min_rounds` each).
fn interleave(
    budget: Duration,
    min_rounds: usize,
    mut a: impl FnMut(),
    mut b: impl FnMut(),
) -> (Samples, Samples) {
    let (mut sa, mut sb) = (Vec::new(), Vec::new());
    // one warm-up each: page faults of fresh arrays are not what we measure
    a();
    b();
    let t0 = Instant::now();
    while sa.len() < min_rounds || (t0.elapsed() < budget && sa.len() < 1000) {
        let t = Instant::now();
        a();
        sa.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        b();
        sb.push(t.elapsed().as_secs_f64());
    }
    (Samples(sa), Samples(sb))
}

fn grid(w: usize, h: usize, density: f64, seed: u64) -> Grid {
    let mut rng = StdRng::seed_from_u64(seed);
    let geo = Geometry {
        width: w,
        height: h,
        resolution: 0.1,
        origin: Vec2::zeros(),
    };
    let mut blocked: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
    // keep the corners free for start and goal
    for (i, j) in [(2, 2), (w - 3, h * 3 / 10)] {
        blocked[i + j * w] = false;
    }
    Grid::from_blocked(geo, blocked)
}

fn pathfinding_astar(lat: &Lattice<'_>, start: State, goal: GoalSpec) -> Option<f64> {
    let geo = lat.grid.geometry;
    let w = geo.width;
    let (gi, gj) = (goal.i as f64, goal.j as f64);
    let res = geo.resolution;
    let r = pathfinding::directed::astar::astar(
        &(start.id(w) as u32),
        |&s| {
            let st = State::from_id(s as usize, w);
            Action::ALL.into_iter().filter_map(move |a| {
                lat.step(st, a)
                    .map(|n| (n.id(w) as u32, OrderedFloat(lat.cost(st, a))))
            })
        },
        |&s| {
            let st = State::from_id(s as usize, w);
            let (di, dj) = (st.i as f64 - gi, st.j as f64 - gj);
            OrderedFloat((di * di + dj * dj).sqrt() * res)
        },
        |&s| {
            let st = State::from_id(s as usize, w);
            st.i == goal.i && st.j == goal.j
        },
    );
    r.map(|(_, c)| c.0)
}

fn bench_plain(name: &str, g: &Grid, budget: Duration) {
    let lat = Lattice::new(g, 0.01);
    let geo = g.geometry;
    let start = State { i: 2, j: 2, h: 0 };
    // off the diagonal, so the Euclidean heuristic is not exact and the search has work to do
    let goal = GoalSpec {
        i: geo.width - 3,
        j: geo.height * 3 / 10,
        heading: None,
    };
    let mut ctx = SearchContext::new();
    let params = SearchParams {
        max_expansions: u64::MAX,
        timeout: Duration::from_secs(600),
        ..Default::default()
    };
    let ours = astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params);
    assert_eq!(ours.outcome, Outcome::Reached, "{name}: no path");
    let theirs = pathfinding_astar(&lat, start, goal).expect("pathfinding finds the path too");
    assert!(
        (ours.cost - theirs).abs() < 1e-6,
        "{name}: path cost {} vs pathfinding {theirs}",
        ours.cost
    );
    let (a, b) = interleave(
        budget,
        3,
        || {
            black_box(astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params));
        },
        || {
            black_box(pathfinding_astar(&lat, start, goal));
        },
    );
    println!(
        "| plain A* {name} | {:.2} ms | pathfinding::astar {:.2} ms | {:.2}× faster | {} expansions, cost {:.3} m, {} runs each |",
        a.median() * 1e3,
        b.median() * 1e3,
        b.median() / a.median(),
        ours.expanded,
        ours.cost,
        a.0.len()
    );
}

fn queue_scene(w: u32, h: u32, res: f64, start: (f64, f64)) -> Scene {
    let (cx, cy) = (w as f64 * res / 2.0, h as f64 * res / 2.0);
    let people: Vec<(Vec2, f64)> = (1..=4)
        .map(|k| (Vec2::new(0.0, k as f64 * 0.8), std::f64::consts::FRAC_PI_2))
        .collect();
    let scene = hplsv::learn::scenes::queue_scene(w, h, res, Vec2::new(cx, cy), &people, None);
    Scene {
        start: Pose {
            x: start.0,
            y: start.1,
            yaw: 0.0,
        },
        ..scene
    }
}

fn seeded_model(rt: &Runtime) -> Option<hplsv::model::Model> {
    let l = LAYOUT;
    let card: ModelCard = serde_json::from_value(serde_json::json!({
        "id": "bench", "scenario": "queue", "onnx": "bench.onnx",
        "features": {"layout": l.name, "version": l.version, "dim": l.dim, "slots": l.slots},
        "actions": ["forward", "backward", "turn_left", "turn_right"],
        "k_s": 1.0, "w": 10.0, "k_thresh": 0.5, "gamma": 0.97, "horizon_m": 3.0
    }))
    .ok()?;
    let mlp = Mlp::seeded(&[l.dim, 64, 64, 4], 5);
    hplsv::model::Model::from_bytes(card, &mlp.to_onnx("bench"), rt).ok()
}

fn bench_social(budget: Duration) {
    let svc = PlanService::new(
        Arc::new(ModelRegistry::empty(Runtime::Unavailable("bench".into()))),
        Limits::default(),
    );
    // 100×100 at 0.1 m: a 10 m room with a 4-person queue in the middle
    for (label, start) in [
        ("start behind the queue", (5.0, 0.5)),
        ("start beyond the queue head", (5.0, 9.5)),
        ("start to the side", (0.5, 6.0)),
    ] {
        let plain = PlanRequest::from_scene(queue_scene(100, 100, 0.1, start), PlannerKind::Astar);
        let social = PlanRequest {
            planner: PlannerKind::Oracle,
            ..plain.clone()
        };
        let rp = svc.plan(&plain).unwrap();
        let rs = svc.plan(&social).unwrap(); // fills the cost-map cache
        let (a, b) = interleave(
            budget,
            20,
            || {
                black_box(svc.plan(&social).unwrap());
            },
            || {
                black_box(svc.plan(&plain).unwrap());
            },
        );
        println!(
            "| social (oracle, cached) vs plain A*, 100×100, {label} | {:.3} ms | {:.3} ms | {:.2}× | expansions {} vs {}; per expansion {:.2}×; violations {} vs {} |",
            a.median() * 1e3,
            b.median() * 1e3,
            a.median() / b.median(),
            rs.expanded,
            rp.expanded,
            (a.median() / rs.expanded as f64) / (b.median() / rp.expanded as f64),
            rs.violations,
            rp.violations,
        );
    }
}

/// Cold hplsv planning (the cost map built on every run) against plain A*, with a seeded network
/// of the contract's shape and with the shipped model (`models/`, the default model), whose
/// ensemble runs one inference per member.
fn bench_cold(budget: Duration) {
    let rt = runtime::init(&runtime::resolve_dylib(None));
    let Some(model) = seeded_model(&rt) else {
        println!(
            "| cold hplsv | skipped: ONNX Runtime unavailable (run scripts/setup-ort.sh) | | | |"
        );
        return;
    };
    let reg = ModelRegistry::empty(rt.clone());
    let id = reg.insert(model).card.id.clone();
    reg.set_default(&id).expect("the model was just inserted");
    let label = format!("seeded {}→64→64→4 network", LAYOUT.dim);
    cold_row(&label, reg, None, budget);
    let shipped = ModelRegistry::open(concat!(env!("CARGO_MANIFEST_DIR"), "/models"), rt);
    match shipped.default_model() {
        Some(m) => {
            let id = m.card.id.clone();
            cold_row(&format!("shipped {id}"), shipped, Some(id), budget);
        }
        None => println!("| cold hplsv, shipped model | skipped: no model in models/ | | | |"),
    }
}

fn cold_row(label: &str, reg: ModelRegistry, model: Option<String>, budget: Duration) {
    let svc = PlanService::new(Arc::new(reg), Limits::default());
    let mut rng = StdRng::seed_from_u64(1);
    let mut base =
        PlanRequest::from_scene(queue_scene(100, 100, 0.1, (5.0, 0.5)), PlannerKind::Hplsv);
    base.model = model;
    let plain = PlanRequest {
        planner: PlannerKind::Astar,
        ..base.clone()
    };
    let mut last = None;
    let (a, b) = interleave(
        budget,
        10,
        || {
            // a new queue position each run: the cost map is never cached
            let mut req = base.clone();
            let dy = rng.random_range(-1.0..1.0);
            for p in &mut req.scene.people {
                p.y += dy;
            }
            let r = svc.plan(&req).unwrap();
            assert!(!r.cost_map_cached);
            last = Some(r);
        },
        || {
            black_box(svc.plan(&plain).unwrap());
        },
    );
    let r = last.unwrap();
    println!(
        "| cold hplsv ({label}, inference included) vs plain A*, 100×100 | {:.2} ms | {:.2} ms | {:.2}× | last run: cost map {:.2} ms, search {:.2} ms, violations {} |",
        a.median() * 1e3,
        b.median() * 1e3,
        a.median() / b.median(),
        r.cost_map_ms,
        r.search_ms,
        r.violations
    );
}

fn main() {
    // `cargo bench -- quick` for a short run
    let quick = std::env::args().any(|a| a == "quick");
    let budget = Duration::from_secs(if quick { 1 } else { 5 });
    println!("| case | ours | baseline | ratio | notes |");
    println!("|---|---|---|---|---|");
    bench_plain("100×100 free", &grid(100, 100, 0.0, 1), budget);
    bench_plain("100×100 cluttered (25 %)", &grid(100, 100, 0.25, 2), budget);
    bench_plain("1000×1000 free", &grid(1000, 1000, 0.0, 3), budget * 4);
    bench_plain(
        "1000×1000 cluttered (25 %)",
        &grid(1000, 1000, 0.25, 4),
        budget * 4,
    );
    bench_social(budget);
    bench_cold(budget);
}

//! Planning benchmarks, run with `cargo bench --bench plan`: each pair of planners is timed
//! alternately in one run (A, B, A, B, …) and compared by the ratio of medians, because
//! absolute times on a shared machine are noisy.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use hplsv::grid::{Geometry, Grid, Vec2};
use hplsv::lattice::{Action, Lattice, State};
use hplsv::model::{ModelRegistry, Runtime, runtime};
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

/// Plain A* against `pathfinding`: with our context reused across runs (how the service runs),
/// and with a fresh context per run on both sides (what a caller of either crate pays once).
fn bench_plain(name: &str, g: &Grid, budget: Duration) {
    let lat = Lattice::new(g, 0.01);
    let geo = g.geometry;
    let start = State { i: 2, j: 2, h: 0 };
    // off the diagonal, so the Euclidean heuristic is not exact and the search has work to do
    let goal = GoalSpec {
        i: geo.width - 3,
        j: geo.height * 3 / 10,
        heading: None,
        heading_slack: 0,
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
    for fresh in [false, true] {
        let (a, b) = interleave(
            budget,
            3,
            || {
                if fresh {
                    let mut ctx = SearchContext::new();
                    black_box(astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params));
                } else {
                    black_box(astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params));
                }
            },
            || {
                black_box(pathfinding_astar(&lat, start, goal));
            },
        );
        println!(
            "| plain A* {name}, {} | {:.2} ms | pathfinding::astar {:.2} ms | {:.2}× faster | {} expansions, cost {:.3} m, {} runs each |",
            if fresh {
                "fresh context per run"
            } else {
                "context reused"
            },
            a.median() * 1e3,
            b.median() * 1e3,
            b.median() / a.median(),
            ours.expanded,
            ours.cost,
            a.0.len()
        );
    }
}

fn queue_scene(w: u32, h: u32, res: f64, start: (f64, f64)) -> Scene {
    let (cx, cy) = (w as f64 * res / 2.0, h as f64 * res / 2.0);
    let people: Vec<(Vec2, f64)> = (1..=4)
        .map(|k| (Vec2::new(0.0, k as f64 * 0.8), std::f64::consts::FRAC_PI_2))
        .collect();
    let scene = hplsv::scenes::queue_scene(w, h, res, Vec2::new(cx, cy), &people, None);
    Scene {
        start: Pose {
            x: start.0,
            y: start.1,
            yaw: 0.0,
        },
        ..scene
    }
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

/// The shipped models (`models/`, or the directory `HPLSV_BENCH_MODELS` names, whose
/// `DEFAULT` then picks the defaults measured), or `None` without ONNX Runtime.
fn shipped() -> Option<Arc<ModelRegistry>> {
    let rt = runtime::init(&runtime::resolve_dylib(None));
    if !rt.is_ready() {
        println!(
            "| hplsv rows | skipped: ONNX Runtime unavailable (run scripts/setup-ort.sh) | | | |"
        );
        return None;
    }
    let dir = std::env::var("HPLSV_BENCH_MODELS")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/models").into());
    Some(Arc::new(ModelRegistry::open(dir, rt)))
}

/// A queue of 4, 0.8 m apart, its end at the goal in the middle of a `side`-cell square map at
/// `res`, with the start 4.5 m from the goal beyond the queue's head (the detour query: the
/// straight way runs through the queue).
fn detour_scene(side: u32, res: f64) -> Scene {
    let c = side as f64 * res / 2.0;
    queue_scene(side, side, res, (c, c + 4.5))
}

/// Every person steps `step` metres in a random direction, or back towards where they stood in
/// `base` once they are more than [`DRIFT_M`] from it: people shift about, the scene stays the
/// scene (a random walk would carry a queue apart over a hundred plans).
fn jostle(scene: &mut Scene, base: &Scene, rng: &mut StdRng, step: f64) {
    for (p, q) in scene.people.iter_mut().zip(&base.people) {
        let (dx, dy) = (p.x - q.x, p.y - q.y);
        let away = (dx * dx + dy * dy).sqrt();
        let a: f64 = if away > DRIFT_M {
            dy.atan2(dx) + std::f64::consts::PI
        } else {
            rng.random_range(0.0..std::f64::consts::TAU)
        };
        p.x += step * a.cos();
        p.y += step * a.sin();
    }
}

/// How far from where they stood jostled people may wander.
const DRIFT_M: f64 = 0.2;

/// Per-planner figures of a run of plans.
#[derive(Default)]
struct Run {
    ms: Vec<f64>,
    expanded: Vec<f64>,
    rows: Vec<f64>,
    violations: usize,
    found: usize,
    /// The response's split of each plan's time: the social cost's (its rows' features and
    /// inference within it) and the search's, ms.
    cost_ms: Vec<f64>,
    features_ms: Vec<f64>,
    inference_ms: Vec<f64>,
    search_ms: Vec<f64>,
    /// The models each plan used, e.g. `queue-v8` or `queue-v8+groups-v1`, and how often.
    models: std::collections::BTreeMap<String, usize>,
}

impl Run {
    fn add(&mut self, ms: f64, r: &hplsv::planner::PlanResponse) {
        self.ms.push(ms);
        self.expanded.push(r.expanded as f64);
        self.rows.push(r.rows_evaluated as f64);
        self.violations += r.violations;
        self.found += usize::from(r.found);
        self.cost_ms.push(r.cost_map_ms);
        self.features_ms.push(r.features_ms);
        self.inference_ms.push(r.inference_ms);
        self.search_ms.push(r.search_ms);
        if !r.models.is_empty() {
            *self.models.entry(r.models.join("+")).or_default() += 1;
        }
    }
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// A robot's replan loop: `plans` plans of the same query while every person moves `step`
/// metres a plan, so the cost-map cache never hits; hplsv, the oracle and plain A* plan each
/// scene in turn (rotating who goes first), so all three see the same machine.
fn bench_replan(label: &str, reg: &Arc<ModelRegistry>, base: Scene, plans: usize, step: f64) {
    // (name, planner, params.reuse_within_m, service); the opt-in reuse has a service (a cache)
    // of its own, so that it never reads a table exact hplsv built for the same scene, and so
    // does hplsv computing its layers on one core (the same tables as the default's on every
    // core: the cost of a plan on one core, as when other plans run)
    let kinds: [(&str, PlannerKind, Option<f64>, usize); 5] = [
        ("hplsv", PlannerKind::Hplsv, None, 0),
        ("oracle", PlannerKind::Oracle, None, 0),
        ("astar", PlannerKind::Astar, None, 0),
        (
            "hplsv, reuse_within_m 0.1 (opt-in, approximate)",
            PlannerKind::Hplsv,
            Some(0.1),
            1,
        ),
        (
            "hplsv on one core (with_parallel_layers(false))",
            PlannerKind::Hplsv,
            None,
            2,
        ),
    ];
    let services: Vec<PlanService> = (0..3)
        .map(|k| PlanService::new(reg.clone(), Limits::default()).with_parallel_layers(k != 2))
        .collect();
    let svc = |k: usize| &services[kinds[k].3];
    let request = |k: usize, scene: &Scene| {
        let mut req = PlanRequest::from_scene(scene.clone(), kinds[k].1);
        req.params.reuse_within_m = kinds[k].2;
        req
    };
    let mut runs: Vec<Run> = kinds.iter().map(|_| Run::default()).collect();
    let mut rng = StdRng::seed_from_u64(7);
    let mut scene = base.clone();
    // one warm-up each: the first plan pays for the search context's pages
    for k in 0..kinds.len() {
        svc(k).plan(&request(k, &scene)).unwrap();
    }
    for n in 0..plans {
        jostle(&mut scene, &base, &mut rng, step);
        for o in 0..kinds.len() {
            let k = (n + o) % kinds.len();
            let req = request(k, &scene);
            let t = Instant::now();
            let r = svc(k).plan(&req).unwrap();
            runs[k].add(t.elapsed().as_secs_f64() * 1e3, &r);
            if kinds[k].1 == PlannerKind::Hplsv && kinds[k].2.is_none() {
                assert!(r.rows_evaluated > 0, "a moved scene is never cached");
            }
        }
    }
    let (h, o) = (&runs[0], &runs[1]);
    for ((name, _, _, _), r) in kinds.iter().zip(&runs) {
        println!(
            "| replan, {label}, {name} | {:.2} ms | | | {:.0} expansions, {:.0} rows evaluated, {:.0} ns per expansion, median split: social cost {:.2} ms (features {:.2} + inference {:.2}, summed over its parts and threads), search {:.2} ms; found {}/{plans}, violations {}{} |",
            median(&r.ms),
            mean(&r.expanded),
            mean(&r.rows),
            median(&r.ms) * 1e6 / mean(&r.expanded),
            median(&r.cost_ms),
            median(&r.features_ms),
            median(&r.inference_ms),
            median(&r.search_ms),
            r.found,
            r.violations,
            if r.models.is_empty() {
                String::new()
            } else {
                format!(", models {:?}", r.models)
            },
        );
    }
    println!(
        "| replan, {label}: hplsv vs oracle | {:.2} ms | {:.2} ms | {:.2}× | expansions {:.2}× the oracle's; {plans} plans, people moving {:.0} cm a plan |",
        median(&h.ms),
        median(&o.ms),
        median(&h.ms) / median(&o.ms),
        mean(&h.expanded) / mean(&o.expanded),
        step * 100.0,
    );
    let one = &runs[4];
    println!(
        "| replan, {label}: hplsv on one core vs oracle | {:.2} ms | {:.2} ms | {:.2}× | its layers on one thread, as when other plans run; equal work |",
        median(&one.ms),
        median(&o.ms),
        median(&one.ms) / median(&o.ms),
    );
}

/// Cold hplsv (every run a new scene: nothing cached) against plain A* and the oracle on the
/// same detour query.
fn bench_cold(reg: &Arc<ModelRegistry>, budget: Duration) {
    let svc = PlanService::new(reg.clone(), Limits::default());
    let base = detour_scene(100, 0.1);
    let mut rng = StdRng::seed_from_u64(1);
    for other in [PlannerKind::Astar, PlannerKind::Oracle] {
        let mut last = None;
        // both sides plan the scene A has just moved
        let scene = std::cell::RefCell::new(base.clone());
        let mut other_last = None;
        let (a, b) = interleave(
            budget,
            20,
            || {
                jostle(&mut scene.borrow_mut(), &base, &mut rng, 0.05);
                let r = svc
                    .plan(&PlanRequest::from_scene(
                        scene.borrow().clone(),
                        PlannerKind::Hplsv,
                    ))
                    .unwrap();
                assert!(!r.cost_map_cached);
                last = Some(r);
            },
            || {
                other_last = Some(
                    svc.plan(&PlanRequest::from_scene(scene.borrow().clone(), other))
                        .unwrap(),
                );
            },
        );
        let (r, p) = (last.unwrap(), other_last.unwrap());
        println!(
            "| cold hplsv vs {other:?}, 100×100 at 0.1 m, start beyond the queue head | {:.2} ms | {:.2} ms | {:.2}× | last run: {} vs {} expansions, {} rows evaluated in {:.2} ms, search {:.2} ms, violations {} vs {} |",
            a.median() * 1e3,
            b.median() * 1e3,
            a.median() / b.median(),
            r.expanded,
            p.expanded,
            r.rows_evaluated,
            r.cost_map_ms,
            r.search_ms,
            r.violations,
            p.violations,
        );
    }
}

/// The physical limit: the default queue model's multiply-adds per row, and this machine's
/// measured single-precision matrix-product rate at the network's shapes (matrixmultiply's
/// sgemm, one thread) against what inference achieves through ONNX Runtime.
fn bench_physical(reg: &Arc<ModelRegistry>) {
    for scenario in ["queue", "groups", "walkers"] {
        if let Some(model) = reg.default_for(scenario).and_then(|id| reg.get(&id)) {
            physical_row(&model);
        }
    }
}

fn physical_row(model: &hplsv::model::Model) {
    use hplsv::model::QsModel;
    let t = &model.card.training;
    // layer widths the card's training config records under `dqn.<key>`
    let widths_of = |key: &str| -> Vec<usize> {
        t["config"]["dqn"][key]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|v| v.as_u64())
                    .map(|v| v as usize)
                    .collect()
            })
            .unwrap_or_default()
    };
    let hidden = widths_of("hidden");
    let members = t["ensemble"]["members"].as_u64().unwrap_or(1) as usize;
    let d = model.card.features.dim;
    let layout = model.card.layout();
    let encoder = widths_of("encoder");
    let set = layout.set_shape(encoder.len());
    // a set network's trunk reads the head beside the pooled embedding; its encoder runs over
    // every person present, and in the rows below (every value 0.1) every block is present
    let (trunk_in, encoder_macs) = match set {
        Some(s) => {
            let mut ew = vec![s.per];
            ew.extend(&encoder);
            let per_person: usize = ew.windows(2).map(|w| w[0] * w[1]).sum();
            (s.head + ew[ew.len() - 1], s.people * per_person)
        }
        None => (d, 0),
    };
    let mut widths = vec![trunk_in];
    widths.extend(&hidden);
    widths.push(layout.spec().outputs);
    // a state row prices one (cell, heading), a cell row all 8 of its cell
    let states_a_row = layout.spec().outputs / 4;
    let macs: usize =
        members * (encoder_macs + widths.windows(2).map(|w| w[0] * w[1]).sum::<usize>());
    // sgemm at the first layer's shape, 128 rows (a tile), repeated
    let rows = 128;
    let (k, n) = (widths[0], widths[1]);
    let a = vec![0.5f32; rows * k];
    let b = vec![0.25f32; k * n];
    let mut c = vec![0.0f32; rows * n];
    let reps = 2000;
    let t0 = Instant::now();
    for _ in 0..reps {
        unsafe {
            matrixmultiply::sgemm(
                rows,
                k,
                n,
                1.0,
                a.as_ptr(),
                k as isize,
                1,
                b.as_ptr(),
                n as isize,
                1,
                0.0,
                c.as_mut_ptr(),
                n as isize,
                1,
            );
        }
        black_box(&c);
    }
    let gflops = 2.0 * (rows * k * n * reps) as f64 / t0.elapsed().as_secs_f64() / 1e9;
    let obs = vec![0.1f32; rows * d];
    // a fresh session's first runs are slow (allocations, thread start-up): warm both up
    for _ in 0..20 {
        black_box(model.q_values(&obs, rows).unwrap());
        black_box(model.q_values_solo(&obs, rows).unwrap());
    }
    let t0 = Instant::now();
    let reps = 400;
    for _ in 0..reps {
        black_box(model.q_values(&obs, rows).unwrap());
    }
    let per_row = t0.elapsed().as_secs_f64() / (reps * rows) as f64;
    let t0 = Instant::now();
    for _ in 0..reps {
        black_box(model.q_values_solo(&obs, rows).unwrap());
    }
    let per_row_solo = t0.elapsed().as_secs_f64() / (reps * rows) as f64;
    // the features of the model's layout, a cell's rows at a time, on the detour scene
    let scene = detour_scene(100, 0.1);
    let seen =
        hplsv::features::PeopleEgo::new(Vec2::new(scene.goal.x, scene.goal.y), &scene.people);
    let version = layout.blocks().expect("the default model reads people-ego");
    let mut cell = vec![0.0f32; 8 / states_a_row * d];
    let cells = 20_000;
    let t0 = Instant::now();
    for c in 0..cells {
        let p = Vec2::new(
            3.0 + (c % 40) as f64 * 0.1,
            3.0 + (c / 40 % 70) as f64 * 0.1,
        );
        if layout.per_cell() {
            seen.write_cell_row(p, 0.1, &mut cell);
        } else if set.is_some() {
            seen.write_set_cell(p, 0.1, &mut cell);
        } else {
            seen.write_cell(version, p, 0.1, &mut cell);
        }
        black_box(&cell);
    }
    let features_ns = t0.elapsed().as_secs_f64() * 1e9 / (cells * 8) as f64;
    println!(
        "| features, {} ({} v{}, D = {d}) | {features_ns:.0} ns a (cell, heading) | | | a cell's rows at once, 4 people |",
        model.card.id,
        layout.spec().name,
        layout.spec().version
    );
    println!(
        "| physical limit, {} ({members} × {}{widths:?}) | {:.0} ns a (cell, heading) (1 thread), {:.0} (all cores) | sgemm {:.1} GFLOP/s (matrixmultiply, 1 thread, {rows}×{k}×{n}) | {:.2}× the sgemm bound | {macs} multiply-adds a row of {states_a_row} (cell, heading): {:.0} ns a row at the sgemm rate; ONNX Runtime reaches {:.1} GFLOP/s on one thread |",
        model.card.id,
        set.map_or(String::new(), |s| format!(
            "{} people (every block present) × {:?} encoder → ",
            s.people, encoder
        )),
        per_row * 1e9 / states_a_row as f64,
        per_row_solo * 1e9 / states_a_row as f64,
        gflops,
        per_row / (2.0 * macs as f64 / (gflops * 1e9)),
        2.0 * macs as f64 / gflops,
        2.0 * macs as f64 / per_row / 1e9,
    );
}

/// In-process throughput on every core: the demo (30×30 at 1 m, two people) planned by
/// `threads` threads sharing one service for `secs` seconds, warm (the same scene, cached) and with
/// moving people (each plan's people moved uniformly within ±5 cm of the preset: nothing
/// cached). `scripts/load.sh` runs the same plans over HTTP and compares.
fn bench_throughput(reg: &Arc<ModelRegistry>, secs: f64) {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for planner in [PlannerKind::Astar, PlannerKind::Hplsv] {
        for moving in [false, true] {
            let svc = Arc::new(
                PlanService::new(reg.clone(), Limits::default()).with_pooled_contexts(threads),
            );
            let base = hplsv::scenes::demo_scene();
            let t0 = Instant::now();
            let counts: Vec<usize> = std::thread::scope(|sc| {
                let hs: Vec<_> = (0..threads)
                    .map(|t| {
                        let (svc, base) = (svc.clone(), base.clone());
                        sc.spawn(move || {
                            let mut rng = StdRng::seed_from_u64(t as u64);
                            let mut n = 0;
                            while t0.elapsed().as_secs_f64() < secs {
                                let mut scene = base.clone();
                                if moving {
                                    for (p, q) in scene.people.iter_mut().zip(&base.people) {
                                        p.x = q.x + rng.random_range(-0.05..0.05);
                                        p.y = q.y + rng.random_range(-0.05..0.05);
                                    }
                                }
                                let r = svc.plan(&PlanRequest::from_scene(scene, planner)).unwrap();
                                assert!(r.found);
                                n += 1;
                            }
                            n
                        })
                    })
                    .collect();
                hs.into_iter().map(|h| h.join().unwrap()).collect()
            });
            let total: usize = counts.iter().sum();
            println!(
                "| in-process throughput, demo 30×30, {planner:?}, {} | {:.0} plans/s | | | {threads} threads, {total} plans in {:.1} s |",
                if moving { "people moving" } else { "warm" },
                total as f64 / t0.elapsed().as_secs_f64(),
                t0.elapsed().as_secs_f64(),
            );
        }
    }
}

fn main() {
    // `cargo bench --bench plan -- quick` for a short run; any other argument picks sections
    // by name (plain, social, cold, replan, physical, throughput)
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let quick = args.iter().any(|a| a == "quick");
    let picked: Vec<&String> = args.iter().filter(|a| *a != "quick").collect();
    let run = |name: &str| picked.is_empty() || picked.iter().any(|p| name.contains(p.as_str()));
    let budget = Duration::from_secs(if quick { 1 } else { 5 });
    let plans = if quick { 20 } else { 100 };
    println!("| case | ours | baseline | ratio | notes |");
    println!("|---|---|---|---|---|");
    if run("plain") {
        bench_plain("100×100 free", &grid(100, 100, 0.0, 1), budget);
        bench_plain("100×100 cluttered (25 %)", &grid(100, 100, 0.25, 2), budget);
        bench_plain("1000×1000 free", &grid(1000, 1000, 0.0, 3), budget * 4);
        bench_plain(
            "1000×1000 cluttered (25 %)",
            &grid(1000, 1000, 0.25, 4),
            budget * 4,
        );
    }
    if run("social") {
        bench_social(budget);
    }
    let Some(reg) = shipped() else { return };
    if run("cold") {
        bench_cold(&reg, budget);
    }
    if run("replan") {
        bench_replan(
            "10×10 m room at 0.1 m",
            &reg,
            detour_scene(100, 0.1),
            plans,
            0.05,
        );
        bench_replan(
            "20×20 m hall at 0.05 m",
            &reg,
            detour_scene(400, 0.05),
            plans,
            0.05,
        );
        bench_replan(
            "2048² at 0.05 m (102 m), a queue in the middle",
            &reg,
            detour_scene(2048, 0.05),
            plans,
            0.05,
        );
    }
    if run("physical") {
        bench_physical(&reg);
    }
    if run("throughput") {
        bench_throughput(&reg, if quick { 2.0 } else { 8.0 });
    }
}

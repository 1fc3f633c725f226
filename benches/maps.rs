//! Real-map benchmark, run with `cargo bench --bench maps`: Nav2's own nav2_bringup maps
//! (examples/maps/nav2) and building-sized ones of 4000² cells (a seeded office floor at
//! 0.05 m, `hplsv::floorplan`, and Nav2's maps tiled to that size), seeded start/goal pairs at
//! least 5 m apart, each with no people, a queue of 4 at the goal and a talking group beside it;
//! every planner at ε = 0 (the optimal search) and at the default `suboptimality`: p50/p95 time
//! cold (a new service: no static layer, field or tiles; Nav2's maps only), to a new goal on a
//! service whose static layer is built (as on a stored map) and to the same goal again,
//! expansions, expansions per metre, the field's cells, each path's cost over the optimum (the
//! same pair at ε = 0) and over its own lower bound, and whether the static layer was reused;
//! beside the straight-line heuristic (Nav2's maps only) and the 2-D field without the turn
//! table on the same lattice, and the `pathfinding` crate's 2-D A* on the same inflated grid. It
//! also checks what the targets say of the paths: no pose within the robot's radius of an
//! occupied cell, and the share of reverse moves. `-- quick` plans 4 pairs per map instead of
//! 10; a map's name picks maps (`-- quick depot`) and `planner=<label>` planners; `-- memory`
//! measures the peak memory a plan adds on the large maps.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use hplsv::grid::{Grid, map_obstacles};
use hplsv::model::{ModelRegistry, Runtime, runtime};
use hplsv::planner::{HeuristicKind, Limits, PlanRequest, PlanResponse, PlanService, PlannerKind};
use hplsv::scene::{Goal, Person, Pose, Scene};
use hplsv::search::DEFAULT_SUBOPTIMALITY;
use ordered_float::OrderedFloat;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// Nav2's maps, then building-sized ones (4000² cells): a seeded office floor at 0.05 m and
/// two of Nav2's maps tiled to that size. (tb3_sandbox tiled is left out: its copies are walled
/// off from each other, and the sampler seldom finds two cells 5 m apart in one of them — a run
/// spent minutes looking; name it to try, `-- quick tb3_sandbox_4000`.)
const MAPS: [&str; 6] = [
    "depot",
    "warehouse",
    "tb3_sandbox",
    "office_4000",
    "depot_4000",
    "warehouse_4000",
];
/// The side of a building-sized map: 200 m at 0.05 m.
const LARGE: usize = 4000;

/// A map by name: Nav2's own, or a large one built from it (or the office generator).
fn load_map(name: &str) -> hplsv::scene::MapSpec {
    if name == "office_4000" {
        return hplsv::floorplan::office(SEED, LARGE, LARGE, 0.05);
    }
    let base = name.strip_suffix("_4000").unwrap_or(name);
    let yaml =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/maps/nav2/{base}.yaml"));
    let map = hplsv::mapio::load(&yaml, 1 << 24).expect("the nav2 maps load");
    if base == name {
        map
    } else {
        hplsv::floorplan::tile(&map, LARGE, LARGE)
    }
}
const SEED: u64 = 21;

fn pct(v: &[f64], p: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn registry() -> Arc<ModelRegistry> {
    let rt = runtime::init(&runtime::resolve_dylib(None));
    if rt.is_ready() {
        return Arc::new(ModelRegistry::open(
            concat!(env!("CARGO_MANIFEST_DIR"), "/models"),
            rt,
        ));
    }
    println!("(no ONNX Runtime: hplsv rows are skipped; run ./scripts/setup-ort.sh)");
    Arc::new(ModelRegistry::empty(Runtime::Unavailable("bench".into())))
}

#[derive(Clone, Copy, PartialEq)]
enum People {
    None,
    Queue,
    Group,
}

impl People {
    fn name(self) -> &'static str {
        match self {
            People::None => "no people",
            People::Queue => "queue of 4 at the goal",
            People::Group => "talking group by the goal",
        }
    }
}

/// People around `goal` on free cells of `free`, or `None` where they do not fit.
fn people_at(kind: People, goal: (f64, f64), grid: &Grid, rng: &mut StdRng) -> Option<Vec<Person>> {
    let geo = grid.geometry;
    let ok = |x: f64, y: f64| {
        geo.cell_at(x, y)
            .is_some_and(|(i, j)| !grid.is_blocked(geo.index(i, j)))
    };
    let person = Person::at;
    let base = rng.random_range(0.0..std::f64::consts::TAU);
    for turn in 0..8 {
        let a = base + turn as f64 * std::f64::consts::FRAC_PI_4;
        let (dx, dy) = (a.cos(), a.sin());
        let people: Vec<Person> = match kind {
            People::None => return Some(Vec::new()),
            // members 0.8 m apart behind the goal, facing the head (away from the goal)
            People::Queue => (1..=4)
                .map(|k| {
                    person(
                        goal.0 + dx * 0.8 * k as f64,
                        goal.1 + dy * 0.8 * k as f64,
                        a,
                    )
                })
                .collect(),
            // three people 0.6 m from a centre 1.6 m to the side, facing it
            People::Group => {
                let c = (goal.0 + dx * 1.6, goal.1 + dy * 1.6);
                (0..3)
                    .map(|k| {
                        let t = a + k as f64 * std::f64::consts::TAU / 3.0;
                        let (x, y) = (c.0 + 0.6 * t.cos(), c.1 + 0.6 * t.sin());
                        person(x, y, (c.1 - y).atan2(c.0 - x))
                    })
                    .collect()
            }
        };
        if people.iter().all(|p| ok(p.x, p.y)) {
            return Some(people);
        }
    }
    None
}

struct Case {
    scene: Scene,
    people: People,
}

/// Seeded start/goal pairs ≥ 5 m apart on free cells (for the default robot) that the start
/// can reach, each with the three kinds of people.
fn cases(map: &hplsv::scene::MapSpec, pairs: usize) -> Vec<Case> {
    let mut rng = StdRng::seed_from_u64(SEED);
    let mut scene = Scene {
        map: map.clone(),
        start: Pose {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        },
        goal: Goal {
            x: 0.0,
            y: 0.0,
            yaw: None,
        },
        people: Vec::new(),
        allow_unknown: false,
    };
    // the robot's grid without people (the default footprint): where a start or goal may be
    let geo = hplsv::grid::Geometry::of(map);
    let layer = hplsv::costmap::StaticLayer::build(
        &geo,
        &map_obstacles(scene.view()),
        &hplsv::costmap::Footprint::default(),
    );
    let grid = Grid::from_costs(geo, layer.cost);
    let label = hplsv::heuristic::components(&grid);
    let geo = grid.geometry;
    let free: Vec<usize> = (0..geo.cells()).filter(|&k| !grid.is_blocked(k)).collect();
    let mut out = Vec::new();
    while out.len() < pairs * 3 {
        let s = free[rng.random_range(0..free.len())];
        let g = free[rng.random_range(0..free.len())];
        let (ps, pg) = (
            geo.center(geo.ij(s).0, geo.ij(s).1),
            geo.center(geo.ij(g).0, geo.ij(g).1),
        );
        if label[s] != label[g] || (ps - pg).norm() < 5.0 {
            continue;
        }
        scene.start = Pose {
            x: ps.x,
            y: ps.y,
            yaw: rng.random_range(-3.1..3.1),
        };
        scene.goal = Goal {
            x: pg.x,
            y: pg.y,
            yaw: None,
        };
        let mut all = Vec::new();
        for kind in [People::None, People::Queue, People::Group] {
            match people_at(kind, (pg.x, pg.y), &grid, &mut rng) {
                Some(p) => all.push(Case {
                    scene: Scene {
                        people: p,
                        ..scene.clone()
                    },
                    people: kind,
                }),
                None => break,
            }
        }
        if all.len() == 3 {
            out.extend(all);
        }
    }
    out
}

fn registry_none() -> Arc<ModelRegistry> {
    Arc::new(ModelRegistry::empty(Runtime::Unavailable("bench".into())))
}

#[derive(Default)]
struct Row {
    ms: Vec<f64>,
    new_goal_ms: Vec<f64>,
    warm_ms: Vec<f64>,
    expanded: Vec<f64>,
    field_cells: Vec<f64>,
    per_m: Vec<f64>,
    over_optimum: Vec<f64>,
    over_bound: Vec<f64>,
    found: usize,
    n: usize,
    moves: usize,
    reverse: usize,
    too_close: usize,
}

/// Moves and reverse moves of a response's path (a move changes the cell; it is a reverse
/// move when it goes against the heading).
fn count_moves(r: &PlanResponse, res: f64) -> (usize, usize) {
    let (mut moves, mut rev) = (0, 0);
    for w in r.path.windows(2) {
        let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
        if dx.abs() + dy.abs() > res * 0.5 {
            moves += 1;
            if dx * w[0].yaw.cos() + dy * w[0].yaw.sin() < 0.0 {
                rev += 1;
            }
        }
    }
    (moves, rev)
}

/// A line of /proc/self/status, in kB.
fn status_kb(key: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(key))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// `-- memory`: the peak resident memory one plan adds on each building-sized map, measured
/// from the process's high-water mark (reset before the plan: /proc/self/clear_refs), for a
/// first plan (the static layer built) and a second to a new goal (the layer reused), with
/// what the navigation cache then holds.
fn memory(maps: &[&str]) {
    let reg = registry();
    println!(
        "| map | planner | step | found | expansions | peak added MiB | nav cache: layers, fields, MiB allocated | static layer built / reused |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for &name in maps.iter().filter(|m| m.ends_with("_4000")) {
        let map = load_map(name);
        let cases = cases(&map, 3);
        for planner in [
            PlannerKind::Astar,
            PlannerKind::Oracle,
            PlannerKind::Proxemic,
            PlannerKind::Hplsv,
        ] {
            if planner == PlannerKind::Hplsv && reg.default_model().is_none() {
                continue;
            }
            let svc = PlanService::new(reg.clone(), Limits::default());
            // queue cases of three pairs: the map prepared, then a plan to each of two goals
            let steps: [(&str, &Case); 3] = [
                ("prepare the map (static layer, landmarks)", &cases[1]),
                ("plan, new goal", &cases[4]),
                ("plan, another new goal", &cases[7]),
            ];
            for (k, (step, case)) in steps.into_iter().enumerate() {
                let req = PlanRequest::from_scene(case.scene.clone(), planner);
                let base = status_kb("VmRSS:");
                std::fs::write("/proc/self/clear_refs", "5").expect("the peak resets");
                let r = if k == 0 {
                    svc.prepare_map(&req).expect("valid");
                    None
                } else {
                    Some(svc.plan(&req).expect("valid"))
                };
                let peak = status_kb("VmHWM:");
                let nav = svc.nav_stats();
                println!(
                    "| {name} | {planner:?} | {step} | {} | {} | {:.0} | {}, {}, {:.0} | {}/{} |",
                    r.as_ref().map_or("–".into(), |r| r.found.to_string()),
                    r.as_ref().map_or("–".into(), |r| r.expanded.to_string()),
                    peak.saturating_sub(base) as f64 / 1024.0,
                    nav.layers,
                    nav.fields,
                    (nav.layer_bytes + nav.field_bytes) as f64 / (1 << 20) as f64,
                    nav.layer_builds,
                    nav.layer_hits,
                );
            }
        }
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    // any other argument picks maps by name (`-- quick depot`)
    let picked: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| {
            !a.starts_with('-') && a != "quick" && a != "memory" && !a.starts_with("planner=")
        })
        .collect();
    // `planner=<label>` keeps only the planners whose label contains it (`planner=astar`)
    let only: Option<String> =
        std::env::args().find_map(|a| a.strip_prefix("planner=").map(String::from));
    let mut maps: Vec<&str> = MAPS
        .into_iter()
        .filter(|m| picked.is_empty() || picked.iter().any(|p| m.contains(p.as_str())))
        .collect();
    if picked.iter().any(|p| p == "tb3_sandbox_4000") {
        maps = vec!["tb3_sandbox_4000"];
    }
    if std::env::args().any(|a| a == "memory") {
        memory(&maps);
        return;
    }
    let pairs = if quick { 4 } else { 10 };
    let reg = registry();
    let has_model = reg.default_model().is_some();
    println!(
        "| map | people | planner | ε | found | cold p50 ms | cold p95 ms | new goal p50 ms | new goal p95 ms | same goal p50 ms | p50 expansions | p95 expansions | expansions per m | p50 field cells | max cost / optimum | max cost / lower bound | static layer built / reused |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut yard = Vec::new();
    let mut totals = Row::default();
    for &name in &maps {
        let map = load_map(name);
        let large = map.width as usize * map.height as usize > 1 << 22;
        let cases = cases(&map, pairs);
        // "new goal": one service for the map, its static layer and landmarks built first (as
        // on a stored map), every goal and social table forgotten before each row, so each
        // pair's goal is one it has not seen (a cold field)
        let stored = PlanService::new(reg.clone(), Limits::default());
        let t = Instant::now();
        stored
            .prepare_map(&PlanRequest::from_scene(
                cases[0].scene.clone(),
                PlannerKind::Astar,
            ))
            .expect("the map's grid");
        println!(
            "({name}: static layer and landmarks built in {:.0} ms)",
            t.elapsed().as_secs_f64() * 1e3
        );
        for kind in [People::None, People::Queue, People::Group] {
            let mut planners: Vec<(String, PlannerKind, HeuristicKind)> = vec![
                (
                    "astar, straight-line h".into(),
                    PlannerKind::Astar,
                    HeuristicKind::Euclidean,
                ),
                (
                    "astar, 2-D field only".into(),
                    PlannerKind::Astar,
                    HeuristicKind::ObstacleAware2d,
                ),
                (
                    "astar".into(),
                    PlannerKind::Astar,
                    HeuristicKind::ObstacleAware,
                ),
                (
                    "oracle".into(),
                    PlannerKind::Oracle,
                    HeuristicKind::ObstacleAware,
                ),
                (
                    "proxemic".into(),
                    PlannerKind::Proxemic,
                    HeuristicKind::ObstacleAware,
                ),
            ];
            if has_model {
                planners.push((
                    "hplsv".into(),
                    PlannerKind::Hplsv,
                    HeuristicKind::ObstacleAware,
                ));
            }
            // the straight line on a building-sized map: tens of millions of expansions
            if large {
                planners.retain(|(_, _, h)| *h != HeuristicKind::Euclidean);
            }
            // a label's exact name first (`planner=astar` is not the straight-line row too)
            let exact = only
                .as_ref()
                .is_some_and(|o| planners.iter().any(|(l, _, _)| l == o));
            planners.retain(|(l, _, _)| {
                only.as_ref().is_none_or(|o| {
                    if exact {
                        l == o
                    } else {
                        l.contains(o.as_str())
                    }
                })
            });
            // each pair's optimal cost (ε = 0) per planner, for the rows at the default ε
            let mut optimum: std::collections::HashMap<(String, usize), f64> = Default::default();
            for eps in [0.0, DEFAULT_SUBOPTIMALITY] {
                for (label, planner, heuristic) in &planners {
                    let (label, planner, heuristic) = (label.clone(), *planner, *heuristic);
                    let mut row = Row::default();
                    stored.forget_goals();
                    for (k, case) in cases.iter().enumerate().filter(|(_, c)| c.people == kind) {
                        let mut req = PlanRequest::from_scene(case.scene.clone(), planner);
                        req.params.heuristic = Some(heuristic);
                        req.params.suboptimality = Some(eps);
                        if !large {
                            // cold: a new service holds no static layer, field or tiles
                            let svc = PlanService::new(reg.clone(), Limits::default());
                            let t = Instant::now();
                            let _ = svc.plan(&req).expect("the benchmark's requests are valid");
                            row.ms.push(t.elapsed().as_secs_f64() * 1e3);
                            // the map's landmarks, started by this first plan on it, end before
                            // the next measurement (they would share its cores)
                            svc.settle();
                        }
                        let t = Instant::now();
                        let r = stored.plan(&req).expect("valid");
                        row.new_goal_ms.push(t.elapsed().as_secs_f64() * 1e3);
                        row.field_cells.push(r.heuristic_cells as f64);
                        let t = Instant::now();
                        let _ = stored.plan(&req).expect("valid");
                        row.warm_ms.push(t.elapsed().as_secs_f64() * 1e3);
                        row.n += 1;
                        row.expanded.push(r.expanded as f64);
                        if r.found {
                            row.found += 1;
                            row.per_m.push(r.expanded as f64 / r.length_m.max(1e-9));
                            row.over_bound.push(r.cost / r.lower_bound.max(1e-12));
                            if eps == 0.0 {
                                optimum.insert((label.clone(), k), r.cost);
                            } else if let Some(opt) = optimum.get(&(label.clone(), k)) {
                                row.over_optimum.push(r.cost / opt);
                            }
                            let (m, rv) = count_moves(&r, map.resolution);
                            row.moves += m;
                            row.reverse += rv;
                            row.too_close += too_close(&stored, &req, &r);
                        }
                        if label == "astar" && kind == People::None && eps == 0.0 {
                            yard.push((name, case.scene.clone()));
                        }
                    }
                    if heuristic == HeuristicKind::ObstacleAware {
                        totals.moves += row.moves;
                        totals.reverse += row.reverse;
                        totals.too_close += row.too_close;
                    }
                    let nav = stored.nav_stats();
                    println!(
                        "| {name} | {} | {label} | {eps} | {}/{} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.0} | {:.0} | {:.1} | {:.0} | {} | {:.4} | {} |",
                        kind.name(),
                        row.found,
                        row.n,
                        pct(&row.ms, 0.5),
                        pct(&row.ms, 0.95),
                        pct(&row.new_goal_ms, 0.5),
                        pct(&row.new_goal_ms, 0.95),
                        pct(&row.warm_ms, 0.5),
                        pct(&row.expanded, 0.5),
                        pct(&row.expanded, 0.95),
                        pct(&row.per_m, 0.5),
                        pct(&row.field_cells, 0.5),
                        if row.over_optimum.is_empty() {
                            "–".to_string()
                        } else {
                            format!("{:.4}", pct(&row.over_optimum, 1.0))
                        },
                        pct(&row.over_bound, 1.0),
                        format_args!("{}/{}", nav.layer_builds, nav.layer_hits),
                    );
                }
            }
        }
    }
    // the yardstick: pathfinding's 2-D A* (8-connected, octile steps, straight-line h) on the
    // same inflated grid, no headings
    println!();
    println!("| map | pathfinding 2-D A* p50 ms | p95 ms |");
    println!("|---|---|---|");
    for &name in &maps {
        let mut ms = Vec::new();
        for (_, scene) in yard.iter().filter(|(n, _)| *n == name) {
            let svc = PlanService::new(registry_none(), Limits::default());
            let req = PlanRequest::from_scene(scene.clone(), PlannerKind::Astar);
            let grid = svc.robot_grid(&req).expect("the pair's grid");
            let geo = grid.geometry;
            let s = geo.cell_at(scene.start.x, scene.start.y).unwrap();
            let g = geo.cell_at(scene.goal.x, scene.goal.y).unwrap();
            let t = Instant::now();
            let r = pathfinding::directed::astar::astar(
                &s,
                |&(i, j)| {
                    let mut v = Vec::with_capacity(8);
                    for (di, dj) in hplsv::lattice::DIRS {
                        let (ni, nj) = (i as i64 + di as i64, j as i64 + dj as i64);
                        if ni < 0 || nj < 0 || ni >= geo.width as i64 || nj >= geo.height as i64 {
                            continue;
                        }
                        let (ni, nj) = (ni as usize, nj as usize);
                        if !grid.is_blocked(geo.index(ni, nj)) {
                            let c = if di != 0 && dj != 0 {
                                std::f64::consts::SQRT_2
                            } else {
                                1.0
                            };
                            v.push(((ni, nj), OrderedFloat(c)));
                        }
                    }
                    v
                },
                |&(i, j)| {
                    let (dx, dy) = (i as f64 - g.0 as f64, j as f64 - g.1 as f64);
                    OrderedFloat((dx * dx + dy * dy).sqrt())
                },
                |&c| c == g,
            );
            ms.push(t.elapsed().as_secs_f64() * 1e3);
            assert!(r.is_some(), "pathfinding finds the pair's path too");
        }
        println!("| {name} | {:.1} | {:.1} |", pct(&ms, 0.5), pct(&ms, 0.95));
    }
    println!();
    println!(
        "reverse moves: {} of {} ({:.2} %); poses within robot_radius of an occupied cell: {}",
        totals.reverse,
        totals.moves,
        100.0 * totals.reverse as f64 / totals.moves.max(1) as f64,
        totals.too_close
    );
}

/// Poses of a path whose cell centre is within the robot's radius of an occupied cell's
/// centre (a map obstacle, or a cell a person occupies), checked by brute force.
fn too_close(svc: &PlanService, req: &PlanRequest, r: &PlanResponse) -> usize {
    let map = &req.scene.map;
    let obstacles = map_obstacles(req.view());
    let geo = svc.robot_grid(req).expect("the pair's grid").geometry;
    let rr = r.params.robot_radius;
    let reach = (rr / map.resolution).ceil() as i64 + 1;
    let mut n = 0;
    for p in &r.path {
        let (ci, cj) = geo.cell_at(p.x, p.y).unwrap();
        let c = geo.center(ci, cj);
        let mut close = false;
        for j in (cj as i64 - reach).max(0)..=(cj as i64 + reach).min(geo.height as i64 - 1) {
            for i in (ci as i64 - reach).max(0)..=(ci as i64 + reach).min(geo.width as i64 - 1) {
                let (i, j) = (i as usize, j as usize);
                if obstacles[geo.index(i, j)] && (geo.center(i, j) - c).norm() <= rr {
                    close = true;
                }
            }
        }
        for q in &req.scene.people {
            let d = (nalgebra::Vector2::new(q.x, q.y) - c).norm();
            if d <= r.params.person_radius + rr {
                close = true;
            }
        }
        n += close as usize;
    }
    n
}

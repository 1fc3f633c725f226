//! Costs on demand (`social::lazy`): a learned table filled tile by tile where the search reads
//! it plans exactly as the whole table does, evaluates only what the search touches, is cached
//! with the tiles it filled, and stops on the model's errors and on cancellation.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{ort, temp_dir, write_test_model};
use hplsv::cancel::Cancel;
use hplsv::features::{LAYOUT, Layout};
use hplsv::grid::{Grid, Vec2};
use hplsv::lattice::{Lattice, State, heading_of};
use hplsv::model::{ModelError, ModelRegistry, QsModel};
use hplsv::nn::Mlp;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scenario::{Layers, SceneInput};
use hplsv::scene::{DEFAULT_PERSON_RADIUS, Pose, Scene};
use hplsv::search::{GoalSpec, Outcome, SearchContext, SearchParams, astar};
use hplsv::social::hplsv::Hplsv;
use hplsv::social::lazy::{LazyCosts, PlanCosts, TILE};
use hplsv::social::{BuildInput, CostProvider};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// A queue of `n` people 0.8 m apart north of the goal, facing it, on a `w`×`h` map at `res`.
fn scene(w: u32, h: u32, res: f64, goal: Vec2, n: usize, start: (f64, f64)) -> Scene {
    let people: Vec<(Vec2, f64)> = (1..=n)
        .map(|k| (Vec2::new(0.0, k as f64 * 0.8), -std::f64::consts::FRAC_PI_2))
        .collect();
    let mut s = hplsv::scenes::queue_scene(w, h, res, goal, &people, None);
    s.start = Pose {
        x: start.0,
        y: start.1,
        yaw: 0.0,
    };
    s
}

fn provider(model: Arc<dyn QsModel>) -> Hplsv {
    Hplsv {
        model,
        model_key: "t".into(),
        k_s: 1.0,
        c_floor: 0.0,
        horizon_m: 2.0,
        feature_dim: LAYOUT.dim,
        layout: Layout::PeopleEgo,
    }
}

/// Runs `f` with the build input of `scene` read by every scenario.
fn with_input<R>(scene: &Scene, f: impl FnOnce(&BuildInput<'_>, &Grid) -> R) -> R {
    let grid = Grid::build(scene.view(), DEFAULT_PERSON_RADIUS).unwrap();
    let geo = grid.geometry;
    let goal = Vec2::new(scene.goal.x, scene.goal.y);
    let layers = Layers::defaults(&SceneInput {
        goal,
        people: &scene.people,
        geometry: &geo,
        ahead_s: 0.0,
    });
    let input = BuildInput {
        geometry: &geo,
        goal,
        goal_cell: geo.cell_at(goal.x, goal.y).unwrap(),
        people: &scene.people,
        social: &layers,
        limits: Default::default(),
    };
    f(&input, &grid)
}

fn search(grid: &Grid, scene: &Scene, costs: &mut PlanCosts) -> hplsv::search::SearchResult {
    let geo = grid.geometry;
    let lat = Lattice::new(grid, 0.01);
    let (si, sj) = geo.cell_at(scene.start.x, scene.start.y).unwrap();
    let (gi, gj) = geo.cell_at(scene.goal.x, scene.goal.y).unwrap();
    let params = SearchParams {
        w: 3.0,
        k_thresh: Some(0.5),
        ..Default::default()
    };
    astar(
        &mut SearchContext::new(),
        &lat,
        State {
            i: si,
            j: sj,
            h: heading_of(scene.start.yaw),
        },
        GoalSpec {
            i: gi,
            j: gj,
            heading: None,
            heading_slack: 0,
        },
        costs,
        &params,
    )
}

#[test]
fn a_table_filled_on_demand_plans_exactly_as_the_whole_table() {
    let mut rng = StdRng::seed_from_u64(3);
    let mut cases = 0;
    for k in 0..12 {
        let model: Arc<dyn QsModel> = Arc::new(Mlp::seeded(&[LAYOUT.dim, 16, 4], 100 + k));
        let p = provider(model);
        let res = [0.1, 0.2, 0.25][k as usize % 3];
        let side = (8.0 / res) as u32;
        let goal = Vec2::new(rng.random_range(2.0..6.0), rng.random_range(1.0..4.0));
        let start = (rng.random_range(0.5..7.5), rng.random_range(0.5..7.5));
        let s = scene(side, side, res, goal, rng.random_range(1..6), start);
        with_input(&s, |input, grid| {
            let lazy = p.prepare(input).unwrap();
            assert_eq!(lazy.filled_tiles(), 0, "nothing is evaluated up front");
            let whole = LazyCosts::complete(p.build(input).unwrap());
            let mut on_demand = PlanCosts::new(vec![lazy], Cancel::new());
            let mut up_front = PlanCosts::new(vec![whole.clone()], Cancel::new());
            let a = search(grid, &s, &mut on_demand);
            let b = search(grid, &s, &mut up_front);
            assert_eq!(a, b, "case {k}: the same search either way");
            assert_eq!(up_front.rows, 0, "a whole table evaluates nothing more");
            if a.expanded > 0 && on_demand.rows > 0 {
                cases += 1;
            }
            // what was filled is what the whole table holds, tile for tile
            on_demand.fill_all().unwrap();
            let (filled, grown) = on_demand.into_parts().next().unwrap();
            assert!(grown);
            assert_eq!(filled.map().costs, whole.map().costs, "case {k}");
        });
    }
    assert!(cases >= 10, "only {cases} cases read a learned cost");
}

/// A model that prices nothing: Q_s = 0 everywhere. Counts its rows.
#[derive(Default)]
struct Free {
    rows: AtomicUsize,
}

impl QsModel for Free {
    fn q_values(&self, _: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        self.rows.fetch_add(rows, Ordering::Relaxed);
        Ok(vec![0.0; rows * 4])
    }
}

#[test]
fn a_cold_plan_evaluates_the_tiles_the_search_reads_not_the_region() {
    // a 40 m hall at 0.05 m: a queue of 8 between a start and a goal 30 m apart; the search
    // goes along a corridor and reads a small part of the queue's region
    let s = scene(800, 800, 0.05, Vec2::new(35.0, 20.0), 8, (5.0, 20.5));
    let model = Arc::new(Free::default());
    let p = provider(model.clone());
    with_input(&s, |input, grid| {
        let lazy = p.prepare(input).unwrap();
        let region_rows = lazy.region().cells() * 8;
        let mut costs = PlanCosts::new(vec![lazy], Cancel::new());
        let r = search(grid, &s, &mut costs);
        assert_eq!(r.outcome, Outcome::Reached);
        assert!(costs.rows > 0, "the search entered the region");
        assert_eq!(costs.rows as usize, model.rows.load(Ordering::Relaxed));
        assert!(
            (costs.rows as usize) * 10 < region_rows,
            "{} rows of {region_rows} evaluated",
            costs.rows
        );
        // whole tiles of TILE × TILE cells, 8 headings each (edge tiles may be smaller)
        assert!(costs.rows as usize <= costs.parts()[0].filled_tiles() * TILE * TILE * 8);
        assert!(costs.rows as u64 <= r.expanded * TILE as u64 * TILE as u64 * 8);
    });
}

/// A model that fails from its `n`-th call on.
struct FailsAfter {
    calls: AtomicUsize,
    n: usize,
}

impl QsModel for FailsAfter {
    fn q_values(&self, _: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        if self.calls.fetch_add(1, Ordering::Relaxed) + 1 >= self.n {
            return Err(ModelError::Ort {
                id: "t".into(),
                message: "injected".into(),
            });
        }
        Ok(vec![0.0; rows * 4])
    }
}

#[test]
fn a_model_failing_mid_search_or_a_cancel_stops_the_search_with_the_reason() {
    let s = scene(200, 200, 0.1, Vec2::new(10.0, 5.0), 6, (10.0, 19.5));
    let model = Arc::new(FailsAfter {
        calls: AtomicUsize::new(0),
        n: 5,
    });
    let p = provider(model.clone());
    with_input(&s, |input, grid| {
        let mut costs = PlanCosts::new(vec![p.prepare(input).unwrap()], Cancel::new());
        let r = search(grid, &s, &mut costs);
        assert_eq!(r.outcome, Outcome::Cancelled);
        assert!(matches!(
            costs.take_error(),
            Some(hplsv::social::ProviderError::Model(ModelError::Ort { .. }))
        ));
        // no more inference after the failure
        assert_eq!(model.calls.load(Ordering::Relaxed), 5);

        let cancel = Cancel::new();
        cancel.cancel();
        let free = provider(Arc::new(Free::default()));
        let mut costs = PlanCosts::new(vec![free.prepare(input).unwrap()], cancel);
        let r = search(grid, &s, &mut costs);
        assert_eq!(r.outcome, Outcome::Cancelled);
        assert_eq!(costs.rows, 0, "a cancelled plan evaluates nothing");
        assert!(matches!(
            costs.take_error(),
            Some(hplsv::social::ProviderError::Cancelled)
        ));
    });
}

#[test]
fn the_service_caches_the_tiles_a_plan_filled_and_fills_all_for_a_cost_map() {
    let rt = ort();
    let dir = temp_dir("lazy-svc");
    write_test_model(&dir, "seeded", 11);
    let svc = PlanService::new(Arc::new(ModelRegistry::open(&dir, rt)), Limits::default());
    let base = scene(100, 100, 0.1, Vec2::new(5.0, 5.0), 4, (5.0, 9.5));
    let mut req = PlanRequest::from_scene(base, PlannerKind::Hplsv);
    let a = svc.plan(&req).unwrap();
    assert!(a.found);
    assert!(a.rows_evaluated > 0 && !a.cost_map_cached);
    assert!(a.social_cells > 0 && a.inference_ms > 0.0 && a.features_ms > 0.0);
    // the same plan again evaluates nothing
    let b = svc.plan(&req).unwrap();
    assert_eq!(b.rows_evaluated, 0);
    assert!(b.cost_map_cached);
    assert_eq!((b.social_cells, b.inference_ms), (0, 0.0));
    assert_eq!((a.path.clone(), a.expanded), (b.path.clone(), b.expanded));
    // a lattice plan's learned layer is whole: a cost map needs nothing more
    req.include_cost_map = true;
    let c = svc.plan(&req).unwrap();
    assert_eq!(c.rows_evaluated, 0);
    assert_eq!(c.path, a.path);
    let cm = c.cost_map.as_ref().unwrap();
    assert!(cm.data.iter().any(|&v| v > 0.0));
    req.scene.start.x = 0.5;
    let d = svc.plan(&req).unwrap();
    assert_eq!(d.rows_evaluated, 0, "the whole table was cached");
    // a space-time plan fills tiles where it goes, not a layer
    req.scene.people[1].vx = 0.6;
    let t = svc.plan(&req).unwrap();
    assert!(t.params.time_aware && t.rows_evaluated > 0);
    assert_eq!((t.params.social_resolution, t.social_cells), (None, 0));
    req.scene.people[1].vx = 0.0;
    assert_eq!(d.cost_map, c.cost_map);
    // people who moved are a new table
    req.scene.people[0].x += 0.05;
    let e = svc.plan(&req).unwrap();
    assert!(e.rows_evaluated > 0 && !e.cost_map_cached);
}

/// A change to a plan request.
type Change = dyn Fn(&mut PlanRequest);

#[test]
fn a_table_is_reused_for_people_who_moved_within_the_tolerance_asked_for_and_only_then() {
    let rt = ort();
    let dir = temp_dir("lazy-reuse");
    write_test_model(&dir, "seeded", 12);
    let svc = PlanService::new(Arc::new(ModelRegistry::open(&dir, rt)), Limits::default());
    let base = scene(100, 100, 0.1, Vec2::new(5.0, 5.0), 4, (5.0, 9.5));
    let mut req = PlanRequest::from_scene(base, PlannerKind::Hplsv);
    req.include_cost_map = true;
    let a = svc.plan(&req).unwrap();
    assert!(a.rows_evaluated > 0);
    assert_eq!(a.cost_map_reused_within_m, None);
    // one person 3 cm away, another turned by 0.02 rad: within 5 cm
    let mut moved = req.clone();
    moved.scene.people[1].x += 0.03;
    moved.scene.people[2].yaw += 0.02;
    moved.params.reuse_within_m = Some(0.05);
    let b = svc.plan(&moved).unwrap();
    assert_eq!(b.rows_evaluated, 0, "the whole table was reused");
    let r = b.cost_map_reused_within_m.expect("reused");
    assert!((r - 0.03).abs() < 1e-9, "{r}");
    // priced as the people stood: the same table (the map differs only where a moved person's
    // footprint blocks or frees a cell, and blocked cells show 0)
    let (ca, cb) = (
        &a.cost_map.as_ref().unwrap().data,
        &b.cost_map.as_ref().unwrap().data,
    );
    let differ = ca.iter().zip(cb).filter(|(x, y)| x != y).count();
    assert!(differ <= 20, "{differ} cells differ");
    assert_eq!(b.params.reuse_within_m, Some(0.05));
    // (change, why it is not reused)
    let cases: [(&Change, &str); 4] = [
        (&|r| r.params.reuse_within_m = None, "off by default"),
        (
            &|r| r.scene.people[1].x += 0.06,
            "moved beyond the tolerance",
        ),
        (
            &|r| r.scene.people[0].yaw += 0.2,
            "turned beyond the tolerance",
        ),
        (
            &|r| {
                r.scene.people.pop();
            },
            "another number of people",
        ),
    ];
    for (change, why) in cases {
        let mut other = moved.clone();
        change(&mut other);
        let c = svc.plan(&other).unwrap();
        assert!(c.rows_evaluated > 0, "{why}");
        assert_eq!(c.cost_map_reused_within_m, None, "{why}");
    }
    // a bad tolerance is refused before any work
    let mut bad = moved.clone();
    bad.params.reuse_within_m = Some(0.7);
    assert!(svc.plan(&bad).is_err());
}

#[test]
fn cost_map_cached_means_the_tables_came_from_the_cache_for_every_planner() {
    let svc = PlanService::new(
        Arc::new(ModelRegistry::empty(hplsv::model::Runtime::Unavailable(
            "t".into(),
        ))),
        Limits::default(),
    );
    let base = scene(100, 100, 0.1, Vec2::new(5.0, 5.0), 4, (5.0, 9.5));
    for planner in [PlannerKind::Oracle, PlannerKind::Proxemic] {
        let req = PlanRequest::from_scene(base.clone(), planner);
        let a = svc.plan(&req).unwrap();
        assert!(!a.cost_map_cached, "{planner:?}: built, not cached");
        assert_eq!(a.rows_evaluated, 0, "{planner:?} learns nothing");
        let b = svc.plan(&req).unwrap();
        assert!(b.cost_map_cached, "{planner:?}: the same scene again");
    }
    let a = svc
        .plan(&PlanRequest::from_scene(base, PlannerKind::Astar))
        .unwrap();
    assert!(!a.cost_map_cached, "plain A* has no table");
}

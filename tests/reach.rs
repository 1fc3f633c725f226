//! Where the learned cost is priced, with the shipped defaults: nowhere in a scene with nobody
//! in it (on a big free map hplsv is then plain A*, where the networks' cost round the goal
//! once made the search expand every state first), and above the cards' noise floor, which
//! narrows the search (`params.c_floor`).

mod common;

use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use std::sync::Arc;

use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanError, PlanRequest, PlanResponse, PlanService};
use serde_json::json;

fn service() -> PlanService {
    let reg = ModelRegistry::open(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models"),
        common::ort(),
    );
    PlanService::new(Arc::new(reg), Limits::default())
}

/// A free `w`×`h` map at `res` m/cell, from (1, 1) to `goal`, with `people`.
fn request(
    w: usize,
    h: usize,
    res: f64,
    goal: (f64, f64),
    people: serde_json::Value,
) -> PlanRequest {
    serde_json::from_value(json!({
        "map": {"width": w, "height": h, "resolution": res, "origin": {"x": 0.0, "y": 0.0},
                "data": vec![0; w * h]},
        "start": {"x": 1.0, "y": 1.0, "yaw": 0.0},
        "goal": {"x": goal.0, "y": goal.1},
        "people": people,
        "planner": "hplsv",
    }))
    .unwrap()
}

fn plan(svc: &PlanService, req: &PlanRequest, planner: &str) -> PlanResponse {
    let mut req = req.clone();
    req.planner = serde_json::from_value(json!(planner)).unwrap();
    svc.plan(&req).unwrap()
}

#[test]
fn with_nobody_in_the_scene_hplsv_is_plain_astar() {
    let svc = service();
    // 30 × 15 m at 0.05 m, as Nav2's depot: the defaults charged 17–39 here round the goal
    let req = request(600, 300, 0.05, (20.0, 8.0), json!([]));
    let (h, a) = (plan(&svc, &req, "hplsv"), plan(&svc, &req, "astar"));
    assert!(h.found && a.found);
    assert_eq!(
        h.models.len(),
        3,
        "every default model is asked: {:?}",
        h.models
    );
    assert_eq!(h.rows_evaluated, 0);
    assert_eq!(h.social_cost, 0.0);
    assert_eq!(h.expanded, a.expanded);
    assert_eq!(h.path, a.path);
}

#[test]
fn far_from_everybody_nothing_is_inferred() {
    let svc = service();
    // one person standing 12 m from the straight line: the path never comes near them
    let far = request(
        600,
        300,
        0.05,
        (20.0, 2.0),
        json!([{"x": 10.0, "y": 14.0, "yaw": 0.0}]),
    );
    let h = plan(&svc, &far, "hplsv");
    let a = plan(&svc, &far, "astar");
    assert_eq!(h.path, a.path);
    // the layer covers the person's reach (2 m, the cards' horizon), on its 0.2 m social grid
    // whatever the map's 0.05 m cells: at most the 22 × 22 social cells of its box, where the
    // map's cells of it would be 6,400; nothing beyond it
    assert_eq!(h.params.social_resolution, Some(0.2));
    assert!(
        h.social_cells > 0 && h.social_cells <= 3 * 22 * 22,
        "{} social cells for one person",
        h.social_cells
    );
    let mut everyone_far = far.clone();
    everyone_far.scene.people[0].x = 25.0;
    let moved = plan(&svc, &everyone_far, "hplsv");
    assert_eq!(
        moved.social_cells, h.social_cells,
        "the layer is the person's reach, wherever they stand on the open floor"
    );
    // the same person beside the path is priced
    let near = request(
        600,
        300,
        0.05,
        (20.0, 2.0),
        json!([{"x": 10.0, "y": 1.5, "yaw": 0.0}]),
    );
    assert!(plan(&svc, &near, "hplsv").rows_evaluated > 0);
}

#[test]
fn the_noise_floor_narrows_the_search_and_is_reported() {
    let svc = service();
    // a queue of three whose end is the goal, approached from beyond its head, 0.1 m cells
    let people = json!([
        {"x": 5.0, "y": 5.8, "yaw": -FRAC_PI_2},
        {"x": 5.0, "y": 6.6, "yaw": -FRAC_PI_2},
        {"x": 5.0, "y": 7.4, "yaw": -FRAC_PI_2}
    ]);
    let mut req = request(100, 100, 0.1, (5.0, 5.0), people);
    req.scene.start.x = 5.5;
    req.scene.start.y = 9.0;
    let floored = plan(&svc, &req, "hplsv");
    assert_eq!(floored.params.c_floor, Some(0.03), "the cards' floor");
    req.params.c_floor = Some(0.0);
    let raw = plan(&svc, &req, "hplsv");
    assert_eq!(raw.params.c_floor, Some(0.0));
    assert!(floored.found && raw.found);
    assert!(
        // measured: 13,393 against 25,363
        floored.expanded * 3 < raw.expanded * 2,
        "expansions with the floor {}, without {}",
        floored.expanded,
        raw.expanded
    );
    assert_eq!(floored.violations, 0);
    // the other planners have no floor
    assert_eq!(plan(&svc, &req, "oracle").params.c_floor, None);
}

#[test]
fn a_floor_out_of_range_is_refused() {
    let svc = service();
    let mut req = request(40, 40, 0.25, (5.0, 5.0), json!([]));
    req.params.c_floor = Some(0.95);
    match svc.plan(&req) {
        Err(PlanError::Scene(e)) => assert_eq!(e.field, "params.c_floor", "{e}"),
        other => panic!("expected a 422 on params.c_floor, got {other:?}"),
    }
}

/// The learned layer is computed at its social resolution, not the map's: the same queue on a
/// map of 0.05 m cells costs no more rows than on 0.1 m cells (the bound is 1.3×),
/// where computed at each map's own cells it costs about four times as many, and the map's
/// cells read it (the same detour round the queue at both resolutions).
#[test]
fn a_finer_map_costs_the_learned_layer_no_more_rows() {
    let svc = service();
    let people = json!([
        {"x": 5.0, "y": 5.8, "yaw": -FRAC_PI_2},
        {"x": 5.0, "y": 6.6, "yaw": -FRAC_PI_2},
        {"x": 5.0, "y": 7.4, "yaw": -FRAC_PI_2}
    ]);
    let at = |w: usize, res: f64, social: Option<f64>| {
        let mut req = request(w, w, res, (5.0, 5.0), people.clone());
        req.scene.start.x = 5.5;
        req.scene.start.y = 9.0;
        req.params.social_resolution = social;
        plan(&svc, &req, "hplsv")
    };
    let (coarse, fine) = (at(100, 0.1, None), at(200, 0.05, None));
    assert!(coarse.found && fine.found);
    assert!(coarse.rows_evaluated > 0);
    assert!(
        fine.rows_evaluated as f64 <= 1.3 * coarse.rows_evaluated as f64,
        "rows at 0.05 m {} against {} at 0.1 m",
        fine.rows_evaluated,
        coarse.rows_evaluated
    );
    assert_eq!(
        fine.violations, 0,
        "the fine map's plan keeps out of the zone"
    );
    // the ablation: each map's own cells
    let (own_coarse, own_fine) = (at(100, 0.1, Some(0.0)), at(200, 0.05, Some(0.0)));
    assert_eq!(own_fine.params.social_resolution, Some(0.05));
    assert!(
        own_fine.rows_evaluated > 3 * own_coarse.rows_evaluated,
        "{} rows at 0.05 m, {} at 0.1 m",
        own_fine.rows_evaluated,
        own_coarse.rows_evaluated
    );
}

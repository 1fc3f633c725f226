//! A plan's `timeout_ms` covers every stage, not the search alone: a cost map too large to
//! build in it ends the plan with `reason: limit` (as a search cut off by its limit): proxemic,
//! whose table reads every person for every cell before the search.

mod common;

use std::sync::Arc;

use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanRequest, PlanService, Reason};
use serde_json::json;

fn service() -> PlanService {
    let reg = ModelRegistry::open(
        concat!(env!("CARGO_MANIFEST_DIR"), "/models"),
        common::ort(),
    );
    PlanService::new(Arc::new(reg), Limits::default())
}

/// A 512² map at 0.05 m with 100 people spread over it, start and goal 0.5 m apart: the
/// search needs a few hundred expansions (well under its first clock check), the tables read
/// 100 people for each of a quarter of a million cells (seconds, against 1 ms).
fn request(planner: &str, timeout_ms: u64) -> PlanRequest {
    let people: Vec<_> = (0..100)
        .map(|k| {
            let (i, j) = (k % 20, k / 20);
            json!({"x": 2.0 + 1.2 * i as f64, "y": 2.0 + 4.5 * j as f64, "yaw": 0.0})
        })
        .collect();
    serde_json::from_value(json!({
        "map": {"width": 512, "height": 512, "resolution": 0.05, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 0.6, "y": 0.6, "yaw": 0.0},
        "goal": {"x": 1.1, "y": 0.6},
        "people": people,
        "planner": planner,
        "params": {"timeout_ms": timeout_ms},
    }))
    .unwrap()
}

#[test]
fn the_cost_maps_build_is_under_the_plans_timeout() {
    let svc = service();
    let planner = "proxemic";
    // with time for it, the plan is found: the scene is plannable
    let r = svc.plan(&request(planner, 30_000)).unwrap();
    assert!(r.found, "{planner}: {:?}", r.reason);
    svc.forget_goals();
    // with 1 ms the build cannot finish: the plan ends at its limit, found nothing, and says so
    let r = svc.plan(&request(planner, 1)).unwrap();
    assert!(!r.found, "{planner}: found although its time ran out");
    assert_eq!(r.reason, Reason::Limit, "{planner}");
    assert!(r.path.is_empty(), "{planner}");
}

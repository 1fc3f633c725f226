//! Plans of scenes where nobody walks are the same as before space-time planning existed: every
//! planner's path on the evaluation sets' static scenes is compared with digests recorded by
//! the build before it (commit 46eff36), in `tests/golden/static_paths.json`. hplsv's digests
//! were recorded anew once, when it began to price every norm everywhere (issue 24: no zone
//! analysis decides where a network runs), at the commit that made that change, and again when
//! its learned cost became a whole layer at 0.2 m searched with its floor (issue 36: only
//! hplsv's digests changed), and when the groups' default became groups-set-v1 (issue 36: only
//! hplsv's); the other planners' are 46eff36's. `HPLSV_WRITE_GOLDEN=1 cargo test --test static_paths` records them
//! anew. They are of the 2-D field's search (`heuristic: obstacle_aware_2d`, the default before
//! the turn table, issue 38); the default heuristic's paths may take another of the equally
//! cheap ways, and a second test checks that they cost exactly what the 2-D field's do (the
//! point robot plans at ε = 0, the optimum).

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use hplsv::model::ModelRegistry;
use hplsv::planner::{HeuristicKind, Limits, PlanRequest, PlanService, PlannerKind};
use sha2::{Digest, Sha256};

const GOLDEN: &str = "tests/golden/static_paths.json";

/// One digest per (set, planner): of every case's path poses, in order; and every case's cost.
fn digests(heuristic: HeuristicKind) -> (BTreeMap<String, String>, BTreeMap<String, Vec<f64>>) {
    let registry = ModelRegistry::open(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models"),
        common::ort(),
    );
    let service = PlanService::new(Arc::new(registry), Limits::default());
    let mut out = BTreeMap::new();
    let mut costs = BTreeMap::new();
    let mut planned = 0;
    for set in hplsv::scenes::sets(7, 6) {
        for planner in PlannerKind::all() {
            let mut h = Sha256::new();
            let mut c = Vec::new();
            for scene in &set.scenes {
                if scene.people.iter().any(|p| p.vx != 0.0 || p.vy != 0.0) {
                    continue;
                }
                let mut req = PlanRequest::from_scene(scene.clone(), planner);
                req.params = req.params.or_point_robot();
                req.params.heuristic = Some(heuristic);
                let r = service.plan(&req).expect("a static scene plans");
                planned += 1;
                c.push(r.cost);
                for p in &r.path {
                    h.update(format!("{:.6} {:.6} {:.6};", p.x, p.y, p.yaw));
                }
                h.update(format!("|{:.9}|", r.social_cost));
            }
            let key = format!("{} / {}", set.name, planner.name());
            out.insert(key.clone(), format!("{:x}", h.finalize()));
            costs.insert(key, c);
        }
    }
    assert!(planned > 100, "only {planned} static plans");
    (out, costs)
}

/// The turn table changes which of the equally cheap paths a search takes, never their cost:
/// every static scene's plan costs what the 2-D field's does, for every planner whose search is
/// optimal at ε = 0 (hplsv's learned heuristic is not a lower bound, so another h_n may lead it
/// elsewhere).
#[test]
fn the_turn_table_keeps_every_optimal_cost() {
    let (_, two_d) = digests(HeuristicKind::ObstacleAware2d);
    let (_, turned) = digests(HeuristicKind::ObstacleAware);
    let mut compared = 0;
    for (key, costs) in &turned {
        if key.ends_with("/ hplsv") {
            continue;
        }
        for (a, b) in costs.iter().zip(&two_d[key]) {
            assert!((a - b).abs() <= 1e-9 * a.max(1.0), "{key}: {a} vs {b}");
            compared += 1;
        }
    }
    assert!(compared > 100, "only {compared} plans compared");
}

#[test]
fn static_scenes_plan_exactly_as_before_space_time_planning() {
    let (now, _) = digests(HeuristicKind::ObstacleAware2d);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    if std::env::var_os("HPLSV_WRITE_GOLDEN").is_some() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap()).unwrap();
        return;
    }
    let before: BTreeMap<String, String> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(before.len(), now.len());
    let changed: Vec<&String> = now
        .iter()
        .filter(|(k, v)| before.get(*k) != Some(v))
        .map(|(k, _)| k)
        .collect();
    assert!(changed.is_empty(), "static plans changed: {changed:?}");
}

//! Plans of scenes where nobody walks are the same as before space-time planning existed: every
//! planner's path on the evaluation sets' static scenes is compared with digests recorded by
//! the build before it (commit 46eff36), in `tests/golden/static_paths.json`. hplsv's digests
//! were recorded anew once, when it began to price every norm everywhere (issue 24: no zone
//! analysis decides where a network runs), at the commit that made that change, and again when
//! its learned cost became a whole layer at 0.2 m searched with its floor (issue 36: only
//! hplsv's digests changed), and when the groups' default became groups-set-v1 (issue 36: only
//! hplsv's); the other planners' are 46eff36's. `HPLSV_WRITE_GOLDEN=1 cargo test --test static_paths` records them
//! anew.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use sha2::{Digest, Sha256};

const GOLDEN: &str = "tests/golden/static_paths.json";

/// One digest per (set, planner): of every case's path poses, in order.
fn digests() -> BTreeMap<String, String> {
    let registry = ModelRegistry::open(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models"),
        common::ort(),
    );
    let service = PlanService::new(Arc::new(registry), Limits::default());
    let mut out = BTreeMap::new();
    let mut planned = 0;
    for set in hplsv::scenes::sets(7, 6) {
        for planner in PlannerKind::ALL {
            let mut h = Sha256::new();
            for scene in &set.scenes {
                if scene.people.iter().any(|p| p.vx != 0.0 || p.vy != 0.0) {
                    continue;
                }
                let mut req = PlanRequest::from_scene(scene.clone(), planner);
                req.params = req.params.or_point_robot();
                let r = service.plan(&req).expect("a static scene plans");
                planned += 1;
                for p in &r.path {
                    h.update(format!("{:.6} {:.6} {:.6};", p.x, p.y, p.yaw));
                }
                h.update(format!("|{:.9}|", r.social_cost));
            }
            out.insert(
                format!("{} / {}", set.name, planner.name()),
                format!("{:x}", h.finalize()),
            );
        }
    }
    assert!(planned > 100, "only {planned} static plans");
    out
}

#[test]
fn static_scenes_plan_exactly_as_before_space_time_planning() {
    let now = digests();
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

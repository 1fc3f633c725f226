//! Leakage guard (b), over HTTP: the default model's plans do not follow the queue zone's
//! parameters. A request that changes only `margin`, `entry_half_width` and `link_distance`
//! changes what the zone counts (`violations`, `queue.zone_cells`), never hplsv's path or
//! its social cost. The zone-reading ablation fails the same check, so the check can fail.

mod common;

use axum::http::StatusCode;
use common::{ort, state_with};
use hplsv::http::{HttpConfig, app};
use hplsv::model::ModelRegistry;
use hplsv::planner::Limits;
use serde_json::{Value, json};
use std::path::Path;

async fn plan(app: &axum::Router, body: &Value) -> Value {
    let (status, _, bytes) = common::send(app, "POST", "/v1/plan", Some(body), None).await;
    assert_eq!(status, StatusCode::OK);
    serde_json::from_slice(&bytes).unwrap()
}

/// A 0.2 m scene: a queue of four below the goal, one bystander, starts all round it.
fn requests(model: Option<&str>) -> Vec<Value> {
    let starts = [
        (1.1, 1.1),
        (5.9, 1.3),
        (0.7, 5.1),
        (5.5, 5.5),
        (3.1, 0.5),
        (0.5, 3.3),
        (5.7, 3.1),
        (1.9, 5.7),
        (4.5, 0.9),
        (2.3, 2.1),
    ];
    starts
        .iter()
        .map(|&(x, y)| {
            let mut r = json!({
                "map": {"width": 32, "height": 32, "resolution": 0.2, "origin": {"x": 0.0, "y": 0.0}},
                "start": {"x": x, "y": y, "yaw": 0.0},
                "goal": {"x": 3.1, "y": 4.1},
                "people": [
                    {"x": 3.1, "y": 3.3, "yaw": -1.57},
                    {"x": 3.1, "y": 2.5, "yaw": -1.57},
                    {"x": 3.2, "y": 1.7, "yaw": -1.57},
                    {"x": 3.0, "y": 0.9, "yaw": -1.57},
                    {"x": 4.9, "y": 4.7, "yaw": 3.0}
                ],
                "planner": "hplsv",
                "params": common::point_robot()
            });
            if let Some(m) = model {
                r["model"] = json!(m);
            }
            r
        })
        .collect()
}

fn with_zone(mut r: Value, margin: f64, half: f64, link: f64) -> Value {
    r["params"]["queue"] =
        json!({"margin": margin, "entry_half_width": half, "link_distance": link});
    r
}

/// (how many plans changed path or social cost, how many changed their zone count)
async fn changes(app: &axum::Router, model: Option<&str>) -> (usize, usize) {
    let (mut moved, mut counted) = (0, 0);
    let reqs = requests(model);
    assert!(!reqs.is_empty());
    for r in reqs {
        let base = plan(app, &r).await;
        assert_eq!(base["found"], true, "{base}");
        for (m, h, l) in [(0.9, 0.5, 2.5), (0.3, 0.1, 0.7), (0.6, 0.25, 1.5)] {
            let other = plan(app, &with_zone(r.clone(), m, h, l)).await;
            if other["path"] != base["path"] || other["social_cost"] != base["social_cost"] {
                moved += 1;
            }
            if other["violations"] != base["violations"]
                || other["layers"][0]["zone_cells"] != base["layers"][0]["zone_cells"]
            {
                counted += 1;
            }
        }
    }
    (moved, counted)
}

#[tokio::test]
async fn the_default_model_plans_the_same_whatever_the_zone_parameters() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let app = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let (moved, counted) = changes(&app, None).await;
    assert_eq!(moved, 0, "hplsv's plans followed the zone's parameters");
    // the parameters did take effect: the zone the plans are judged by changed
    assert_eq!(counted, 30);
}

#[tokio::test]
async fn the_zone_reading_ablation_follows_the_zone_parameters() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/ablations");
    let app = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let (moved, _) = changes(&app, Some("queue-v5-zone")).await;
    assert!(moved >= 10, "only {moved} of 30 ablation plans moved");
}

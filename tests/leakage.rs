//! Leakage guard (b), over HTTP: hplsv's plans follow no scenario's zone parameters. On a
//! queue, a talking group, people walking by and a scene of all three, a request that changes
//! only one registered scenario's `params.<scenario>` (each of them in turn, read from the
//! registry, so a norm added later is guarded too) changes what the zones count
//! (`layers[].zone_cells`), never hplsv's path or its social cost: without a named model every
//! default model prices the scene everywhere, and no zone analysis decides where a network
//! runs. The zone-reading ablation fails the same check, so the check can fail.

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
    assert_eq!(
        status,
        StatusCode::OK,
        "{}",
        String::from_utf8_lossy(&bytes)
    );
    serde_json::from_slice(&bytes).unwrap()
}

/// A person standing (`yaw` only) or walking (`vx`, `vy`).
fn person(x: f64, y: f64, yaw: f64, v: (f64, f64)) -> Value {
    json!({"x": x, "y": y, "yaw": yaw, "vx": v.0, "vy": v.1})
}

const STILL: (f64, f64) = (0.0, 0.0);

/// A scene of the test: its name, people, goal and starts.
type TestScene = (&'static str, Vec<Value>, (f64, f64), Vec<(f64, f64)>);

/// The scenes, on a 6.4 m room of 0.2 m cells.
fn scenes() -> Vec<TestScene> {
    let queue = vec![
        person(3.1, 3.3, -1.57, STILL),
        person(3.1, 2.5, -1.57, STILL),
        person(3.2, 1.7, -1.57, STILL),
        person(3.0, 0.9, -1.57, STILL),
        person(4.9, 4.7, 3.0, STILL),
    ];
    // three people facing the centre of a circle at (3.2, 3.2)
    let group = vec![
        person(3.9, 3.2, 3.0, STILL),
        person(2.85, 3.8, -1.05, STILL),
        person(2.85, 2.6, 1.05, STILL),
    ];
    // two people walking across the room, one each way
    let walkers = vec![
        person(0.9, 2.9, 0.0, (0.9, 0.0)),
        person(5.5, 3.9, 3.0, (-1.1, 0.0)),
    ];
    // a queue of two below the goal, a pair talking to its left, one walker passing
    let mixed = vec![
        person(3.1, 3.3, -1.57, STILL),
        person(3.1, 2.5, -1.57, STILL),
        person(1.2, 3.6, 0.0, STILL),
        person(2.0, 3.6, 3.0, STILL),
        person(5.6, 1.6, 2.36, (-0.6, 0.6)),
    ];
    let around = vec![(1.1, 1.1), (5.9, 1.3), (0.7, 5.1), (5.5, 5.5), (3.1, 0.5)];
    vec![
        ("queue", queue, (3.1, 4.1), around.clone()),
        ("group", group, (3.2, 5.7), around.clone()),
        (
            "walkers",
            walkers,
            (3.2, 5.9),
            vec![(3.2, 0.5), (1.5, 0.7), (4.9, 0.5), (0.5, 1.5), (5.9, 1.9)],
        ),
        ("mixed", mixed, (3.1, 4.1), around),
    ]
}

/// Each registered scenario's parameters, changed one scenario at a time, two ways: every
/// number of its defaults halved (narrower) and half as large again (wider). Read from the
/// registry, so a norm added later is guarded without an edit here.
fn changes() -> Vec<(&'static str, Value)> {
    let mut out = Vec::new();
    for (name, used) in common::scenario_defaults() {
        for factor in [0.5, 1.5] {
            let changed: serde_json::Map<String, Value> = used
                .iter()
                .filter_map(|(k, v)| Some((k.clone(), json!(v.as_f64()? * factor))))
                .collect();
            assert!(!changed.is_empty(), "{name} has numbers to change");
            out.push((name, Value::Object(changed)));
        }
    }
    out
}

fn request(people: &[Value], goal: (f64, f64), start: (f64, f64), model: Option<&str>) -> Value {
    let mut r = json!({
        "map": {"width": 32, "height": 32, "resolution": 0.2, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": start.0, "y": start.1, "yaw": 0.0},
        "goal": {"x": goal.0, "y": goal.1},
        "people": people,
        "planner": "hplsv",
        "params": common::point_robot()
    });
    if let Some(m) = model {
        r["model"] = json!(m);
    }
    r
}

/// The zone cells of one scenario's layer, if the plan read it.
fn zone(plan: &Value, scenario: &str) -> Option<Value> {
    plan["layers"]
        .as_array()?
        .iter()
        .find(|l| l["scenario"] == scenario)
        .map(|l| l["zone_cells"].clone())
}

/// Per (scene, changed scenario): how many plans changed path or social cost, and how many
/// changed that scenario's zone.
async fn moved(app: &axum::Router, model: Option<&str>) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    for (name, people, goal, starts) in scenes() {
        assert!(!starts.is_empty());
        let bases = {
            let mut v = Vec::new();
            for &s in &starts {
                let base = plan(app, &request(&people, goal, s, model)).await;
                assert_eq!(base["found"], true, "{name}: {base}");
                v.push(base);
            }
            v
        };
        for (scenario, params) in changes() {
            let (mut moved, mut zoned) = (0, 0);
            for (&s, base) in starts.iter().zip(&bases) {
                let mut r = request(&people, goal, s, model);
                r["params"][scenario] = params.clone();
                let other = plan(app, &r).await;
                if other["path"] != base["path"] || other["social_cost"] != base["social_cost"] {
                    moved += 1;
                }
                if zone(&other, scenario) != zone(base, scenario) {
                    zoned += 1;
                }
            }
            out.push((
                format!("{name} scene, params.{scenario} {params}"),
                moved,
                zoned,
            ));
        }
    }
    out
}

#[tokio::test]
async fn the_default_models_plan_the_same_whatever_any_scenarios_parameters() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let app = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let table = moved(&app, None).await;
    let registered = hplsv::scenario::names();
    assert_eq!(table.len(), scenes().len() * 2 * registered.len());
    let leaks: Vec<_> = table.iter().filter(|(_, m, _)| *m > 0).collect();
    assert!(
        leaks.is_empty(),
        "hplsv's plans followed zone parameters: {leaks:?}"
    );
    // the parameters did take effect: every registered scenario's changes moved its zone on
    // some scene, and every change did so on the mixed scene (which has everyone's people)
    for scenario in &registered {
        for (what, _, zoned) in table
            .iter()
            .filter(|(w, _, _)| w.contains(&format!("params.{scenario} ")))
        {
            if what.starts_with("mixed scene") {
                assert!(
                    *zoned > 0,
                    "{what}: the zone did not change, so nothing was tested"
                );
            }
        }
    }
}

#[tokio::test]
async fn the_zone_reading_ablation_follows_the_zone_parameters() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/ablations");
    let app = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let table = moved(&app, Some("queue-v5-zone")).await;
    let on_queue: usize = table
        .iter()
        .filter(|(w, _, _)| w.starts_with("queue scene") && w.contains("params.queue"))
        .map(|(_, m, _)| m)
        .sum();
    assert!(
        on_queue >= 3,
        "only {on_queue} of 10 ablation plans moved: {table:?}"
    );
}

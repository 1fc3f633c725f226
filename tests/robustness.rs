//! Property tests: random scenes and parameters, valid or not, never panic the planner and always
//! get 200, 413 or 422 with a problem body naming the field.

mod common;

use axum::http::StatusCode;
use common::{local_app, ort, state_with, temp_dir, write_test_model};
use hplsv::http::HttpConfig;
use hplsv::model::ModelRegistry;
use hplsv::planner::Limits;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use serde_json::{Value, json};

/// Numbers as a hostile client sends them: ordinary, edge and absurd.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -5.0..40.0f64,
        1 => Just(0.0),
        1 => Just(-1.0),
        1 => Just(1e-12),
        1 => Just(1e9),
        1 => Just(-1e300),
        1 => Just(1e154),
    ]
}

/// A coordinate as a share of the map's extent (mostly on it, sometimes just off), or now and
/// then an absurd number.
fn place() -> impl Strategy<Value = Result<f64, f64>> {
    prop_oneof![
        12 => (-0.1..1.1f64).prop_map(Ok),
        1 => number().prop_map(Err),
    ]
}

fn person() -> impl Strategy<Value = (Result<f64, f64>, Result<f64, f64>, f64)> {
    (
        place(),
        place(),
        prop_oneof![9 => -4.0..4.0f64, 1 => number()],
    )
}

fn params() -> impl Strategy<Value = Value> {
    let names = [
        "w",
        "k_thresh",
        "k_s",
        "turn_cost",
        "person_radius",
        "queue.link_distance",
        "queue.margin",
        "queue.entry_half_width",
        "groups.stride",
        "groups.pair_distance",
        "proxemic_amplitude",
        "proxemic_covariance",
        "proxemic_cutoff",
        "proxemic_factor",
    ];
    (
        proptest::collection::vec((0..names.len(), number()), 0..4),
        prop::option::of(prop_oneof![Just(0u64), 1..200_000u64, Just(u64::MAX)]),
        prop::option::of(prop_oneof![Just(0u64), 1..300u64, Just(10_000_000u64)]),
    )
        .prop_map(move |(kv, exp, ms)| {
            let mut p = serde_json::Map::new();
            for (k, v) in kv {
                // a scenario's knobs are the object params.<scenario>
                match names[k].split_once('.') {
                    Some((sc, field)) => {
                        let o = p.entry(sc).or_insert_with(|| json!({}));
                        o[field] = json!(v);
                    }
                    None => {
                        p.insert(names[k].into(), json!(v));
                    }
                }
            }
            if let Some(e) = exp {
                p.insert("max_expansions".into(), json!(e));
            }
            if let Some(t) = ms {
                p.insert("timeout_ms".into(), json!(t));
            }
            Value::Object(p)
        })
}

fn request() -> impl Strategy<Value = Value> {
    (
        (1u32..40, 1u32..40),
        prop_oneof![4 => Just(1.0), 2 => Just(0.5), 2 => Just(0.1), 1 => Just(0.05), 1 => number()],
        prop_oneof![6 => Just((0.0, 0.0)), 2 => (-30.0..30.0f64, -30.0..30.0f64), 1 => (number(), number())],
        (place(), place(), prop_oneof![9 => -4.0..4.0f64, 1 => number()]),
        (place(), place()),
        proptest::collection::vec(person(), 0..8),
        prop_oneof![
            Just("astar"),
            Just("proxemic"),
            Just("oracle"),
            Just("hplsv")
        ],
        prop_oneof![3 => Just(json!({})), 1 => params()],
        proptest::collection::vec(prop_oneof![6 => Just(0i64), 1 => Just(100), 1 => Just(-1), 1 => Just(50)], 0..6),
    )
        .prop_map(
            |((w, h), res, (ox, oy), (sx, sy, syaw), (gx, gy), people, planner, params, walls)| {
                let at = |c: Result<f64, f64>, o: f64, n: u32| match c {
                    Ok(f) if res.is_finite() => o + f * n as f64 * res,
                    Ok(f) => f,
                    Err(v) => v,
                };
                // occupancy either absent or the right length, obstacles scattered in it
                let data: Option<Vec<i64>> = (!walls.is_empty()).then(|| {
                    let n = (w * h) as usize;
                    (0..n).map(|k| walls[(k * 7 + k / 3) % walls.len()]).collect()
                });
                let mut map = json!({"width": w, "height": h, "resolution": res,
                    "origin": {"x": ox, "y": oy}});
                if let Some(d) = data {
                    map["data"] = json!(d);
                }
                let people: Vec<Value> = people
                    .into_iter()
                    .map(|(x, y, yaw)| json!({"x": at(x, ox, w), "y": at(y, oy, h), "yaw": yaw}))
                    .collect();
                json!({
                    "map": map,
                    "start": {"x": at(sx, ox, w), "y": at(sy, oy, h), "yaw": syaw},
                    "goal": {"x": at(gx, ox, w), "y": at(gy, oy, h)},
                    "people": people,
                    "planner": planner,
                    "params": params,
                    "include_cost_map": true,
                })
            },
        )
}

/// Posts one body to a shared app (a seeded model for hplsv, small limits so 413s happen).
fn plan(body: &Value) -> (StatusCode, Value) {
    thread_local! {
        static APP: (tokio::runtime::Runtime, axum::Router) = {
            let dir = temp_dir("robustness");
            write_test_model(&dir, "m", 1);
            let st = state_with(
                ModelRegistry::open(&dir, ort()),
                Limits { max_cells: 1200, max_social_cells: 800, ..Limits::default() },
                HttpConfig::default(),
            );
            (
                tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap(),
                local_app(st),
            )
        };
    }
    APP.with(|(rt, app)| {
        rt.block_on(async {
            let (s, _, b) = common::send(app, "POST", "/v1/plan", Some(body), None).await;
            (
                s,
                serde_json::from_slice::<Value>(&b).unwrap_or(Value::Null),
            )
        })
    })
}

#[test]
fn the_generated_scenes_reach_every_outcome() {
    // the property below means little if every case were refused at the first field
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = request();
    let mut tally = std::collections::BTreeMap::<u16, usize>::new();
    for _ in 0..300 {
        let body = strategy.new_tree(&mut runner).unwrap().current();
        *tally.entry(plan(&body).0.as_u16()).or_default() += 1;
    }
    assert!(tally.get(&200).copied().unwrap_or(0) >= 30, "{tally:?}");
    assert!(
        tally.contains_key(&413) && tally.contains_key(&422),
        "{tally:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn any_scene_is_planned_or_refused_never_a_panic_or_a_5xx(body in request()) {
        let (status, v) = plan(&body);
        prop_assert!(
            [StatusCode::OK, StatusCode::PAYLOAD_TOO_LARGE, StatusCode::UNPROCESSABLE_ENTITY]
                .contains(&status),
            "{status}: {v} for {body}"
        );
        if status == StatusCode::OK {
            prop_assert!(v["found"].is_boolean());
            let cells = v["cost_map"]["data"].as_array().map_or(0, |d| d.len());
            prop_assert_eq!(cells as u64, body["map"]["width"].as_u64().unwrap() * body["map"]["height"].as_u64().unwrap());
        } else {
            prop_assert!(v["field"].is_string(), "{}: {} for {}", status, v, body);
        }
    }
}

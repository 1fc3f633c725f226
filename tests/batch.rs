//! `POST /v1/plan/batch`: one scene, several plans — each the plan `POST /v1/plan` makes with
//! the same options; the request's faults are the batch's, naming the plan; a plan the server
//! cannot make is that item's problem while the others are planned.

mod common;

use axum::http::StatusCode;
use common::{demo_json, state_with, temp_dir, write_test_model};
use hplsv::http::HttpConfig;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use serde_json::{Value, json};

fn app(registry: ModelRegistry) -> axum::Router {
    common::local_app(state_with(
        registry,
        Limits::default(),
        HttpConfig::default(),
    ))
}

fn no_runtime() -> Runtime {
    Runtime::Unavailable("library missing (test)".into())
}

async fn post(app: &axum::Router, uri: &str, body: &Value) -> (StatusCode, Value) {
    let (s, h, b) = common::send(app, "POST", uri, Some(body), None).await;
    if !s.is_success() {
        assert_eq!(h["content-type"], "application/problem+json", "{s}");
    }
    (s, serde_json::from_slice(&b).unwrap())
}

/// The demo scene's fields with `plans`, and without the single plan's `planner`.
fn batch(plans: Value) -> Value {
    let mut b = demo_json();
    let o = b.as_object_mut().unwrap();
    for k in hplsv::planner::PLAN_OPTION_FIELDS {
        o.remove(k);
    }
    o.insert("plans".into(), plans);
    b
}

/// What a plan is, without its timings (which differ run to run).
fn essence(p: &Value) -> Value {
    json!({
        "found": p["found"], "reason": p["reason"], "path": p["path"], "cost": p["cost"],
        "violations": p["violations"], "expanded": p["expanded"], "params": p["params"],
        "cost_map": p["cost_map"],
    })
}

#[tokio::test]
async fn each_plan_of_a_batch_is_the_plan_its_options_make_alone() {
    let app = app(ModelRegistry::empty(no_runtime()));
    let plans = json!([
        {"planner": "astar"},
        {"planner": "proxemic", "params": {"w": 2.0}},
        {"planner": "oracle", "include_cost_map": true},
        {"planner": "oracle", "params": {"w": 0.0}},
    ]);
    let (s, v) = post(&app, "/v1/plan/batch", &batch(plans.clone())).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let items = v["plans"].as_array().unwrap();
    assert_eq!(items.len(), 4);
    for (i, opts) in plans.as_array().unwrap().iter().enumerate() {
        let mut single = demo_json();
        for (k, val) in opts.as_object().unwrap() {
            single[k] = val.clone();
        }
        let (s, alone) = post(&app, "/v1/plan", &single).await;
        assert_eq!(s, StatusCode::OK, "{alone}");
        assert_eq!(items[i]["planner"], opts["planner"], "item {i} in order");
        assert!(items[i].get("problem").is_none(), "{}", items[i]);
        assert_eq!(essence(&items[i]["plan"]), essence(&alone), "item {i}");
    }
    // the options really differ per plan: each plan used its own weight, and only the plan
    // that asked for the cost map carries one
    assert_eq!(items[2]["plan"]["params"]["w"], 100.0);
    assert_eq!(items[3]["plan"]["params"]["w"], 0.0);
    assert!(items[2]["plan"]["cost_map"].is_object());
    assert!(items[3]["plan"]["cost_map"].is_null());
    assert_eq!(items[1]["plan"]["params"]["w"], 2.0);
}

#[tokio::test]
async fn a_batch_s_faults_are_its_4xx_naming_the_plan_they_belong_to() {
    let app = app(ModelRegistry::empty(no_runtime()));
    let nine: Vec<Value> = (0..9).map(|_| json!({"planner": "astar"})).collect();
    let mut off_map = batch(json!([{"planner": "astar"}, {"planner": "oracle"}]));
    off_map["start"] = json!({"x": -5.0, "y": 2.5, "yaw": 0.0});
    let mut with_planner = batch(json!([{"planner": "astar"}]));
    with_planner["planner"] = json!("oracle");
    let cases: Vec<(&str, Value, StatusCode, Option<&str>)> = vec![
        (
            "no plans",
            batch(json!([])),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("plans"),
        ),
        (
            "nine plans",
            batch(json!(nine)),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("plans"),
        ),
        (
            "an unknown option",
            batch(json!([{"planner": "astar"}, {"planner": "astar", "bogus": 1}])),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("plans[1].bogus"),
        ),
        (
            "a plan's param out of range",
            batch(json!([{"planner": "astar"}, {"planner": "oracle", "params": {"w": -1.0}}])),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("plans[1].params.w"),
        ),
        (
            "an unknown model",
            batch(
                json!([{"planner": "astar"}, {"planner": "astar"}, {"planner": "hplsv", "model": "nope"}]),
            ),
            StatusCode::NOT_FOUND,
            Some("plans[2].model"),
        ),
        (
            "the scene's own fault",
            off_map,
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("start"),
        ),
        (
            "a single plan's planner",
            with_planner,
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("planner"),
        ),
        (
            "plans not a list",
            batch(json!({"planner": "astar"})),
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("plans"),
        ),
    ];
    assert!(!cases.is_empty());
    for (what, body, status, field) in cases {
        let (s, v) = post(&app, "/v1/plan/batch", &body).await;
        assert_eq!(s, status, "{what}: {v}");
        assert_eq!(v["field"].as_str(), field, "{what}: {v}");
        if let Some(f) = field {
            let detail = v["detail"].as_str().unwrap();
            assert!(
                detail.contains(f) || status == StatusCode::NOT_FOUND,
                "{what}: {detail}"
            );
        }
    }
}

#[tokio::test]
async fn a_plan_the_server_cannot_make_is_its_item_s_problem_and_the_others_are_planned() {
    let dir = temp_dir("batch503");
    write_test_model(&dir, "seeded", 3);
    // the card loads, but without ONNX Runtime hplsv cannot run
    let app = app(ModelRegistry::open(&dir, no_runtime()));
    let (s, v) = post(
        &app,
        "/v1/plan/batch",
        &batch(json!([{"planner": "astar"}, {"planner": "hplsv"}, {"planner": "oracle"}])),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let items = v["plans"].as_array().unwrap();
    assert_eq!(items[0]["plan"]["found"], true);
    assert_eq!(items[2]["plan"]["found"], true);
    assert_eq!(items[1]["planner"], "hplsv");
    assert!(items[1]["plan"].is_null());
    assert_eq!(items[1]["problem"]["status"], 503);
    let detail = items[1]["problem"]["detail"].as_str().unwrap();
    assert!(detail.contains("scripts/setup-ort.sh"), "{detail}");
    assert!(
        !detail.contains("library missing (test)"),
        "internal detail leaked: {detail}"
    );
}

/// A batch asked for as `application/x-ndjson`: its request, and the response (headers sent).
async fn stream(app: &axum::Router, body: &Value) -> axum::response::Response {
    use tower::ServiceExt;
    let req = axum::http::Request::post("/v1/plan/batch")
        .header("content-type", "application/json")
        .header("accept", "application/x-ndjson")
        .body(axum::body::Body::from(body.to_string()))
        .unwrap();
    app.clone().oneshot(req).await.unwrap()
}

/// The next line of a streamed body, waiting for its frames.
async fn next_line(body: &mut axum::body::Body, buf: &mut Vec<u8>) -> Option<Value> {
    use http_body_util::BodyExt;
    loop {
        if let Some(at) = buf.iter().position(|&b| b == b'\n') {
            let line: Vec<u8> = buf.drain(..=at).collect();
            return Some(serde_json::from_slice(&line).expect("each line is one JSON object"));
        }
        let frame = body.frame().await?.expect("the stream reads");
        if let Ok(data) = frame.into_data() {
            buf.extend_from_slice(&data);
        }
    }
}

/// Streamed, the batch's items are its JSON answer's, a line each (`index` its place), and
/// every one comes.
#[tokio::test]
async fn a_streamed_batch_has_the_json_batchs_plans_a_line_each() {
    let app = app(ModelRegistry::empty(no_runtime()));
    let body = batch(
        json!([{"planner": "astar"}, {"planner": "oracle"}, {"planner": "proxemic"}, {"planner": "hplsv"}]),
    );
    let (s, whole) = post(&app, "/v1/plan/batch", &body).await;
    assert_eq!(s, StatusCode::OK);
    let res = stream(&app, &body).await;
    assert_eq!(res.status(), StatusCode::OK);
    assert_eq!(res.headers()["content-type"], "application/x-ndjson");
    let mut body = res.into_body();
    let (mut buf, mut items) = (Vec::new(), Vec::new());
    while let Some(v) = next_line(&mut body, &mut buf).await {
        items.push(v);
    }
    assert!(buf.is_empty(), "the stream ends with a whole line");
    assert_eq!(items.len(), 4);
    items.sort_by_key(|v| v["index"].as_u64().unwrap());
    for (k, item) in items.iter().enumerate() {
        let want = &whole["plans"][k];
        assert_eq!(item["index"], k);
        assert_eq!(item["planner"], want["planner"]);
        if want["plan"].is_null() {
            // hplsv without ONNX Runtime: the same problem
            assert_eq!(
                item["problem"]["status"], want["problem"]["status"],
                "{item}"
            );
            assert_eq!(item["problem"]["status"], 503);
            continue;
        }
        for f in [
            "found",
            "path",
            "length_m",
            "travel_cost",
            "cost",
            "violations",
            "expanded",
        ] {
            assert_eq!(item["plan"][f], want["plan"][f], "{k}: {f}");
        }
        assert_eq!(common::check_plans(item), 1);
    }
    // a plan's own 4xx, found after the answer's 200 went out, is its line's problem
    let bad = batch(json!([{"planner": "astar"}, {"planner": "oracle", "params": {"w": -1.0}}]));
    let mut body = stream(&app, &bad).await.into_body();
    let mut lines = Vec::new();
    let mut buf = Vec::new();
    while let Some(v) = next_line(&mut body, &mut buf).await {
        lines.push(v);
    }
    let refused = lines
        .iter()
        .find(|v| v["index"] == 1)
        .expect("the oracle's line");
    assert_eq!(refused["problem"]["status"], 422);
    assert_eq!(refused["problem"]["field"], "plans[1].params.w");
    assert!(
        lines
            .iter()
            .any(|v| v["index"] == 0 && v["plan"]["found"] == true)
    );
}

/// The point of the stream: a fast plan's line arrives while a slow plan still searches, and a
/// client that goes away (drops the stream) stops the slow search. The debug build's stall hook
/// holds every plan that is not small (hplsv here) until it is cancelled.
#[cfg(debug_assertions)]
#[tokio::test]
async fn a_fast_plan_streams_while_a_slow_one_searches_and_dropping_the_stream_cancels_it() {
    let svc = hplsv::planner::PlanService::new(
        std::sync::Arc::new(ModelRegistry::empty(no_runtime())),
        Limits::default(),
    )
    .with_stalled_searches(true);
    let st = hplsv::http::AppState::new(
        svc,
        HttpConfig {
            maps_dir: Some(temp_dir("stream-maps")),
            ..HttpConfig::default()
        },
    );
    let planner = st.planner.clone();
    let app = common::local_app(st);
    let res = stream(
        &app,
        &batch(json!([{"planner": "hplsv"}, {"planner": "astar"}])),
    )
    .await;
    assert_eq!(res.status(), StatusCode::OK);
    let mut body = res.into_body();
    let mut buf = Vec::new();
    let first = next_line(&mut body, &mut buf).await.expect("a line");
    assert_eq!(first["index"], 1, "astar's line comes first: {first}");
    assert_eq!(first["plan"]["found"], true);
    // hplsv is still searching (stalled) while astar's path is out
    assert_eq!(planner.running().0, 1);
    assert_eq!(planner.cancelled(), 0);
    drop(body);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    while planner.cancelled() < 1 || planner.running().0 > 0 {
        assert!(
            std::time::Instant::now() < deadline,
            "the slow search never stopped"
        );
        tokio::time::sleep(std::time::Duration::from_millis(5)).await;
    }
}

//! Fair admission through the router: plan slots go round the clients, the queue is bounded
//! (a 503 with Retry-After beyond it, for a peer's share as for the whole), small plans never
//! wait for a slot, and large responses are held within the response budget until their
//! bodies are taken. Searches stall (the debug build's hook) so that slots stay held until a
//! test lets them go: no outcome depends on the machine's speed.

mod common;

use std::net::SocketAddr;
use std::sync::Arc;

use axum::body::Body;
use axum::extract::connect_info::ConnectInfo;
use axum::http::{Request, StatusCode, header};
use hplsv::http::{AppState, HttpConfig};
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::{Limits, PlanService};
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

#[cfg(debug_assertions)]
const LOCKOUT: std::time::Duration = std::time::Duration::from_secs(20);

fn state(config: HttpConfig, stall: bool) -> AppState {
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let svc = PlanService::new(Arc::new(reg), Limits::default());
    #[cfg(debug_assertions)]
    let svc = svc.with_stalled_searches(stall);
    #[cfg(not(debug_assertions))]
    assert!(!stall, "the stall hook is the debug build's");
    let config = HttpConfig {
        maps_dir: Some(common::temp_dir("admission-maps")),
        ..config
    };
    AppState::new(svc, config)
}

/// A plan across a `side`² map at 0.1 m (not a small plan from 33 cells a side).
fn plan_body(side: usize, extra: Value) -> Value {
    let m = side as f64 * 0.1;
    let mut b = json!({
        "map": {"width": side, "height": side, "resolution": 0.1, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": m * 0.25, "y": m * 0.25, "yaw": 0.0},
        "goal": {"x": m * 0.75, "y": m * 0.75},
        "people": [{"x": m * 0.75, "y": m * 0.25, "yaw": 0.0}],
        "planner": "astar",
    });
    for (k, v) in extra.as_object().unwrap() {
        b[k] = v.clone();
    }
    b
}

fn from(peer: u8, body: &Value) -> Request<Body> {
    let mut req = Request::post("/v1/plan")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(body.to_string()))
        .unwrap();
    req.extensions_mut()
        .insert(ConnectInfo(SocketAddr::from(([127, 0, 0, peer], 40000))));
    req
}

#[cfg(debug_assertions)]
async fn wait_until(mut cond: impl FnMut() -> bool) {
    let deadline = tokio::time::Instant::now() + LOCKOUT;
    while !cond() {
        assert!(tokio::time::Instant::now() < deadline, "never reached");
        tokio::time::sleep(std::time::Duration::from_millis(5)).await;
    }
}

async fn problem(res: axum::response::Response) -> (StatusCode, Option<String>, Value) {
    let status = res.status();
    let retry = res
        .headers()
        .get(header::RETRY_AFTER)
        .map(|v| v.to_str().unwrap().to_string());
    let bytes = res.into_body().collect().await.unwrap().to_bytes();
    (status, retry, serde_json::from_slice(&bytes).unwrap())
}

#[cfg(debug_assertions)]
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_plan_queue_is_bounded_per_peer_and_in_all_and_small_plans_skip_it() {
    let st = state(
        HttpConfig {
            max_concurrent_plans: 1,
            max_queued_plans: 2,
            max_queued_plans_per_peer: 1,
            request_timeout: std::time::Duration::from_secs(120),
            ..HttpConfig::default()
        },
        true,
    );
    let app = hplsv::http::app(st.clone());
    let heavy = plan_body(40, json!({}));
    // peer 1's first plan takes the one slot (and stalls), its second waits
    let running = tokio::spawn(app.clone().oneshot(from(1, &heavy)));
    wait_until(|| st.planner.running().0 == 1).await;
    let queued = tokio::spawn(app.clone().oneshot(from(1, &heavy)));
    wait_until(|| st.plan_slots.queued() == 1).await;
    // a third from peer 1: over its share of the queue, refused at once
    let res = app.clone().oneshot(from(1, &heavy)).await.unwrap();
    let (s, retry, v) = problem(res).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(v["code"], "overloaded", "{v}");
    assert_eq!(retry.as_deref(), Some("1"));
    // another peer still has room; a third finds the queue full
    let other = tokio::spawn(app.clone().oneshot(from(2, &heavy)));
    wait_until(|| st.plan_slots.queued() == 2).await;
    let (s, retry, v) = problem(app.clone().oneshot(from(3, &heavy)).await.unwrap()).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert!(retry.is_some());
    // a small plan from the peer with its share taken takes no slot: answered now
    let small = plan_body(20, json!({}));
    let res = tokio::time::timeout(LOCKOUT, app.clone().oneshot(from(1, &small)))
        .await
        .expect("a small plan waited for a slot")
        .unwrap();
    assert_eq!(res.status(), StatusCode::OK);
    // a batch whose plans cannot all be queued is refused whole
    let batch = json!({
        "map": heavy["map"], "start": heavy["start"], "goal": heavy["goal"],
        "plans": [{"planner": "astar"}, {"planner": "proxemic"}],
    });
    let mut req = Request::post("/v1/plan/batch")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(batch.to_string()))
        .unwrap();
    req.extensions_mut()
        .insert(ConnectInfo(SocketAddr::from(([127, 0, 0, 4], 40000))));
    let (s, _, v) = problem(app.clone().oneshot(req).await.unwrap()).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(v["code"], "overloaded");
    // a waiter that gives up leaves the queue: its place is free again
    other.abort();
    let _ = other.await;
    wait_until(|| st.plan_slots.queued() == 1).await;
    running.abort();
    queued.abort();
}

/// The bytes of a plan with its cost map on a 300² map, as the server sends them.
async fn cost_map_plan(app: &axum::Router) -> axum::response::Response {
    let body = plan_body(
        300,
        json!({"planner": "proxemic", "include_cost_map": true}),
    );
    app.clone().oneshot(from(1, &body)).await.unwrap()
}

/// A cost-map plan as a server with room sends it, and a server whose response budget holds
/// one such answer and a half.
async fn budget_for_one_and_a_half() -> (Value, axum::Router) {
    let roomy = hplsv::http::app(state(HttpConfig::default(), false));
    let res = cost_map_plan(&roomy).await;
    assert_eq!(res.status(), StatusCode::OK);
    let first = res.into_body().collect().await.unwrap().to_bytes();
    let size = first.len();
    assert!(
        size > hplsv::http::respond::LARGE_BYTES,
        "the response ({size} B) is not a large one"
    );
    let st = state(
        HttpConfig {
            response_budget_bytes: size * 3 / 2,
            ..HttpConfig::default()
        },
        false,
    );
    (
        serde_json::from_slice(&first).unwrap(),
        hplsv::http::app(st),
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn large_responses_are_held_within_the_budget_until_their_bodies_are_taken() {
    let (first, app) = budget_for_one_and_a_half().await;
    let held = cost_map_plan(&app).await;
    assert_eq!(held.status(), StatusCode::OK);
    // while its body is not taken, a second does not fit
    let (s, retry, v) = problem(cost_map_plan(&app).await).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(v["code"], "overloaded");
    assert_eq!(retry.as_deref(), Some("1"));
    // a small answer is never held up by it
    let small = app
        .clone()
        .oneshot(from(1, &plan_body(20, json!({}))))
        .await
        .unwrap();
    assert_eq!(small.status(), StatusCode::OK);
    // the first body dropped (its client gone, or read): the budget is back
    drop(held);
    let res = cost_map_plan(&app).await;
    assert_eq!(res.status(), StatusCode::OK);
    let got = res.into_body().collect().await.unwrap().to_bytes();
    // the body sent in pieces is whole: the same cost map, cell for cell
    let v: Value = serde_json::from_slice(&got).unwrap();
    assert!(
        v["cost_map"]["data"]
            .as_array()
            .is_some_and(|d| !d.is_empty())
    );
    assert_eq!(v["cost_map"], first["cost_map"]);
    assert_eq!(v["path"], first["path"]);
}

/// A streamed batch of `plans` on the 300² scene, asked for as NDJSON.
fn stream_request(plans: Value) -> Request<Body> {
    let scene = plan_body(300, json!({}));
    let batch = json!({
        "map": scene["map"], "start": scene["start"], "goal": scene["goal"], "people": scene["people"],
        "plans": plans,
    });
    let mut req = Request::post("/v1/plan/batch")
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::ACCEPT, "application/x-ndjson")
        .body(Body::from(batch.to_string()))
        .unwrap();
    req.extensions_mut()
        .insert(ConnectInfo(SocketAddr::from(([127, 0, 0, 2], 40000))));
    req
}

/// The streamed lines of a body read to its end.
async fn lines(body: Body) -> Vec<Value> {
    let bytes = body.collect().await.unwrap().to_bytes();
    bytes
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .map(|l| serde_json::from_slice(l).unwrap())
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_streamed_batchs_large_lines_are_held_within_the_budget_as_json_answers_are() {
    let (first, app) = budget_for_one_and_a_half().await;
    let size = first.to_string().len();
    let cost = json!([{"planner": "proxemic", "include_cost_map": true}]);
    // a streamed cost map not yet taken by its client holds the budget: a JSON one does not fit
    let res = app
        .clone()
        .oneshot(stream_request(cost.clone()))
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::OK);
    let mut body = res.into_body();
    let piece = body.frame().await.unwrap().unwrap().into_data().unwrap();
    assert!(
        piece.len() < size,
        "sent in pieces: {} of {size} B",
        piece.len()
    );
    let (s, retry, v) = problem(cost_map_plan(&app).await).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(v["code"], "overloaded");
    assert_eq!(retry.as_deref(), Some("1"));
    // the rest of the line, whole: the same cost map as the single plan's
    let mut rest = piece.to_vec();
    rest.extend_from_slice(&body.collect().await.unwrap().to_bytes());
    let item: Value = serde_json::from_slice(rest.strip_suffix(b"\n").unwrap()).unwrap();
    assert_eq!(item["plan"]["cost_map"], first["cost_map"]);
    // taken: the budget is back
    assert_eq!(cost_map_plan(&app).await.status(), StatusCode::OK);
    // and a JSON answer held, a streamed cost map finds no room: that line is its 503, while a
    // small line beside it is sent
    let held = cost_map_plan(&app).await;
    assert_eq!(held.status(), StatusCode::OK);
    let res = app
        .clone()
        .oneshot(stream_request(
            json!([{"planner": "astar"}, {"planner": "proxemic", "include_cost_map": true}]),
        ))
        .await
        .unwrap();
    let items = lines(res.into_body()).await;
    assert_eq!(items.len(), 2);
    let by = |i: u64| items.iter().find(|it| it["index"] == i).unwrap();
    assert_eq!(by(0)["plan"]["found"], true);
    assert_eq!(by(1)["problem"]["code"], "overloaded", "{}", by(1));
    drop(held);
}

/// A batch whose items are large is joined off the runtime and sent whole: the same plan as
/// one request makes, each item in its place.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_large_batch_is_joined_whole() {
    let app = hplsv::http::app(state(HttpConfig::default(), false));
    let single = cost_map_plan(&app).await;
    let single: Value =
        serde_json::from_slice(&single.into_body().collect().await.unwrap().to_bytes()).unwrap();
    let scene = plan_body(300, json!({}));
    let batch = json!({
        "map": scene["map"], "start": scene["start"], "goal": scene["goal"], "people": scene["people"],
        "plans": [{"planner": "astar"}, {"planner": "proxemic", "include_cost_map": true}],
    });
    let mut req = Request::post("/v1/plan/batch")
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(batch.to_string()))
        .unwrap();
    req.extensions_mut()
        .insert(ConnectInfo(SocketAddr::from(([127, 0, 0, 1], 40000))));
    let res = app.clone().oneshot(req).await.unwrap();
    assert_eq!(res.status(), StatusCode::OK);
    let bytes = res.into_body().collect().await.unwrap().to_bytes();
    assert!(bytes.len() > hplsv::http::respond::LARGE_BYTES);
    let v: Value = serde_json::from_slice(&bytes).unwrap();
    let plans = v["plans"].as_array().unwrap();
    assert_eq!(plans.len(), 2);
    assert_eq!(plans[0]["planner"], "astar");
    assert_eq!(plans[1]["planner"], "proxemic");
    assert_eq!(plans[1]["plan"]["cost_map"], single["cost_map"]);
    assert_eq!(plans[1]["plan"]["path"], single["path"]);
}

//! Helpers shared by the integration tests: scenes, ONNX Runtime, test models and the app.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use hplsv::http::{AppState, HttpConfig};
use hplsv::model::{ModelCard, ModelRegistry, Runtime, runtime};
use hplsv::nn::Mlp;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scene::{Pose, Scene};
use serde_json::json;

pub const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// The paper's demo: 30×30 at 1 m, goal at the centre cell (15, 15), two people above it
/// with one free cell between each, all facing +y (towards the head of the queue).
pub fn demo_scene(start: (f64, f64)) -> Scene {
    let mut s = hplsv::scenes::demo_scene();
    s.start = Pose {
        x: start.0,
        y: start.1,
        yaw: 0.0,
    };
    s
}

pub fn demo_json() -> serde_json::Value {
    serde_json::to_value(PlanRequest::from_scene(
        demo_scene((2.5, 2.5)),
        PlannerKind::Oracle,
    ))
    .unwrap()
}

/// The library the setup script installs, or $ORT_DYLIB_PATH.
pub fn ort_dylib() -> PathBuf {
    match std::env::var_os("ORT_DYLIB_PATH") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join(runtime::DEFAULT_DYLIB),
    }
}

/// ONNX Runtime for tests that need it; fails loudly (these tests must run, not skip).
pub fn ort() -> Runtime {
    let rt = runtime::init(&ort_dylib());
    if let Some(why) = rt.unavailable_reason() {
        panic!("ONNX Runtime is needed by this test: {why}; run scripts/setup-ort.sh first");
    }
    rt
}

/// Layer widths of the test network: the contract's D inputs, 4 outputs.
pub fn test_widths() -> Vec<usize> {
    vec![hplsv::features::LAYOUT.dim, 32, 32, 4]
}

pub fn card(id: &str, onnx: &str) -> ModelCard {
    let l = hplsv::features::LAYOUT;
    serde_json::from_value(json!({
        "id": id,
        "scenario": "queue",
        "description": "test network with seeded weights (not trained)",
        "onnx": onnx,
        "features": {"layout": l.name, "version": l.version, "dim": l.dim, "slots": l.slots},
        "actions": ["forward", "backward", "turn_left", "turn_right"],
        "k_s": 1.0,
        "w": 10.0,
        "k_thresh": 0.5,
        "gamma": 0.97,
        "horizon_m": 3.0,
        "training": {"kind": "none: seeded weights for tests"},
        "evaluation": {}
    }))
    .unwrap()
}

/// Writes a seeded test network and its card into `dir`; returns the network.
pub fn write_test_model(dir: &Path, id: &str, seed: u64) -> Mlp {
    let mlp = Mlp::seeded(&test_widths(), seed);
    let onnx = format!("{id}.onnx");
    std::fs::write(dir.join(&onnx), mlp.to_onnx("hplsv-tests")).unwrap();
    std::fs::write(
        dir.join(format!("{id}.json")),
        serde_json::to_vec_pretty(&card(id, &onnx)).unwrap(),
    )
    .unwrap();
    // the first model written is pinned as the default, as a user setting up a directory would
    let default = dir.join(hplsv::model::DEFAULT_FILE);
    if !default.exists() {
        std::fs::write(default, format!("{id}\n")).unwrap();
    }
    mlp
}

/// A fresh temporary directory under the target dir.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
        "{name}-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn state_with(registry: ModelRegistry, limits: Limits, config: HttpConfig) -> AppState {
    AppState::new(PlanService::new(Arc::new(registry), limits), config)
}

/// The app as a client on this machine (loopback) sees it: with no admin token, the mutating
/// routes are open to such clients only.
pub fn local_app(state: AppState) -> axum::Router {
    hplsv::http::app(state).layer(axum::extract::connect_info::MockConnectInfo(
        std::net::SocketAddr::from(([127, 0, 0, 1], 40000)),
    ))
}

/// One request through the router with `oneshot`: a JSON body when given (with its content
/// type), an optional bearer token; returns the status, the headers and the body bytes.
pub async fn send(
    app: &axum::Router,
    method: &str,
    uri: &str,
    body: Option<&serde_json::Value>,
    bearer: Option<&str>,
) -> (axum::http::StatusCode, axum::http::HeaderMap, Vec<u8>) {
    use axum::http::header;
    use http_body_util::BodyExt;
    use tower::ServiceExt;
    let mut req = axum::http::Request::builder().method(method).uri(uri);
    if body.is_some() {
        req = req.header(header::CONTENT_TYPE, "application/json");
    }
    if let Some(t) = bearer {
        req = req.header(header::AUTHORIZATION, format!("Bearer {t}"));
    }
    let req = req
        .body(
            body.map(|b| axum::body::Body::from(b.to_string()))
                .unwrap_or_else(axum::body::Body::empty),
        )
        .unwrap();
    let res = app.clone().oneshot(req).await.unwrap();
    let status = res.status();
    let headers = res.headers().clone();
    let bytes = res.into_body().collect().await.unwrap().to_bytes().to_vec();
    if let Ok(v) = serde_json::from_slice::<serde_json::Value>(&bytes) {
        check_plans(&v);
    }
    (status, headers, bytes)
}

/// Holds every plan found anywhere in a response body (a plan, a batch's items) to its fields'
/// meaning: `length_m` is the sum of the path's segment lengths, to 1 mm; returns how many
/// plans it checked. Every router test's response goes through it.
pub fn check_plans(v: &serde_json::Value) -> usize {
    match v {
        serde_json::Value::Object(o) => {
            let mut n = 0;
            if let (Some(len), Some(path)) = (
                o.get("length_m").and_then(|l| l.as_f64()),
                o.get("path").and_then(|p| p.as_array()),
            ) {
                assert!(
                    (len - path_length(path)).abs() < 1e-3,
                    "length_m {len} is not the path's length {}",
                    path_length(path)
                );
                n += 1;
            }
            n + o.values().map(check_plans).sum::<usize>()
        }
        serde_json::Value::Array(a) => a.iter().map(check_plans).sum(),
        _ => 0,
    }
}

/// The sum of a JSON path's segment lengths, pose to pose, metres.
pub fn path_length(path: &[serde_json::Value]) -> f64 {
    path.windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let d = |k: &str| b[k].as_f64().unwrap() - a[k].as_f64().unwrap();
            d("x").hypot(d("y"))
        })
        .sum()
}

/// `params` for the paper's point robot (`PlanParams::point_robot`): the scenes of the
/// evaluation sets and presets at their own scale, with no footprint or inflation.
pub fn point_robot() -> serde_json::Value {
    serde_json::to_value(hplsv::planner::PlanParams::point_robot())
        .expect("params serialise")
        .as_object()
        .expect("an object")
        .iter()
        .filter(|(_, v)| !v.is_null())
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// Every registered scenario's parameters after defaults, as its own reading of an empty scene
/// reports them (`params_used`).
pub fn scenario_defaults() -> Vec<(&'static str, serde_json::Map<String, serde_json::Value>)> {
    let geometry = hplsv::grid::Geometry {
        width: 4,
        height: 4,
        resolution: 1.0,
        origin: hplsv::grid::Vec2::new(0.0, 0.0),
    };
    let input = hplsv::scenario::SceneInput {
        goal: hplsv::grid::Vec2::new(2.0, 2.0),
        people: &[],
        geometry: &geometry,
        ahead_s: 0.0,
    };
    hplsv::scenario::all()
        .iter()
        .map(|s| {
            let used = s.analyse(&input, None).expect("defaults").params_used();
            (s.name(), used.as_object().expect("an object").clone())
        })
        .collect()
}

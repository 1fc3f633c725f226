//! Operations: `/metrics` scraped after real plans, request ids accepted, generated and echoed,
//! CORS off by default and on for configured origins, and the JSON log format.

mod common;

use axum::http::{Request, StatusCode};
use hplsv::http::HttpConfig;
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use http_body_util::BodyExt;
use serde_json::json;
use tower::ServiceExt;

fn app(config: HttpConfig) -> axum::Router {
    let dir = common::temp_dir("ops");
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(dir),
        ..config
    };
    common::local_app(common::state_with(reg, Limits::default(), config))
}

async fn text(app: &axum::Router, uri: &str) -> (StatusCode, String, String) {
    let res = app
        .clone()
        .oneshot(Request::get(uri).body(axum::body::Body::empty()).unwrap())
        .await
        .unwrap();
    let status = res.status();
    let ct = res
        .headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    let body = res.into_body().collect().await.unwrap().to_bytes();
    (status, ct, String::from_utf8(body.to_vec()).unwrap())
}

/// The value of one sample line (`name{labels} value`), if present.
fn sample(metrics: &str, line_start: &str) -> Option<f64> {
    metrics
        .lines()
        .find(|l| l.starts_with(line_start))
        .and_then(|l| l.rsplit(' ').next()?.parse().ok())
}

#[tokio::test]
async fn metrics_count_plans_by_planner_and_outcome() {
    let app = app(HttpConfig::default());
    let mut plan = common::demo_json();
    for planner in ["astar", "astar", "oracle"] {
        plan["planner"] = json!(planner);
        let (s, _, _) = common::send(&app, "POST", "/v1/plan", Some(&plan), None).await;
        assert_eq!(s, StatusCode::OK);
    }
    // a wall round the goal: unreachable
    let mut walled = common::demo_json();
    let (w, h) = (30usize, 30usize);
    let mut data = vec![0i64; w * h];
    for (i, j) in [
        (14, 14),
        (15, 14),
        (16, 14),
        (14, 15),
        (16, 15),
        (14, 16),
        (15, 16),
        (16, 16),
    ] {
        data[i + j * w] = 100;
    }
    walled["map"]["data"] = json!(data);
    walled["planner"] = json!("astar");
    walled["people"] = json!([]);
    let (s, _, b) = common::send(&app, "POST", "/v1/plan", Some(&walled), None).await;
    assert_eq!(s, StatusCode::OK, "{}", String::from_utf8_lossy(&b));
    let mut bad = common::demo_json();
    bad["planner"] = json!("oracle");
    bad["map"]["resolution"] = json!(0);
    let (s, _, _) = common::send(&app, "POST", "/v1/plan", Some(&bad), None).await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY);
    let (s, _, _) = common::send(&app, "GET", "/no/such/page", None, None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);

    let (s, ct, m) = text(&app, "/metrics").await;
    assert_eq!(s, StatusCode::OK);
    assert!(ct.starts_with("application/openmetrics-text"), "{ct}");
    assert!(m.trim_end().ends_with("# EOF"));
    let count = |l: &str| sample(&m, l).unwrap_or_else(|| panic!("no {l} in\n{m}"));
    assert_eq!(
        count(r#"hplsv_plans_total{planner="astar",outcome="found"}"#),
        2.0
    );
    assert_eq!(
        count(r#"hplsv_plans_total{planner="oracle",outcome="found"}"#),
        1.0
    );
    assert_eq!(
        count(r#"hplsv_plans_total{planner="astar",outcome="unreachable"}"#),
        1.0
    );
    assert_eq!(
        count(r#"hplsv_plans_total{planner="oracle",outcome="invalid"}"#),
        1.0
    );
    assert_eq!(
        count(r#"hplsv_plan_duration_seconds_count{planner="astar"}"#),
        3.0
    );
    assert!(count(r#"hplsv_plan_expansions_sum{planner="oracle"}"#) > 10.0);
    // small plans take no slot (they run at once), so none waited for one
    assert_eq!(count("hplsv_plan_slot_wait_seconds_count"), 0.0);
    // routes by template; unmatched paths share one label, so scans cannot grow the series
    assert_eq!(
        count(r#"hplsv_http_requests_total{method="POST",route="/v1/plan",status="200"}"#),
        4.0
    );
    assert_eq!(
        count(r#"hplsv_http_requests_total{method="GET",route="unmatched",status="404"}"#),
        1.0
    );
    for gauge in [
        "hplsv_plans_running",
        "hplsv_models_available",
        "hplsv_maps_stored",
    ] {
        assert_eq!(count(&format!("{gauge} ")), 0.0, "{gauge}");
    }
    assert!(m.contains(r#"hplsv_training_jobs{state="running"} 0"#));
    // the oracle's table was built (miss); nothing was cached yet for the first astar plans
    assert!(count(r#"hplsv_cost_cache_total{result="miss"}"#) >= 1.0);
}

async fn request_id_of(app: &axum::Router, given: Option<&str>) -> String {
    let mut req = Request::get("/healthz");
    if let Some(id) = given {
        req = req.header("x-request-id", id);
    }
    let res = app
        .clone()
        .oneshot(req.body(axum::body::Body::empty()).unwrap())
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::OK);
    res.headers()
        .get("x-request-id")
        .expect("every response has an id")
        .to_str()
        .unwrap()
        .to_string()
}

#[tokio::test]
async fn metrics_labels_stay_bounded_whatever_the_request_methods() {
    let app = app(HttpConfig::default());
    for k in 0..40 {
        let req = Request::builder()
            .method(format!("X-RANDOM-{k}").as_str())
            .uri(format!("/no/such/path/{k}"))
            .body(axum::body::Body::empty())
            .unwrap();
        let _ = app.clone().oneshot(req).await.unwrap();
    }
    // a request is counted once answered: the second scrape shows the first
    let _ = text(&app, "/metrics").await;
    let (_, _, m) = text(&app, "/metrics").await;
    assert!(!m.contains("X-RANDOM"), "a method became a label");
    let other: Vec<&str> = m
        .lines()
        .filter(|l| l.starts_with("hplsv_http_requests_total{") && l.contains("method=\"other\""))
        .collect();
    assert_eq!(other.len(), 1, "{other:?}");
    assert_eq!(sample(&m, other[0].split(' ').next().unwrap()), Some(40.0));
    // the standard ones keep their names
    assert!(m.contains("method=\"GET\""));
    // and a scrape's size does not depend on the methods or the paths seen
    for k in 40..400 {
        let req = Request::builder()
            .method(format!("Y-{k}").as_str())
            .uri(format!("/other/{k}"))
            .body(axum::body::Body::empty())
            .unwrap();
        let _ = app.clone().oneshot(req).await.unwrap();
    }
    let (_, _, again) = text(&app, "/metrics").await;
    let series = |t: &str| t.lines().filter(|l| !l.starts_with('#')).count();
    assert_eq!(
        series(&again),
        series(&m),
        "new series from new methods or paths"
    );
}

#[tokio::test]
async fn metrics_have_process_and_build_figures_and_buckets_past_the_plan_timeout() {
    let app = app(HttpConfig::default());
    let (_, _, m) = text(&app, "/metrics").await;
    let rss = sample(&m, "process_resident_memory_bytes").expect("resident memory");
    assert!(rss > 1e6, "{rss}");
    assert!(sample(&m, "process_open_fds").unwrap() >= 3.0);
    assert!(sample(&m, "process_threads").unwrap() >= 1.0);
    assert!(sample(&m, "process_cpu_seconds_total").unwrap() > 0.0);
    assert!(sample(&m, "process_start_time_seconds").unwrap() > 1.7e9);
    let build = format!(
        "hplsv_build_info{{version=\"{}\"}}",
        env!("CARGO_PKG_VERSION")
    );
    assert_eq!(sample(&m, &build), Some(1.0), "{m}");
    // the latency buckets reach past the longest plan timeout (30 s by default)
    let top = m
        .lines()
        .filter(|l| l.starts_with("hplsv_plan_slot_wait_seconds_bucket{le=\""))
        .filter_map(|l| l.split('"').nth(1)?.parse::<f64>().ok())
        .fold(0.0, f64::max);
    let cap = hplsv::planner::Limits::default().max_timeout_ms as f64 / 1e3;
    assert!(
        top >= cap,
        "the top bucket {top} s is under the {cap} s cap"
    );
    // one EOF, at the end (two registries are written)
    assert_eq!(m.matches("# EOF").count(), 1);
    assert!(m.trim_end().ends_with("# EOF"));
}

#[tokio::test]
async fn request_ids_are_echoed_or_generated() {
    let app = app(HttpConfig::default());
    assert_eq!(
        request_id_of(&app, Some("robot-7/plan-42")).await,
        "robot-7/plan-42"
    );
    let generated = request_id_of(&app, None).await;
    assert!(uuid::Uuid::parse_str(&generated).is_ok(), "{generated}");
    assert_ne!(generated, request_id_of(&app, None).await);
    // ids that cannot go into a log line as they are get replaced
    for bad in ["x".repeat(200), "has space".to_string(), String::new()] {
        let got = request_id_of(&app, Some(&bad)).await;
        assert_ne!(got, bad);
        assert!(uuid::Uuid::parse_str(&got).is_ok(), "{got}");
    }
    // problems carry it too
    let res = app
        .clone()
        .oneshot(
            Request::post("/v1/plan")
                .header("content-type", "application/json")
                .header("x-request-id", "bad-body-1")
                .body(axum::body::Body::from("{"))
                .unwrap(),
        )
        .await
        .unwrap();
    assert_eq!(res.status(), StatusCode::BAD_REQUEST);
    assert_eq!(res.headers()["x-request-id"], "bad-body-1");
}

async fn preflight(app: &axum::Router, origin: &str) -> (StatusCode, Option<String>) {
    let res = app
        .clone()
        .oneshot(
            Request::options("/v1/plan")
                .header("origin", origin)
                .header("access-control-request-method", "POST")
                .header("access-control-request-headers", "content-type")
                .body(axum::body::Body::empty())
                .unwrap(),
        )
        .await
        .unwrap();
    let allow = res
        .headers()
        .get("access-control-allow-origin")
        .map(|v| v.to_str().unwrap().to_string());
    (res.status(), allow)
}

#[tokio::test]
async fn cors_is_off_by_default_and_on_for_configured_origins() {
    let off = app(HttpConfig::default());
    let (s, allow) = preflight(&off, "https://ops.example.org").await;
    assert_eq!(s, StatusCode::METHOD_NOT_ALLOWED);
    assert_eq!(allow, None);

    let on = app(HttpConfig {
        cors_origins: vec!["https://ops.example.org".into()],
        ..HttpConfig::default()
    });
    let (s, allow) = preflight(&on, "https://ops.example.org").await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(allow.as_deref(), Some("https://ops.example.org"));
    let (_, allow) = preflight(&on, "https://evil.example.com").await;
    assert_eq!(allow, None);
    // a real request from the origin gets the header, and can read the request id
    let res = on
        .clone()
        .oneshot(
            Request::get("/healthz")
                .header("origin", "https://ops.example.org")
                .body(axum::body::Body::empty())
                .unwrap(),
        )
        .await
        .unwrap();
    assert_eq!(
        res.headers()["access-control-allow-origin"],
        "https://ops.example.org"
    );
    assert!(
        res.headers()["access-control-expose-headers"]
            .to_str()
            .unwrap()
            .contains("x-request-id")
    );

    let any = app(HttpConfig {
        cors_origins: vec!["*".into()],
        ..HttpConfig::default()
    });
    assert_eq!(preflight(&any, "https://a.b").await.1.as_deref(), Some("*"));

    for bad in ["ops.example.org", "https://x.org/", "https://x.org/path"] {
        assert!(hplsv::http::ops::cors(&[bad.to_string()]).is_err(), "{bad}");
    }
}

#[test]
fn json_logs_are_one_object_a_line_with_the_request_id() {
    use std::io::{BufRead, BufReader};
    let dir = common::temp_dir("ops-log");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_hplsv"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--frontend-dir",
            "/nonexistent",
            "--log-format",
            "json",
        ])
        .arg("--models-dir")
        .arg(&dir)
        .env("ORT_DYLIB_PATH", common::ort_dylib())
        .env_remove("RUST_LOG")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // the address is in the `listening` event: in JSON mode nothing but JSON is written, on
    // either stream (a collector that merges them saw a plain "hplsv listening on" line)
    let mut log = BufReader::new(child.stderr.take().unwrap());
    let mut err = String::new();
    let base = loop {
        let mut l = String::new();
        assert!(
            log.read_line(&mut l).unwrap() > 0,
            "the log ended before the listening line: {err}"
        );
        err.push_str(&l);
        let v: serde_json::Value =
            serde_json::from_str(&l).unwrap_or_else(|e| panic!("{e}: {l:?}"));
        if v["message"] == "listening" {
            break v["url"].as_str().unwrap().to_string();
        }
    };
    assert!(base.starts_with("http://127.0.0.1:"), "{base}");
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into();
    let res = agent
        .get(format!("{base}/healthz"))
        .header("x-request-id", "log-test-77")
        .call()
        .unwrap();
    assert_eq!(res.status().as_u16(), 200);
    // read the log until the request's access line has been written (the event), then stop
    loop {
        let mut l = String::new();
        assert!(
            log.read_line(&mut l).unwrap() > 0,
            "the log ended before the access line: {err}"
        );
        err.push_str(&l);
        if l.contains("log-test-77") && l.contains("\"status\"") {
            break;
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    let mut out = String::new();
    std::io::Read::read_to_string(&mut child.stdout.take().unwrap(), &mut out).unwrap();
    assert_eq!(out, "", "stdout in JSON mode");
    let lines: Vec<serde_json::Value> = err
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l:?}")))
        .collect();
    assert!(!lines.is_empty());
    let access = lines
        .iter()
        .find(|v| v["span"]["id"] == "log-test-77")
        .unwrap_or_else(|| panic!("no access log line for the request in {err}"));
    assert_eq!(access["level"], "INFO");
    assert_eq!(access["status"], 200);
    // the latency is a number (it was the string "268496 μs")
    assert!(
        access["latency_ms"].as_f64().is_some_and(|ms| ms >= 0.0),
        "{access}"
    );
    // to the microsecond, as the clock is read: 1.558, not 1.5579420000000002
    let ms = access["latency_ms"].to_string();
    assert!(
        ms.split_once('.').is_none_or(|(_, frac)| frac.len() <= 3),
        "latency_ms {ms}"
    );
    assert_eq!(access["span"]["path"], "/healthz");
    // no terminal colour codes in a log written to a pipe
    assert!(!err.contains('\u{1b}'));
}

//! End to end: the real `hplsv` binary, started as a user would, over real HTTP.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{demo_json, ort_dylib, temp_dir, write_test_model};
use serde_json::{Value, json};

struct Server {
    child: Child,
    base: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(models_dir: &std::path::Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hplsv"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--frontend-dir",
            "/nonexistent",
        ])
        .arg("--models-dir")
        .arg(models_dir)
        .env("ORT_DYLIB_PATH", ort_dylib())
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the hplsv binary starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let base = line
        .trim()
        .strip_prefix("hplsv listening on ")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"))
        .to_string();
    Server { child, base }
}

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(30)))
        .build()
        .into()
}

fn post(a: &ureq::Agent, url: &str, body: String) -> (u16, String, Value) {
    let mut res = a
        .post(url)
        .header("content-type", "application/json")
        .send(body)
        .unwrap();
    let ct = res
        .headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    let text = res.body_mut().read_to_string().unwrap();
    (
        res.status().as_u16(),
        ct,
        serde_json::from_str(&text).unwrap_or(Value::Null),
    )
}

fn get(a: &ureq::Agent, url: &str) -> (u16, Value) {
    let mut res = a.get(url).call().unwrap();
    let text = res.body_mut().read_to_string().unwrap();
    (
        res.status().as_u16(),
        serde_json::from_str(&text).unwrap_or(Value::Null),
    )
}

#[test]
fn real_server_plans_reports_errors_and_stops_on_sigterm() {
    let dir = temp_dir("e2e");
    write_test_model(&dir, "seeded", 21);
    let mut server = start(&dir);
    let a = agent();
    let base = server.base.clone();

    assert_eq!(
        get(&a, &format!("{base}/healthz")),
        (200, json!({"status": "ok"}))
    );
    let (s, ready) = get(&a, &format!("{base}/readyz"));
    assert_eq!(s, 200);
    assert_eq!(ready["status"], "ready", "{ready}");

    for planner in ["astar", "proxemic", "oracle", "hplsv"] {
        let mut body = demo_json();
        body["planner"] = json!(planner);
        body["start"] = json!({"x": 15.5, "y": 27.5, "yaw": -1.57});
        let (s, ct, v) = post(&a, &format!("{base}/v1/plan"), body.to_string());
        assert_eq!(s, 200, "{planner}: {v}");
        assert_eq!(ct, "application/json");
        assert_eq!(v["found"], true);
        if planner == "astar" {
            assert!(v["queue_violations"].as_u64().unwrap() > 0);
        }
        if planner == "oracle" {
            assert_eq!(v["queue_violations"], 0);
        }
    }

    let (s, ct, v) = post(&a, &format!("{base}/v1/plan"), "{\"map\": [".into());
    assert_eq!((s, ct.as_str()), (400, "application/problem+json"));
    assert_eq!(v["status"], 400);

    let (s, models) = get(&a, &format!("{base}/v1/models"));
    assert_eq!(s, 200);
    assert_eq!(models["models"][0]["card"]["id"], "seeded");
    let (s, doc) = get(&a, &format!("{base}/openapi.json"));
    assert_eq!(s, 200);
    assert_eq!(
        doc,
        serde_json::from_str::<Value>(include_str!("../openapi/openapi.json")).unwrap()
    );

    // SIGTERM: graceful shutdown, exit status 0
    let pid = server.child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let t0 = Instant::now();
    loop {
        if let Some(status) = server.child.try_wait().unwrap() {
            assert!(status.success(), "exit status {status}");
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "server did not stop on SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

//! End to end: the real `hplsv` binary, started as a user would, over real HTTP.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::{demo_json, ort_dylib, temp_dir, write_test_model};
use serde_json::{Value, json};

/// Tests that time the server, or that load the whole machine, take this lock: a timing
/// assertion must not share the two CI cores with a burst of 2048² searches.
static MACHINE: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn machine() -> std::sync::MutexGuard<'static, ()> {
    MACHINE.lock().unwrap_or_else(|p| p.into_inner())
}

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
    start_with(models_dir, &[])
}

fn start_with(models_dir: &std::path::Path, extra: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hplsv"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--frontend-dir",
            "/nonexistent",
        ])
        .args(extra)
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
            assert!(v["violations"].as_u64().unwrap() > 0);
        }
        if planner == "oracle" {
            assert_eq!(v["violations"], 0);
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
            t0.elapsed() < Duration::from_secs(60),
            "server did not stop on SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A `side`² free map at 5 cm with a wall across the middle, open only at the far end: plain A*
/// with the straight-line heuristic floods most of it, so the search outlives a short request
/// timeout (the obstacle-aware heuristic would find the gap in a fraction of that).
fn walled_plan(side: usize) -> String {
    let mut data = vec!["0"; side * side];
    for cell in data.iter_mut().skip((side / 2) * side).take(side - 2) {
        *cell = "100";
    }
    format!(
        r#"{{"map":{{"width":{side},"height":{side},"resolution":0.05,"data":[{}]}},"start":{{"x":0.5,"y":0.5,"yaw":0}},"goal":{{"x":0.5,"y":{}}},"planner":"astar","params":{{"timeout_ms":30000,"max_expansions":50000000,"heuristic":"euclidean"}}}}"#,
        data.join(","),
        side as f64 * 0.05 - 0.5
    )
}

/// Polls `/readyz` until `done` holds of it, for at most five minutes (a deadline for a hung
/// server, not a measurement: the event waited for is what `done` checks), and returns it.
fn ready_when(base: &str, done: impl Fn(&Value) -> bool) -> Value {
    let a = agent();
    let t0 = Instant::now();
    loop {
        let (_, ready) = get(&a, &format!("{base}/readyz"));
        if done(&ready) {
            return ready;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "the server never got there: {ready}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Polls `ok` until it holds, for at most ten minutes (a deadline for a server that never gets
/// there, not a measurement).
fn eventually(what: &str, mut ok: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !ok() {
        assert!(
            t0.elapsed() < Duration::from_secs(600),
            "{what} never happened"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Follows a training job on `base` until it is no longer running; its final status.
fn job_end(a: &ureq::Agent, base: &str, job: &Value) -> Value {
    let url = format!("{base}/v1/train/{}", job["id"].as_str().unwrap());
    let mut last = Value::Null;
    eventually("the job's end", || {
        last = get(a, &url).1;
        last["state"] != "running"
    });
    last
}

/// Whether the server has closed a connection (end of stream now), not reading or waiting.
fn closed_by_server(s: &mut std::net::TcpStream) -> bool {
    use std::io::Read;
    s.set_nonblocking(true).unwrap();
    let mut buf = [0u8; 4096];
    let closed = loop {
        match s.read(&mut buf) {
            Ok(0) => break true,
            Ok(_) => continue,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break false,
            Err(_) => break true,
        }
    };
    s.set_nonblocking(false).unwrap();
    closed
}

/// The server's resident and peak resident memory, MiB, from /proc.
fn rss_mib(pid: u32) -> (u64, u64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let field = |name: &str| -> u64 {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.split_whitespace().next())
            .and_then(|v| v.parse::<u64>().ok())
            .unwrap_or_else(|| panic!("no {name} in /proc/{pid}/status"))
            / 1024
    };
    (field("VmRSS:"), field("VmHWM:"))
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "needs the debug build's --test-stall-searches hook"
)]
fn a_timed_out_plan_stops_and_frees_its_slot() {
    let dir = temp_dir("e2e-timeout");
    // the hook makes every plan too large for the async runtime wait for its cancel: a search
    // that outlasts the request's deadline on any machine, where a big map outlasted it only
    // on a slow enough one
    let srv = start_with(
        &dir,
        &[
            "--request-timeout-ms",
            "800",
            "--max-concurrent-plans",
            "1",
            "--test-stall-searches",
        ],
    );
    let a = agent();
    // 64² cells: planned on a worker (and so stalled); it would take milliseconds otherwise
    let (s, ct, v) = post(&a, &format!("{}/v1/plan", srv.base), walled_plan(64));
    assert_eq!(s, 503, "{v}");
    assert_eq!(ct, "application/problem+json");
    // the abandoned search itself ends, not only its request: it stops as cancelled (had it
    // run on to its path, `plans_cancelled` would stay 0)
    let ready = ready_when(&srv.base, |r| r["plans_running"] == 0);
    // the search did start: the 503 is not a body that timed out before planning
    assert_eq!(ready["plans_running_peak"], 1, "{ready}");
    assert_eq!(ready["plans_cancelled"], 1, "{ready}");
    // and the only slot is free again for the next plan
    let (s, _, v) = post(
        &a,
        &format!("{}/v1/plan", srv.base),
        demo_json().to_string(),
    );
    assert_eq!(s, 200, "{v}");
    let (_, ready) = get(&a, &format!("{}/readyz", srv.base));
    assert_eq!(ready["plans_running"], 0, "{ready}");
    assert_eq!(ready["plans_running_peak"], 1, "{ready}");
    assert_eq!(ready["plans_cancelled"], 1, "{ready}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_burst_of_huge_maps_stays_within_the_slots_and_the_memory_bound() {
    let _machine = machine();
    let dir = temp_dir("e2e-burst");
    let srv = start_with(
        &dir,
        &[
            "--request-timeout-ms",
            "1500",
            "--max-concurrent-plans",
            "2",
        ],
    );
    let body = std::sync::Arc::new(walled_plan(2048));
    let url = format!("{}/v1/plan", srv.base);
    let clients = 16;
    let threads: Vec<_> = (0..clients)
        .map(|_| {
            let (body, url) = (body.clone(), url.clone());
            std::thread::spawn(move || {
                let a = agent();
                (0..2)
                    .map(|_| {
                        // a request not admitted in time is answered and closed before its body
                        // is read: the client may see that as a send error
                        match a
                            .post(&url)
                            .header("content-type", "application/json")
                            .send(body.as_str())
                        {
                            Ok(r) => r.status().as_u16(),
                            Err(_) => 0,
                        }
                    })
                    .collect::<Vec<u16>>()
            })
        })
        .collect();
    let statuses: Vec<u16> = threads
        .into_iter()
        .flat_map(|t| t.join().unwrap())
        .collect();
    assert_eq!(statuses.len(), 2 * clients);
    // how many finish within the time limit depends on the machine (a flood takes ~6 s in the
    // test build here); what is promised holds on any: each is planned, timed out, or refused
    // before its body is read — never another error
    assert!(
        statuses.iter().all(|&s| s == 200 || s == 503 || s == 0),
        "{statuses:?}"
    );
    // every search ends, finished or cancelled, and never more ran at once than the slots
    let ready = ready_when(&srv.base, |r| r["plans_running"] == 0);
    assert!(
        ready["plans_running_peak"].as_u64().unwrap() <= 2,
        "{ready}"
    );
    eprintln!(
        "burst: {} planned, {} timed out, {} refused unread; {ready}",
        statuses.iter().filter(|&&s| s == 200).count(),
        statuses.iter().filter(|&&s| s == 503).count(),
        statuses.iter().filter(|&&s| s == 0).count()
    );
    let (rss, peak) = rss_mib(srv.child.id());
    // the documented bound with these settings (docs/operations.md): 2 GiB
    assert!(peak <= 2048, "peak RSS {peak} MiB");
    assert!(rss <= 512, "RSS after the burst {rss} MiB");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The server's requests in flight now, from its metrics (this request included).
fn in_flight(a: &ureq::Agent, base: &str) -> u64 {
    let mut res = a.get(format!("{base}/metrics")).call().unwrap();
    let text = res.body_mut().read_to_string().unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix("hplsv_http_requests_in_flight "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no hplsv_http_requests_in_flight in {text}"))
}

fn host_port(base: &str) -> String {
    base.trim_start_matches("http://").to_string()
}

#[test]
fn slow_headers_and_bodies_are_cut_off_and_connections_are_capped() {
    use std::io::{Read, Write};
    use std::net::TcpStream;
    let _machine = machine();
    let dir = temp_dir("e2e-conn");
    let srv = start_with(
        &dir,
        &[
            "--header-timeout-ms",
            "500",
            "--body-timeout-ms",
            "500",
            "--max-connections",
            "2",
        ],
    );
    let addr = host_port(&srv.base);

    // the client's own read timeout is a minute: a connection the server does not close ends
    // in a read error here, not in an end of stream
    let patience = Some(Duration::from_secs(60));
    // a request head trickled in: the server closes the connection (the header deadline)
    let mut slow = TcpStream::connect(&addr).unwrap();
    slow.set_read_timeout(patience).unwrap();
    slow.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
        .unwrap();
    let mut buf = Vec::new();
    assert!(
        slow.read_to_end(&mut buf).is_ok(),
        "the server kept a half-sent request head open"
    );

    // an idle keep-alive connection is closed after the same deadline
    let mut idle = TcpStream::connect(&addr).unwrap();
    idle.set_read_timeout(patience).unwrap();
    idle.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        .unwrap();
    let mut first = [0u8; 256];
    let n = idle.read(&mut first).unwrap();
    assert!(first[..n].starts_with(b"HTTP/1.1 200"));
    let mut rest = Vec::new();
    assert!(
        idle.read_to_end(&mut rest).is_ok(),
        "the server kept an idle keep-alive connection open"
    );

    // a body that stops arriving: 408 with a problem, within the body deadline
    let mut trickle = TcpStream::connect(&addr).unwrap();
    trickle.set_read_timeout(patience).unwrap();
    trickle
        .write_all(b"POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{\"map\":")
        .unwrap();
    let mut head = [0u8; 512];
    let n = trickle.read(&mut head).unwrap();
    let text = String::from_utf8_lossy(&head[..n]);
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("application/problem+json"), "{text}");
    drop(trickle);

    // two idle connections take both slots (each is served once, so the server has accepted
    // it): a third client is still served, at once — idle connections give way to new ones
    // (issue 25; the previous accept loop kept it in the backlog until the header deadline
    // closed one). tests/connections.rs checks the cap and the eviction with long deadlines.
    // Before each connection, the ones before it have been idle for the pressure window (their
    // responses were read, so the server counts them idle): each new one takes an idle one's
    // place instead of being admitted over the cap, where a client that is slow to send its
    // request (a busy machine) would be closed as silent.
    let window = hplsv::http::serve::ConnLimits::default().pressure_idle;
    let idle: Vec<TcpStream> = (0..2)
        .map(|_| {
            std::thread::sleep(window);
            let mut c = TcpStream::connect(&addr).unwrap();
            c.set_read_timeout(patience).unwrap();
            c.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
                .unwrap();
            let mut first = [0u8; 256];
            let n = c.read(&mut first).unwrap();
            assert!(first[..n].starts_with(b"HTTP/1.1 200"));
            c
        })
        .collect();
    std::thread::sleep(window);
    let (s, _) = get(&agent(), &format!("{}/healthz", srv.base));
    assert_eq!(s, 200);
    drop(idle);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_trained_model_never_becomes_the_default_by_itself() {
    let dir = temp_dir("e2e-pin");
    write_test_model(&dir, "pinned", 1);
    // training scheduled like any other work: at the default (SCHED_IDLE) a busy machine
    // decides whether the job ends before the deadline below
    let srv = start_with(&dir, &["--training-priority", "normal"]);
    let a = agent();
    let body = json!({"scenario": "queue", "config": {"steps": 300, "scenes": {"cells": [12, 20]},
        "dqn": {"hidden": [16], "warmup": 100, "buffer": 1000}, "card": {"w": 0.0}}});
    let (s, _, job) = post(&a, &format!("{}/v1/train", srv.base), body.to_string());
    assert_eq!(s, 202, "{job}");
    let done = job_end(&a, &srv.base, &job);
    assert_eq!(done["state"], "succeeded", "{done}");
    let (_, models) = get(&a, &format!("{}/v1/models", srv.base));
    assert_eq!(models["default"], "pinned", "{models}");
    assert_eq!(models["models"].as_array().unwrap().len(), 2);
    let mut plan = demo_json();
    plan["planner"] = json!("hplsv");
    let (s, _, v) = post(&a, &format!("{}/v1/plan", srv.base), plan.to_string());
    assert_eq!(s, 200, "{v}");
    assert_eq!(v["model"], "pinned");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn slow_small_uploads_do_not_hold_up_other_plans() {
    use std::io::Write;
    use std::net::TcpStream;
    let _machine = machine();
    let dir = temp_dir("e2e-trickle");
    // the stalled uploads below are cut off only after a minute
    let srv = start_with(
        &dir,
        &["--max-concurrent-plans", "1", "--body-timeout-ms", "60000"],
    );
    let addr = host_port(&srv.base);
    // more stalled uploads than there are plan slots: each declares a small body and stops
    let mut stalled: Vec<TcpStream> = (0..8)
        .map(|_| {
            let mut s = TcpStream::connect(&addr).unwrap();
            s.write_all(b"POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 400\r\n\r\n{\"map\":")
                .unwrap();
            s
        })
        .collect();
    // the event: the server has all eight in flight (and the metrics request itself), so the
    // plan below really is sent while they hold whatever they hold
    let a = agent();
    eventually("the uploads in flight", || in_flight(&a, &srv.base) >= 9);
    let (s, _, v) = post(
        &agent(),
        &format!("{}/v1/plan", srv.base),
        demo_json().to_string(),
    );
    assert_eq!(s, 200, "{v}");
    // answered while every stalled upload still holds its connection (had the plan waited for
    // their slots or budget, it would have come only after the server cut them off)
    assert!(
        !stalled.iter_mut().any(closed_by_server),
        "the plan was answered only after the stalled uploads were cut off"
    );
    drop(stalled);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Replicas: a training server and a plan-only one on one models directory. What one trains,
/// promotes, deletes or stores (maps) the other serves without a restart.
#[test]
fn two_servers_on_one_models_dir_serve_each_others_models_and_maps() {
    let dir = temp_dir("e2e-replicas");
    write_test_model(&dir, "pinned", 1);
    // a dedicated trainer, as deploy/compose.yaml runs one: training at normal priority
    let trainer = start_with(
        &dir,
        &["--models-poll-ms", "200", "--training-priority", "normal"],
    );
    let planner = start_with(
        &dir,
        &["--models-poll-ms", "200", "--max-training-jobs", "0"],
    );
    let a = agent();
    let body = json!({"scenario": "queue", "config": {"steps": 300, "scenes": {"cells": [12, 20]},
        "dqn": {"hidden": [16], "warmup": 100, "buffer": 1000}, "card": {"w": 0.0}}});
    // the plan replica refuses training, and says where to go
    let (s, _, p) = post(&a, &format!("{}/v1/train", planner.base), body.to_string());
    assert_eq!(s, 503, "{p}");
    assert!(p["detail"].as_str().unwrap().contains("hplsv train"), "{p}");

    let (s, _, job) = post(&a, &format!("{}/v1/train", trainer.base), body.to_string());
    assert_eq!(s, 202, "{job}");
    let done = job_end(&a, &trainer.base, &job);
    assert_eq!(done["state"], "succeeded", "{done}");
    let id = done["model_id"].as_str().unwrap().to_string();

    // the other server picks the new model up by itself
    eventually("the plan replica lists the new model", || {
        get(&a, &format!("{}/v1/models/{id}", planner.base)).0 == 200
    });
    let mut plan = demo_json();
    plan["planner"] = json!("hplsv");
    plan["model"] = json!(id);
    let (s, _, v) = post(&a, &format!("{}/v1/plan", planner.base), plan.to_string());
    assert_eq!(s, 200, "{v}");
    assert_eq!(v["model"], json!(id));

    // promoting it on one makes it the default on both
    let res = a
        .put(format!("{}/v1/models/default", trainer.base))
        .header("content-type", "application/json")
        .send(json!({"id": id}).to_string())
        .unwrap();
    assert_eq!(res.status().as_u16(), 200);
    eventually("the plan replica takes the new default", || {
        get(&a, &format!("{}/v1/models", planner.base)).1["default"] == json!(id)
    });
    plan["model"] = Value::Null;
    let (_, _, v) = post(&a, &format!("{}/v1/plan", planner.base), plan.to_string());
    assert_eq!(v["model"], json!(id), "{v}");

    // deleting the old default on one drops it on the other
    let res = a
        .delete(format!("{}/v1/models/pinned", trainer.base))
        .call()
        .unwrap();
    assert_eq!(res.status().as_u16(), 204);
    eventually("the plan replica drops the deleted model", || {
        get(&a, &format!("{}/v1/models/pinned", planner.base)).0 == 404
    });

    // a map stored through one plans on the other
    let pgm = {
        let mut b = b"P5\n4 4\n255\n".to_vec();
        b.extend_from_slice(&[254; 16]);
        b
    };
    let yaml = "image: x.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";
    let boundary = "b0undary";
    let mut form = Vec::new();
    for (name, bytes) in [("yaml", yaml.as_bytes()), ("image", &pgm[..])] {
        form.extend_from_slice(format!("--{boundary}\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"{name}\"\r\n\r\n").as_bytes());
        form.extend_from_slice(bytes);
        form.extend_from_slice(b"\r\n");
    }
    form.extend_from_slice(format!("--{boundary}--\r\n").as_bytes());
    let res = a
        .put(format!("{}/v1/maps/tiny", trainer.base))
        .header(
            "content-type",
            format!("multipart/form-data; boundary={boundary}"),
        )
        .send(&form[..])
        .unwrap();
    assert_eq!(res.status().as_u16(), 201);
    let scene = json!({"map": {"name": "tiny"}, "start": {"x": 0.5, "y": 0.5, "yaw": 0.0},
        "goal": {"x": 3.5, "y": 3.5}, "planner": "astar"});
    let (s, _, v) = post(&a, &format!("{}/v1/plan", planner.base), scene.to_string());
    assert_eq!(s, 200, "{v}");
    assert_eq!(v["found"], true);

    // the plan replica's metrics count what it served
    let mut res = a.get(format!("{}/metrics", planner.base)).call().unwrap();
    let text = res.body_mut().read_to_string().unwrap();
    assert!(
        text.contains(r#"hplsv_plans_total{planner="hplsv",outcome="found"} 2"#),
        "{text}"
    );
    assert!(text.contains(r#"hplsv_plans_total{planner="astar",outcome="found"} 1"#));
    assert!(text.contains("hplsv_maps_stored 1"), "{text}");
    drop((trainer, planner));
    let _ = std::fs::remove_dir_all(&dir);
}

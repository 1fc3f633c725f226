//! The training API lifecycle through `oneshot`: start, progress, SSE, finish, model listed and
//! usable; cancel; conflicts; bad configs; restarts.

mod common;

use axum::http::{StatusCode, header};
use common::{demo_json, local_app, ort, state_with, temp_dir};
use hplsv::http::HttpConfig;
use hplsv::learn::jobs::{JobLimits, JobManager, JobState, TrainingPriority};
use hplsv::model::ModelRegistry;
use hplsv::planner::Limits;
use serde_json::{Value, json};
use std::sync::Arc;
use std::time::Duration;

fn tiny(steps: usize) -> Value {
    json!({
        "steps": steps,
        "scenes": {"cells": [12, 20]},
        "dqn": {"hidden": [16], "warmup": 200, "buffer": 2000}
    })
}

async fn call(
    app: &axum::Router,
    method: &str,
    uri: &str,
    body: Option<Value>,
) -> (StatusCode, Option<String>, String) {
    let (status, headers, bytes) = common::send(app, method, uri, body.as_ref(), None).await;
    let loc = headers
        .get(header::LOCATION)
        .map(|v| v.to_str().unwrap().to_string());
    (status, loc, String::from_utf8(bytes).unwrap())
}

/// The job's final state, once its watch channel says it has ended (five minutes at most: a
/// deadline for a hung job, not a measurement), as `GET` on its location gives it.
async fn wait_final(app: &axum::Router, jobs: &JobManager, loc: &str) -> Value {
    let id = loc.rsplit('/').next().expect("a job location");
    let mut rx = jobs.get(id).expect("the job exists");
    tokio::time::timeout(
        Duration::from_secs(300),
        rx.wait_for(|s| s.state.is_final()),
    )
    .await
    .expect("the job did not finish")
    .expect("the job's status channel is open");
    let (s, _, text) = call(app, "GET", loc, None).await;
    assert_eq!(s, StatusCode::OK);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_ne!(v["state"], "running", "{v}");
    v
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn train_lifecycle() {
    let dir = temp_dir("train-api");
    // scheduled like the test itself: at the server's default (SCHED_IDLE), other work on the
    // machine decides whether the jobs end before the deadline below
    let config = HttpConfig {
        jobs: JobLimits {
            priority: TrainingPriority::Normal,
            ..JobLimits::default()
        },
        ..HttpConfig::default()
    };
    let state = state_with(ModelRegistry::open(&dir, ort()), Limits::default(), config);
    let jobs = state.jobs.clone();
    let app = local_app(state);

    // bad requests
    for (body, field) in [
        (json!({"scenario": "conversation"}), "scenario"),
        (
            json!({"scenario": "queue", "config": {"steps": 0}}),
            "config.steps",
        ),
        (
            json!({"scenario": "queue", "config": {"dqn": {"gamma": 2.0}}}),
            "config.dqn.gamma",
        ),
        (
            json!({"scenario": "queue", "config": {"dqn": {"gama": 0.9}}}),
            "config.dqn.gama",
        ),
        (
            json!({"scenario": "queue", "config": {"steps": "many"}}),
            "config.steps",
        ),
        // the zone-reading ablation layout is not installed over HTTP
        (
            json!({"scenario": "queue", "config": {"features": "queue-ego"}}),
            "config.features",
        ),
        (
            json!({"scenario": "queue", "config": {"features": "zone"}}),
            "config.features",
        ),
        // the card's planner defaults within the plan knobs' own ranges
        (
            json!({"scenario": "queue", "config": {"card": {"w": 1e308}}}),
            "config.card.w",
        ),
        (
            json!({"scenario": "queue", "config": {"card": {"horizon_m": 1e308}}}),
            "config.card.horizon_m",
        ),
        (
            json!({"scenario": "queue", "config": {"card": {"k_thresh": 1.5}}}),
            "config.card.k_thresh",
        ),
        // every number has an upper bound, and the description a size
        (
            json!({"scenario": "queue", "config": {"description": "x".repeat(5 << 20)}}),
            "config.description",
        ),
        (
            json!({"scenario": "queue", "config": {"id": "m".repeat(65)}}),
            "config.id",
        ),
        (
            json!({"scenario": "queue", "config": {"dqn": {"warmup": 1u64 << 40}}}),
            "config.dqn.warmup",
        ),
        (
            json!({"scenario": "queue", "config": {"dqn": {"eps_decay_steps": 1u64 << 40}}}),
            "config.dqn.eps_decay_steps",
        ),
        (
            json!({"scenario": "queue", "config": {"dqn": {"target_every": 1u64 << 40}}}),
            "config.dqn.target_every",
        ),
        // the schema's int64, as the parser reads it (2^63 was accepted)
        (json!({"scenario": "queue", "seed": 1u64 << 63}), "seed"),
        (
            json!({"scenario": "queue", "config": {"seed": u64::MAX}}),
            "config.seed",
        ),
        // the groups' own section is checked like the queue's knobs
        (
            json!({"scenario": "groups", "config": {"scenes": {"groups": {"cells": [30, 10]}}}}),
            "config.scenes.groups.cells",
        ),
        // and the walkers' (each norm's section from its data module): an empty list, a
        // resolution out of range
        (
            json!({"scenario": "walkers", "config": {"scenes": {"walkers": {"resolutions": []}}}}),
            "config.scenes.walkers.resolutions",
        ),
        (
            json!({"scenario": "walkers", "config": {"scenes": {"walkers": {"resolutions": [0.1, 9.0]}}}}),
            "config.scenes.walkers.resolutions[1]",
        ),
    ] {
        let (s, _, text) = call(&app, "POST", "/v1/train", Some(body)).await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{text}");
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["field"], field, "{text}");
    }

    // start, and a second one is refused while it runs
    let (s, loc, text) = call(
        &app,
        "POST",
        "/v1/train",
        Some(json!({"scenario": "queue", "seed": 4, "config": tiny(4000)})),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED, "{text}");
    let loc = loc.expect("a Location header");
    let started: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        loc,
        format!("/v1/train/{}", started["id"].as_str().unwrap())
    );
    assert_eq!(started["state"], "running");
    let (s, _, _) = call(
        &app,
        "POST",
        "/v1/train",
        Some(json!({"scenario": "queue", "config": tiny(1000)})),
    )
    .await;
    assert_eq!(s, StatusCode::CONFLICT);

    // the event stream: progress events, ending with the final state
    let (s, _, sse) = call(&app, "GET", &format!("{loc}/events"), None).await;
    assert_eq!(s, StatusCode::OK);
    let events: Vec<Value> = sse
        .lines()
        .filter_map(|l| l.strip_prefix("data: ").or_else(|| l.strip_prefix("data:")))
        .map(|d| serde_json::from_str(d).unwrap())
        .collect();
    assert!(events.len() >= 2, "{sse}");
    assert!(sse.contains("event: progress"));
    let last = events.last().unwrap();
    assert_eq!(last["state"], "succeeded", "{last}");
    let steps: Vec<u64> = events
        .iter()
        .map(|e| e["progress"]["step"].as_u64().unwrap())
        .collect();
    assert!(steps.windows(2).all(|w| w[0] <= w[1]), "{steps:?}");
    assert_eq!(*steps.last().unwrap(), 4000);

    let done = wait_final(&app, &jobs, &loc).await;
    assert_eq!(done["state"], "succeeded");
    assert!(done["curve"].as_array().unwrap().len() > 2);
    let model_id = done["model_id"].as_str().unwrap().to_string();
    // model ids are public (GET /v1/models); the job's id is its owner's secret
    let job_id = done["id"].as_str().unwrap();
    assert!(
        !model_id.contains(job_id.trim_start_matches("job-")),
        "the model id {model_id} reveals the job id {job_id}"
    );

    // the model is listed and plans, with no restart
    let (s, _, text) = call(&app, "GET", &format!("/v1/models/{model_id}"), None).await;
    assert_eq!(s, StatusCode::OK, "{text}");
    let card: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(card["card"]["training"]["steps"], 4000);
    assert_eq!(card["card"]["training"]["seed"], 4);
    // installed as a candidate, with the hash of what was written; never the default by itself
    assert_eq!(card["default"], false, "{card}");
    assert_eq!(card["card"]["onnx_sha256"], card["sha256"], "{card}");
    let (s, _, _) = call(&app, "GET", "/v1/models/default", None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    let mut plan = demo_json();
    plan["planner"] = json!("hplsv");
    plan["model"] = json!(model_id);
    let (s, _, text) = call(&app, "POST", "/v1/plan", Some(plan)).await;
    assert_eq!(s, StatusCode::OK, "{text}");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["model"], model_id);

    // cancel a long job
    let (s, loc2, _) = call(
        &app,
        "POST",
        "/v1/train",
        Some(json!({"scenario": "queue", "config": tiny(1_900_000)})),
    )
    .await;
    assert_eq!(s, StatusCode::ACCEPTED);
    let loc2 = loc2.unwrap();
    let (s, _, _) = call(&app, "DELETE", &loc2, None).await;
    assert_eq!(s, StatusCode::ACCEPTED);
    let v = wait_final(&app, &jobs, &loc2).await;
    assert_eq!(v["state"], "cancelled");
    let (s, _, _) = call(&app, "DELETE", &loc2, None).await;
    assert_eq!(s, StatusCode::CONFLICT);
    let (s, _, _) = call(&app, "GET", "/v1/train/job-nope", None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);

    // a model id that exists is a conflict
    let (s, _, _) = call(
        &app,
        "POST",
        "/v1/train",
        Some(json!({"scenario": "queue", "config": {"id": model_id, "steps": 10}})),
    )
    .await;
    assert_eq!(s, StatusCode::CONFLICT);
    let (s, _, text) = call(&app, "GET", "/v1/train", None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(
        serde_json::from_str::<Value>(&text).unwrap()["jobs"]
            .as_array()
            .unwrap()
            .len(),
        2
    );

    // after a restart: finished jobs and models are still there; a job that was running is interrupted
    let running = dir.join(".jobs").join("job-0-0.json");
    let mut st: Value = serde_json::from_str(
        &std::fs::read_to_string(
            dir.join(".jobs")
                .join(format!("{}.json", done["id"].as_str().unwrap())),
        )
        .unwrap(),
    )
    .unwrap();
    st["id"] = json!("job-0-0");
    st["state"] = json!("running");
    // cut off before its model was installed: an ONNX its card never joined, and temporary
    // files of a writer that is gone (a child process that has exited)
    st["model_id"] = json!("never-installed");
    std::fs::write(&running, st.to_string()).unwrap();
    let mut child = std::process::Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let leftovers = [
        dir.join("never-installed.onnx"),
        dir.join(format!(".never-installed.onnx.tmp-{dead}")),
        dir.join(format!(".never-installed.json.tmp-{dead}")),
        dir.join(format!(".other.onnx.tmp-{dead}")),
        dir.join(".jobs").join(".job-0-2.tmp"),
    ];
    for f in &leftovers {
        std::fs::write(f, b"partial").unwrap();
    }
    // a live writer's temporary file (this process's) is left alone
    let live = dir.join(format!(".live.onnx.tmp-{}", std::process::id()));
    std::fs::write(&live, b"being written").unwrap();
    // cut off after its model's card was renamed in, before its final record: it succeeded
    st["id"] = json!("job-0-1");
    st["model_id"] = json!(model_id);
    std::fs::write(dir.join(".jobs").join("job-0-1.json"), st.to_string()).unwrap();
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    assert!(reg.get(&model_id).is_some());
    let jobs = JobManager::open(reg, dir.clone(), JobLimits::default());
    let states: Vec<(String, JobState)> =
        jobs.list().into_iter().map(|j| (j.id, j.state)).collect();
    assert!(
        states.contains(&("job-0-0".into(), JobState::Interrupted)),
        "{states:?}"
    );
    assert!(
        states.contains(&("job-0-1".into(), JobState::Succeeded)),
        "a job whose model is installed reads succeeded: {states:?}"
    );
    for f in &leftovers {
        assert!(!f.exists(), "{} was not collected", f.display());
    }
    assert!(live.exists(), "a live writer's temporary file was removed");
    std::fs::remove_file(&live).unwrap();
    // and on disk: a second restart reads the same
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    let again = JobManager::open(reg, dir.clone(), JobLimits::default());
    let job1 = again
        .list()
        .into_iter()
        .find(|j| j.id == "job-0-1")
        .unwrap();
    assert_eq!(job1.state, JobState::Succeeded);
    assert!(states.iter().any(|(_, s)| *s == JobState::Succeeded));
    assert!(states.iter().any(|(_, s)| *s == JobState::Cancelled));
}

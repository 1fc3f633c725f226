//! Who may change what everyone gets: the pinned default model, authorised writes (token or
//! loopback), deleting models, quotas and caps on training, and a training run that panics.

mod common;

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use axum::extract::connect_info::MockConnectInfo;
use axum::http::{StatusCode, header};
use common::{demo_json, local_app, ort, state_with, temp_dir, write_test_model};
use hplsv::http::{HttpConfig, app};
use hplsv::learn::jobs::{JobLimits, JobManager, JobState};
use hplsv::learn::train::{Progress, TrainConfig, TrainError, Trained};
use hplsv::model::{DEFAULT_FILE, ModelRegistry};
use hplsv::planner::Limits;
use serde_json::{Value, json};

const TOKEN: &str = "s3cret-token-for-tests-0123456789";

async fn call(
    app: &axum::Router,
    method: &str,
    uri: &str,
    body: Option<Value>,
    bearer: Option<&str>,
) -> (StatusCode, Value, axum::http::HeaderMap) {
    let (status, headers, bytes) = common::send(app, method, uri, body.as_ref(), bearer).await;
    (
        status,
        serde_json::from_slice(&bytes).unwrap_or(Value::Null),
        headers,
    )
}

/// A models directory with three seeded models, `a` pinned as the default.
fn three_models(name: &str) -> std::path::PathBuf {
    let dir = temp_dir(name);
    write_test_model(&dir, "a", 1);
    write_test_model(&dir, "b", 2);
    write_test_model(&dir, "c", 3);
    assert_eq!(
        std::fs::read_to_string(dir.join(DEFAULT_FILE)).unwrap(),
        "a\n"
    );
    dir
}

fn remote(a: axum::Router) -> axum::Router {
    a.layer(MockConnectInfo(SocketAddr::from(([192, 0, 2, 7], 51000))))
}

/// Every mutating route, with a body that would be valid.
fn mutations() -> Vec<(&'static str, String, Option<Value>)> {
    vec![
        (
            "POST",
            "/v1/train".into(),
            Some(json!({"scenario": "queue", "config": {"steps": 10}})),
        ),
        ("DELETE", "/v1/train/job-0".into(), None),
        ("PUT", "/v1/models/default".into(), Some(json!({"id": "b"}))),
        ("DELETE", "/v1/models/c".into(), None),
    ]
}

#[tokio::test]
async fn the_default_is_pinned_by_file_flag_or_put_never_by_sort_order() {
    let dir = three_models("admin-default");
    // `a` is first in order and pinned; pin `c` instead and `a` stops being the default
    std::fs::write(dir.join(DEFAULT_FILE), "c\n").unwrap();
    let reg = ModelRegistry::open(&dir, ort());
    assert_eq!(reg.default_id().as_deref(), Some("c"));
    // the flag overrides the file
    let reg = ModelRegistry::open_with_default(&dir, ort(), Some("b".into()));
    assert_eq!(reg.default_id().as_deref(), Some("b"));
    // a directory without DEFAULT has no default at all, however its models sort
    std::fs::remove_file(dir.join(DEFAULT_FILE)).unwrap();
    let a = local_app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let mut plan = demo_json();
    plan["planner"] = json!("hplsv");
    let (s, v, _) = call(&a, "POST", "/v1/plan", Some(plan.clone()), None).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    let (s, _, _) = call(&a, "GET", "/v1/models/default", None, None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);

    // PUT sets it, for every later request and after a restart
    let (s, v, _) = call(
        &a,
        "PUT",
        "/v1/models/default",
        Some(json!({"id": "b"})),
        None,
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["card"]["id"], "b");
    assert_eq!(v["default"], true);
    let (s, v, _) = call(&a, "POST", "/v1/plan", Some(plan.clone()), None).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["model"], "b");
    let (_, list, _) = call(&a, "GET", "/v1/models", None, None).await;
    assert_eq!(list["default"], "b");
    let roles: Vec<(String, bool)> = list["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (
                m["card"]["id"].as_str().unwrap().into(),
                m["default"] == true,
            )
        })
        .collect();
    assert_eq!(
        roles,
        vec![("a".into(), false), ("b".into(), true), ("c".into(), false)]
    );
    // a plan may still name a candidate, which changes nothing for anyone else
    plan["model"] = json!("c");
    let (s, v, _) = call(&a, "POST", "/v1/plan", Some(plan), None).await;
    assert_eq!((s, v["model"].as_str()), (StatusCode::OK, Some("c")));
    let (_, d, _) = call(&a, "GET", "/v1/models/default", None, None).await;
    assert_eq!(d["card"]["id"], "b");
    assert_eq!(
        ModelRegistry::open(&dir, ort()).default_id().as_deref(),
        Some("b")
    );

    // unknown ids and bad bodies change nothing
    for (body, want) in [
        (json!({"id": "nope"}), StatusCode::NOT_FOUND),
        (
            json!({"id": "a", "extra": 1}),
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        (json!({}), StatusCode::UNPROCESSABLE_ENTITY),
    ] {
        let (s, v, _) = call(&a, "PUT", "/v1/models/default", Some(body), None).await;
        assert_eq!(s, want, "{v}");
    }
    let (_, d, _) = call(&a, "GET", "/v1/models/default", None, None).await;
    assert_eq!(d["card"]["id"], "b");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn delete_removes_a_candidate_but_never_the_default() {
    let dir = three_models("admin-delete");
    let a = local_app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let (s, v, _) = call(&a, "DELETE", "/v1/models/a", None, None).await;
    assert_eq!(s, StatusCode::CONFLICT, "{v}");
    assert!(dir.join("a.json").exists() && dir.join("a.onnx").exists());
    let (s, _, _) = call(&a, "DELETE", "/v1/models/c", None, None).await;
    assert_eq!(s, StatusCode::NO_CONTENT);
    assert!(!dir.join("c.json").exists() && !dir.join("c.onnx").exists());
    let (s, _, _) = call(&a, "GET", "/v1/models/c", None, None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    let (s, _, _) = call(&a, "DELETE", "/v1/models/c", None, None).await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    let ids: Vec<String> = ModelRegistry::open(&dir, ort())
        .list()
        .iter()
        .map(|m| m.card.id.clone())
        .collect();
    assert_eq!(ids, ["a", "b"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn a_card_whose_hash_does_not_match_its_onnx_is_refused() {
    let dir = three_models("admin-hash");
    let mut card: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("b.json")).unwrap()).unwrap();
    card["onnx_sha256"] = json!("00".repeat(32));
    std::fs::write(dir.join("b.json"), card.to_string()).unwrap();
    let reg = ModelRegistry::open(&dir, ort());
    assert!(reg.get("b").is_none());
    let refused = reg.refused();
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert!(refused[0].error.contains("SHA-256"), "{refused:?}");
    // a rescan keeps the refusal listed
    reg.rescan();
    assert_eq!(reg.refused().len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn without_a_token_only_loopback_clients_may_write() {
    let dir = three_models("admin-loopback");
    let st = state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    );
    let far = remote(app(st.clone()));
    let unknown_peer = app(st.clone());
    let cases = mutations();
    assert_eq!(cases.len(), 4);
    for (method, uri, body) in cases {
        for a in [&far, &unknown_peer] {
            let (s, v, _) = call(a, method, &uri, body.clone(), None).await;
            assert_eq!(s, StatusCode::FORBIDDEN, "{method} {uri}: {v}");
            assert_eq!(v["type"], "urn:hplsv:problem:forbidden");
        }
    }
    // nothing changed: the default, the models, the jobs
    let reg = st.planner.registry();
    assert_eq!(reg.default_id().as_deref(), Some("a"));
    assert_eq!(reg.list().len(), 3);
    assert!(st.jobs.list().is_empty());
    // reads and plans stay open to everyone
    for uri in ["/v1/models", "/v1/models/default", "/readyz"] {
        let (s, _, _) = call(&far, "GET", uri, None, None).await;
        assert_eq!(s, StatusCode::OK, "{uri}");
    }
    // but not the list of jobs: it hands out every job's id and config
    let (s, v, _) = call(&far, "GET", "/v1/train", None, None).await;
    assert_eq!(s, StatusCode::FORBIDDEN, "{v}");
    assert_eq!(v["type"], "urn:hplsv:problem:forbidden");
    let (s, _, _) = call(&far, "POST", "/v1/plan", Some(demo_json()), None).await;
    assert_eq!(s, StatusCode::OK);
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn an_ipv4_client_of_a_dual_stack_listener_is_loopback_when_it_is_local() {
    // bound to [::], a local IPv4 client arrives as ::ffff:127.0.0.1: loopback all the same;
    // a mapped remote address is not
    let dir = three_models("admin-mapped");
    let st = state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    );
    let peer = |ip: &str| {
        let addr: SocketAddr = format!("[{ip}]:51000").parse().unwrap();
        app(st.clone()).layer(MockConnectInfo(addr))
    };
    for (ip, allowed) in [
        ("::ffff:127.0.0.1", true),
        ("::ffff:127.9.8.7", true),
        ("::1", true),
        ("::ffff:192.0.2.7", false),
        ("2001:db8::7", false),
    ] {
        let body = json!({"id": "a"});
        let (s, v, _) = call(&peer(ip), "PUT", "/v1/models/default", Some(body), None).await;
        let want = if allowed {
            StatusCode::OK
        } else {
            StatusCode::FORBIDDEN
        };
        assert_eq!(s, want, "{ip}: {v}");
    }
    assert_eq!(st.planner.registry().default_id().as_deref(), Some("a"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn with_a_token_every_write_needs_it_even_from_loopback() {
    let dir = three_models("admin-token");
    let st = state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig {
            admin_token: Some(TOKEN.into()),
            ..HttpConfig::default()
        },
    );
    let local = local_app(st.clone());
    let far = remote(app(st.clone()));
    for (method, uri, body) in mutations() {
        for a in [&local, &far] {
            for bad in [None, Some("wrong"), Some(&TOKEN[..TOKEN.len() - 1])] {
                let (s, v, h) = call(a, method, &uri, body.clone(), bad).await;
                assert_eq!(s, StatusCode::UNAUTHORIZED, "{method} {uri} {bad:?}: {v}");
                assert!(
                    h.get(header::WWW_AUTHENTICATE)
                        .unwrap()
                        .to_str()
                        .unwrap()
                        .starts_with("Bearer")
                );
            }
        }
    }
    assert_eq!(st.planner.registry().default_id().as_deref(), Some("a"));
    // the token opens them, from anywhere
    let (s, v, _) = call(
        &far,
        "PUT",
        "/v1/models/default",
        Some(json!({"id": "b"})),
        Some(TOKEN),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let (s, _, _) = call(&far, "DELETE", "/v1/models/c", None, Some(TOKEN)).await;
    assert_eq!(s, StatusCode::NO_CONTENT);
    // the list of jobs is read as writes are: the token, from anywhere
    for a in [&local, &far] {
        let (s, v, _) = call(a, "GET", "/v1/train", None, None).await;
        assert_eq!(s, StatusCode::UNAUTHORIZED, "{v}");
        let (s, v, _) = call(a, "GET", "/v1/train", None, Some(TOKEN)).await;
        assert_eq!(s, StatusCode::OK, "{v}");
        assert_eq!(v["jobs"], json!([]));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn training_configs_over_the_caps_are_422_naming_the_field() {
    let dir = three_models("admin-caps");
    let a = local_app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let cases = [
        (json!({"steps": 100_000_000}), "config.steps"),
        (json!({"ensemble": 4}), "config.ensemble"),
        (
            json!({"max_episode_steps": 1_000_000_000_000u64}),
            "config.max_episode_steps",
        ),
        (json!({"dqn": {"hidden": [4096]}}), "config.dqn.hidden[0]"),
        (
            json!({"dqn": {"hidden": [64, 64, 64, 64]}}),
            "config.dqn.hidden",
        ),
        (
            json!({"dqn": {"hidden": [64, 1024]}}),
            "config.dqn.hidden[1]",
        ),
        (json!({"dqn": {"buffer": 4_000_000}}), "config.dqn.buffer"),
        (
            json!({"scenes": {"queue_len": [1, 1_000_000_000]}}),
            "config.scenes.queue_len[1]",
        ),
        (
            json!({"scenes": {"corridor_prob": 2.0}}),
            "config.scenes.corridor_prob",
        ),
        (
            json!({"scenes": {"window_m": [5.0, 1e9]}}),
            "config.scenes.window_m[1]",
        ),
        (json!({"rewards": {"k_g": 1e30}}), "config.rewards.k_g"),
        (json!({"stepz": 10}), "config.stepz"),
        // objects only: a derived struct would also read an array of its fields in order
        (json!({"dqn": [[64, 64]]}), "config.dqn"),
        (json!({"scenes": [0.1]}), "config.scenes"),
        (json!({"rewards": [1.0]}), "config.rewards"),
        (json!({"id": "default"}), "config.id"),
    ];
    for (config, field) in cases {
        let (s, v, _) = call(
            &a,
            "POST",
            "/v1/train",
            Some(json!({"scenario": "queue", "config": config})),
            None,
        )
        .await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{config}: {v}");
        assert_eq!(v["field"], field, "{v}");
    }
    let (_, jobs, _) = call(&a, "GET", "/v1/train", None, None).await;
    assert_eq!(jobs["jobs"], json!([]));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A trainer that finishes at once with nothing learned: the quota tests need jobs, not models.
fn instant_failure(
    _: &TrainConfig,
    _: &AtomicBool,
    _: &mut dyn FnMut(&Progress),
) -> Result<Trained, TrainError> {
    Err(TrainError::Cancelled)
}

fn panicking(
    _: &TrainConfig,
    _: &AtomicBool,
    _: &mut dyn FnMut(&Progress),
) -> Result<Trained, TrainError> {
    panic!("a member ran out of luck")
}

/// The job's final status, waited for on its watch channel (a minute at most: a deadline for
/// a hung job, not a measurement).
fn wait_final(jobs: &JobManager, id: &str) -> hplsv::learn::jobs::JobStatus {
    let mut rx = jobs.get(id).expect("the job exists");
    tokio::runtime::Builder::new_current_thread()
        .enable_time()
        .build()
        .unwrap()
        .block_on(async {
            tokio::time::timeout(Duration::from_secs(60), rx.wait_for(|s| s.state.is_final()))
                .await
                .expect("the job did not end")
                .expect("the job's status channel is open")
                .clone()
        })
}

/// The scheduling policy of the last training thread that ran `records_policy`.
static POLICY: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(-1);

fn records_policy(
    _: &TrainConfig,
    _: &AtomicBool,
    _: &mut dyn FnMut(&Progress),
) -> Result<Trained, TrainError> {
    // SAFETY: asks about the calling thread only
    POLICY.store(
        unsafe { libc::sched_getscheduler(0) },
        std::sync::atomic::Ordering::SeqCst,
    );
    Err(TrainError::Cancelled)
}

#[test]
fn training_runs_at_idle_priority_unless_the_server_asks_for_normal() {
    use hplsv::learn::jobs::TrainingPriority;
    let dir = three_models("admin-priority");
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    // idle first: a thread left in SCHED_IDLE and reused would show in the normal job's run
    let cases = [
        (TrainingPriority::Idle, libc::SCHED_IDLE),
        (TrainingPriority::Normal, libc::SCHED_OTHER),
    ];
    for (priority, policy) in cases {
        let limits = JobLimits {
            priority,
            ..JobLimits::default()
        };
        let jobs = Arc::new(
            JobManager::open(reg.clone(), dir.clone(), limits).with_trainer(records_policy),
        );
        POLICY.store(-1, std::sync::atomic::Ordering::SeqCst);
        let st = jobs.start(TrainConfig::default(), false).unwrap();
        wait_final(&jobs, &st.id);
        assert_eq!(
            POLICY.load(std::sync::atomic::Ordering::SeqCst),
            policy,
            "{priority:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_panicking_run_fails_its_job_and_the_next_job_can_start() {
    let dir = three_models("admin-panic");
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    let jobs =
        Arc::new(JobManager::open(reg, dir.clone(), JobLimits::default()).with_trainer(panicking));
    let st = jobs.start(TrainConfig::default(), false).unwrap();
    let fin = wait_final(&jobs, &st.id);
    assert_eq!(fin.state, JobState::Failed);
    assert!(
        fin.error.as_deref().unwrap().contains("ran out of luck"),
        "{:?}",
        fin.error
    );
    // the limit of one running job is free again
    let st2 = jobs.start(TrainConfig::default(), false).unwrap();
    assert_eq!(wait_final(&jobs, &st2.id).state, JobState::Failed);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_member_that_panics_inside_train_fails_the_run_with_its_message() {
    // the real trainer: an ensemble member whose config makes its network panic. A hidden
    // layer is validated ≥ 1 unit, so the panic comes from the progress callback instead,
    // which runs on the first member's thread inside `train`
    let cfg = TrainConfig {
        steps: 400,
        ensemble: 2,
        ..TrainConfig::default()
    };
    let cancel = AtomicBool::new(false);
    let r = hplsv::learn::train::train(&cfg, &cancel, &mut |_| panic!("progress exploded"));
    match r {
        Err(TrainError::Panicked(m)) => assert!(m.contains("progress exploded"), "{m}"),
        other => panic!("expected a failed run, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn quotas_prune_old_jobs_and_refuse_too_many_candidates_atomically() {
    let dir = three_models("admin-quota");
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    let limits = JobLimits {
        max_kept_jobs: 3,
        max_candidates: 16,
        ..JobLimits::default()
    };
    let jobs =
        Arc::new(JobManager::open(reg.clone(), dir.clone(), limits).with_trainer(instant_failure));
    let mut ids = Vec::new();
    for _ in 0..5 {
        let st = jobs.start(TrainConfig::default(), false).unwrap();
        // random 128-bit ids
        assert_eq!(st.id.len(), "job-".len() + 32, "{}", st.id);
        wait_final(&jobs, &st.id);
        ids.push(st.id);
    }
    let kept: Vec<String> = jobs.list().into_iter().map(|j| j.id).collect();
    assert_eq!(kept.len(), 3, "{kept:?}");
    for old in &ids[..2] {
        assert!(!kept.contains(old));
        assert!(!dir.join(".jobs").join(format!("{old}.json")).exists());
    }
    // two candidates (b, c) are installed: a quota of 2 refuses the next job
    let full = Arc::new(
        JobManager::open(
            reg.clone(),
            dir.clone(),
            JobLimits {
                max_candidates: 2,
                ..JobLimits::default()
            },
        )
        .with_trainer(instant_failure),
    );
    let e = full.start(TrainConfig::default(), false).unwrap_err();
    assert!(e.to_string().contains("candidate"), "{e}");
    // a disk budget below what the directory holds refuses it too
    let tiny = JobManager::open(
        reg,
        dir.clone(),
        JobLimits {
            disk_budget_bytes: 1,
            ..JobLimits::default()
        },
    );
    let e = Arc::new(tiny)
        .start(TrainConfig::default(), false)
        .unwrap_err();
    assert!(e.to_string().contains("budget"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn concurrent_starts_never_run_more_jobs_than_the_limit() {
    let dir = three_models("admin-race");
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    // a trainer that stays running until cancelled, so every start after the first must fail
    fn until_cancelled(
        _: &TrainConfig,
        cancel: &AtomicBool,
        _: &mut dyn FnMut(&Progress),
    ) -> Result<Trained, TrainError> {
        while !cancel.load(std::sync::atomic::Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(5));
        }
        Err(TrainError::Cancelled)
    }
    for _round in 0..5 {
        let jobs = Arc::new(
            JobManager::open(reg.clone(), dir.clone(), JobLimits::default())
                .with_trainer(until_cancelled),
        );
        let barrier = Arc::new(std::sync::Barrier::new(16));
        let handles: Vec<_> = (0..16)
            .map(|_| {
                let (jobs, barrier) = (jobs.clone(), barrier.clone());
                std::thread::spawn(move || {
                    barrier.wait();
                    jobs.start(TrainConfig::default(), false).ok()
                })
            })
            .collect();
        let started: Vec<_> = handles
            .into_iter()
            .filter_map(|h| h.join().unwrap())
            .collect();
        assert_eq!(started.len(), 1);
        jobs.cancel(&started[0].id).unwrap();
        wait_final(&jobs, &started[0].id);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_scenarios_default_is_not_a_candidate_for_the_quota() {
    // the shipped store: its three defaults (queue, groups, walkers) and the rest candidates
    let dir = temp_dir("admin-quota");
    for e in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/models")).unwrap() {
        let p = e.unwrap().path();
        let keep = p.extension().is_some_and(|x| x == "json" || x == "onnx")
            || p.file_name().is_some_and(|n| n == DEFAULT_FILE);
        if keep && p.is_file() {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let reg = Arc::new(ModelRegistry::open(&dir, ort()));
    let defaults = reg.defaults_by_scenario();
    assert_eq!(defaults.len(), 3, "{defaults:?}");
    let mut distinct: Vec<&String> = defaults.values().collect();
    distinct.sort();
    distinct.dedup();
    let candidates = reg.list().len() - distinct.len();
    assert!(candidates > 0);
    let cfg = TrainConfig {
        id: "quota-probe".into(),
        ..TrainConfig::default()
    };
    let with_quota = |n: usize| {
        Arc::new(
            JobManager::open(
                reg.clone(),
                dir.clone(),
                JobLimits {
                    max_candidates: n,
                    ..JobLimits::default()
                },
            )
            .with_trainer(instant_failure),
        )
    };
    // one place left: the job starts (the groups' and walkers' defaults were counted before)
    let started = with_quota(candidates + 1).start(cfg.clone(), false);
    assert!(started.is_ok(), "{:?}", started.err());
    // none left: refused
    let e = with_quota(candidates).start(cfg, false).unwrap_err();
    assert!(e.to_string().contains("candidate"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test]
async fn the_served_schema_carries_this_servers_training_caps() {
    // a small server's caps are in its /openapi.json, so a client (or Schemathesis) that
    // keeps to the schema is not refused for going over them; one over each bound is a 422
    // naming that very field
    use hplsv::learn::train::TrainCaps;
    let caps = TrainCaps {
        max_steps: 20_000,
        max_hidden_units: 64,
        max_layers: 2,
        max_buffer: 50_000,
        max_batch: 128,
        max_episode_steps: 300,
        max_ensemble: 1,
    };
    let dir = three_models("admin-schema-caps");
    let a = local_app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig {
            train_caps: caps,
            ..HttpConfig::default()
        },
    ));
    let (s, doc, _) = call(&a, "GET", "/openapi.json", None, None).await;
    assert_eq!(s, StatusCode::OK);
    let schemas = &doc["components"]["schemas"];
    // the CLI's defaults (1.2M steps, 128-unit layers, a 300k buffer…) are over these caps, so
    // a request must give those fields: required in the schema, and refused when left out
    let required = |v: &Value| -> Vec<String> {
        let mut r: Vec<String> = serde_json::from_value(v["required"].clone()).unwrap_or_default();
        r.sort();
        r
    };
    assert!(required(&schemas["TrainRequest"]).contains(&"config".to_string()));
    assert_eq!(required(&schemas["TrainOverrides"]), ["dqn", "steps"]);
    assert_eq!(
        required(&schemas["TrainOverrides"]["properties"]["dqn"]),
        ["buffer", "hidden"]
    );
    let (s, v, _) = call(
        &a,
        "POST",
        "/v1/train",
        Some(json!({"scenario": "queue"})),
        None,
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    let o = &schemas["TrainOverrides"]["properties"];
    /// A bound's schema, its cap, a config with a value there, and the field a 422 names.
    type Case<'a> = (&'a Value, usize, fn(u64) -> Value, &'static str);
    let cases: [Case; 7] = [
        (
            &o["steps"],
            caps.max_steps,
            |v| json!({"steps": v}),
            "config.steps",
        ),
        (
            &o["ensemble"],
            caps.max_ensemble,
            |v| json!({"ensemble": v}),
            "config.ensemble",
        ),
        (
            &o["max_episode_steps"],
            caps.max_episode_steps,
            |v| json!({"max_episode_steps": v}),
            "config.max_episode_steps",
        ),
        (
            &o["dqn"]["properties"]["buffer"],
            caps.max_buffer,
            |v| json!({"dqn": {"buffer": v}}),
            "config.dqn.buffer",
        ),
        (
            &o["dqn"]["properties"]["batch"],
            caps.max_batch,
            |v| json!({"dqn": {"batch": v}}),
            "config.dqn.batch",
        ),
        (
            &o["dqn"]["properties"]["hidden"]["items"],
            caps.max_hidden_units,
            |v| json!({"dqn": {"hidden": [v]}}),
            "config.dqn.hidden[0]",
        ),
        (
            &json!({"maximum": o["dqn"]["properties"]["hidden"]["maxItems"]}),
            caps.max_layers,
            |v| json!({"dqn": {"hidden": vec![16; v as usize]}}),
            "config.dqn.hidden",
        ),
    ];
    for (schema, cap, config, field) in cases {
        assert_eq!(
            schema["maximum"].as_f64(),
            Some(cap as f64),
            "{field}: {schema}"
        );
        // the examples keep to the bound too
        for e in schema["examples"].as_array().into_iter().flatten() {
            assert!(e.as_u64().is_some_and(|v| v <= cap as u64), "{field}: {e}");
        }
        // the schema's bound is the check's: at it, the caps pass; one over, a 422 on the field
        // (over a base within every cap: the CLI's defaults are over this server's)
        let within = |v: u64| {
            let mut c = json!({"steps": 1000, "ensemble": 1, "max_episode_steps": 100,
                "dqn": {"hidden": [16], "buffer": 1000, "batch": 32}});
            merge(&mut c, config(v));
            c
        };
        let at: TrainConfig = serde_json::from_value(within(cap as u64)).unwrap();
        assert!(caps.check(&at).is_ok(), "{field} at its cap");
        let (s, v, _) = call(
            &a,
            "POST",
            "/v1/train",
            Some(json!({"scenario": "queue", "config": within(cap as u64 + 1)})),
            None,
        )
        .await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{field}: {v}");
        assert_eq!(v["field"], field, "{v}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `over`'s fields written into `base`, objects merged key by key.
fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Object(b), Value::Object(o)) => {
            for (k, v) in o {
                merge(b.entry(k).or_insert(Value::Null), v);
            }
        }
        (b, o) => *b = o,
    }
}

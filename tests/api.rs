//! Every status code of the HTTP API, through `oneshot` on the app.

mod common;

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use common::{demo_json, ort, state_with, temp_dir, write_test_model};
use hplsv::http::{HttpConfig, app};
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

fn no_runtime() -> Runtime {
    Runtime::Unavailable("library missing (test)".into())
}

fn plain_app() -> axum::Router {
    app(state_with(
        ModelRegistry::empty(no_runtime()),
        Limits::default(),
        HttpConfig::default(),
    ))
}

async fn call(
    app: axum::Router,
    method: &str,
    uri: &str,
    body: Option<String>,
    content_type: Option<&str>,
) -> (StatusCode, String, Value) {
    let mut req = Request::builder().method(method).uri(uri);
    if let Some(ct) = content_type {
        req = req.header(header::CONTENT_TYPE, ct);
    }
    let req = req
        .body(body.map(Body::from).unwrap_or_else(Body::empty))
        .unwrap();
    let res = app.oneshot(req).await.unwrap();
    let status = res.status();
    let ct = res
        .headers()
        .get(header::CONTENT_TYPE)
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    let bytes = res.into_body().collect().await.unwrap().to_bytes();
    let v = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
    (status, ct, v)
}

async fn post_plan(app: axum::Router, body: Value) -> (StatusCode, String, Value) {
    call(
        app,
        "POST",
        "/v1/plan",
        Some(body.to_string()),
        Some("application/json"),
    )
    .await
}

fn assert_problem(
    status: StatusCode,
    ct: &str,
    v: &Value,
    expect: StatusCode,
    field: Option<&str>,
) {
    assert_eq!(status, expect, "{v}");
    assert_eq!(ct, "application/problem+json");
    assert_eq!(v["status"], expect.as_u16());
    assert!(
        v["type"]
            .as_str()
            .unwrap()
            .starts_with("urn:hplsv:problem:")
    );
    assert!(!v["title"].as_str().unwrap().is_empty());
    assert!(!v["detail"].as_str().unwrap().is_empty());
    assert!(!v["code"].as_str().unwrap().is_empty(), "{v}");
    if let Some(f) = field {
        assert_eq!(v["field"], f, "{v}");
    }
}

#[tokio::test]
async fn plan_ok() {
    let (s, ct, v) = post_plan(plain_app(), demo_json()).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(ct, "application/json");
    assert_eq!(v["found"], true);
    assert_eq!(v["reason"], "reached");
    assert_eq!(v["planner"], "oracle");
    assert_eq!(v["violations"], 0);
    assert_eq!(v["path"][0], json!({"x": 2.5, "y": 2.5, "yaw": 0.0}));
    assert!(v["length_m"].as_f64().unwrap() > 18.0);
    assert!(v.get("cost_map").is_none());
    assert_eq!(v["layers"][0]["members"], json!([0, 1]));
}

#[tokio::test]
async fn plan_with_cost_map() {
    let mut body = demo_json();
    body["include_cost_map"] = json!(true);
    let (s, _, v) = call(
        plain_app(),
        "POST",
        "/v1/plan",
        Some(body.to_string()),
        Some("application/json; charset=utf-8"),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let data = v["cost_map"]["data"].as_array().unwrap();
    assert_eq!(data.len(), 900);
    // the oracle's map: 1 exactly in the free zone cells
    assert_eq!(data.iter().filter(|x| x.as_f64() == Some(1.0)).count(), 13);
}

#[tokio::test]
async fn the_cost_map_names_the_cells_people_block_and_not_the_walls() {
    let scene = hplsv::scenes::presets::scene("walled-room").unwrap();
    let mut body = serde_json::to_value(&scene).unwrap();
    body["planner"] = json!("oracle");
    body["include_cost_map"] = json!(true);
    body["output"] = json!("nav_msgs");
    body["ros"] = json!({"costmap": true});
    body["params"] = common::point_robot();
    let (s, _, v) = post_plan(plain_app(), body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let cells: Vec<usize> = v["cost_map"]["people_cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap() as usize)
        .collect();
    let (w, res) = (scene.map.width as usize, scene.map.resolution);
    let walls = scene.map.data.as_ref().unwrap();
    assert!(cells.windows(2).all(|p| p[0] < p[1]), "ascending");
    // each person's own cell, and nothing a wall already blocks
    for p in &scene.people {
        let k = (p.x / res).floor() as usize + (p.y / res).floor() as usize * w;
        assert!(cells.contains(&k), "({}, {}) in {cells:?}", p.x, p.y);
    }
    assert!(cells.iter().all(|&k| walls[k] == 0), "{cells:?}");
    assert!(cells.len() >= scene.people.len());
    // the same cells the nav_msgs costmap marks lethal where the map is free
    let grid = v["nav_msgs"]["costmap"]["data"].as_array().unwrap();
    let lethal_free: Vec<usize> = (0..grid.len())
        .filter(|&k| grid[k].as_u64() == Some(254) && walls[k] == 0)
        .collect();
    assert_eq!(lethal_free, cells);
    let data = v["cost_map"]["data"].as_array().unwrap();
    assert!(cells.iter().all(|&k| data[k].as_f64() == Some(0.0)));
}

#[tokio::test]
async fn unreachable_and_limit_are_200_with_a_reason() {
    let mut body = demo_json();
    body["params"] = json!({"max_expansions": 10});
    let (s, _, v) = post_plan(plain_app(), body).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["found"], false);
    assert_eq!(v["reason"], "limit");
    let mut body = demo_json();
    let mut data = vec![0i8; 900];
    for i in 0..30 {
        data[i + 10 * 30] = 100; // a wall across row 10
    }
    body["map"]["data"] = json!(data);
    let (s, _, v) = post_plan(plain_app(), body).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["reason"], "unreachable");
    assert_eq!(v["path"], json!([]));
}

#[tokio::test]
async fn a_plan_that_cannot_be_made_says_why_in_a_code_nav2_shares() {
    // a 10 × 10 m map at 1 m with one wall cell at (5, 5)
    let mut data = vec![0; 100];
    data[5 + 5 * 10] = 100;
    let scene = |start: (f64, f64), goal: (f64, f64)| {
        json!({
            "map": {"width": 10, "height": 10, "resolution": 1.0, "data": data},
            "start": {"x": start.0, "y": start.1, "yaw": 0.0},
            "goal": {"x": goal.0, "y": goal.1},
            "planner": "astar",
            "params": {"robot_radius": 0.0, "inflation_radius": 0.0, "goal_tolerance": 0.0},
        })
    };
    use hplsv::planner::codes::{FailureCode, nav2};
    let cases = [
        (
            (-3.0, 1.5),
            (8.5, 8.5),
            "start_off_map",
            FailureCode::StartOffMap,
        ),
        (
            (1.5, 1.5),
            (99.0, 1.0),
            "goal_off_map",
            FailureCode::GoalOffMap,
        ),
        (
            (5.5, 5.5),
            (8.5, 8.5),
            "start_occupied",
            FailureCode::StartOccupied,
        ),
        (
            (1.5, 1.5),
            (5.5, 5.5),
            "goal_occupied",
            FailureCode::GoalOccupied,
        ),
    ];
    for (start, goal, code, failure) in cases {
        let (s, ct, v) = post_plan(plain_app(), scene(start, goal)).await;
        assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, None);
        assert_eq!(v["code"], code, "{v}");
        // the same table gives the ROS node its Nav2 error code
        assert_eq!(failure.name(), code);
        assert_ne!(failure.nav2(), nav2::NONE);
    }
    // one that is not a plan's: the problem type's name
    let (s, ct, v) = post_plan(plain_app(), json!({"map": 1})).await;
    assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some("map"));
    assert_eq!(v["code"], "invalid_scene", "{v}");
}

#[tokio::test]
async fn malformed_json_is_400() {
    for body in ["{\"map\":", "not json", "{} trailing", ""] {
        let (s, ct, v) = call(
            plain_app(),
            "POST",
            "/v1/plan",
            Some(body.into()),
            Some("application/json"),
        )
        .await;
        assert_problem(s, &ct, &v, StatusCode::BAD_REQUEST, None);
    }
}

#[tokio::test]
async fn bad_scenes_are_422_and_name_the_field() {
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|b| b["start"]["x"] = json!(-3.0)), "start"),
        (
            Box::new(|b| b["goal"] = json!({"x": 99.0, "y": 1.0})),
            "goal",
        ),
        (
            Box::new(|b| b["map"]["resolution"] = json!(0.0)),
            "map.resolution",
        ),
        (
            Box::new(|b| b["map"]["resolution"] = json!(-1.0)),
            "map.resolution",
        ),
        (
            Box::new(|b| b["map"]["data"] = json!([0, 0, 0])),
            "map.data",
        ),
        (Box::new(|b| b["map"]["width"] = json!("wide")), "map.width"),
        (Box::new(|b| b["planner"] = json!("dijkstra")), "planner"),
        (
            Box::new(|b| {
                b.as_object_mut().unwrap().remove("goal");
            }),
            "goal",
        ),
        (Box::new(|b| b["params"] = json!({"w": -1.0})), "params.w"),
        (
            Box::new(|b| b["params"] = json!({"turn_cost": -0.1})),
            "params.turn_cost",
        ),
        (
            Box::new(|b| b["params"] = json!({"wieght": 1.0})),
            "params.wieght",
        ),
        (
            Box::new(|b| b["people"][1]["yaw"] = json!(null)),
            "people[1].yaw",
        ),
        // a model is hplsv's alone: another planner would ignore it (a megabyte of it too)
        (
            Box::new(|b| {
                b["planner"] = json!("astar");
                b["model"] = json!("x".repeat(1 << 20));
            }),
            "model",
        ),
        (
            Box::new(|b| {
                b["planner"] = json!("oracle");
                b["model"] = json!("queue-v8");
            }),
            "model",
        ),
    ];
    for (edit, field) in cases {
        let mut body = demo_json();
        edit(&mut body);
        let (s, ct, v) = post_plan(plain_app(), body).await;
        assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some(field));
    }
    // infinite numbers cannot be written in JSON except as an overflow: still the field's fault
    let text = demo_json().to_string().replace("\"x\":2.5", "\"x\":1e999");
    let (s, ct, v) = call(
        plain_app(),
        "POST",
        "/v1/plan",
        Some(text),
        Some("application/json"),
    )
    .await;
    assert_problem(
        s,
        &ct,
        &v,
        StatusCode::UNPROCESSABLE_ENTITY,
        Some("start.x"),
    );
    // a start in a wall is the start's fault; on a person it is not (the robot plans its way
    // out: tests/robot.rs)
    let mut body = demo_json();
    let mut data = vec![0i8; 900];
    data[2 + 2 * 30] = 100;
    body["map"]["data"] = json!(data);
    let (s, ct, v) = post_plan(plain_app(), body).await;
    assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some("start"));
    let mut body = demo_json();
    body["start"] = json!({"x": 15.5, "y": 17.5, "yaw": 0.0});
    let (s, _, v) = post_plan(plain_app(), body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["found"], true, "{v}");
    // goal in an obstacle cell
    let mut body = demo_json();
    let mut data = vec![0i8; 900];
    data[15 + 15 * 30] = 100;
    body["map"]["data"] = json!(data);
    let (s, ct, v) = post_plan(plain_app(), body).await;
    assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some("goal"));
    // unknown cells refused on request
    let mut body = demo_json();
    let mut data = vec![0i8; 900];
    data[2 + 2 * 30] = -1;
    body["map"]["data"] = json!(data);
    body["allow_unknown"] = json!(false);
    let (s, ct, v) = post_plan(plain_app(), body).await;
    assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some("start"));
}

#[tokio::test]
async fn only_json_bodies_are_read() {
    // form encoding is what a cross-site form sends without a preflight; no type at all is a
    // bare `curl -d`: neither is read as JSON
    let cases = [
        Some("text/plain"),
        Some("application/x-www-form-urlencoded"),
        Some("multipart/form-data; boundary=x"),
        None,
    ];
    for ct_sent in cases {
        let (s, ct, v) = call(
            plain_app(),
            "POST",
            "/v1/plan",
            Some(demo_json().to_string()),
            ct_sent,
        )
        .await;
        assert_problem(s, &ct, &v, StatusCode::UNSUPPORTED_MEDIA_TYPE, None);
        assert!(
            v["detail"].as_str().unwrap().contains("application/json"),
            "{ct_sent:?}: {v}"
        );
    }
}

#[tokio::test]
async fn unknown_fields_and_out_of_range_numbers_are_422_naming_the_field() {
    // (edit of the demo body, the field the 422 must name)
    type Edit = fn(&mut Value);
    let cases: Vec<(Edit, &str)> = vec![
        (|b| b["peopel"] = json!([]), "peopel"),
        (|b| b["map"]["orign"] = json!({"x": 0, "y": 0}), "map.orign"),
        (|b| b["map"]["origin"]["z"] = json!(0), "map.origin.z"),
        (|b| b["map"]["origin"]["yaw"] = json!(0.5), "map.origin.yaw"),
        (|b| b["start"]["theta"] = json!(0), "start.theta"),
        (|b| b["goal"]["z"] = json!(0), "goal.z"),
        (|b| b["people"][0]["vz"] = json!(0), "people[0].vz"),
        (|b| b["people"][0]["vx"] = json!(50), "people[0].vx"),
        (
            |b| b["params"]["layers"] = json!(["queue", "crowds"]),
            "params.layers[1]",
        ),
        // the field itself, not its parent object
        (
            |b| b["params"]["groups"] = json!({"stirde": 1}),
            "params.groups.stirde",
        ),
        (
            |b| b["params"]["queue"] = json!({"bogus": true}),
            "params.queue.bogus",
        ),
        (
            |b| b["params"]["walkers"] = json!({"horizon_s": "soon"}),
            "params.walkers.horizon_s",
        ),
        (|b| b["params"]["wieght"] = json!(1), "params.wieght"),
        (
            |b| b["params"]["person_radius"] = json!(1e154),
            "params.person_radius",
        ),
        (|b| b["params"]["w"] = json!(1e7), "params.w"),
        (|b| b["params"]["k_thresh"] = json!(2), "params.k_thresh"),
        (
            |b| b["params"]["turn_cost"] = json!(1e300),
            "params.turn_cost",
        ),
        (
            |b| b["params"]["queue"] = json!({"margin": 1e9}),
            "params.queue.margin",
        ),
        (
            |b| b["params"]["proxemic_amplitude"] = json!(3),
            "params.proxemic_amplitude",
        ),
        (
            |b| b["params"]["max_expansions"] = json!(0),
            "params.max_expansions",
        ),
        (
            |b| b["params"]["timeout_ms"] = json!(0),
            "params.timeout_ms",
        ),
        (|b| b["map"]["resolution"] = json!(1e308), "map.resolution"),
        (|b| b["map"]["resolution"] = json!(1e-9), "map.resolution"),
        (|b| b["map"]["origin"]["x"] = json!(1e12), "map.origin.x"),
        (|b| b["start"]["yaw"] = json!(1e9), "start.yaw"),
        (
            |b| b["people"][0]["id"] = json!("x".repeat(200)),
            "people[0].id",
        ),
        // objects only: serde's derived structs would also read an array of their fields in
        // order, so each of these planned before
        (|b| b["start"] = json!([2.5, 2.5, 0.0]), "start"),
        (|b| b["goal"] = json!([15.5, 15.5]), "goal"),
        (|b| b["people"][0] = json!([15.5, 17.5, 1.57]), "people[0]"),
        (|b| b["map"] = json!([30, 30, 1.0]), "map"),
        (|b| b["map"] = json!(["lobby"]), "map"),
        (|b| b["params"]["queue"] = json!([0.5]), "params.queue"),
        (|b| b["params"]["walkers"] = json!([2.0]), "params.walkers"),
        (|b| b["params"]["groups"] = json!([2.5]), "params.groups"),
        (|b| b["ros"] = json!({"stamp": [1, 2]}), "ros.stamp"),
    ];
    assert!(!cases.is_empty());
    for (edit, field) in cases {
        let mut body = demo_json();
        edit(&mut body);
        let (s, ct, v) = post_plan(plain_app(), body).await;
        assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some(field));
    }
    // a body of the wrong shape as a whole blames no field (rather than the empty one)
    for body in [json!([1, 2]), json!(3), json!("scene")] {
        let (s, ct, v) = post_plan(plain_app(), body).await;
        assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, None);
        assert!(v.get("field").is_none(), "{v}");
    }
    // origin yaw 0 (a ROS map_server origin [x, y, 0]) is the unrotated map and plans
    let mut body = demo_json();
    body["map"]["origin"]["yaw"] = json!(0.0);
    let (s, _, v) = post_plan(plain_app(), body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
}

#[tokio::test]
async fn over_the_limits_is_413() {
    let small_body = HttpConfig {
        max_body_bytes: 200,
        ..HttpConfig::default()
    };
    let a = app(state_with(
        ModelRegistry::empty(no_runtime()),
        Limits::default(),
        small_body,
    ));
    let (s, ct, v) = post_plan(a, demo_json()).await;
    assert_problem(s, &ct, &v, StatusCode::PAYLOAD_TOO_LARGE, None);

    let small_map = Limits {
        max_cells: 100,
        ..Limits::default()
    };
    let a = app(state_with(
        ModelRegistry::empty(no_runtime()),
        small_map,
        HttpConfig::default(),
    ));
    let (s, ct, v) = post_plan(a, demo_json()).await;
    assert_problem(s, &ct, &v, StatusCode::PAYLOAD_TOO_LARGE, Some("map"));

    let few_people = Limits {
        max_people: 1,
        ..Limits::default()
    };
    let a = app(state_with(
        ModelRegistry::empty(no_runtime()),
        few_people,
        HttpConfig::default(),
    ));
    let (s, ct, v) = post_plan(a, demo_json()).await;
    assert_problem(s, &ct, &v, StatusCode::PAYLOAD_TOO_LARGE, Some("people"));
}

#[tokio::test]
async fn unknown_model_is_404_and_unknown_route_too() {
    let dir = temp_dir("api404");
    write_test_model(&dir, "seeded", 3);
    let a = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let mut body = demo_json();
    body["planner"] = json!("hplsv");
    body["model"] = json!("no-such-model");
    let (s, ct, v) = post_plan(a.clone(), body).await;
    assert_problem(s, &ct, &v, StatusCode::NOT_FOUND, Some("model"));
    let (s, ct, v) = call(a.clone(), "GET", "/v1/models/no-such-model", None, None).await;
    assert_problem(s, &ct, &v, StatusCode::NOT_FOUND, None);
    let (s, ct, v) = call(a.clone(), "GET", "/v1/nothing", None, None).await;
    assert_problem(s, &ct, &v, StatusCode::NOT_FOUND, None);
    // and the model that exists plans
    let mut body = demo_json();
    body["planner"] = json!("hplsv");
    let (s, _, v) = post_plan(a, body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["model"], "seeded");
}

#[tokio::test]
async fn wrong_method_is_405() {
    let (s, ct, v) = call(plain_app(), "GET", "/v1/plan", None, None).await;
    assert_problem(s, &ct, &v, StatusCode::METHOD_NOT_ALLOWED, None);
}

#[tokio::test]
async fn runtime_unavailable_is_503_and_other_planners_keep_working() {
    let dir = temp_dir("api503");
    write_test_model(&dir, "seeded", 3);
    // the cards load, but without ONNX Runtime no model can run
    let a = app(state_with(
        ModelRegistry::open(&dir, no_runtime()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let mut body = demo_json();
    body["planner"] = json!("hplsv");
    let (s, ct, v) = post_plan(a.clone(), body).await;
    assert_problem(s, &ct, &v, StatusCode::SERVICE_UNAVAILABLE, None);
    let detail = v["detail"].as_str().unwrap();
    assert!(detail.contains("scripts/setup-ort.sh"), "{detail}");
    assert!(
        !detail.contains("library missing (test)"),
        "internal detail leaked: {detail}"
    );
    for planner in ["astar", "proxemic", "oracle"] {
        let mut body = demo_json();
        body["planner"] = json!(planner);
        let (s, _, v) = post_plan(a.clone(), body).await;
        assert_eq!(s, StatusCode::OK, "{planner}: {v}");
    }
    let (s, _, v) = call(a.clone(), "GET", "/v1/models", None, None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["models"][0]["available"], false);
    // a probe takes a degraded replica out of rotation: hplsv, the default planner, cannot run
    let (s, ct, v) = call(a.clone(), "GET", "/readyz", None, None).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE, "{v}");
    assert_eq!(ct, "application/json");
    assert_eq!(v["status"], "degraded");
    assert_eq!(v["onnx_runtime"], false);
    assert!(
        v["onnx_runtime_detail"]
            .as_str()
            .unwrap()
            .contains("setup-ort")
    );
    // unless the deployment says it serves the plain planners alone
    let plain_only = app(state_with(
        ModelRegistry::open(&dir, no_runtime()),
        Limits::default(),
        HttpConfig {
            ready_when_degraded: true,
            ..HttpConfig::default()
        },
    ));
    let (s, _, v) = call(plain_only, "GET", "/readyz", None, None).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["status"], "degraded");
    // no model installed at all
    let mut body = demo_json();
    body["planner"] = json!("hplsv");
    let (s, ct, v) = post_plan(plain_app(), body).await;
    assert_problem(s, &ct, &v, StatusCode::SERVICE_UNAVAILABLE, None);
}

#[tokio::test]
async fn models_health_and_openapi() {
    let dir = temp_dir("apimodels");
    write_test_model(&dir, "b-model", 1);
    write_test_model(&dir, "a-model", 2);
    let a = app(state_with(
        ModelRegistry::open(&dir, ort()),
        Limits::default(),
        HttpConfig::default(),
    ));
    let (s, _, v) = call(a.clone(), "GET", "/v1/models", None, None).await;
    assert_eq!(s, StatusCode::OK);
    let ids: Vec<&str> = v["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["card"]["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, vec!["a-model", "b-model"]);
    let (s, _, v) = call(a.clone(), "GET", "/v1/models/b-model", None, None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["card"]["features"]["dim"], hplsv::features::LAYOUT.dim);
    assert_eq!(v["available"], true);
    let (s, _, v) = call(a.clone(), "GET", "/healthz", None, None).await;
    assert_eq!((s, v), (StatusCode::OK, json!({"status": "ok"})));
    let (s, _, v) = call(a.clone(), "GET", "/readyz", None, None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["status"], "ready");
    assert_eq!(v["models_available"], 2);
    let (s, _, v) = call(a, "GET", "/openapi.json", None, None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["openapi"], "3.1.0");
    assert!(v["paths"]["/v1/plan"]["post"].is_object());
}

#[tokio::test]
async fn example_scenes_are_listed_and_each_plans_as_it_is() {
    let (s, ct, v) = call(plain_app(), "GET", "/v1/scenes", None, None).await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(ct, "application/json");
    let names: Vec<&str> = v["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    // the queue's presets first, then every other scenario's, in layer order
    let expected: Vec<&str> = hplsv::scenes::all()
        .iter()
        .flat_map(|s| s.presets().into_iter().map(|p| p.name))
        .collect();
    assert_eq!(names, expected);
    assert_eq!(
        names[..5],
        [
            "demo",
            "demo-rotated",
            "map-100",
            "continuous",
            "walled-room"
        ]
    );
    for name in names {
        let (s, _, scene) = call(
            plain_app(),
            "GET",
            &format!("/v1/scenes/{name}"),
            None,
            None,
        )
        .await;
        assert_eq!(s, StatusCode::OK, "{name}");
        assert!(scene["people"].as_array().unwrap().len() >= 2, "{name}");
        // a preset is a plan request once a planner is added: plain A* cuts, the oracle not
        // the presets are the paper's scenes: a point robot cuts between their people
        let mut scene = scene.clone();
        scene["params"] = common::point_robot();
        let mut astar = scene.clone();
        astar["planner"] = json!("astar");
        let (s, _, a) = post_plan(plain_app(), astar).await;
        assert_eq!(s, StatusCode::OK, "{name}: {a}");
        let mut oracle = scene.clone();
        oracle["planner"] = json!("oracle");
        let (_, _, o) = post_plan(plain_app(), oracle).await;
        assert_eq!(a["found"], true, "{name}");
        assert_eq!(o["found"], true, "{name}");
        assert!(a["violations"].as_u64().unwrap() > 0, "{name}: astar cuts");
        assert_eq!(o["violations"], 0, "{name}: the oracle does not");
        // the zone cells (of every layer) are the cells the violations count
        let zone: Vec<u64> = o["layers"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|l| l["zone_cells"].as_array().unwrap())
            .map(|c| c.as_u64().unwrap())
            .collect();
        assert!(!zone.is_empty(), "{name}");
        let w = scene["map"]["width"].as_u64().unwrap();
        let res = scene["map"]["resolution"].as_f64().unwrap();
        let on_zone = a["path"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| {
                let i = (p["x"].as_f64().unwrap() / res).floor() as u64;
                let j = (p["y"].as_f64().unwrap() / res).floor() as u64;
                zone.contains(&(i + j * w))
            })
            .count();
        // (a space-time plan counts each pose against the zones of its time; `zone_cells` are
        // the zones of now)
        if a["params"]["time_aware"] == false {
            assert_eq!(on_zone as u64, a["violations"].as_u64().unwrap(), "{name}");
        }
    }
    let (s, ct, v) = call(plain_app(), "GET", "/v1/scenes/nope", None, None).await;
    assert_problem(s, &ct, &v, StatusCode::NOT_FOUND, None);
}

#[test]
fn only_plans_bounded_under_a_millisecond_run_on_the_async_workers() {
    use hplsv::planner::{PlanRequest, PlanService, PlannerKind, SMALL_PLAN_STATES};
    let svc = PlanService::new(
        std::sync::Arc::new(ModelRegistry::empty(Runtime::Unavailable("t".into()))),
        Limits::default(),
    );
    let demo = common::demo_scene((2.5, 2.5));
    assert!(u64::from(demo.map.width * demo.map.height) * 8 <= SMALL_PLAN_STATES);
    // (map side, planner, small)
    let cases = [
        (30, PlannerKind::Astar, true),
        (30, PlannerKind::Oracle, true),
        (30, PlannerKind::Proxemic, true),
        // a learned cost may have to be evaluated: always off the runtime
        (30, PlannerKind::Hplsv, false),
        (33, PlannerKind::Astar, false),
        (100, PlannerKind::Oracle, false),
    ];
    for (side, planner, small) in cases {
        let mut req = PlanRequest::from_scene(demo.clone(), planner);
        (req.scene.map.width, req.scene.map.height) = (side, side);
        assert_eq!(svc.is_small(&req), small, "{side}² {planner:?}");
    }
}

#[tokio::test]
async fn plan_workers_run_jobs_on_their_own_threads_and_survive_a_panic() {
    use hplsv::http::workers::Workers;
    let w = Workers::new(2);
    let names: Vec<String> = futures_util::future::join_all((0..8).map(|k| {
        w.run(move || {
            assert!(k < 8);
            std::thread::current().name().unwrap_or("").to_string()
        })
    }))
    .await
    .into_iter()
    .map(|n| n.expect("ran"))
    .collect();
    assert_eq!(names.len(), 8);
    assert!(
        names.iter().all(|n| n.starts_with("hplsv-plan-")),
        "{names:?}"
    );
    // a job that panics gives None and takes no worker with it
    assert_eq!(w.run(|| -> u32 { panic!("injected") }).await, None);
    for _ in 0..4 {
        assert_eq!(w.run(|| 7).await, Some(7));
    }
}

#[tokio::test]
async fn a_key_given_twice_is_named() {
    // at the top level (the field was missing from the problem) and inside an object
    let demo = demo_json().to_string();
    for (body, field) in [
        (demo.replacen('{', "{\"planner\":\"astar\",", 1), "planner"),
        (
            demo.replacen("\"start\":{", "\"start\":{\"x\":1.0,", 1),
            "start.x",
        ),
    ] {
        assert!(body != demo, "the duplicate was written in");
        let (s, ct, v) = call(
            plain_app(),
            "POST",
            "/v1/plan",
            Some(body),
            Some("application/json"),
        )
        .await;
        assert_problem(s, &ct, &v, StatusCode::UNPROCESSABLE_ENTITY, Some(field));
    }
}

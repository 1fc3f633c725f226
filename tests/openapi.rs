//! The committed OpenAPI document is the generated one, and documents every schema and field.

use serde_json::Value;

const COMMITTED: &str = include_str!("../openapi/openapi.json");

#[test]
fn committed_document_matches_the_code() {
    let generated = hplsv::http::openapi::document_json();
    if generated != COMMITTED {
        panic!(
            "openapi/openapi.json is stale; regenerate it with\n    cargo run -q -- openapi > openapi/openapi.json"
        );
    }
}

fn walk_properties(name: &str, schema: &Value, missing: &mut Vec<String>) {
    if let Some(props) = schema.get("properties").and_then(Value::as_object) {
        for (field, s) in props {
            let documented = |k: &str| {
                s.get(k).is_some()
                    || s.get("allOf")
                        .or_else(|| s.get("oneOf"))
                        .and_then(Value::as_array)
                        .is_some_and(|v| v.iter().any(|x| x.get(k).is_some()))
            };
            // a field that is a $ref takes its description and example from the referenced schema
            let is_ref = s.get("$ref").is_some()
                || s.get("oneOf")
                    .and_then(Value::as_array)
                    .is_some_and(|v| v.iter().any(|x| x.get("$ref").is_some()))
                || s.get("allOf").is_some();
            if !is_ref && !documented("description") {
                missing.push(format!("{name}.{field}: description"));
            }
            if !is_ref && !documented("example") && !documented("examples") {
                missing.push(format!("{name}.{field}: example"));
            }
        }
    }
}

#[test]
fn every_schema_and_field_has_a_description_and_an_example() {
    let doc: Value = serde_json::from_str(COMMITTED).unwrap();
    let schemas = doc["components"]["schemas"].as_object().unwrap();
    let mut missing = Vec::new();
    for (name, s) in schemas {
        let has = |k: &str| s.get(k).is_some();
        if !has("description") {
            missing.push(format!("{name}: description"));
        }
        if !has("example")
            && !has("examples")
            && s.get("properties").is_none()
            && s.get("enum").is_none()
            && s.get("oneOf").is_none()
        {
            missing.push(format!("{name}: example"));
        }
        walk_properties(name, s, &mut missing);
    }
    assert!(missing.is_empty(), "undocumented: {missing:#?}");
    for (path, ops) in doc["paths"].as_object().unwrap() {
        for (method, op) in ops.as_object().unwrap() {
            assert!(
                op.get("summary").is_some() || op.get("description").is_some(),
                "{method} {path} has no summary"
            );
        }
    }
}

/// A plan request is a scene plus options, parsed field by field: the document's `PlanRequest`
/// lists exactly the fields the parser takes, and a scene's fields are among them.
#[test]
fn the_plan_request_schema_lists_the_fields_the_parser_takes() {
    let doc: Value = serde_json::from_str(COMMITTED).unwrap();
    let props: Vec<&str> = doc["components"]["schemas"]["PlanRequest"]["properties"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let scene = doc["components"]["schemas"]["Scene"]["properties"]
        .as_object()
        .unwrap();
    assert!(!scene.is_empty());
    for k in scene.keys() {
        assert!(props.contains(&k.as_str()), "{k}");
    }
    // a request with every field set: what the service serialises is what the schema lists,
    // and it parses back
    let scene = hplsv::scenes::presets::scene("lobby-rush").unwrap();
    let mut req =
        hplsv::planner::PlanRequest::from_scene(scene, hplsv::planner::PlannerKind::Oracle);
    req.model = Some("m".into());
    req.include_cost_map = true;
    req.ros = Some(Default::default());
    req.previous_path = vec![req.scene.start];
    req.params.w = Some(3.0);
    req.params
        .scenarios
        .insert("walkers".into(), serde_json::json!({"horizon_s": 1.5}));
    let value = serde_json::to_value(&req).unwrap();
    let mut keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut props_sorted = props.clone();
    props_sorted.sort_unstable();
    keys.sort_unstable();
    assert_eq!(props_sorted, keys);
    let text = serde_json::to_string(&req).unwrap();
    let back: hplsv::planner::PlanRequest = serde_json::from_str(&text).unwrap();
    assert_eq!(back, req);
    // each field the schema lists is taken, and one it does not list is refused by name
    for k in &props {
        assert!(text.contains(&format!("\"{k}\"")), "{k}");
    }
    let unknown = text.replacen('{', "{\"peopel\":[],", 1);
    let e = serde_json::from_str::<hplsv::planner::PlanRequest>(&unknown).unwrap_err();
    assert!(e.to_string().contains("unknown field `peopel`"), "{e}");
    // a field given twice is refused, not silently overwritten
    let twice = text.replacen('{', "{\"planner\":\"astar\",", 1);
    assert!(serde_json::from_str::<hplsv::planner::PlanRequest>(&twice).is_err());
    // an array is not a request (derived structs would take one as positional fields)
    assert!(serde_json::from_str::<hplsv::planner::PlanRequest>("[]").is_err());
    // and allow_unknown defaults to true, ros to none
    let minimal: hplsv::planner::PlanRequest = serde_json::from_str(
        r#"{"map":{"width":2,"height":2,"resolution":1},"start":{"x":0.5,"y":0.5,"yaw":0},"goal":{"x":1.5,"y":1.5}}"#,
    )
    .unwrap();
    assert!(minimal.scene.allow_unknown);
    assert_eq!(minimal.ros, None);
}

#[test]
fn the_plan_option_fields_are_plan_options_own() {
    // the list a batch's errors are named by (`plans[i].params.w`) is PlanOptions's fields,
    // and a plan request's fields are the scene's and those
    let doc: Value = serde_json::from_str(COMMITTED).unwrap();
    let keys = |name: &str| {
        let mut k: Vec<String> = doc["components"]["schemas"][name]["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        k.sort_unstable();
        k
    };
    let mut fields: Vec<String> = hplsv::planner::PLAN_OPTION_FIELDS
        .iter()
        .map(|f| f.to_string())
        .collect();
    fields.sort_unstable();
    assert_eq!(keys("PlanOptions"), fields);
    let mut request = keys("Scene");
    request.extend(fields);
    request.sort_unstable();
    assert_eq!(keys("PlanRequest"), request);
}

/// The four contract gaps Schemathesis found without the repository's config (issue 25):
/// schema = parser.
#[test]
fn the_schema_says_what_the_parser_takes() {
    let doc: Value = serde_json::from_str(COMMITTED).unwrap();
    let schemas = &doc["components"]["schemas"];
    // params.layers: an enum of the registered scenarios, so `[""]` is not schema-valid
    let items = &schemas["PlanParams"]["properties"]["layers"]["items"];
    let names: Vec<&str> = items["enum"]
        .as_array()
        .expect("layers' items are an enum")
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names, hplsv::scenario::names());
    // config.scenarios is always refused (scenarios are named in `scenario`), so not offered;
    // the card's record of a config has it
    let request = &schemas["TrainRequest"]["properties"]["config"]["$ref"];
    assert_eq!(request, "#/components/schemas/TrainOverrides");
    let config = &schemas["TrainOverrides"]["properties"];
    assert!(config.get("scenarios").is_none(), "{config}");
    assert!(config.get("steps").is_some());
    assert!(
        schemas["TrainConfig"]["properties"]
            .get("scenarios")
            .is_some()
    );
    // the generator's [lo, hi] ranges are pairs in the schema as in the parser; lists are not
    let scenes = &config["scenes"]["properties"];
    for range in [
        "cells",
        "queue_len",
        "bystanders",
        "bystander_m",
        "spacing_m",
        "window_m",
    ] {
        let r = &scenes[range];
        assert_eq!(
            (&r["minItems"], &r["maxItems"]),
            (&2.into(), &2.into()),
            "{range}: {r}"
        );
        let one: Result<hplsv::learn::train::TrainConfig, _> =
            serde_json::from_value(serde_json::json!({"scenes": {range: [r["examples"][0][0]]}}));
        assert!(one.is_err(), "{range} of one item parsed");
    }
    assert_eq!(scenes["groups"]["properties"]["cells"]["maxItems"], 2);
    // lists need one value, of any number
    for list in [
        &scenes["resolutions"],
        &config["dqn"]["properties"]["hidden"],
    ] {
        assert_eq!(list["minItems"], 1, "{list}");
    }
    assert!(scenes["resolutions"].get("maxItems").is_none());
    // every number's range is the check's (config::bounds): one example each way
    assert_eq!(config["steps"]["minimum"], 1);
    assert_eq!(scenes["cells"]["items"]["maximum"], 512);
    let cfg_lr = |lr: f64| {
        serde_json::from_value::<hplsv::learn::train::TrainConfig>(
            serde_json::json!({"dqn": {"lr": lr}}),
        )
        .unwrap()
        .validate()
        .map_err(|e| e.field)
    };
    let cfg = |v: serde_json::Value| {
        serde_json::from_value::<hplsv::learn::train::TrainConfig>(v)
            .unwrap()
            .validate()
            .map_err(|e| e.field)
    };
    // f32 numbers: closed ranges whose ends an f32 holds, so rounding never leaves them
    let lr = &config["dqn"]["properties"]["lr"];
    let (lo, hi) = (
        lr["minimum"].as_f64().unwrap(),
        lr["maximum"].as_f64().unwrap(),
    );
    assert!(lo > 0.0 && hi < 1.0, "{lr}");
    assert_eq!(cfg_lr(lo), Ok(()));
    assert_eq!(cfg_lr(hi), Ok(()));
    assert!(cfg_lr(5e-324).is_err() && cfg_lr(0.999_999_999).is_err());
    assert_eq!(
        cfg(serde_json::json!({"dqn": {"lr": 1.0}})),
        Err("dqn.lr".into())
    );
    assert_eq!(cfg(serde_json::json!({"steps": 0})), Err("steps".into()));
    assert_eq!(
        cfg(serde_json::json!({"scenes": {"cells": [12, 513]}})),
        Err("scenes.cells[1]".into())
    );
    assert!(cfg(serde_json::json!({"scenes": {"cells": [12, 512]}})).is_ok());
    // the seed is an int64 (the parser refuses 2^63, tests/train_api.rs)
    let seed = &schemas["TrainRequest"]["properties"]["seed"];
    assert_eq!(seed["format"], "int64", "{seed}");
    // the upload's example image is an image the store takes, with the example YAML
    let paths = &doc["paths"]["/v1/maps/{name}"]["put"]["requestBody"]["content"]["multipart/form-data"]
        ["schema"];
    let upload = match paths.get("$ref").and_then(Value::as_str) {
        Some(r) => &schemas[r.rsplit('/').next().unwrap()],
        None => paths,
    };
    let yaml = upload["properties"]["yaml"]["example"].as_str().unwrap();
    let image = upload["properties"]["image"]["example"].as_str().unwrap();
    let dir = std::env::temp_dir().join(format!("openapi-example-{}", std::process::id()));
    let store = hplsv::maps::MapStore::open(&dir, 1 << 20).unwrap();
    let (info, _) = store.put("example", yaml, image.as_bytes()).unwrap();
    assert_eq!((info.width, info.height), (2, 1));
    let _ = std::fs::remove_dir_all(&dir);
}

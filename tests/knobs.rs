//! The plan knobs, each declared once (`hplsv::planner::KNOBS`): the request schema, the
//! OpenAPI ranges, the documented defaults, the defaults a plan applies and echoes, and
//! `GET /v1/params` all agree with the declaration; and a new knob is one declaration.

mod common;

use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::knobs::*;
use hplsv::planner::{KNOBS, KnobDefault, Limits, PlanRequest, PlanService, PlannerKind};
use serde_json::{Value, json};

fn document() -> Value {
    serde_json::from_str(&hplsv::http::openapi::document_json()).unwrap()
}

#[test]
fn every_knob_is_a_property_of_the_request_schema_with_its_range_and_no_other_is() {
    let doc = document();
    let props = doc["components"]["schemas"]["PlanParams"]["properties"]
        .as_object()
        .expect("PlanParams has properties");
    let mut names: Vec<&str> = props.keys().map(String::as_str).collect();
    names.sort();
    // and `layers`, and each scenario's own object
    let scenarios = hplsv::scenario::names();
    let mut knobs: Vec<&str> = KNOBS
        .iter()
        .map(|k| k.name)
        .chain(["layers"])
        .chain(scenarios.iter().copied())
        .collect();
    knobs.sort();
    assert_eq!(names, knobs);
    assert!(KNOBS.len() >= 30);
    for k in KNOBS {
        let p = &props[k.name];
        let Some(r) = k.range else {
            assert!(
                p.get("minimum").is_none() && p.get("maximum").is_none(),
                "{}",
                k.name
            );
            continue;
        };
        assert_eq!(p["maximum"].as_f64(), Some(r.max), "{}", k.name);
        let lo = if r.min_exclusive {
            "exclusiveMinimum"
        } else {
            "minimum"
        };
        assert_eq!(p[lo].as_f64(), Some(r.min), "{}", k.name);
        // the schema's description is the declaration's documentation
        let said: String = k.doc.lines().map(str::trim).collect::<Vec<_>>().join(" ");
        let described: String = p["description"]
            .as_str()
            .unwrap_or("")
            .lines()
            .map(str::trim)
            .collect::<Vec<_>>()
            .join(" ");
        assert_eq!(described.trim(), said.trim(), "{}", k.name);
    }
}

/// The value a knob's documentation gives after "Default" ("Default 0.01.", "Default: 77/254",
/// "Default 8,000,000", "Default true"), if it gives one.
fn documented_default(doc: &str) -> Option<Value> {
    let at = doc.find("Default")? + "Default".len();
    let token: String = doc[at..]
        .trim_start_matches([':', ' '])
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ':' && *c != '(')
        .collect();
    let token = token.trim_end_matches(['.', ',', ';']).replace(',', "");
    if let Some((a, b)) = token.split_once('/') {
        return Some(json!(a.parse::<f64>().ok()? / b.parse::<f64>().ok()?));
    }
    if let Ok(x) = token.parse::<f64>() {
        return Some(json!(x));
    }
    match token.as_str() {
        "true" => Some(json!(true)),
        "false" => Some(json!(false)),
        _ => None,
    }
}

#[test]
fn each_documented_default_is_the_declared_one() {
    let mut checked = 0;
    for k in KNOBS {
        let declared = match k.default {
            KnobDefault::Number(x) => json!(x),
            KnobDefault::Integer(x) => json!(x as f64),
            KnobDefault::Flag(x) => json!(x),
            KnobDefault::Text(t) => {
                assert!(
                    k.doc.contains(&format!("`{t}` (default)")),
                    "{}: {}",
                    k.name,
                    k.doc
                );
                checked += 1;
                continue;
            }
            KnobDefault::Said(_) => continue,
        };
        let documented = documented_default(k.doc).unwrap_or_else(|| {
            panic!(
                "params.{}'s documentation states no default: {}",
                k.name, k.doc
            )
        });
        match (&declared, &documented) {
            (Value::Number(a), Value::Number(b)) => {
                assert!(
                    (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-12,
                    "{}: declared {a}, documented {b}",
                    k.name
                )
            }
            _ => assert_eq!(declared, documented, "{}", k.name),
        }
        checked += 1;
    }
    assert!(checked >= 25, "{checked}");
    // the reader itself
    assert_eq!(
        documented_default("x. Default 77/254."),
        Some(json!(77.0 / 254.0))
    );
    assert_eq!(documented_default("Default 8,000,000."), Some(json!(8e6)));
    assert_eq!(documented_default("Default 3: reversing"), Some(json!(3.0)));
    assert_eq!(documented_default("no default here"), None);
}

#[test]
fn the_echo_is_the_declared_knobs_with_an_echo_clause_in_declaration_order() {
    let doc = document();
    let props = doc["components"]["schemas"]["ParamsUsed"]["properties"]
        .as_object()
        .expect("ParamsUsed has properties");
    let echoed: Vec<&str> = KNOBS.iter().filter(|k| k.echoed).map(|k| k.name).collect();
    let mut want = echoed.clone();
    // the echo's own field: a space-time plan's time knobs
    want.push("time");
    // (serde_json's maps sort their keys: the struct keeps the declaration's order)
    want.sort();
    let got: Vec<&str> = props.keys().map(String::as_str).collect();
    assert_eq!(got, want);
    // the knobs whose echo is elsewhere, each with its reason at the declaration
    let not: Vec<&str> = KNOBS.iter().filter(|k| !k.echoed).map(|k| k.name).collect();
    assert_eq!(
        not,
        [
            "k_s",
            "proxemic_amplitude",
            "proxemic_covariance",
            "proxemic_cutoff",
            "proxemic_factor",
            "allow_wait",
            "prediction_horizon_s",
            "time_step_s"
        ]
    );
}

#[test]
fn a_plan_without_params_applies_and_echoes_every_declared_default() {
    // a test model, so that hplsv plans too
    let dir = common::temp_dir("knobs-models");
    common::write_test_model(&dir, "knobs-test", 1);
    let service = PlanService::new(
        std::sync::Arc::new(ModelRegistry::open(&dir, common::ort())),
        Limits::default(),
    );
    let mut compared = 0;
    for planner in PlannerKind::all() {
        // 0.1 m cells: finer than the social resolution's default, which is then echoed as is
        let req: PlanRequest = serde_json::from_value(json!({
            "map": {"width": 60, "height": 60, "resolution": 0.1, "origin": {"x": 0.0, "y": 0.0}},
            "start": {"x": 0.55, "y": 0.55, "yaw": 0.0}, "goal": {"x": 5.05, "y": 5.05},
            "people": [{"x": 3.0, "y": 1.5, "yaw": 1.57}],
            "planner": planner.name(),
        }))
        .unwrap();
        let res = service.plan(&req).expect("a plan");
        let echo = serde_json::to_value(&res.params).unwrap();
        for k in KNOBS {
            if !k.echoed {
                assert!(
                    echo.get(k.name).is_none(),
                    "{} is echoed: give its declaration an echo clause",
                    k.name
                );
                continue;
            }
            let want = match k.default {
                KnobDefault::Number(x) => json!(x),
                KnobDefault::Integer(x) => json!(x),
                KnobDefault::Flag(x) => json!(x),
                KnobDefault::Text(t) => json!(t),
                // decided by the plan (a card's, a planner's)
                KnobDefault::Said(_) => continue,
            };
            // a knob is echoed by the planners that read it
            if !k.read_by.reads(planner) {
                continue;
            }
            let got = echo
                .get(k.name)
                .unwrap_or_else(|| panic!("{}: params.{} is not echoed", planner.name(), k.name));
            // time_aware echoes whether the plan was made in space-time: nobody walks here
            if k.name == "time_aware" {
                assert_eq!(got, &json!(false));
            } else {
                assert_eq!(got, &want, "{}: params.{}", planner.name(), k.name);
            }
            compared += 1;
        }
    }
    assert!(compared >= 70, "{compared}");
}

#[tokio::test]
async fn get_params_serves_the_declarations_and_the_point_robot() {
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let app = common::local_app(common::state_with(
        reg,
        Limits::default(),
        Default::default(),
    ));
    let (status, _, body) = common::send(&app, "GET", "/v1/params", None, None).await;
    assert_eq!(status, 200);
    let v: Value = serde_json::from_slice(&body).unwrap();
    let knobs = v["knobs"].as_array().unwrap();
    assert_eq!(knobs.len(), KNOBS.len());
    for (served, k) in knobs.iter().zip(KNOBS) {
        assert_eq!(served["name"], k.name);
        assert_eq!(served["type"], k.kind);
        assert_eq!(served["unit"], k.unit);
        let readers: Vec<PlannerKind> = serde_json::from_value(served["read_by"].clone()).unwrap();
        assert_eq!(readers, k.read_by.planners());
        match k.default {
            KnobDefault::Number(x) => assert_eq!(served["default"], json!(x)),
            KnobDefault::Said(s) => {
                assert_eq!(served["default_said"], s);
                assert!(served.get("default").is_none());
            }
            _ => assert!(served.get("default").is_some()),
        }
    }
    assert_eq!(v["profiles"]["point_robot"], common::point_robot());
    assert_eq!(v["profiles"]["point_robot"]["robot_radius"], json!(0.0));
}

// A knob nobody ships: declared once, it is a field of its struct with its schema, in the
// list, checked against its range and defaulted.
hplsv::hplsv_knobs! {
    /// Throwaway knobs.
    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
    pub struct Throwaway / THROWAWAY / throwaway {
        /// A gain, metres. Default 2.
        gain: f64 = number(2.0), range closed(0.0, 10.0), unit "m", example 2.0, read_by SOCIAL, echo f64 {
            /// The gain used, metres.
            #[schema(example = 2.0)]
        };
        /// A flag nobody echoes. Default false.
        quiet: bool = flag(false), range None, unit "", example true, read_by ALL;
        ..
    }
    /// Throwaway knobs as used.
    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
    pub struct ThrowawayUsed {
        ..
        /// A field of the echo's own.
        pub extra: bool,
    }
}

#[test]
fn a_new_knob_is_one_declaration() {
    assert_eq!(THROWAWAY.len(), 2);
    let k = &throwaway::gain;
    assert_eq!((k.name, k.kind, k.unit), ("gain", "number", "m"));
    assert_eq!(k.read_by, SOCIAL);
    assert_eq!(k.number(None).unwrap(), 2.0);
    assert_eq!(k.number(Some(3.5)).unwrap(), 3.5);
    let e = k.number(Some(11.0)).unwrap_err();
    assert_eq!(e.field, "params.gain");
    assert_eq!(documented_default(k.doc), Some(json!(2.0)));
    let t: Throwaway = serde_json::from_value(json!({"gain": 4.0})).unwrap();
    assert_eq!(t.gain, Some(4.0));
    use utoipa::PartialSchema;
    let schema = serde_json::to_value(Throwaway::schema()).unwrap();
    let gain = &schema["properties"]["gain"];
    assert_eq!(gain["example"], json!(2.0), "{schema}");
    assert!(gain["description"].as_str().unwrap().contains("A gain"));
    // the echo: the gain (its clause's doc and example) and the echo's own field, not the flag
    assert!(k.echoed && !throwaway::quiet.echoed);
    let used = serde_json::to_value(ThrowawayUsed::schema()).unwrap();
    let fields: Vec<&String> = used["properties"].as_object().unwrap().keys().collect();
    assert_eq!(fields, ["extra", "gain"], "{used}");
    assert_eq!(used["properties"]["gain"]["example"], json!(2.0));
    assert!(
        used["properties"]["gain"]["description"]
            .as_str()
            .unwrap()
            .contains("The gain used")
    );
    let u = ThrowawayUsed {
        gain: 1.5,
        extra: true,
    };
    assert_eq!(
        serde_json::to_value(&u).unwrap(),
        json!({"gain": 1.5, "extra": true})
    );
}

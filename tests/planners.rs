//! A planner is one file and one registry line: a throwaway planner, written here as its own
//! file would be and registered with one line, is planned with by name, checked, listed by
//! `GET /v1/planners`, read by the knobs of its kind and has its own under `params.<planner>`
//! (checked, read, in the document) — with no other edit anywhere.

mod common;

use hplsv::http::HttpConfig;
use hplsv::model::ModelRegistry;
use hplsv::planner::planners::{self, ChooseInput, Chosen, Part, Planner};
use hplsv::planner::{Limits, PlanError, PlanRequest, PlanService, PlannerKind, knob};
use hplsv::range::Range;
use hplsv::scenario::{param, parse_params, schema_with};
use hplsv::social::oracle::Oracle;
use serde_json::{Value, json};

/// The throwaway planner's file: the oracle's zones at a weight of its own, its knob `gain`
/// (default 50, not the oracle's 100) under `params.throwaway`.
struct Throwaway;

const GAIN: &[(&str, Range)] = &[("gain", Range::closed(0.0, 1000.0))];

#[derive(Debug, Default, serde::Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
struct ThrowawayParams {
    /// Weight of the zones' cost. Default 50.
    gain: Option<f64>,
}

fn gain(own: Option<&Value>) -> Result<f64, PlanError> {
    let p: ThrowawayParams = parse_params("throwaway", own)?;
    Ok(param("throwaway", GAIN, "gain", p.gain)?.unwrap_or(50.0))
}

impl Planner for Throwaway {
    fn name(&self) -> &'static str {
        "throwaway"
    }

    fn summary(&self) -> &'static str {
        "Each norm's zone at 50 per transition into it (a test planner)."
    }

    fn params_schema(&self) -> Option<utoipa::openapi::RefOr<utoipa::openapi::schema::Schema>> {
        Some(schema_with::<ThrowawayParams>(GAIN))
    }

    fn check_params(&self, params: &Value) -> Result<(), PlanError> {
        gain(Some(params)).map(|_| ())
    }

    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError> {
        let gain = gain(input.own)?;
        let parts = (0..input.layers.layers.len())
            .map(|l| Part {
                provider: Box::new(Oracle),
                layers: Some(vec![l]),
            })
            .collect();
        Ok(Chosen::plain(
            parts,
            input.knobs.w.unwrap_or(gain),
            input.knobs.k_thresh,
        ))
    }
}

/// The registry line, once for this test binary.
fn registered() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| planners::register(&Throwaway).expect("a new name registers"));
}

fn demo(planner: &str) -> Value {
    let mut v = serde_json::to_value(PlanRequest::from_scene(
        // from above the queue, where the straight line cuts it (tests/queue.rs)
        common::demo_scene((15.5, 27.5)),
        PlannerKind::Astar,
    ))
    .unwrap();
    v["planner"] = json!(planner);
    v["params"] = common::point_robot();
    v
}

fn service() -> PlanService {
    PlanService::new(
        std::sync::Arc::new(ModelRegistry::empty(common::ort())),
        Limits::default(),
    )
}

#[test]
fn a_registered_planner_is_planned_with_by_name_and_its_cost_steers_the_path() {
    // before its registry line, the name is refused as any unknown one
    let before = serde_json::from_value::<PlanRequest>(demo("throwaway-unregistered"))
        .expect_err("an unknown planner is refused");
    assert!(
        before
            .to_string()
            .contains("unknown variant `throwaway-unregistered`"),
        "{before}"
    );
    registered();
    let svc = service();
    let plan = |name: &str| {
        let req: PlanRequest = serde_json::from_value(demo(name)).expect("a registered name");
        svc.plan(&req).expect("a plan")
    };
    let mine = plan("throwaway");
    let astar = plan("astar");
    assert_eq!(mine.planner.name(), "throwaway");
    assert!(mine.found && astar.found);
    // the demo's straight line cuts the queue; the throwaway's cost goes round it
    assert!(
        astar.violations > 0,
        "astar cuts the queue: {}",
        astar.violations
    );
    assert_eq!(mine.violations, 0);
    assert!(mine.length_m > astar.length_m);
    // its knobs are checked as any planner's: a bad w is a 422 naming the field
    let mut bad = demo("throwaway");
    bad["params"]["w"] = json!(-1.0);
    let req: PlanRequest = serde_json::from_value(bad).unwrap();
    let err = svc.plan(&req).expect_err("w out of range");
    assert!(err.to_string().contains("params.w"), "{err}");
    // its own knobs are under params.throwaway: checked by it (whichever planner a request
    // asks for), read by it — a gain near 0 cuts the queue as astar does
    let mut own = demo("throwaway");
    own["params"]["throwaway"] = json!({"gain": -1.0});
    let req: PlanRequest = serde_json::from_value(own.clone()).unwrap();
    let err = svc.plan(&req).expect_err("gain out of range");
    assert!(err.to_string().contains("params.throwaway.gain"), "{err}");
    own["planner"] = json!("astar");
    let req: PlanRequest = serde_json::from_value(own.clone()).unwrap();
    assert!(
        svc.plan(&req).is_err(),
        "checked whichever planner reads it"
    );
    own["planner"] = json!("throwaway");
    own["params"]["throwaway"] = json!({"gain": 0.0001});
    let req: PlanRequest = serde_json::from_value(own).unwrap();
    let weak = svc.plan(&req).expect("a plan");
    assert!(
        weak.violations > 0 && weak.params.w < 0.001,
        "{}",
        weak.params.w
    );
    assert_eq!(mine.params.w, 50.0);
    // a planner without knobs of its own refuses its object
    let mut none = demo("astar");
    none["params"]["astar"] = json!({});
    let req: PlanRequest = serde_json::from_value(none).unwrap();
    let err = svc.plan(&req).expect_err("astar takes no knobs of its own");
    assert!(err.to_string().contains("params.astar"), "{err}");
    // not learned: a model is not read, so naming one is refused
    let mut with_model = demo("throwaway");
    with_model["model"] = json!("some-model");
    let req: PlanRequest = serde_json::from_value(with_model).unwrap();
    assert!(svc.plan(&req).is_err());
    // and its plans on a small map are small ones (no network to run)
    let req: PlanRequest = serde_json::from_value(demo("throwaway")).unwrap();
    assert_eq!(
        svc.is_small(&req),
        svc.is_small(&serde_json::from_value(demo("oracle")).unwrap())
    );
}

#[test]
fn a_registered_planner_is_listed_and_reads_the_knobs_of_its_kind() {
    registered();
    let names: Vec<&str> = PlannerKind::all().iter().map(|p| p.name()).collect();
    assert_eq!(names, ["astar", "proxemic", "oracle", "hplsv", "throwaway"]);
    // a social planner reads the social cost's knobs, and not hplsv's or proxemic's own
    let me = PlannerKind::by_name("throwaway").unwrap();
    assert!(knob::w.read_by.reads(me));
    assert!(knob::robot_radius.read_by.reads(me));
    assert!(!knob::k_s.read_by.reads(me));
    assert!(!knob::proxemic_amplitude.read_by.reads(me));
    // names are unique
    assert!(planners::register(&Throwaway).is_err());
    // the document gives its own knobs' schema under PlanParams
    let doc: Value = serde_json::from_str(&hplsv::http::openapi::document_json()).unwrap();
    let props = &doc["components"]["schemas"]["PlanParams"]["properties"];
    assert_eq!(
        props["throwaway"]["$ref"],
        json!("#/components/schemas/ThrowawayPlannerParams")
    );
    let gain = &doc["components"]["schemas"]["ThrowawayPlannerParams"]["properties"]["gain"];
    assert_eq!(gain["maximum"].as_f64(), Some(1000.0));

    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    rt.block_on(async {
        let app = common::local_app(common::state_with(
            ModelRegistry::empty(common::ort()),
            Limits::default(),
            HttpConfig::default(),
        ));
        let (status, _, body) = common::send(&app, "GET", "/v1/planners", None, None).await;
        assert_eq!(status, 200);
        let v: Value = serde_json::from_slice(&body).unwrap();
        let listed: Vec<&str> = v["planners"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap())
            .collect();
        assert_eq!(listed, names);
        let t = &v["planners"][4];
        assert_eq!(t["social"], json!(true));
        assert_eq!(t["learned"], json!(false));
        assert_eq!(v["default"], json!("hplsv"));
        // the knobs it reads are said so in /v1/params
        let (_, _, body) = common::send(&app, "GET", "/v1/params", None, None).await;
        let p: Value = serde_json::from_slice(&body).unwrap();
        let w = p["knobs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|k| k["name"] == "w")
            .unwrap();
        assert!(
            w["read_by"]
                .as_array()
                .unwrap()
                .contains(&json!("throwaway"))
        );
        // and a plan by HTTP
        let (status, _, body) =
            common::send(&app, "POST", "/v1/plan", Some(&demo("throwaway")), None).await;
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    });
}

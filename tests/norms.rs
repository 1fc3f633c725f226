//! A norm is two files and two registry lines: a throwaway norm — its rule (a `Scenario` and
//! its `Zone`) and its scene data (a `NormData`), written here as their two files would be and
//! registered with one line each — is read by every plan, priced by the oracle, counted in the
//! response, listed by the API with its example scene, and reported as unpriced by hplsv and
//! `/readyz` (no model covers it), with no other edit anywhere.

mod common;

use std::path::Path;

use hplsv::grid::Vec2;
use hplsv::http::HttpConfig;
use hplsv::model::ModelRegistry;
use hplsv::planner::Limits;
use hplsv::range::Range;
use hplsv::scenario::{self, Scenario, SceneInput, Zone, param, parse_params, schema_with};
use hplsv::scene::{Person, Scene, SceneError};
use hplsv::scenes::{self, EvalSet, NormData, Preset, SceneConfig};
use rand::rngs::StdRng;
use serde_json::{Value, json};

// ---- the rule's file: everyone's personal bubble, `radius` metres round them ----

const NAME: &str = "bubble";
const BOUNDS: &[(&str, Range)] = &[("radius", Range::closed(0.0, 5.0))];

#[derive(Debug, Clone, Copy, Default, serde::Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
struct BubbleParams {
    /// Radius of everyone's bubble, metres. Default 1.
    radius: Option<f64>,
}

struct BubbleRule;

struct BubbleZone {
    people: Vec<Vec2>,
    radius: f64,
}

impl Zone for BubbleZone {
    fn scenario(&self) -> &'static str {
        NAME
    }
    fn violates(&self, p: Vec2) -> bool {
        self.people.iter().any(|q| (p - *q).norm() < self.radius)
    }
    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let r = Vec2::new(self.radius, self.radius);
        let lo = self.people.iter().copied().reduce(|a, b| a.inf(&b))?;
        let hi = self.people.iter().copied().reduce(|a, b| a.sup(&b))?;
        Some((lo - r, hi + r))
    }
    fn members(&self) -> Vec<usize> {
        (0..self.people.len()).collect()
    }
    fn params_used(&self) -> Value {
        json!({"radius": self.radius})
    }
}

impl Scenario for BubbleRule {
    fn name(&self) -> &'static str {
        NAME
    }
    fn description(&self) -> &'static str {
        "Keep out of everyone's personal bubble (a test norm)."
    }
    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        schema_with::<BubbleParams>(BOUNDS)
    }
    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&Value>,
    ) -> Result<Box<dyn Zone>, SceneError> {
        let p: BubbleParams = parse_params(NAME, params)?;
        let radius = param(NAME, BOUNDS, "radius", p.radius)?.unwrap_or(1.0);
        Ok(Box::new(BubbleZone {
            people: input.people.iter().map(Person::position).collect(),
            radius,
        }))
    }
}

// ---- the data's file: one example scene, one evaluation set ----

struct BubbleData;

fn bubble_scene() -> Scene {
    // one person standing on the straight line from the start to the goal, in a 6 m room
    serde_json::from_value(json!({
        "map": {"width": 30, "height": 30, "resolution": 0.2, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 0.5, "y": 3.1, "yaw": 0.0},
        "goal": {"x": 5.5, "y": 3.1},
        "people": [{"x": 3.0, "y": 3.5, "yaw": 0.0}],
    }))
    .expect("a scene")
}

impl NormData for BubbleData {
    fn rule(&self) -> &'static dyn Scenario {
        &BubbleRule
    }
    fn random_scene(&self, _rng: &mut StdRng, _cfg: &SceneConfig) -> Scene {
        bubble_scene()
    }
    fn eval_sets(&self, _seed: u64, _per: usize) -> Vec<EvalSet> {
        vec![EvalSet {
            name: "bubble".into(),
            layers: vec![NAME],
            scenes: vec![bubble_scene()],
        }]
    }
    fn presets(&self) -> Vec<Preset> {
        vec![Preset {
            name: "bubble-demo",
            title: "Bubble",
            description: "Someone standing on the straight line.",
            build: bubble_scene,
        }]
    }
}

// ---- the two registry lines, once for this test binary ----

fn registered() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        scenario::register(&BubbleRule).expect("a new name registers");
        scenes::register(&BubbleData).expect("its data registers");
    });
}

fn request(planner: &str, params: Value) -> Value {
    let mut r = serde_json::to_value(bubble_scene()).unwrap();
    r["planner"] = json!(planner);
    let mut p = common::point_robot();
    for (k, v) in params.as_object().unwrap() {
        p[k] = v.clone();
    }
    r["params"] = p;
    r
}

fn layer<'a>(plan: &'a Value, name: &str) -> Option<&'a Value> {
    plan["layers"]
        .as_array()?
        .iter()
        .find(|l| l["scenario"] == name)
}

#[tokio::test]
async fn a_registered_norm_is_read_priced_counted_and_listed() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let app = |reg: ModelRegistry| {
        common::local_app(common::state_with(
            reg,
            Limits::default(),
            HttpConfig::default(),
        ))
    };
    let shipped = app(ModelRegistry::open(&models, common::ort()));
    let plan = |app: axum::Router, body: Value| async move {
        let (status, _, bytes) = common::send(&app, "POST", "/v1/plan", Some(&body), None).await;
        (status, serde_json::from_slice::<Value>(&bytes).unwrap())
    };
    // before its registry lines, its knobs are refused as any unknown key of params
    let (status, before) = plan(shipped.clone(), request("oracle", json!({"bubble": {}}))).await;
    assert_eq!(status, 422, "{before}");
    assert!(
        layer(
            &plan(shipped.clone(), request("astar", json!({}))).await.1,
            NAME
        )
        .is_none()
    );

    registered();
    let (_, astar) = plan(shipped.clone(), request("astar", json!({}))).await;
    let (_, oracle) = plan(shipped.clone(), request("oracle", json!({}))).await;
    assert_eq!(astar["found"], true);
    assert_eq!(oracle["found"], true);
    // astar walks through the bubble; the oracle, which prices every registered norm, not
    let a = layer(&astar, NAME).expect("astar's plan reads the new layer");
    let o = layer(&oracle, NAME).expect("the oracle's plan reads the new layer");
    assert!(a["violations"].as_u64().unwrap() > 0, "{a}");
    assert_eq!(o["violations"], 0, "{o}");
    assert_eq!(o["params"], json!({"radius": 1.0}));
    // its knobs are checked and echoed as the built-in norms' are
    let (status, bad) = plan(
        shipped.clone(),
        request("oracle", json!({"bubble": {"radius": -1.0}})),
    )
    .await;
    assert_eq!(status, 422);
    assert!(bad.to_string().contains("params.bubble.radius"), "{bad}");
    let (_, small) = plan(
        shipped.clone(),
        request("astar", json!({"bubble": {"radius": 0.3}})),
    )
    .await;
    assert_eq!(
        layer(&small, NAME).unwrap()["params"],
        json!({"radius": 0.3})
    );
    // hplsv: no shipped model covers it, said rather than skipped
    let (status, learned) = plan(shipped.clone(), request("hplsv", json!({}))).await;
    assert_eq!(status, 200, "{learned}");
    assert_eq!(learned["unpriced_layers"], json!([NAME]));
    // the API lists it, its example scene, and /readyz what no model covers
    let (_, _, body) = common::send(&shipped, "GET", "/v1/scenarios", None, None).await;
    let listed: Value = serde_json::from_slice(&body).unwrap();
    assert!(
        listed
            .to_string()
            .contains("Keep out of everyone's personal bubble")
    );
    let (_, _, body) = common::send(&shipped, "GET", "/v1/scenes", None, None).await;
    let presets: Value = serde_json::from_slice(&body).unwrap();
    assert!(
        presets["scenes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["name"] == "bubble-demo"),
        "{presets}"
    );
    let (_, _, body) = common::send(&shipped, "GET", "/readyz", None, None).await;
    let ready: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(ready["scenarios_without_model"], json!([NAME]), "{ready}");
    // and the evaluator reads its sets by name, as any norm's
    let sets = scenes::sets_of(7, 5, Some(NAME));
    assert_eq!(sets.len(), 1);
    assert_eq!(sets[0].layers, vec![NAME]);
}

//! `GET /v1/params`: every plan knob as declared (`crate::planner::KNOBS`) — its type, default,
//! range, unit, the planners that read it and its documentation — and the named sets of
//! values a client may start from (the paper's point robot), so that a client's defaults are
//! the server's, served rather than copied.

use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use crate::planner::{KNOBS, Knob, KnobDefault, PlanParams, PlannerKind};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list_params))
}

/// A knob's default value: a number (an integer knob's written as one), a flag or a string.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum KnobValue {
    Number(f64),
    Integer(u64),
    Flag(bool),
    Text(&'static str),
}

/// `anyOf` number, boolean, string: a derived `oneOf` with an integer beside the number would
/// refuse every integer default, which both match (Schemathesis: 3.0 under `oneOf`).
impl utoipa::PartialSchema for KnobValue {
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        use utoipa::openapi::schema::{AnyOfBuilder, ObjectBuilder, Type};
        AnyOfBuilder::new()
            .item(ObjectBuilder::new().schema_type(Type::Number))
            .item(ObjectBuilder::new().schema_type(Type::Boolean))
            .item(ObjectBuilder::new().schema_type(Type::String))
            .description(Some(
                "A knob's default value: a number (integers included), a flag or a string.",
            ))
            .examples([serde_json::json!(0.01)])
            .into()
    }
}

impl ToSchema for KnobValue {}

/// One plan knob, `params.<name>`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct KnobInfo {
    /// Its name in `params`.
    #[schema(example = "turn_cost")]
    pub name: &'static str,
    /// Its JSON type: `number`, `integer`, `boolean` or `string`.
    #[serde(rename = "type")]
    #[schema(example = "number")]
    pub kind: &'static str,
    /// The value a plan takes when the request leaves the knob out; absent when the plan
    /// decides it (then `default_said` says how).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub default: Option<KnobValue>,
    /// The default in words when the plan decides it (a model card's, a planner's).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = "the model card's")]
    pub default_said: Option<&'static str>,
    /// The least value allowed (inclusive).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 0.0)]
    pub minimum: Option<f64>,
    /// The bound every value must be above.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 0.0)]
    pub exclusive_minimum: Option<f64>,
    /// The greatest value allowed (for integers, the document's bound; a server may cap lower:
    /// see `/readyz`'s limits and a 422's message).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 100.0)]
    pub maximum: Option<f64>,
    /// Its unit ("" for none).
    #[schema(example = "m")]
    pub unit: &'static str,
    /// The planners that read it (the others accept and check it, and ignore it).
    #[schema(example = json!(["astar", "proxemic", "oracle", "hplsv"]))]
    pub read_by: Vec<PlannerKind>,
    /// What it is, as the request schema documents it.
    #[schema(example = "Cost of one 45° in-place turn, metres of travel. Default 0.01.")]
    pub description: String,
}

impl KnobInfo {
    fn of(k: &Knob) -> KnobInfo {
        let (default, default_said) = match k.default {
            KnobDefault::Number(x) => (Some(KnobValue::Number(x)), None),
            KnobDefault::Integer(x) => (Some(KnobValue::Integer(x)), None),
            KnobDefault::Flag(x) => (Some(KnobValue::Flag(x)), None),
            KnobDefault::Text(x) => (Some(KnobValue::Text(x)), None),
            KnobDefault::Said(s) => (None, Some(s)),
        };
        let (minimum, exclusive_minimum, maximum) = match k.range {
            Some(r) if r.min_exclusive => (None, Some(r.min), Some(r.max)),
            Some(r) => (Some(r.min), None, Some(r.max)),
            None => (None, None, None),
        };
        KnobInfo {
            name: k.name,
            kind: k.kind,
            default,
            default_said,
            minimum,
            exclusive_minimum,
            maximum,
            unit: k.unit,
            read_by: k.read_by.planners(),
            description: k
                .doc
                .lines()
                .map(str::trim)
                .collect::<Vec<_>>()
                .join(" ")
                .trim()
                .to_string(),
        }
    }
}

/// The plan knobs and the named sets of them.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ParamsInfo {
    /// Every knob of `params`, in the request schema's order (the scenarios' own knobs,
    /// `params.<scenario>`, are in the request schema's `params.<scenario>` objects).
    #[schema(example = json!([{"name": "turn_cost", "type": "number", "default": 0.01, "minimum": 0.0,
        "maximum": 100.0, "unit": "m", "read_by": ["astar", "proxemic", "oracle", "hplsv"],
        "description": "Cost of one 45° in-place turn, metres of travel. Default 0.01."}]))]
    pub knobs: Vec<KnobInfo>,
    /// Named sets of knob values to start a request's `params` from.
    pub profiles: Profiles,
}

/// Named sets of knob values (each a `params` object with only its knobs set).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Profiles {
    /// The paper's robot: no radius, no inflation, reverse at the forward cost, the goal cell
    /// or nothing, the optimal search; the evaluation sets are judged with it.
    #[schema(value_type = PlanParams)]
    pub point_robot: serde_json::Value,
}

/// `params` with its unset knobs left out.
fn set_values(p: &PlanParams) -> serde_json::Value {
    let mut v = serde_json::to_value(p).expect("params serialise");
    if let Some(o) = v.as_object_mut() {
        o.retain(|_, x| !x.is_null());
    }
    v
}

/// List the plan knobs.
///
/// Each knob of a plan's `params` with its type, default, range, unit and the planners that
/// read it; and named sets of values (`point_robot`) a client may start from.
#[utoipa::path(
    get,
    path = "/v1/params",
    tag = "plan",
    responses((status = 200, description = "The plan knobs", body = ParamsInfo))
)]
async fn list_params() -> Json<ParamsInfo> {
    Json(ParamsInfo {
        knobs: KNOBS.iter().map(KnobInfo::of).collect(),
        profiles: Profiles {
            point_robot: set_values(&PlanParams::point_robot()),
        },
    })
}

//! `GET /v1/scenarios`: the registered social scenarios (the layers a scene is read with), what
//! each norm is, its default model and its example scenes.

use axum::Json;
use axum::extract::State;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list_scenarios))
}

/// One registered scenario.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ScenarioInfo {
    /// Its name: the key of `params.<name>`, of `params.layers` entries and of a plan's `layers`.
    #[schema(example = "queue")]
    pub name: &'static str,
    /// The norm, in one line.
    #[schema(example = "Join a queue at its end")]
    pub description: &'static str,
    /// The model hplsv prices this scenario with when a plan names none, if one is set.
    #[schema(example = "queue-v8")]
    pub default_model: Option<String>,
    /// Its example scenes (`GET /v1/scenes/{name}`).
    #[schema(example = json!(["demo", "walled-room"]))]
    pub presets: Vec<&'static str>,
}

/// The registered scenarios, in layer order.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ScenarioList {
    /// Scenarios, in layer order.
    #[schema(example = json!([{"name": "queue", "description": "Join a queue at its end", "default_model": "queue-v8", "presets": ["demo"]}]))]
    pub scenarios: Vec<ScenarioInfo>,
}

/// List the social scenarios.
///
/// Every scene is read by all of them (or those in `params.layers`); a path violates the scene
/// where it violates any of their zones.
#[utoipa::path(
    get,
    path = "/v1/scenarios",
    tag = "scenes",
    responses((status = 200, description = "The registered scenarios", body = ScenarioList))
)]
async fn list_scenarios(State(st): State<AppState>) -> Json<ScenarioList> {
    let reg = st.planner.registry();
    Json(ScenarioList {
        scenarios: crate::scenario::all()
            .iter()
            .map(|s| ScenarioInfo {
                name: s.name(),
                description: s.description(),
                default_model: reg.default_for(s.name()),
                presets: crate::scenes::by_name(s.name())
                    .map(|d| d.presets().iter().map(|p| p.name).collect())
                    .unwrap_or_default(),
            })
            .collect(),
    })
}

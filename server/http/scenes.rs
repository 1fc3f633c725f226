//! `GET /v1/scenes` and `GET /v1/scenes/{name}`: the example scenes (the page's presets), in the
//! format `/v1/plan` takes.

use axum::Json;
use axum::extract::Path;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::error::{ApiError, Problem};
use crate::scene::Scene;
use crate::scenes::presets::{self, PresetInfo};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_scenes))
        .routes(routes!(get_scene))
}

/// The example scenes.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct SceneList {
    /// Presets, in display order.
    #[schema(example = json!([{"name": "demo", "title": "The paper's 30×30 demo", "description": "Two people queue above the goal at 1 m cells.", "scenario": "queue"}]))]
    pub scenes: Vec<PresetInfo>,
}

/// List example scenes.
///
/// The presets the page offers, each with the scenario it shows; fetch one with
/// `GET /v1/scenes/{name}`.
#[utoipa::path(
    get,
    path = "/v1/scenes",
    tag = "scenes",
    responses((status = 200, description = "The example scenes", body = SceneList))
)]
async fn list_scenes() -> Json<SceneList> {
    Json(SceneList {
        scenes: presets::list(),
    })
}

/// Get an example scene.
///
/// The scene's fields are those of a `/v1/plan` request: add `planner` (and anything else) and
/// post it.
#[utoipa::path(
    get,
    path = "/v1/scenes/{name}",
    tag = "scenes",
    params(("name" = String, Path, description = "Preset name", example = "demo")),
    responses(
        (status = 200, description = "The scene", body = Scene),
        (status = 404, description = "No such preset", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_scene(Path(name): Path<String>) -> Result<Json<Scene>, ApiError> {
    presets::scene(&name)
        .map(Json)
        .ok_or_else(|| ApiError::not_found(format!("no example scene named {name:?}")))
}

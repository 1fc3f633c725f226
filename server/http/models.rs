//! `GET /v1/models` and `GET /v1/models/{id}`: the model cards of the installed models.

use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::error::{ApiError, Problem};
use crate::model::{Model, ModelCard, Refusal};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_models))
        .routes(routes!(get_model))
}

/// A model card and whether the model can run now.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ModelInfo {
    /// Whether planner hplsv can use the model now (false while ONNX Runtime is unavailable).
    #[schema(example = true)]
    pub available: bool,
    /// The model card.
    pub card: ModelCard,
}

/// The installed models.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ModelList {
    /// Accepted models, by id; the first is hplsv's default.
    #[schema(example = json!([]))]
    pub models: Vec<ModelInfo>,
    /// Cards found in the models directory but refused, with the reason.
    #[schema(example = json!([{"file": "old.json", "error": "feature layout people-ego v0 does not match"}]))]
    pub refused: Vec<Refusal>,
}

fn info(m: &Model) -> ModelInfo {
    ModelInfo {
        available: m.is_available(),
        card: m.card.clone(),
    }
}

/// List models.
#[utoipa::path(
    get,
    path = "/v1/models",
    tag = "models",
    responses((status = 200, description = "Installed models and refused cards", body = ModelList))
)]
async fn list_models(State(st): State<AppState>) -> Json<ModelList> {
    let reg = st.planner.registry();
    Json(ModelList {
        models: reg.list().iter().map(|m| info(m)).collect(),
        refused: reg.refused(),
    })
}

/// Get one model's card.
#[utoipa::path(
    get,
    path = "/v1/models/{id}",
    tag = "models",
    params(("id" = String, Path, description = "Model id", example = "queue-v8")),
    responses(
        (status = 200, description = "The model card", body = ModelInfo),
        (status = 404, description = "No such model", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_model(
    State(st): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<ModelInfo>, ApiError> {
    st.planner
        .registry()
        .get(&id)
        .map(|m| Json(info(&m)))
        .ok_or_else(|| ApiError::not_found(format!("no model with id {id:?}")))
}

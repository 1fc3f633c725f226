//! `/v1/models`: the installed models' cards, which one is the default (`GET`/`PUT
//! /v1/models/default`), and deleting a candidate (`DELETE /v1/models/{id}`). A trained model
//! arrives as a candidate; only an authorised PUT makes it what everyone plans with.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::auth::{Admin, AuthProblems};
use super::error::{ApiError, Problem};
use super::extract::{ApiJson, JsonBodyProblems};
use crate::model::{Model, ModelCard, ModelRegistry, Refusal, RegistryError};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_models))
        .routes(routes!(get_default, set_default))
        .routes(routes!(get_model, delete_model))
}

/// A model card, its role and whether the model can run now.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ModelInfo {
    /// Whether planner hplsv can use the model now (false while ONNX Runtime is unavailable).
    #[schema(example = true)]
    pub available: bool,
    /// Whether this is a default model, used when a plan names none (for the scenarios in
    /// `default_for`); the others are candidates, used only by requests that name them.
    #[schema(example = true)]
    pub default: bool,
    /// The scenarios this model is the default of.
    #[schema(example = json!(["queue"]))]
    pub default_for: Vec<String>,
    /// The scenarios the model prices (its card's `scenario`, split at `+`).
    #[schema(example = json!(["queue"]))]
    pub scenarios: Vec<String>,
    /// SHA-256 of the ONNX file as loaded, hex.
    #[schema(example = "e4b2f66673f069f2ac0c774d51d2e838452a4e147034414f8570cb4a7f06394e")]
    pub sha256: String,
    /// The model card.
    pub card: ModelCard,
}

/// Which model to make the default.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"id": "queue-v8"}))]
pub struct DefaultModel {
    /// An installed model's id.
    #[schema(example = "queue-v8")]
    pub id: String,
}

crate::strict::objects_only!(DefaultModel, "{id}", serialize);

/// The installed models.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ModelList {
    /// The first default model's id (what hplsv plans with when no scenario a request applies
    /// has a default of its own), if one is set.
    #[schema(example = "queue-v8")]
    pub default: Option<String>,
    /// Each scenario's default model: hplsv prices that scenario with it in every scene.
    #[schema(example = json!({"queue": "queue-v8", "groups": "groups-v1"}))]
    pub defaults: std::collections::BTreeMap<String, String>,
    /// Accepted models, by id.
    #[schema(example = json!([]))]
    pub models: Vec<ModelInfo>,
    /// Cards found in the models directory but refused, with the reason.
    #[schema(example = json!([{"file": "old.json", "error": "feature layout people-ego v0 does not match"}]))]
    pub refused: Vec<Refusal>,
}

fn info(reg: &ModelRegistry, m: &Model) -> ModelInfo {
    let default_for: Vec<String> = reg
        .defaults_by_scenario()
        .into_iter()
        .filter(|(_, id)| *id == m.card.id)
        .map(|(s, _)| s)
        .collect();
    ModelInfo {
        available: m.is_available(),
        default: reg.default_ids().contains(&m.card.id),
        default_for,
        scenarios: m.card.scenarios().iter().map(|s| s.to_string()).collect(),
        sha256: m.sha256.clone(),
        card: m.card.clone(),
    }
}

impl From<RegistryError> for ApiError {
    fn from(e: RegistryError) -> Self {
        match e {
            RegistryError::Unknown(_) => ApiError::not_found(e.to_string()),
            RegistryError::IsDefault(_) => {
                ApiError::new(StatusCode::CONFLICT, "conflict", "Conflict", e.to_string())
            }
            RegistryError::NoDirectory(_) => ApiError::unavailable(e.to_string()),
            RegistryError::Io(err) => ApiError::internal("cannot change the models directory", err),
        }
    }
}

/// List models.
///
/// Every accepted model with its card, whether it can run now and which scenarios it is the
/// default of, and every refused card with the reason.
#[utoipa::path(
    get,
    path = "/v1/models",
    tag = "models",
    responses((status = 200, description = "Installed models and refused cards", body = ModelList))
)]
async fn list_models(State(st): State<AppState>) -> Json<ModelList> {
    let reg = st.planner.registry();
    Json(ModelList {
        default: reg.default_id(),
        defaults: reg.defaults_by_scenario(),
        models: reg.list().iter().map(|m| info(reg, m)).collect(),
        refused: reg.refused(),
    })
}

/// Get one model's card.
///
/// The card (features, actions, k_s, w, k_thresh, training and evaluation records) and the
/// model's role.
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
    let reg = st.planner.registry();
    reg.get(&id)
        .map(|m| Json(info(reg, &m)))
        .ok_or_else(|| ApiError::not_found(format!("no model with id {id:?}")))
}

/// Get the default model.
///
/// The first default: what hplsv plans with when no scenario a request applies has a default
/// of its own.
#[utoipa::path(
    get,
    path = "/v1/models/default",
    tag = "models",
    responses(
        (status = 200, description = "The default model", body = ModelInfo),
        (status = 404, description = "No default model is set", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_default(State(st): State<AppState>) -> Result<Json<ModelInfo>, ApiError> {
    let reg = st.planner.registry();
    reg.default_model()
        .map(|m| Json(info(reg, &m)))
        .ok_or_else(|| {
            ApiError::not_found("no default model is set; PUT /v1/models/default to set one")
        })
}

/// Make a model the default.
///
/// From now on, plans that name no model use it, for every client, and it stays the default
/// after a restart (unless the server is started with `--default-model`). Authorised.
#[utoipa::path(
    put,
    path = "/v1/models/default",
    tag = "models",
    request_body = DefaultModel,
    security((), ("bearer" = [])),
    responses(
        (status = 200, description = "The new default model", body = ModelInfo),
        JsonBodyProblems,
        AuthProblems,
        (status = 404, description = "No such model", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Body of the wrong shape", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "The models directory is missing", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn set_default(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(req): ApiJson<DefaultModel>,
) -> Result<Json<ModelInfo>, ApiError> {
    let reg = st.planner.registry();
    let m = reg.set_default(&req.id)?;
    Ok(Json(info(reg, &m)))
}

/// Delete a model.
///
/// Removes its card and ONNX file. The default model cannot be deleted. Authorised.
#[utoipa::path(
    delete,
    path = "/v1/models/{id}",
    tag = "models",
    params(("id" = String, Path, description = "Model id", example = "queue-job-3f2a")),
    security((), ("bearer" = [])),
    responses(
        (status = 204, description = "Deleted"),
        AuthProblems,
        (status = 404, description = "No such model", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The model is the default", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "The models directory is missing", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn delete_model(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<String>,
) -> Result<StatusCode, ApiError> {
    st.planner.registry().remove(&id)?;
    Ok(StatusCode::NO_CONTENT)
}

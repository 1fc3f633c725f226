//! `GET /healthz` (the process is up) and `GET /readyz` (what it can serve now).

use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(healthz))
        .routes(routes!(readyz))
}

/// Liveness.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Health {
    /// Always `ok` while the process serves requests.
    #[schema(example = "ok")]
    pub status: String,
}

/// Readiness and what is degraded.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Ready {
    /// `ready` when every planner can run and models can be trained; `degraded` when hplsv
    /// (the default planner) cannot (no runtime, or no default model) or the models directory
    /// is gone, while astar, proxemic and oracle still serve. The answer is 503 while degraded
    /// (unless the server runs with `--ready-when-degraded`).
    #[schema(example = "ready")]
    pub status: String,
    /// Whether ONNX Runtime is loaded.
    #[schema(example = true)]
    pub onnx_runtime: bool,
    /// Why ONNX Runtime is not loaded, with the command that installs it.
    #[schema(example = json!(null))]
    pub onnx_runtime_detail: Option<String>,
    /// The default model's id, if one is set and installed.
    #[schema(example = "queue-v8")]
    pub default_model: Option<String>,
    /// Registered scenarios no default model covers: hplsv prices nothing for their norm
    /// (plans name them in `unpriced_layers`) until one is set (`PUT /v1/models/default`).
    #[serde(default)]
    #[schema(example = json!([]))]
    pub scenarios_without_model: Vec<String>,
    /// Whether the models directory is there (training writes into it).
    #[schema(example = true)]
    pub models_dir: bool,
    /// Models that can run now.
    #[schema(example = 1)]
    pub models_available: usize,
    /// Model cards refused at load.
    #[schema(example = 0)]
    pub models_refused: usize,
    /// Plans computing now (never more than the planning slots).
    #[schema(example = 0)]
    pub plans_running: usize,
    /// The most plans that have computed at once since the server started.
    #[schema(example = 2)]
    pub plans_running_peak: usize,
    /// Plans stopped early since the server started because their request's deadline passed
    /// or their client went away (the search ended, not only the request).
    #[schema(example = 0)]
    pub plans_cancelled: u64,
}

/// Liveness probe.
///
/// 200 while the process serves requests; it reads nothing else, so it answers even while
/// every planning slot is busy.
#[utoipa::path(get, path = "/healthz", tag = "health", responses((status = 200, description = "Alive", body = Health)))]
async fn healthz() -> Json<Health> {
    Json(Health {
        status: "ok".into(),
    })
}

/// Readiness probe.
///
/// 200 when every planner can run: ONNX Runtime loaded, a default model set, the models
/// directory there. 503 while degraded (hplsv, the default planner, cannot run, or training
/// cannot write), so that a probe takes the replica out of rotation; the body says what is
/// missing either way. A server started with `--ready-when-degraded` (serving the plain
/// planners alone) answers 200 while degraded.
#[utoipa::path(get, path = "/readyz", tag = "health", responses(
    (status = 200, description = "Ready (or degraded, with `--ready-when-degraded`)", body = Ready),
    (status = 503, description = "Degraded: hplsv cannot run, or the models directory is gone", body = Ready),
))]
async fn readyz(State(st): State<AppState>) -> (StatusCode, Json<Ready>) {
    let reg = st.planner.registry();
    let available = reg.list().iter().filter(|m| m.is_available()).count();
    let rt = reg.runtime();
    let default_model = reg
        .default_model()
        .filter(|m| m.is_available())
        .map(|m| m.card.id.clone());
    let dir_ok = reg.check_dir().is_ok();
    let ready = rt.is_ready() && default_model.is_some() && dir_ok;
    let code = match ready || st.config.ready_when_degraded {
        true => StatusCode::OK,
        false => StatusCode::SERVICE_UNAVAILABLE,
    };
    let body = Json(Ready {
        status: if ready { "ready" } else { "degraded" }.into(),
        onnx_runtime: rt.is_ready(),
        onnx_runtime_detail: rt.unavailable_reason().map(|r| {
            tracing::debug!(reason = r, "runtime unavailable");
            format!(
                "ONNX Runtime is not loaded; run `{}`",
                crate::model::SETUP_COMMAND
            )
        }),
        default_model,
        scenarios_without_model: crate::scenario::names()
            .into_iter()
            .filter(|s| reg.default_for(s).is_none())
            .map(String::from)
            .collect(),
        models_dir: dir_ok,
        models_available: available,
        models_refused: reg.refused().len(),
        plans_running: st.planner.running().0,
        plans_running_peak: st.planner.running().1,
        plans_cancelled: st.planner.cancelled(),
    });
    (code, body)
}

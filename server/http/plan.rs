//! `POST /v1/plan`: plan a path through a scene with one of the four planners.

use axum::Json;
use axum::extract::State;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::error::{ApiError, Problem};
use super::extract::ApiJson;
use crate::planner::{PlanRequest, PlanResponse};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(plan))
}

/// Plan a path.
///
/// Plans from `start` to `goal` on the heading lattice, minimising
/// f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. Social cost maps are
/// cached per scene, so replanning from a new start costs only the search.
#[utoipa::path(
    post,
    path = "/v1/plan",
    tag = "plan",
    request_body(content = PlanRequest, example = json!({
        "map": {"width": 30, "height": 30, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 2.5, "y": 2.5, "yaw": 0.0},
        "goal": {"x": 15.5, "y": 15.5},
        "people": [{"x": 15.5, "y": 17.5, "yaw": 1.57}, {"x": 15.5, "y": 19.5, "yaw": 1.57}],
        "planner": "oracle"
    })),
    responses(
        (status = 200, description = "The plan; `found` says whether the goal was reached", body = PlanResponse),
        (status = 400, description = "Malformed JSON", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "Unknown model", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body, map or people over the limits", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Body is not JSON", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Invalid scene or parameters; `field` names the offender", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "ONNX Runtime unavailable, no model installed, or the request timed out", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn plan(
    State(st): State<AppState>,
    ApiJson(req): ApiJson<PlanRequest>,
) -> Result<Json<PlanResponse>, ApiError> {
    let timeout = st.config.request_timeout;
    let work = async {
        let _slot = st
            .plan_slots
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| ApiError::internal("planning slots closed", e))?;
        let svc = st.planner.clone();
        tokio::task::spawn_blocking(move || svc.plan(&req))
            .await
            .map_err(|e| ApiError::internal("planning task failed", e))?
            .map_err(ApiError::from)
    };
    match tokio::time::timeout(timeout, work).await {
        Ok(res) => res.map(Json),
        Err(_) => Err(ApiError::unavailable(format!(
            "the plan did not finish within the request time limit of {} ms",
            timeout.as_millis()
        ))),
    }
}

//! `POST /v1/plan`: plan a path through a scene with one of the four planners.

use std::time::Instant;

use axum::Json;
use axum::extract::{FromRequest, Request, State};
use axum::http::header;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::error::{ApiError, Problem};
use super::extract::ApiJson;
use crate::cancel::Cancel;
use crate::planner::{PlanRequest, PlanResponse};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(plan))
}

/// Plan a path.
///
/// Plans from `start` to `goal` on the heading lattice, minimising
/// f = g_n + h_n + w·(g_s + h_s) with the chosen planner's social cost. A learned cost is
/// evaluated where the search reads it, a tile of cells at a time (`rows_evaluated` says how
/// much), and the tiles are cached per scene, so replanning from a new start costs the search
/// and whatever new ground it covers.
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
        (status = 404, description = "Unknown model, or no stored map of the name the scene gives", body = Problem, content_type = "application/problem+json"),
        (status = 408, description = "The body did not arrive within the body timeout", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body, map, people or social cost region over the limits", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Body is not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Invalid scene or parameters; `field` names the offender", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "ONNX Runtime unavailable, no default model, or the request timed out", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn plan(State(st): State<AppState>, req: Request) -> Result<Json<PlanResponse>, ApiError> {
    let timeout = st.config.request_timeout;
    let cancel = Cancel::until(Instant::now() + timeout);
    // dropping this future (the timeout below, or the client going away) cancels the work
    let guard = cancel.on_drop();
    let mut planner = None;
    let work = async {
        // admission before the body is read, by its declared size (the limit when it declares
        // none): requests beyond the budget wait with their bodies unread (in the socket, not in
        // memory), so a burst of large maps holds at most the budget; small bodies have a
        // reserve of their own, which large ones — however slowly they arrive — never touch
        let max = st.config.max_body_bytes;
        let declared = req
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok()?.parse::<usize>().ok())
            .map_or(max, |n| n.min(max));
        let (pool, cap) = if declared <= super::SMALL_BODY_BYTES {
            (&st.small_body_reserve, super::SMALL_BODY_RESERVE_KIB)
        } else {
            (&st.plan_body_budget, super::body_budget_kib(max))
        };
        let kib = declared.div_ceil(1024).clamp(1, cap) as u32;
        let _admitted = pool
            .clone()
            .acquire_many_owned(kib)
            .await
            .map_err(|e| ApiError::internal("plan admission closed", e))?;
        let ApiJson(body) = ApiJson::<PlanRequest>::from_request(req, &st).await?;
        planner = Some(body.planner);
        let body = super::maps::resolve(&st.maps, body).await?;
        let waited = Instant::now();
        let slot = st
            .plan_slots
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| ApiError::internal("planning slots closed", e))?;
        st.metrics
            .slot_wait_seconds
            .observe(waited.elapsed().as_secs_f64());
        let svc = st.planner.clone();
        let token = cancel.clone();
        if svc.is_small(&body) {
            // a plan that cannot take long runs here: handing it to a blocking thread and back
            // (two context switches) costs more than the plan
            let _slot = slot;
            return svc.plan_with(&body, &token).map_err(ApiError::from);
        }
        // the slot moves into the job and is released only when the search really ends, so
        // abandoned searches can never outnumber the slots (nor the workers, one per slot)
        // the worker logs inside this request's span (its id, method, path)
        let span = tracing::Span::current();
        st.plan_workers
            .run(move || {
                let _span = span.enter();
                let _slot = slot;
                svc.plan_with(&body, &token)
            })
            .await
            .ok_or_else(|| ApiError::internal("planning task failed", "the plan panicked"))?
            .map_err(ApiError::from)
    };
    let res = match tokio::time::timeout(timeout, work).await {
        Ok(res) => res.map(Json),
        Err(_) => Err(ApiError::unavailable(format!(
            "the plan did not finish within the request time limit of {} ms",
            timeout.as_millis()
        ))),
    };
    if res.is_ok() {
        guard.disarm();
    }
    let name = planner.map_or("unknown", |p| p.name());
    match &res {
        Ok(r) => st.metrics.plan_answered(name, Ok(&r.0)),
        Err(e) => st.metrics.plan_answered(
            name,
            Err(match e.status.as_u16() {
                503 => "unavailable",
                400..=499 => "invalid",
                _ => "error",
            }),
        ),
    }
    res
}

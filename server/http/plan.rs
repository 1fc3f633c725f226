//! `POST /v1/plan` and `POST /v1/plan/batch`: plan a path through a scene with one of the four
//! planners, or one scene with several planners in one request.

use std::time::Instant;

use axum::extract::{FromRequest, Request, State};
use axum::http::StatusCode;
use axum::response::Response;
use futures_util::future::join_all;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::admission::Client;
use super::error::{ApiError, Problem};
use super::extract::HeldJson;
use super::respond;
use crate::cancel::Cancel;
use crate::planner::{PlanBatch, PlanRequest, PlanResponse, PlannerKind};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(plan))
        .routes(routes!(plan_batch))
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
        (status = 503, description = "ONNX Runtime unavailable, no default model, the request timed out, or the server is overloaded (`code: overloaded`: the plan queue or the response budget is full; retry after `Retry-After` seconds)", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn plan(State(st): State<AppState>, req: Request) -> Result<Response, ApiError> {
    let client = Client::of(&req);
    let mut planner = None;
    let deadline = Instant::now() + st.config.request_timeout;
    let res = bounded(&st, async {
        let HeldJson { value: body, held } =
            HeldJson::<PlanRequest>::from_request(req, &st).await?;
        planner = Some(body.planner);
        let body = super::maps::resolve(&st.maps, body).await?;
        if body.include_cost_map {
            respond::has_room(&st)?;
        }
        let planned = run(&st, body, deadline, client).await;
        drop(held);
        planned
    })
    .await;
    let name = planner.map_or("unknown", |p| p.name());
    count(&st, name, res.as_ref().map(|p| &p.summary));
    respond::json(&st, StatusCode::OK, res?.json)
}

/// One plan of a batch: its planner and either the plan or why the server could not make it.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"planner": "hplsv", "plan": null, "problem": {"type": "urn:hplsv:problem:unavailable", "title": "Service unavailable", "status": 503, "detail": "the ONNX Runtime library is not loaded", "code": "unavailable"}}))]
pub struct BatchItem {
    /// The plan's planner (as its options asked).
    pub planner: PlannerKind,
    /// The plan, when the server could make it (`found` says whether the goal was reached).
    pub plan: Option<PlanResponse>,
    /// Why the server could not make this plan (a 5xx of its own, such as hplsv without ONNX
    /// Runtime, while the batch's other plans were made).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<Problem>,
}

/// The plans of a batch, in the order its `plans` asked for them.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct BatchResponse {
    /// One item per plan asked for, in order.
    #[schema(example = json!([{"planner": "hplsv", "plan": null, "problem": {"type": "urn:hplsv:problem:unavailable", "title": "Service unavailable", "status": 503, "detail": "the ONNX Runtime library is not loaded", "code": "unavailable"}}]))]
    pub plans: Vec<BatchItem>,
}

/// Plan one scene with several planners.
///
/// The scene is sent, read (and a stored map looked up) once; each of `plans` is then planned
/// as `POST /v1/plan` would plan the scene with those options, the plans side by side on the
/// planning slots. What is wrong with the request — its body, scene, a plan's params or model
/// — is the batch's 4xx, `field` naming the offender (`plans[2].params.w`); a plan the server
/// cannot make although the request is valid (hplsv without ONNX Runtime, say) is a `problem`
/// in its item while the others are planned. The request time limit covers the whole batch.
#[utoipa::path(
    post,
    path = "/v1/plan/batch",
    tag = "plan",
    request_body(content = PlanBatch, example = json!({
        "map": {"width": 30, "height": 30, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 2.5, "y": 2.5, "yaw": 0.0},
        "goal": {"x": 15.5, "y": 15.5},
        "people": [{"x": 15.5, "y": 17.5, "yaw": 1.57}, {"x": 15.5, "y": 19.5, "yaw": 1.57}],
        "plans": [{"planner": "astar"}, {"planner": "proxemic"}, {"planner": "oracle", "include_cost_map": true}]
    })),
    responses(
        (status = 200, description = "Every plan's item, in order; with `Accept: application/x-ndjson`, each plan's `StreamedItem` on a line of its own as soon as that plan ends", content(
            (BatchResponse = "application/json"),
            (StreamedItem = "application/x-ndjson"),
        )),
        (status = 400, description = "Malformed JSON", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "A plan's unknown model, or no stored map of the name the scene gives", body = Problem, content_type = "application/problem+json"),
        (status = 408, description = "The body did not arrive within the body timeout", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body, map, people or social cost region over the limits", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Body is not application/json", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Invalid scene, plans or parameters; `field` names the offender", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "The batch did not finish within the request time limit, or the server is overloaded (`code: overloaded`: no room in the plan queue for all its plans, or the response budget is full; retry after `Retry-After` seconds)", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn plan_batch(State(st): State<AppState>, req: Request) -> Result<Response, ApiError> {
    let client = Client::of(&req);
    let deadline = Instant::now() + st.config.request_timeout;
    if wants_stream(&req) {
        return stream_batch(st, req, client, deadline).await;
    }
    let res = bounded(&st, async {
        let (requests, held) = read_batch(&st, req, client).await?;
        let runs = requests.into_iter().map(|req| {
            let st = &st;
            async move {
                let planner = req.planner;
                let res = run(st, req, deadline, client).await;
                count(st, planner.name(), res.as_ref().map(|p| &p.summary));
                (planner, res)
            }
        });
        let mut items = Vec::new();
        for (i, (planner, res)) in join_all(runs).await.into_iter().enumerate() {
            match res {
                Ok(plan) => items.push((planner, Ok(plan.json))),
                // the request's fault: the whole batch's answer, naming the plan when it is its own
                Err(e) if e.status.is_client_error() => return Err(in_plan(e, i)),
                // the batch ran out of time: nothing of it is worth more than the 503
                Err(_) if Instant::now() >= deadline => {
                    return Err(timed_out(st.config.request_timeout));
                }
                Err(e) => items.push((planner, Err(e.problem()))),
            }
        }
        drop(held);
        Ok(items)
    })
    .await?;
    // the items' JSON, each written by its plan's worker, joined off the runtime when large
    let large = res
        .iter()
        .map(|(_, r)| r.as_ref().map_or(0, |j| j.len()))
        .sum::<usize>()
        >= respond::LARGE_BYTES;
    let json = if large {
        respond::off_runtime(&st, move || Ok(batch_json(res))).await?
    } else {
        batch_json(res)
    };
    respond::json(&st, StatusCode::OK, json)
}

/// A batch's body read and its scene resolved, as one plan request per item, with the body's
/// budget held: refused whole, not in part, when its plans cannot all have a place in the
/// queue (or a cost map no room in the response budget).
async fn read_batch(
    st: &AppState,
    req: Request,
    client: Client,
) -> Result<(Vec<PlanRequest>, super::extract::BodyHeld), ApiError> {
    let HeldJson {
        value: PlanBatch { base, plans },
        held,
    } = HeldJson::<PlanBatch>::from_request(req, st).await?;
    // the scene moves through the lookup: an inline grid is not copied for it
    let base = super::maps::resolve(&st.maps, base).await?;
    let batch = PlanBatch { base, plans };
    let requests: Vec<PlanRequest> = (0..batch.plans.len()).map(|i| batch.request(i)).collect();
    let heavy = requests.iter().filter(|r| !st.planner.is_small(r)).count();
    if !st.plan_slots.has_room(client, heavy) {
        return Err(queue_full(st));
    }
    if requests.iter().any(|r| r.include_cost_map) {
        respond::has_room(st)?;
    }
    Ok((requests, held))
}

/// The media type of a streamed batch: one JSON object (a `StreamedItem`) a line.
pub const NDJSON: &str = "application/x-ndjson";

/// Whether the client asked for the batch as a stream of items (`Accept: application/x-ndjson`).
fn wants_stream(req: &Request) -> bool {
    req.headers()
        .get_all(axum::http::header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .any(|v| v.split(',').any(|t| t.trim().starts_with(NDJSON)))
}

/// One plan of a streamed batch, a line each, in the order the plans finish: `index` is its
/// place in `plans`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"index": 3, "planner": "hplsv", "plan": null, "problem": {"type": "urn:hplsv:problem:unavailable", "title": "Service unavailable", "status": 503, "detail": "the ONNX Runtime library is not loaded", "code": "unavailable"}}))]
pub struct StreamedItem {
    /// The plan's place in the request's `plans`.
    #[schema(example = 3)]
    pub index: usize,
    /// The plan's planner.
    pub planner: PlannerKind,
    /// The plan, when the server could make it.
    pub plan: Option<PlanResponse>,
    /// Why the server could not make this plan: a 5xx of its own, the time limit, or — the
    /// answer's status being sent before the plans are checked — a 4xx of its own options
    /// (`field` naming it under `plans[i]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<Problem>,
}

/// The batch as a stream: the scene is read and checked as for the JSON answer (its 4xx is the
/// answer's), then each plan's line is sent as soon as that plan ends, so a fast planner's path
/// is drawn while a slow one still searches. The stream owns the plans: a client that goes away
/// drops it, which cancels every search still running; each plan ends by the request's time
/// limit (its line then a 503 problem).
async fn stream_batch(
    st: AppState,
    req: Request,
    client: Client,
    deadline: Instant,
) -> Result<Response, ApiError> {
    use futures_util::StreamExt;
    use futures_util::stream::FuturesUnordered;
    let (requests, held) = bounded(&st, read_batch(&st, req, client)).await?;
    let timeout = st.config.request_timeout;
    let runs: FuturesUnordered<_> = requests
        .into_iter()
        .enumerate()
        .map(|(i, req)| {
            let st = st.clone();
            async move {
                let planner = req.planner;
                let res =
                    match tokio::time::timeout_at(deadline.into(), run(&st, req, deadline, client))
                        .await
                    {
                        Ok(res) => res,
                        Err(_) => Err(timed_out(timeout)),
                    };
                count(&st, planner.name(), res.as_ref().map(|p| &p.summary));
                (i, planner, stream_line(i, planner, res))
            }
        })
        .collect();
    // the body's budget is held until the last plan's line is out; a large line (a cost map)
    // counts against the response budget, as a JSON answer does, until its last piece is
    // taken — or is its plan's 503 `overloaded` when the budget has no room for it
    let lines = runs
        .map(move |(i, planner, line)| {
            let _ = &held;
            let (line, permit) = match respond::hold(&st, line.len()) {
                Ok(permit) => (line, permit),
                Err(e) => (stream_line(i, planner, Err(e)), None),
            };
            futures_util::stream::iter(respond::pieces(line.into()).into_iter().map(move |p| {
                let _ = &permit;
                Ok::<_, std::convert::Infallible>(p)
            }))
        })
        .flatten();
    let mut res = Response::new(axum::body::Body::from_stream(lines));
    res.headers_mut().insert(
        axum::http::header::CONTENT_TYPE,
        axum::http::HeaderValue::from_static(NDJSON),
    );
    Ok(res)
}

/// One streamed item's line (a `StreamedItem` and a newline) from its plan's JSON or error.
fn stream_line(index: usize, planner: PlannerKind, res: Result<Planned, ApiError>) -> Vec<u8> {
    let mut out = Vec::new();
    match res {
        Ok(plan) => {
            out.reserve(plan.json.len() + 64);
            out.extend_from_slice(format!("{{\"index\":{index},\"planner\":").as_bytes());
            serde_json::to_writer(&mut out, &planner).expect("a planner serialises");
            out.extend_from_slice(b",\"plan\":");
            out.extend_from_slice(&plan.json);
            out.push(b'}');
        }
        Err(e) => {
            let e = if e.status.is_client_error() {
                in_plan(e, index)
            } else {
                e
            };
            serde_json::to_writer(
                &mut out,
                &StreamedItem {
                    index,
                    planner,
                    plan: None,
                    problem: Some(e.problem()),
                },
            )
            .expect("an item serialises")
        }
    }
    out.push(b'\n');
    out
}

/// The batch's JSON (a `BatchResponse`) from its items' plans, already JSON.
fn batch_json(items: Vec<(PlannerKind, Result<Vec<u8>, Problem>)>) -> Vec<u8> {
    let len: usize = items
        .iter()
        .map(|(_, r)| r.as_ref().map_or(256, |j| j.len() + 32))
        .sum();
    let mut out = Vec::with_capacity(len + 16);
    out.extend_from_slice(b"{\"plans\":[");
    for (k, (planner, item)) in items.into_iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        match item {
            Ok(plan) => {
                out.extend_from_slice(b"{\"planner\":");
                serde_json::to_writer(&mut out, &planner).expect("a planner serialises");
                out.extend_from_slice(b",\"plan\":");
                out.extend_from_slice(&plan);
                out.push(b'}');
            }
            Err(problem) => serde_json::to_writer(
                &mut out,
                &BatchItem {
                    planner,
                    plan: None,
                    problem: Some(problem),
                },
            )
            .expect("an item serialises"),
        }
    }
    out.extend_from_slice(b"]}");
    out
}

/// A plan's error as the batch's: a field of the plan's own options is named under
/// `plans[i]`; the scene's fields keep their names (every plan of the batch shares them).
fn in_plan(mut e: ApiError, i: usize) -> ApiError {
    if let Some(f) = &e.field {
        let head = f.split(['.', '[']).next().unwrap_or("");
        if crate::planner::PLAN_OPTION_FIELDS.contains(&head) {
            let named = format!("plans[{i}].{f}");
            // the detail names the field the same way ("params.w: must be …")
            if let Some(rest) = e.detail.strip_prefix(f.as_str()) {
                e.detail = format!("{named}{rest}");
            }
            e.field = Some(named);
        }
    }
    e
}

/// Runs `work` within the request time limit; dropping it (the limit, or the client going
/// away) cancels every search it started.
async fn bounded<T>(
    st: &AppState,
    work: impl Future<Output = Result<T, ApiError>>,
) -> Result<T, ApiError> {
    let timeout = st.config.request_timeout;
    match tokio::time::timeout(timeout, work).await {
        Ok(res) => res,
        Err(_) => Err(timed_out(timeout)),
    }
}

fn timed_out(timeout: std::time::Duration) -> ApiError {
    ApiError::unavailable(format!(
        "the plan did not finish within the request time limit of {} ms",
        timeout.as_millis()
    ))
}

/// The answer to a plan the queue has no place for.
fn queue_full(st: &AppState) -> ApiError {
    ApiError::unavailable(format!(
        "every planning slot is busy and the queue is full ({} plans in all, {} from one client; see --max-queued-plans, --max-queued-plans-per-peer); retry shortly",
        st.config.max_queued_plans, st.config.max_queued_plans_per_peer
    ))
    .with_code("overloaded")
    .with_retry_after(1)
}

/// A plan made: its JSON, and the response without its large parts (the cost map, the ROS
/// grids) for the metrics.
struct Planned {
    json: Vec<u8>,
    summary: PlanResponse,
}

impl Planned {
    /// Serialises `plan` (where it was made: on its worker for a large one) and keeps its
    /// summary.
    fn of(mut plan: PlanResponse) -> Result<Planned, ApiError> {
        let json =
            serde_json::to_vec(&plan).map_err(|e| ApiError::internal("serialising a plan", e))?;
        plan.cost_map = None;
        plan.nav_msgs = None;
        Ok(Planned {
            json,
            summary: plan,
        })
    }
}

/// One plan, cancelled at the request's `deadline` or when its future is dropped: a small one
/// at once where it is (no slot: it cannot take long, so no queue of large ones holds it up),
/// any other on a planning slot when its client's turn comes.
async fn run(
    st: &AppState,
    body: PlanRequest,
    deadline: Instant,
    client: Client,
) -> Result<Planned, ApiError> {
    let cancel = Cancel::until(deadline);
    // dropping this future (the timeout, or the client going away) cancels the search
    let guard = cancel.on_drop();
    let svc = st.planner.clone();
    let res = if svc.is_small(&body) {
        // a plan that cannot take long runs here: handing it to a worker thread and back
        // (two context switches) costs more than the plan
        svc.plan_with(&body, &cancel)
            .map_err(ApiError::from)
            .and_then(Planned::of)
    } else {
        let waited = Instant::now();
        let slot = st
            .plan_slots
            .acquire(client)
            .await
            .map_err(|_| queue_full(st))?;
        st.metrics
            .slot_wait_seconds
            .observe(waited.elapsed().as_secs_f64());
        let token = cancel.clone();
        // the slot moves into the job and is released only when the search really ends, so
        // abandoned searches can never outnumber the slots (nor the workers, one per slot);
        // the worker logs inside this request's span (its id, method, path) and writes the
        // plan's JSON there too, off the async runtime
        let span = tracing::Span::current();
        st.plan_workers
            .run(move || {
                let _span = span.enter();
                let _slot = slot;
                svc.plan_with(&body, &token)
                    .map_err(ApiError::from)
                    .and_then(Planned::of)
            })
            .await
            .ok_or_else(|| ApiError::internal("planning task failed", "the plan panicked"))?
    };
    if res.is_ok() {
        guard.disarm();
    }
    res
}

/// Counts an answered plan in the metrics by planner and outcome.
fn count(st: &AppState, planner: &str, res: Result<&PlanResponse, &ApiError>) {
    match res {
        Ok(r) => st.metrics.plan_answered(planner, Ok(r)),
        Err(e) => st.metrics.plan_answered(
            planner,
            Err(match e.status.as_u16() {
                503 => "unavailable",
                400..=499 => "invalid",
                _ => "error",
            }),
        ),
    }
}

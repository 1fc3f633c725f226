//! `/v1/train`: start a training job (202 + Location), follow it (JSON or Server-Sent Events),
//! cancel it. Training runs on its own thread; plans keep being answered meanwhile.

use std::convert::Infallible;
use std::time::Duration;

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use futures_util::Stream;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::auth::{Admin, AuthProblems};
use super::error::{ApiError, Problem};
use super::extract::{ApiJson, JsonBodyProblems};
use crate::learn::jobs::{JobError, JobStatus};
use crate::learn::train::{TrainCaps, TrainConfig};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(start_job, list_jobs))
        .routes(routes!(get_job, cancel_job))
        .routes(routes!(job_events))
}

/// A training request.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"scenario": "queue", "seed": 3, "config": {"steps": 20000}}))]
pub struct TrainRequest {
    /// The social scenario to train (see `GET /v1/scenarios`), or several joined by `+` for one
    /// model of several norms, e.g. `queue+groups`.
    #[schema(example = "queue")]
    pub scenario: String,
    /// Seed of the run (overrides `config.seed`); the same config and seed give the same model.
    #[serde(default)]
    #[schema(example = 3, minimum = 0, value_type = Option<i64>)]
    pub seed: Option<u64>,
    /// Overrides of the training config (the fields of `models/*.toml`: `steps`, `ensemble`,
    /// `max_episode_steps`, `rewards`, `scenes`, `dqn`, `card`, `id`, `description`). Unknown
    /// fields are a 422. Without `id`, the model is named `<scenario>-<16 random hex digits>` (not the job id, which only its owner knows).
    #[serde(default)]
    #[schema(schema_with = config_ref)]
    pub config: Option<serde_json::Value>,
}

crate::strict::objects_only!(
    TrainRequest,
    "a training request {scenario?, seed?, config?, …}",
    serialize
);

/// One Server-Sent Event of `GET /v1/train/{job}/events`, as an event-stream parser yields it.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(example = json!({"event": "progress", "data": "{\"id\":\"job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54\",\"state\":\"running\"}"}))]
pub struct ProgressEvent {
    /// The event type: always `progress`.
    #[schema(example = "progress")]
    pub event: String,
    /// The job as JSON: a `JobStatus` whose `curve` holds only the newest point.
    #[schema(
        content_media_type = "application/json",
        example = "{\"id\":\"job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54\",\"state\":\"running\"}"
    )]
    pub data: String,
}

/// What `GET /v1/train/{job}/events` carries: each event, as an event-stream parser yields it,
/// is a `ProgressEvent`; a client that reads the body whole gets the stream as text.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)] // only its OpenAPI description is used
pub enum ProgressStream {
    Event(ProgressEvent),
    /// The whole stream as text (`event: progress` / `data: …` lines).
    #[schema(
        example = "event: progress\ndata: {\"id\":\"job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54\",\"state\":\"running\"}\n\n"
    )]
    Text(String),
}

/// The training jobs this server knows.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct JobList {
    /// Jobs by id, oldest first.
    #[schema(example = json!([]))]
    pub jobs: Vec<JobStatus>,
}

fn merge(base: &mut serde_json::Value, over: serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) if slot.is_object() && v.is_object() => merge(slot, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

/// The config a request asks for: defaults, then the request's overrides, checked against
/// what any config may be and then against this server's caps.
pub fn config_of(req: &TrainRequest, caps: &TrainCaps) -> Result<(TrainConfig, bool), ApiError> {
    // one scenario, or several joined by `+` (one model of several norms)
    let scenarios: Vec<String> = req.scenario.split('+').map(str::to_string).collect();
    if let Some(bad) = scenarios
        .iter()
        .find(|s| crate::scenario::by_name(s).is_none())
    {
        return Err(ApiError::invalid(
            "scenario",
            format!(
                "unknown scenario {bad:?}; there are {} (several may be joined by +)",
                crate::scenario::names().join(", ")
            ),
        ));
    }
    let mut default = TrainConfig {
        scenarios,
        ..TrainConfig::default()
    };
    // the queue model reads poses only; every other norm needs the people's velocities too (v4:
    // with the nearest swept path, which the walker model needed, and no walking threshold)
    if default.scenarios != [crate::scenario::queue::NAME] {
        default.features = crate::features::Layout::PeopleEgoV4;
    }
    let mut base = serde_json::to_value(default).expect("the default config serialises");
    let mut id_given = false;
    if let Some(over) = &req.config {
        if !over.is_object() {
            return Err(ApiError::invalid("config", "config: must be an object"));
        }
        id_given = over.get("id").is_some();
        if over.get("scenarios").is_some() {
            return Err(ApiError::invalid(
                "config.scenarios",
                "config.scenarios: name the scenarios in `scenario` (joined by + for several)",
            ));
        }
        merge(&mut base, over.clone());
    }
    let mut cfg: TrainConfig = serde_path_to_error::deserialize(base).map_err(|e| {
        let field = format!("config.{}", e.path());
        ApiError::invalid(field.clone(), format!("{field}: {}", e.into_inner()))
    })?;
    if let Some(seed) = req.seed {
        cfg.seed = seed;
    }
    // the schema's integers are int64 (what JSON clients and generators can hold exactly)
    if i64::try_from(cfg.seed).is_err() {
        let field = if req.seed.is_some() {
            "seed"
        } else {
            "config.seed"
        };
        return Err(ApiError::invalid(
            field,
            format!("{field}: must be at most 2^63 - 1 (an int64)"),
        ));
    }
    cfg.validate()
        .and_then(|()| caps.check(&cfg))
        .map_err(|e| ApiError::invalid(format!("config.{}", e.field), format!("config.{e}")))?;
    // a model that reads the zone reads the answer: it is an ablation for the CLI's measurements,
    // never something to install into the models every request plans with
    if cfg.features.reads_zone() {
        return Err(ApiError::invalid(
            "config.features",
            "config.features: the zone-reading layout queue-ego is an ablation for `hplsv train`; models trained over HTTP read people-ego",
        ));
    }
    Ok((cfg, id_given))
}

impl From<JobError> for ApiError {
    fn from(e: JobError) -> Self {
        match e {
            JobError::NotFound(_) => ApiError::not_found(e.to_string()),
            JobError::Busy(..) | JobError::ModelExists(_) | JobError::Finished(_) => {
                ApiError::new(StatusCode::CONFLICT, "conflict", "Conflict", e.to_string())
            }
            JobError::TooManyCandidates(..) => {
                ApiError::new(StatusCode::CONFLICT, "conflict", "Conflict", e.to_string())
            }
            JobError::DiskBudget(..) => ApiError::new(
                StatusCode::INSUFFICIENT_STORAGE,
                "insufficient-storage",
                "Insufficient storage",
                e.to_string(),
            ),
            JobError::NoDirectory(_) | JobError::Disabled => ApiError::unavailable(e.to_string()),
            JobError::Io(err) => ApiError::internal("cannot record a training job", err),
        }
    }
}

/// Start a training job.
///
/// Answers 202 at once with the job and a `Location` to follow it; the model shows up in
/// `/v1/models` when the job succeeds.
#[utoipa::path(
    post,
    path = "/v1/train",
    tag = "train",
    request_body = TrainRequest,
    security((), ("bearer" = [])),
    responses(
        (status = 202, description = "Started", body = JobStatus, headers(("location" = String, description = "URL of the job"))),
        JsonBodyProblems,
        AuthProblems,
        (status = 409, description = "Another job is running, the model id exists, or the candidate quota is full", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Bad scenario or config, or a config over this server's caps; `field` names it", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "The models directory is missing", body = Problem, content_type = "application/problem+json"),
        (status = 507, description = "The models directory is over its disk budget", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn start_job(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(req): ApiJson<TrainRequest>,
) -> Result<Response, ApiError> {
    let (cfg, id_given) = config_of(&req, &st.config.train_caps)?;
    let status = st.jobs.start(cfg, id_given)?;
    let location = format!("/v1/train/{}", status.id);
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, location)],
        Json(status),
    )
        .into_response())
}

/// List training jobs.
///
/// This server's jobs, running and finished (the newest `--max-kept-jobs` are kept).
/// Authorised as writes are: the list holds every job's id, config and description, and an id
/// is what lets a client follow a job, so only those who may start or cancel jobs see all of
/// them. A job's own routes stay open to whoever holds its id (the 202's `Location`).
#[utoipa::path(
    get,
    path = "/v1/train",
    tag = "train",
    security((), ("bearer" = [])),
    responses((status = 200, description = "Jobs", body = JobList), AuthProblems)
)]
async fn list_jobs(State(st): State<AppState>, _: Admin) -> Json<JobList> {
    Json(JobList {
        jobs: st.jobs.list(),
    })
}

/// Get a job's state and progress.
///
/// The job's state, its progress (step, ETA, losses, learning curve) and, once it has
/// succeeded, the model id it installed.
#[utoipa::path(
    get,
    path = "/v1/train/{job}",
    tag = "train",
    params(("job" = String, Path, description = "Job id", example = "job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54")),
    responses(
        (status = 200, description = "The job", body = JobStatus),
        (status = 404, description = "No such job", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_job(
    State(st): State<AppState>,
    Path(job): Path<String>,
) -> Result<Json<JobStatus>, ApiError> {
    let rx = st
        .jobs
        .get(&job)
        .ok_or_else(|| ApiError::from(JobError::NotFound(job)))?;
    let s = rx.borrow().clone();
    Ok(Json(s))
}

/// Cancel a running job.
///
/// The job stops at its next step and installs nothing. Authorised.
#[utoipa::path(
    delete,
    path = "/v1/train/{job}",
    tag = "train",
    params(("job" = String, Path, description = "Job id", example = "job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54")),
    security((), ("bearer" = [])),
    responses(
        (status = 202, description = "Cancelling; the job ends as `cancelled`", body = JobStatus),
        AuthProblems,
        (status = 404, description = "No such job", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The job has already finished", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn cancel_job(
    State(st): State<AppState>,
    _: Admin,
    Path(job): Path<String>,
) -> Result<(StatusCode, Json<JobStatus>), ApiError> {
    Ok((StatusCode::ACCEPTED, Json(st.jobs.cancel(&job)?)))
}

/// Follow a job as Server-Sent Events.
///
/// One `progress` event (data: the job, with only the newest curve point) now and on every
/// change; the stream ends after the job's final state.
#[utoipa::path(
    get,
    path = "/v1/train/{job}/events",
    tag = "train",
    params(("job" = String, Path, description = "Job id", example = "job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54")),
    responses(
        (status = 200, description = "Server-Sent Events: `event: progress` lines whose `data:` is a JobStatus as JSON (with only the newest curve point); the stream ends after the job's final state", content_type = "text/event-stream", body = ProgressStream),
        (status = 404, description = "No such job", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn job_events(
    State(st): State<AppState>,
    Path(job): Path<String>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    let rx = st
        .jobs
        .get(&job)
        .ok_or_else(|| ApiError::from(JobError::NotFound(job)))?;
    let stream =
        futures_util::stream::unfold((rx, true, false), |(mut rx, first, done)| async move {
            if done {
                return None;
            }
            let mut closed = false;
            if !first {
                closed = rx.changed().await.is_err();
            }
            let mut s = rx.borrow_and_update().clone();
            if s.curve.len() > 1 {
                s.curve.drain(..s.curve.len() - 1);
            }
            let fin = s.state.is_final() || closed;
            let ev = Event::default()
                .event("progress")
                .json_data(&s)
                .unwrap_or_else(|_| Event::default().event("progress"));
            Some((Ok(ev), (rx, false, fin)))
        });
    Ok(Sse::new(stream).keep_alive(KeepAlive::new().interval(Duration::from_secs(15))))
}

/// The `TrainOverrides` component, where the request takes it: the training config without
/// `scenarios` (the card's record refers to the whole `TrainConfig`).
fn config_ref() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
    let mut r = utoipa::openapi::Ref::from_schema_name("TrainOverrides");
    r.description = "Overrides of the training config: any of its fields; unknown fields are a 422. Without id, the model is named <scenario>-<16 random hex digits> (not the job id, which only its owner knows).".into();
    r.into()
}

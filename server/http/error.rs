//! `ApiError`: every failure of the HTTP API as an RFC 9457 `application/problem+json` body.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::model::ModelError;
use crate::planner::PlanError;
use crate::planner::codes::FailureCode;

/// An RFC 9457 problem detail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"type": "urn:hplsv:problem:invalid-scene", "title": "Invalid request", "status": 422, "detail": "start: is off the map", "code": "start_off_map", "field": "start"}))]
pub struct Problem {
    /// A URI naming the kind of problem.
    #[serde(rename = "type")]
    #[schema(example = "urn:hplsv:problem:invalid-scene")]
    pub kind: String,
    /// A short summary of the kind of problem.
    #[schema(example = "Invalid scene")]
    pub title: String,
    /// The HTTP status code.
    #[schema(example = 422, minimum = 100, maximum = 599)]
    pub status: u16,
    /// What went wrong with this request, in words.
    #[schema(example = "start: is off the map")]
    pub detail: String,
    /// What went wrong, for a program to act on: for a plan that cannot be made one of
    /// `start_off_map`, `goal_off_map`, `start_occupied`, `goal_occupied`, `timeout`,
    /// `no_path`, `invalid_planner`, `invalid_request`, `internal` (the table that maps them to
    /// Nav2's ComputePathToPose error codes is `planner/codes.rs`, docs/ros.md); otherwise the
    /// problem type's name in snake case (`malformed_json`, `not_found`, `too_large`,
    /// `unauthorized`, `unavailable`, `body_timeout`, …).
    #[schema(example = "start_off_map")]
    pub code: String,
    /// The offending request field as a dotted path (`start.x`, `people[2].yaw`, `map.data`), when one is to blame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = "start")]
    pub field: Option<String>,
}

/// An error of the HTTP API.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub kind: &'static str,
    pub title: &'static str,
    pub detail: String,
    pub field: Option<String>,
    /// The problem's `code` when it is not the type's own name (a plan's failure code).
    pub code: Option<&'static str>,
    /// Seconds after which a refused request may be retried (`Retry-After`).
    pub retry_after: Option<u64>,
}

impl ApiError {
    /// A 401 that names the Bearer scheme (RFC 6750), sent with `WWW-Authenticate`.
    pub fn unauthorized(detail: impl Into<String>) -> Self {
        Self::new(
            StatusCode::UNAUTHORIZED,
            "unauthorized",
            "Unauthorized",
            detail,
        )
    }

    pub fn new(
        status: StatusCode,
        kind: &'static str,
        title: &'static str,
        detail: impl Into<String>,
    ) -> Self {
        ApiError {
            status,
            kind,
            title,
            detail: detail.into(),
            field: None,
            code: None,
            retry_after: None,
        }
    }

    /// Says when to retry (`Retry-After`, seconds): a refusal for load, not for the request.
    pub fn with_retry_after(mut self, secs: u64) -> Self {
        self.retry_after = Some(secs);
        self
    }

    /// Sets the problem's `code`.
    pub fn with_code(mut self, code: &'static str) -> Self {
        self.code = Some(code);
        self
    }

    /// Names the field to blame; an empty path (the body as a whole) names none.
    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        let field = field.into();
        self.field = (!field.is_empty()).then_some(field);
        self
    }

    pub fn bad_json(detail: impl Into<String>) -> Self {
        Self::new(
            StatusCode::BAD_REQUEST,
            "malformed-json",
            "Malformed JSON",
            detail,
        )
    }

    pub fn invalid(field: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid-scene",
            "Invalid request",
            detail,
        )
        .with_field(field)
    }

    pub fn not_found(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, "not-found", "Not found", detail)
    }

    pub fn too_large(detail: impl Into<String>) -> Self {
        Self::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            "too-large",
            "Request too large",
            detail,
        )
    }

    /// A request body that did not arrive whole within `limit` (`--body-timeout-ms`).
    pub fn body_timeout(limit: std::time::Duration) -> Self {
        Self::new(
            StatusCode::REQUEST_TIMEOUT,
            "body-timeout",
            "Request body timeout",
            format!(
                "the request body did not arrive within {} ms (see --body-timeout-ms)",
                limit.as_millis()
            ),
        )
    }

    pub fn unavailable(detail: impl Into<String>) -> Self {
        Self::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "unavailable",
            "Service unavailable",
            detail,
        )
    }

    /// A failure that is ours, not the client's: logged in full, reported without details.
    pub fn internal(context: &str, err: impl std::fmt::Display) -> Self {
        tracing::error!(error = %err, "{context}");
        Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            "Internal error",
            "the server failed to handle this request; the failure was logged",
        )
    }

    pub fn problem(&self) -> Problem {
        Problem {
            kind: format!("urn:hplsv:problem:{}", self.kind),
            title: self.title.to_string(),
            status: self.status.as_u16(),
            detail: self.detail.clone(),
            code: self
                .code
                .map(str::to_string)
                .unwrap_or_else(|| self.kind.replace('-', "_")),
            field: self.field.clone(),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = serde_json::to_vec(&self.problem()).expect("a problem always serialises");
        let mut res = (self.status, body).into_response();
        res.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        if let Some(secs) = self.retry_after {
            res.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(secs));
        }
        if self.status == StatusCode::UNAUTHORIZED {
            res.headers_mut().insert(
                header::WWW_AUTHENTICATE,
                HeaderValue::from_static("Bearer realm=\"hplsv\""),
            );
        }
        res
    }
}

impl From<PlanError> for ApiError {
    fn from(e: PlanError) -> Self {
        // over HTTP a plan is cancelled by its request's deadline (or its client leaving):
        // to the client that is a timeout
        let code = match &e {
            PlanError::Cancelled => FailureCode::Timeout,
            e => FailureCode::of_error(e),
        };
        let err: ApiError = match e {
            PlanError::Scene(s) => ApiError::invalid(s.field.clone(), s.to_string()),
            PlanError::TooLarge { field, message } => {
                ApiError::too_large(format!("{field}: {message}")).with_field(field)
            }
            PlanError::UnknownModel(id) => {
                ApiError::not_found(format!("no model with id {id:?}; see GET /v1/models"))
                    .with_field("model")
            }
            e @ PlanError::NoModel => ApiError::unavailable(e.to_string()),
            PlanError::Model(ModelError::RuntimeUnavailable(why)) => {
                tracing::warn!(reason = %why, "hplsv requested without ONNX Runtime");
                ApiError::unavailable(format!(
                    "the ONNX Runtime library is not loaded, so planner hplsv cannot run; run `{}` and restart the server. Other planners keep working.",
                    crate::model::SETUP_COMMAND
                ))
            }
            PlanError::Model(e) => ApiError::internal("model inference failed", e),
            PlanError::Cancelled => ApiError::unavailable(
                "the plan did not finish within the request time limit (see --request-timeout-ms)",
            ),
        };
        err.with_code(code.name())
    }
}

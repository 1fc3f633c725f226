//! `ApiJson`: a JSON body extractor whose rejections are problem+json and name the offending field.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{StatusCode, header};
use serde::de::DeserializeOwned;

use super::AppState;
use super::admission::BodyHold;
use super::error::ApiError;

/// The answers of `ApiJson` before a handler runs, for each JSON route's OpenAPI responses
/// (422, whose meaning differs per route, each route declares itself).
#[derive(utoipa::IntoResponses)]
#[allow(dead_code)] // only its OpenAPI description is used
pub enum JsonBodyProblems {
    /// Malformed JSON.
    #[response(status = 400, content_type = "application/problem+json")]
    Malformed(super::error::Problem),
    /// The body did not arrive within the body timeout.
    #[response(status = 408, content_type = "application/problem+json")]
    Slow(super::error::Problem),
    /// The body is over the size limit.
    #[response(status = 413, content_type = "application/problem+json")]
    TooLarge(super::error::Problem),
    /// The body is not application/json.
    #[response(status = 415, content_type = "application/problem+json")]
    NotJson(super::error::Problem),
}

/// A JSON request body. Malformed JSON is a 400; well-formed JSON of the wrong shape is a 422
/// naming the field; a body over the size limit is a 413.
pub struct ApiJson<T>(pub T);

impl<T: DeserializeOwned> FromRequest<AppState> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        check_json_type(&req)?;
        let (bytes, _held) = read_body(req, state).await?;
        parse_json(&bytes).map(ApiJson)
    }
}

/// Checks that a request says its body is JSON.
fn check_json_type(req: &Request) -> Result<(), ApiError> {
    // JSON only, and said so: form encoding (or no type at all) is what a cross-site form or
    // a bare `curl -d` sends, and reading it as JSON would let any web page post here
    // without a CORS preflight
    let essence = req
        .headers()
        .get(header::CONTENT_TYPE)
        .map(|ct| {
            let ct = ct.to_str().unwrap_or("").to_ascii_lowercase();
            ct.split(';').next().unwrap_or("").trim().to_string()
        })
        .unwrap_or_default();
    if !(essence == "application/json" || essence.ends_with("+json")) {
        let got = if essence.is_empty() {
            "no content type".to_string()
        } else {
            essence
        };
        return Err(ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported-media-type",
            "Unsupported media type",
            format!("expected content-type application/json, got {got}"),
        ));
    }
    Ok(())
}

/// A JSON body read and parsed, with the body budget it holds: for handlers that keep the
/// parsed value while they work (a plan's scene is about as large as its body).
pub struct HeldJson<T> {
    pub value: T,
    pub held: BodyHeld,
}

impl<T: DeserializeOwned> FromRequest<AppState> for HeldJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        check_json_type(&req)?;
        let (bytes, held) = read_body(req, state).await?;
        Ok(HeldJson {
            value: parse_json(&bytes)?,
            held,
        })
    }
}

/// The budget a body's bytes hold: of the small reserve, then of the large budget.
pub struct BodyHeld {
    _small: BodyHold,
    _large: BodyHold,
}

/// Reads a request body whole, charging each part to the body budgets as it arrives (the
/// first `SMALL_BODY_BYTES` to the small reserve, unless the body declares more, the rest to
/// the large budget; each with a share per peer), so that a body that stalls holds what it
/// sent and no more. Waits, the body unread, when the budget is full.
pub async fn read_body(req: Request, st: &AppState) -> Result<(Bytes, BodyHeld), ApiError> {
    use http_body_util::BodyExt;
    let client = super::admission::Client::of(&req);
    let max = st.config.max_body_bytes;
    let declared = req
        .headers()
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok()?.parse::<usize>().ok());
    if declared.is_some_and(|n| n > max) {
        return Err(too_large());
    }
    let small_first = declared.is_none_or(|n| n <= super::SMALL_BODY_BYTES);
    let mut small = st.small_body_reserve.hold(client.ip);
    let mut large = st.body_budget.hold(client.ip);
    let mut body = req.into_body();
    let mut buf = Vec::with_capacity(declared.unwrap_or(0).min(max));
    // the whole body within the body timeout: a client trickling bytes holds a connection
    // and a buffer, so it gets a deadline rather than the server's patience (the connection
    // holds it to a minimum rate too)
    let limit = st.config.body_timeout;
    let read = async {
        while let Some(frame) = body.frame().await {
            let frame = frame.map_err(body_error)?;
            let Ok(data) = frame.into_data() else {
                continue;
            };
            if buf.len() + data.len() > max {
                return Err(too_large());
            }
            let n = data.len();
            let in_small = if small_first {
                n.min(super::SMALL_BODY_BYTES.saturating_sub(small.bytes()))
            } else {
                0
            };
            if in_small > 0 {
                st.small_body_reserve.grow(&mut small, in_small).await;
            }
            if n > in_small {
                st.body_budget.grow(&mut large, n - in_small).await;
            }
            buf.extend_from_slice(&data);
        }
        Ok::<_, ApiError>(())
    };
    tokio::time::timeout(limit, read)
        .await
        .map_err(|_| ApiError::body_timeout(limit))??;
    Ok((
        Bytes::from(buf),
        BodyHeld {
            _small: small,
            _large: large,
        },
    ))
}

fn too_large() -> ApiError {
    ApiError::too_large("the request body exceeds the configured size limit (see --max-body-bytes)")
}

/// What a failing body read is to the client: too slow (408), or broken off (400).
fn body_error(e: axum::Error) -> ApiError {
    use std::error::Error;
    match e.source().and_then(super::serve::slow_body) {
        Some(slow) => ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            "body-timeout",
            "Request body timeout",
            format!("{slow} (see --body-min-rate, --body-read-timeout-ms)"),
        ),
        None => ApiError::bad_json(format!("cannot read the request body: {e}")),
    }
}

/// Parses JSON with the same error rules as the HTTP API (used by the CLI too).
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        // a shape error inside malformed JSON is still malformed JSON: check syntax first
        // (only on this error path, so good bodies are parsed once)
        if let Err(syntax) = serde_json::from_slice::<serde::de::IgnoredAny>(bytes) {
            return json_error(String::new(), &syntax);
        }
        let path = e.path().to_string();
        let inner = e.into_inner();
        json_error(path, &inner)
    })?;
    de.end().map_err(|e| json_error(String::new(), &e))?;
    Ok(value)
}

fn json_error(path: String, e: &serde_json::Error) -> ApiError {
    use serde_json::error::Category;
    let msg = e.to_string();
    // "number out of range" is how serde_json meets 1e999: a value problem, not a syntax one
    if msg.contains("number out of range") {
        let field = if path == "." { String::new() } else { path };
        return ApiError::invalid(field.clone(), format!("{field}: must be a finite number"));
    }
    match e.classify() {
        Category::Data => {
            let mut field = if path == "." { String::new() } else { path };
            // serde names a missing or duplicated field only in its message (the path stops at
            // the object holding it); an unknown one is already the path's last segment
            if let Some(name) = msg
                .strip_prefix("missing field `")
                .or_else(|| msg.strip_prefix("duplicate field `"))
                .and_then(|r| r.split('`').next())
                // a duplicate inside a nested object is already named by the path
                .filter(|name| !field.ends_with(name))
            {
                field = if field.is_empty() {
                    name.to_string()
                } else {
                    format!("{field}.{name}")
                };
            }
            let detail = if field.is_empty() {
                msg
            } else {
                format!("{field}: {msg}")
            };
            ApiError::invalid(field, detail)
        }
        Category::Syntax | Category::Eof | Category::Io => {
            ApiError::bad_json(format!("malformed JSON: {msg}"))
        }
    }
}

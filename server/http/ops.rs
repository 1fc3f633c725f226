//! The layers operations needs round every route: request ids (accepted or generated, echoed,
//! in every log line of the request), the access log at INFO, and CORS when configured.

use axum::extract::Request;
use axum::http::{HeaderName, HeaderValue, Method, header};
use axum::middleware::Next;
use axum::response::Response;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestId, RequestId};
use tower_http::trace::MakeSpan;

pub static X_REQUEST_ID: HeaderName = HeaderName::from_static("x-request-id");

/// Longest request id accepted from a client, bytes; longer ones are replaced.
pub const MAX_REQUEST_ID_BYTES: usize = 128;

/// A random UUID (v4) for a request that brought no usable id.
#[derive(Clone, Copy, Default)]
pub struct MakeUuid;

impl MakeRequestId for MakeUuid {
    fn make_request_id<B>(&mut self, _: &axum::http::Request<B>) -> Option<RequestId> {
        HeaderValue::from_str(&uuid::Uuid::new_v4().to_string())
            .ok()
            .map(RequestId::new)
    }
}

/// Whether a client's id can go into logs and back out as is: visible ASCII, bounded.
fn usable(v: &HeaderValue) -> bool {
    let b = v.as_bytes();
    !b.is_empty() && b.len() <= MAX_REQUEST_ID_BYTES && b.iter().all(|c| c.is_ascii_graphic())
}

/// Drops a client's request id that is not [`usable`], so one is generated instead.
pub async fn sanitise_request_id(mut req: Request, next: Next) -> Response {
    if req.headers().get(&X_REQUEST_ID).is_some_and(|v| !usable(v)) {
        req.headers_mut().remove(&X_REQUEST_ID);
    }
    next.run(req).await
}

/// Each request's span: its id, method and path (not the query), so every line logged while
/// serving it carries them.
#[derive(Clone, Copy, Default)]
pub struct RequestSpan;

impl<B> MakeSpan<B> for RequestSpan {
    fn make_span(&mut self, req: &axum::http::Request<B>) -> tracing::Span {
        let id = req
            .headers()
            .get(&X_REQUEST_ID)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("-");
        tracing::info_span!("request", id = %id, method = %req.method(), path = %req.uri().path())
    }
}

/// The access log line: status and latency, at INFO, when the response head is sent.
pub fn access_log() -> AccessLog {
    AccessLog
}

/// Writes the access line with its numbers as numbers (`status` 200, `latency_ms` 0.42, to the
/// microsecond), so a JSON log's fields can be summed and compared without parsing `"268496 μs"`.
#[derive(Clone, Copy, Debug, Default)]
pub struct AccessLog;

impl<B> tower_http::trace::OnResponse<B> for AccessLog {
    fn on_response(
        self,
        res: &axum::http::Response<B>,
        latency: std::time::Duration,
        _span: &tracing::Span,
    ) {
        tracing::info!(
            status = res.status().as_u16(),
            // whole microseconds over 1e3: the shortest decimal of that is what is printed
            // (`as_secs_f64() * 1e3` wrote 1.5579420000000002)
            latency_ms = latency.as_micros() as f64 / 1e3,
            "finished processing request"
        );
    }
}

/// CORS for the given origins (`*` for any); `None` when none are configured (the default:
/// browsers on other origins get no CORS headers, and preflights are 405s).
pub fn cors(origins: &[String]) -> Result<Option<CorsLayer>, String> {
    if origins.is_empty() {
        return Ok(None);
    }
    let allow = if origins.iter().any(|o| o == "*") {
        AllowOrigin::any()
    } else {
        let values = origins
            .iter()
            .map(|o| {
                let host = o
                    .strip_prefix("https://")
                    .or_else(|| o.strip_prefix("http://"));
                let ok = host.is_some_and(|h| !h.is_empty() && !h.contains('/'));
                if !ok {
                    return Err(format!(
                        "--cors-origin {o:?}: give an origin like https://example.org (scheme and host, no path), or *"
                    ));
                }
                HeaderValue::from_str(o).map_err(|e| format!("--cors-origin {o:?}: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        AllowOrigin::list(values)
    };
    Ok(Some(
        CorsLayer::new()
            .allow_origin(allow)
            .allow_methods([Method::GET, Method::POST, Method::PUT, Method::DELETE])
            .allow_headers([
                header::CONTENT_TYPE,
                header::AUTHORIZATION,
                X_REQUEST_ID.clone(),
            ])
            .expose_headers([X_REQUEST_ID.clone()])
            .max_age(std::time::Duration::from_secs(600)),
    ))
}

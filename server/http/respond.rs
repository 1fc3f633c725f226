//! Large JSON responses (plans with cost maps, batches, stored grids): serialised off the
//! async runtime, held within one budget of bytes built and not yet taken by their clients
//! (a 503 with Retry-After beyond it), and sent in pieces, so the budget comes back as the
//! client takes them — or as soon as its connection is closed.

use std::pin::Pin;
use std::task::{Context, Poll};

use axum::body::{Body, Bytes};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use tokio::sync::OwnedSemaphorePermit;

use super::AppState;
use super::error::ApiError;

/// The budget's unit, bytes (a semaphore permit each).
const UNIT: usize = 64 << 10;
/// A body of fewer bytes goes out whole, outside the budget: not worth accounting for.
pub const LARGE_BYTES: usize = 256 << 10;
/// The size of the pieces a large body is sent in.
const PIECE: usize = 64 << 10;

/// Permits of a budget of `bytes`.
pub fn budget_units(bytes: usize) -> usize {
    bytes.div_ceil(UNIT).max(1)
}

/// What to tell a client refused for want of response memory.
fn no_room() -> ApiError {
    ApiError::unavailable(
        "the server holds as many large responses as its response budget allows (see --response-budget-mib); retry shortly",
    )
    .with_code("overloaded")
    .with_retry_after(1)
}

/// Whether the budget has room for a large response at all: checked before a request does
/// the work whose answer could not be sent.
pub fn has_room(st: &AppState) -> Result<(), ApiError> {
    if st.response_budget.available_permits() == 0 {
        return Err(no_room());
    }
    Ok(())
}

/// Runs `write` (which writes a large JSON body) on the blocking pool, one at a time per
/// planning slot: megabytes of JSON written on the async runtime would hold up every other
/// request on its thread.
pub async fn off_runtime(
    st: &AppState,
    write: impl FnOnce() -> Result<Vec<u8>, ApiError> + Send + 'static,
) -> Result<Vec<u8>, ApiError> {
    let _slot = st
        .serialise_slots
        .clone()
        .acquire_owned()
        .await
        .map_err(|e| ApiError::internal("serialising slots closed", e))?;
    tokio::task::spawn_blocking(write)
        .await
        .map_err(|e| ApiError::internal("serialising task failed", e))?
}

/// A JSON response of `bytes`: a large one only within the response budget, which it holds
/// until its body is taken (or dropped with its connection).
pub fn json(st: &AppState, status: StatusCode, bytes: Vec<u8>) -> Result<Response, ApiError> {
    let body = if bytes.len() < LARGE_BYTES {
        Body::from(bytes)
    } else {
        let units = budget_units(bytes.len()) as u32;
        let permit = st
            .response_budget
            .clone()
            .try_acquire_many_owned(units)
            .map_err(|_| no_room())?;
        Body::new(Pieces {
            rest: Bytes::from(bytes),
            _permit: permit,
        })
    };
    let mut res = (status, body).into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    Ok(res)
}

/// A large body sent a piece at a time, holding its part of the budget until it is dropped.
struct Pieces {
    rest: Bytes,
    _permit: OwnedSemaphorePermit,
}

impl hyper::body::Body for Pieces {
    type Data = Bytes;
    type Error = std::convert::Infallible;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        _cx: &mut Context<'_>,
    ) -> Poll<Option<Result<hyper::body::Frame<Bytes>, Self::Error>>> {
        if self.rest.is_empty() {
            return Poll::Ready(None);
        }
        let n = self.rest.len().min(PIECE);
        let piece = self.rest.split_to(n);
        Poll::Ready(Some(Ok(hyper::body::Frame::data(piece))))
    }

    fn is_end_stream(&self) -> bool {
        self.rest.is_empty()
    }

    fn size_hint(&self) -> hyper::body::SizeHint {
        hyper::body::SizeHint::with_exact(self.rest.len() as u64)
    }
}

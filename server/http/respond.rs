//! Large JSON responses (plans with cost maps, batches, stored grids): serialised off the
//! async runtime and sent in pieces; those built per request held within one budget of bytes
//! not yet taken by their clients (a 503 with Retry-After beyond it), so the budget comes back
//! as the client takes them — or as soon as its connection is closed; a stored grid's JSON
//! written once and shared by its readers.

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

/// The response budget's hold on `bytes` about to be sent: none for a small body, else its
/// permits (a 503 `overloaded` when the budget has not that many free). Held until the
/// client has taken the bytes.
pub fn hold(st: &AppState, bytes: usize) -> Result<Option<OwnedSemaphorePermit>, ApiError> {
    if bytes < LARGE_BYTES {
        return Ok(None);
    }
    st.response_budget
        .clone()
        .try_acquire_many_owned(budget_units(bytes) as u32)
        .map(Some)
        .map_err(|_| no_room())
}

/// `bytes` as the pieces a large body is sent in (shared, not copied).
pub fn pieces(bytes: Bytes) -> Vec<Bytes> {
    (0..bytes.len().div_ceil(PIECE).max(1))
        .map(|k| bytes.slice(k * PIECE..((k + 1) * PIECE).min(bytes.len())))
        .collect()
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
    let body = match hold(st, bytes.len())? {
        None => Body::from(bytes),
        permit => Body::new(Pieces {
            rest: Bytes::from(bytes),
            _permit: permit,
        }),
    };
    let mut res = (status, body).into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    Ok(res)
}

/// A JSON response of bytes that a cache holds (its memory is the cache's, bounded by it):
/// sent in pieces like any large body, outside the response budget, however many clients
/// read it at once.
pub fn shared_json(bytes: Bytes) -> Response {
    let mut res = (
        StatusCode::OK,
        Body::new(Pieces {
            rest: bytes,
            _permit: None,
        }),
    )
        .into_response();
    res.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    res
}

/// The JSON of the last few stored grids read, each while its decoded map is the store's (a
/// map replaced on disk is a new one): 150 clients reading one 2048² grid share one
/// serialisation and one copy of its megabytes.
#[derive(Default)]
pub struct GridJson {
    entries: std::sync::Mutex<Vec<(std::sync::Weak<crate::scene::MapSpec>, Bytes)>>,
    /// Held while a grid is written: readers arriving meanwhile wait for it (on blocking
    /// threads) rather than write it again side by side.
    writing: std::sync::Mutex<()>,
}

/// Grids whose JSON is kept.
const GRID_JSON_ENTRIES: usize = 4;

impl GridJson {
    /// The JSON of `map`, written now (by `write`) if it is not kept.
    pub fn get_or_write(
        &self,
        map: &std::sync::Arc<crate::scene::MapSpec>,
        write: impl FnOnce(&crate::scene::MapSpec) -> Result<Vec<u8>, ApiError>,
    ) -> Result<Bytes, ApiError> {
        let same = |w: &std::sync::Weak<crate::scene::MapSpec>| {
            w.upgrade().is_some_and(|m| std::sync::Arc::ptr_eq(&m, map))
        };
        let kept = || {
            let entries = self.entries.lock().unwrap_or_else(|p| p.into_inner());
            entries
                .iter()
                .find(|(w, _)| same(w))
                .map(|(_, b)| b.clone())
        };
        if let Some(b) = kept() {
            return Ok(b);
        }
        let _writing = self.writing.lock().unwrap_or_else(|p| p.into_inner());
        // another reader may have written it while this one waited
        if let Some(b) = kept() {
            return Ok(b);
        }
        let bytes = Bytes::from(write(map)?);
        let mut entries = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        entries.retain(|(w, _)| w.strong_count() > 0 && !same(w));
        if entries.len() >= GRID_JSON_ENTRIES {
            entries.remove(0);
        }
        entries.push((std::sync::Arc::downgrade(map), bytes.clone()));
        Ok(bytes)
    }
}

/// A large body sent a piece at a time, holding its part of the budget (if it is charged to
/// it) until it is dropped.
struct Pieces {
    rest: Bytes,
    _permit: Option<OwnedSemaphorePermit>,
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::GridJson;
    use crate::scene::MapSpec;

    fn map(width: usize) -> Arc<MapSpec> {
        Arc::new(
            serde_json::from_value(serde_json::json!({
                "width": width, "height": 2, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}
            }))
            .unwrap(),
        )
    }

    #[test]
    fn a_grid_is_written_once_while_its_map_is_the_same() {
        let cache = GridJson::default();
        let mut writes = 0;
        let a = map(3);
        let mut write = |m: &MapSpec| {
            writes += 1;
            Ok(serde_json::to_vec(m).unwrap())
        };
        let first = cache.get_or_write(&a, &mut write).unwrap();
        let again = cache.get_or_write(&a, &mut write).unwrap();
        assert_eq!(first, again);
        // one copy: the same bytes, not an equal copy
        assert_eq!(first.as_ptr(), again.as_ptr());
        // a map read anew (replaced on disk) is another map, even if equal
        let b = map(3);
        cache.get_or_write(&b, &mut write).unwrap();
        // a dropped map's entry is not found for a new map at its address
        drop(a);
        let c = map(4);
        let got = cache.get_or_write(&c, &mut write).unwrap();
        assert!(String::from_utf8_lossy(&got).contains("\"width\":4"));
        assert_eq!(writes, 3);
    }
}

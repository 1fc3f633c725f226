//! Request bodies read under a minimum rate and a longest pause (408 and close beyond), and
//! the bytes of a request's head.

use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use hyper::body::Incoming;

use super::conn::*;

/// The size of a request's head as sent in HTTP/1 (start line and header lines).
pub(super) fn head_bytes<B>(req: &hyper::Request<B>) -> usize {
    // the URI's parts as sent (an absolute form has scheme and authority), without
    // formatting it anew for every request
    let u = req.uri();
    let uri = u.scheme_str().map_or(0, |s| s.len() + 3)
        + u.authority().map_or(0, |a| a.as_str().len())
        + u.path_and_query().map_or(1, |p| p.as_str().len());
    let line = req.method().as_str().len() + uri + 12;
    line + req
        .headers()
        .iter()
        .map(|(k, v)| k.as_str().len() + v.len() + 4)
        .sum::<usize>()
}

/// A request body that arrived too slowly: slower than the minimum rate on average, or silent
/// for longer than the read timeout while the server waited for it.
#[derive(Debug, thiserror::Error)]
#[error(
    "the request body arrived too slowly (under {min_rate} bytes/s on average, or a pause over {gap_ms} ms)"
)]
pub struct SlowBody {
    pub min_rate: u64,
    pub gap_ms: u128,
}

/// The `SlowBody` in an error's chain, if it is one.
pub fn slow_body<'a>(e: &'a (dyn std::error::Error + 'static)) -> Option<&'a SlowBody> {
    let mut cur: Option<&'a (dyn std::error::Error + 'static)> = Some(e);
    while let Some(err) = cur {
        if let Some(s) = err.downcast_ref::<SlowBody>() {
            return Some(s);
        }
        cur = err.source();
    }
    None
}

/// A request body held to a minimum data rate and a longest pause, both over the time the
/// server waits for the client (not the time it spends elsewhere, such as waiting for budget
/// to read on); its progress is its connection's, for admission.
pub(super) struct Metered {
    pub(super) inner: Incoming,
    pub(super) conn: Arc<Conn>,
    pub(super) progress: Arc<BodyProgress>,
    pub(super) min_rate: u64,
    pub(super) gap: Duration,
    /// Time waited for the client before the current wait.
    pub(super) waited: Duration,
    /// When the current wait began.
    pub(super) since: Option<Instant>,
    pub(super) timer: Option<Pin<Box<tokio::time::Sleep>>>,
    pub(super) failed: bool,
}

impl Metered {
    pub(super) fn new(inner: Incoming, conn: &Arc<Conn>, limits: &ConnLimits) -> Metered {
        let progress = Arc::new(BodyProgress {
            bytes: AtomicU64::new(0),
            waited_ns: AtomicU64::new(0),
            waiting_since: AtomicU64::new(NOT_OWED),
        });
        {
            // a keep-alive connection's earlier bodies are gone: not kept for ever
            let mut bodies = conn.bodies.lock().unwrap_or_else(|e| e.into_inner());
            bodies.retain(|w| w.strong_count() > 0);
            bodies.push(Arc::downgrade(&progress));
        }
        Metered {
            inner,
            conn: conn.clone(),
            progress,
            min_rate: limits.body_min_rate,
            gap: limits.body_read_timeout,
            waited: Duration::ZERO,
            since: None,
            timer: None,
            failed: false,
        }
    }

    /// The client answered (or the body ended): the wait is over.
    pub(super) fn end_wait(&mut self) {
        if let Some(since) = self.since.take() {
            self.waited += since.elapsed();
            self.progress
                .waited_ns
                .store(self.waited.as_nanos() as u64, Ordering::Release);
            self.progress
                .waiting_since
                .store(NOT_OWED, Ordering::Release);
        }
        self.timer = None;
    }

    /// When the current wait fails the body: at the longest pause, or when the average rate
    /// (bytes over all the waiting, past the grace) falls under the minimum.
    pub(super) fn fails_at(&self, since: Instant) -> Instant {
        let gap = since + self.gap;
        if self.min_rate == 0 {
            return gap;
        }
        let bytes = self.progress.bytes.load(Ordering::Relaxed);
        let allowed =
            BODY_RATE_GRACE + Duration::from_secs_f64(bytes as f64 / self.min_rate as f64);
        gap.min(since + allowed.saturating_sub(self.waited))
    }
}

impl hyper::body::Body for Metered {
    type Data = axum::body::Bytes;
    type Error = Box<dyn std::error::Error + Send + Sync>;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<hyper::body::Frame<Self::Data>, Self::Error>>> {
        let this = &mut *self;
        if this.failed {
            return Poll::Ready(None);
        }
        match Pin::new(&mut this.inner).poll_frame(cx) {
            Poll::Ready(Some(Ok(f))) => {
                if let Some(d) = f.data_ref() {
                    this.progress
                        .bytes
                        .fetch_add(d.len() as u64, Ordering::AcqRel);
                }
                this.end_wait();
                Poll::Ready(Some(Ok(f)))
            }
            Poll::Ready(Some(Err(e))) => {
                this.end_wait();
                Poll::Ready(Some(Err(e.into())))
            }
            Poll::Ready(None) => {
                this.end_wait();
                Poll::Ready(None)
            }
            Poll::Pending => {
                let now = Instant::now();
                let since = match this.since {
                    Some(t) => t,
                    None => {
                        this.since = Some(now);
                        this.progress.waiting_since.store(
                            now.saturating_duration_since(this.conn.epoch).as_nanos() as u64,
                            Ordering::Release,
                        );
                        now
                    }
                };
                let at = this.fails_at(since);
                let fired = now >= at || {
                    let timer = this
                        .timer
                        .get_or_insert_with(|| Box::pin(tokio::time::sleep_until(at.into())));
                    if timer.deadline() != at.into() {
                        timer.as_mut().reset(at.into());
                    }
                    timer.as_mut().poll(cx).is_ready()
                };
                if !fired {
                    return Poll::Pending;
                }
                this.failed = true;
                this.end_wait();
                // the connection closes once its 408 is out: what it holds is the client's to
                // give back
                this.conn.close.notify_one();
                Poll::Ready(Some(Err(Box::new(SlowBody {
                    min_rate: this.min_rate,
                    gap_ms: this.gap.as_millis(),
                }))))
            }
        }
    }

    fn is_end_stream(&self) -> bool {
        self.failed || self.inner.is_end_stream()
    }

    fn size_hint(&self) -> hyper::body::SizeHint {
        self.inner.size_hint()
    }
}

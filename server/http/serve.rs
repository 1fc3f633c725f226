//! The accept loop: hyper's connection builder under our limits, whatever the protocol — a cap
//! on open connections and a fair share per peer, where an idle connection gives way to a new
//! one rather than locking it out; idle, age and write deadlines on every connection; a
//! deadline for each request's headers and a bounded head size — with each connection's peer
//! address for the loopback check, and graceful shutdown.

use std::convert::Infallible;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::Body;
use axum::extract::ConnectInfo;
use axum::response::IntoResponse;
use hyper::body::Incoming;
use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
use hyper_util::server::conn::auto::Builder;
use hyper_util::service::TowerToHyperService;
use tokio::net::TcpListener;
use tokio::sync::{Notify, watch};
use tower::ServiceExt;

use super::conn::*;
pub use super::conn::{BODY_RATE_GRACE, ConnLimits, ConnStats, ReasonLabel};
use super::error::ApiError;
use super::lobby::Lobby;
use super::metered::*;
pub use super::metered::{SlowBody, slow_body};

/// Serves `app` on `listener` until `shutdown` resolves, then lets open requests finish.
pub async fn serve_with(
    listener: TcpListener,
    app: Router,
    limits: ConnLimits,
    stats: ConnStats,
    shutdown: impl std::future::Future<Output = ()>,
) {
    let mut builder = Builder::new(TokioExecutor::new());
    builder
        .http1()
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .keep_alive(limits.keep_alive)
        // room for the head and some of the body; the head's own bound is checked exactly below
        .max_buf_size((limits.max_header_bytes + (16 << 10)).max(8192));
    builder
        .http2()
        .timer(TokioTimer::new())
        .keep_alive_interval(Some(limits.header_timeout))
        .keep_alive_timeout(limits.header_timeout)
        .max_header_list_size(limits.max_header_bytes as u32);
    let builder = Arc::new(builder);
    let table = Arc::new(Table {
        inner: Mutex::new(Inner::default()),
        freed: Notify::new(),
        epoch: Instant::now(),
    });
    let (stop_tx, stop_rx) = watch::channel(false);
    tokio::pin!(shutdown);
    // accepted at once, admitted fairly (see `lobby`): a quarter of the cap more sockets at most
    let mut lobby = Lobby::new((limits.max_connections / 4).max(16));
    let max_wait = limits.header_timeout;
    'accept: loop {
        // registered before admission looks, so a connection closing in between wakes us
        let freed = table.freed.notified();
        tokio::pin!(freed);
        freed.as_mut().enable();
        for _ in 0..lobby.expire(Instant::now(), max_wait) {
            stats.count("lobby-expired");
        }
        let mut waiting = false;
        loop {
            let next = {
                let inner = table.lock();
                lobby.take(|ip| inner.per_peer.get(&ip).copied().unwrap_or(0))
            };
            let Some(w) = next else { break };
            match admit(&table, &limits, w.ip, &stats) {
                Admit::Open(c) => spawn_conn(
                    w.stream, w.peer, c, &builder, &app, limits, &table, &stats, &stop_rx,
                ),
                Admit::Refuse => {
                    tracing::debug!(peer = %w.peer, "connection refused: the peer holds its share, none idle");
                }
                // every socket taken: this one (and those behind it) waits for one to close,
                // looking again after the pressure window, by when a body that was only
                // starting may have fallen behind the rate and can give way
                Admit::Wait => {
                    lobby.put_back(w);
                    waiting = true;
                    break;
                }
            }
        }
        stats.waiting.set(lobby.len() as i64);
        let pressure = tokio::time::sleep(limits.pressure_idle);
        tokio::pin!(pressure);
        let expiry = lobby.next_expiry(max_wait);
        let expires = tokio::time::sleep_until(expiry.unwrap_or_else(Instant::now).into());
        tokio::pin!(expires);
        loop {
            tokio::select! {
                // admission before new connections: a crowd reconnecting keeps `accept` ready,
                // and would otherwise keep the waiting from their turn
                biased;
                _ = &mut shutdown => break 'accept,
                _ = &mut freed, if waiting => continue 'accept,
                _ = &mut pressure, if waiting => continue 'accept,
                _ = &mut expires, if expiry.is_some() => continue 'accept,
                r = listener.accept() => match r {
                    Ok((stream, peer)) => {
                        if let Some(out) = lobby.push(stream, peer, Instant::now()) {
                            tracing::debug!(peer = %out.peer, "connection closed: the lobby is full and its peer waits with the most");
                            stats.count("lobby-full");
                        }
                        if !waiting {
                            continue 'accept;
                        }
                        stats.waiting.set(lobby.len() as i64);
                    }
                    Err(e) => {
                        // EMFILE and friends: back off instead of spinning on the error
                        tracing::warn!(error = %e, "accept error");
                        tokio::time::sleep(Duration::from_millis(50)).await;
                    }
                },
            }
        }
    }
    drop(listener);
    let _ = stop_tx.send(true);
    let drained = async {
        loop {
            // a Notified receives notify_waiters from its creation on, polled or not
            let freed = table.freed.notified();
            if table.lock().conns.is_empty() {
                break;
            }
            freed.await;
        }
    };
    tokio::select! {
        _ = drained => {},
        _ = tokio::time::sleep(Duration::from_secs(30)) => {
            tracing::warn!("connections still open 30 s after shutdown began; closing");
        }
    }
}

/// Serves one admitted connection on a task of its own until it ends, closes or is dropped.
#[allow(clippy::too_many_arguments)]
fn spawn_conn(
    stream: tokio::net::TcpStream,
    peer: std::net::SocketAddr,
    conn: Arc<Conn>,
    builder: &Builder<TokioExecutor>,
    app: &Router,
    limits: ConnLimits,
    table: &Arc<Table>,
    stats: &ConnStats,
    stop: &watch::Receiver<bool>,
) {
    stats.accepted.inc();
    stats.open.inc();
    let _ = stream.set_nodelay(true);
    let mut io = tokio_io_timeout::TimeoutStream::new(stream);
    io.set_write_timeout(Some(limits.write_timeout));
    let io = TokioIo::new(Box::pin(io));
    let svc = {
        let (app, conn, in_flight) = (app.clone(), conn.clone(), stats.in_flight.clone());
        let max_head = limits.max_header_bytes;
        tower::service_fn(move |req: hyper::Request<Incoming>| {
            let (app, conn, in_flight) = (app.clone(), conn.clone(), in_flight.clone());
            let mut req = req.map(|b| Metered::new(b, &conn, &limits));
            async move {
                let busy = Busy::new(&conn, &in_flight);
                if head_bytes(&req) > max_head {
                    return Ok::<_, Infallible>(
                        ApiError::new(
                            axum::http::StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
                            "headers-too-large",
                            "Request headers too large",
                            format!("the request's head is over {max_head} bytes"),
                        )
                        .into_response(),
                    );
                }
                req.extensions_mut().insert(ConnectInfo(peer));
                req.extensions_mut().insert(super::admission::Client {
                    ip: conn.ip,
                    conn: conn.id,
                });
                let res = app.oneshot(req).await?;
                // the request stays in flight until its body is gone (streams included)
                Ok(res.map(|b| Body::new(Tracked::new(b, busy))))
            }
        })
    };
    let fut = builder
        .serve_connection_with_upgrades(io, TowerToHyperService::new(svc))
        .into_owned();
    let idle_limit = if conn.probation {
        limits.pressure_idle
    } else {
        limits.idle_timeout
    };
    let (table, stats, mut stop) = (table.clone(), stats.clone(), stop.clone());
    tokio::spawn(async move {
        tokio::pin!(fut);
        let mut closing: Option<Instant> = None;
        // why the server ended the connection, counted once it is out of the table: a
        // client that sees the count sees the slot free
        let mut ended: Option<&'static str> = None;
        loop {
            let now = Instant::now();
            let stalled_at = conn.owed_since().map(|t| t + limits.write_timeout);
            let next = match closing {
                Some(t) if now < t + CLOSE_GRACE => t + CLOSE_GRACE,
                // past the grace with requests still in flight (a stream finishing): look
                // again a grace later; a deadline in the past would wake this loop at once,
                // over and over
                Some(_) => now + CLOSE_GRACE,
                None => {
                    let idle_at = match conn.idle_for(now) {
                        Some(idle) => now + idle_limit.saturating_sub(idle),
                        None => now + idle_limit,
                    };
                    idle_at.min(now + (limits.max_age.saturating_sub(now - conn.opened_at())))
                }
            };
            // a connection with requests in flight looks at its bodies every write timeout
            let next = match (stalled_at, conn.busy.load(Ordering::Acquire)) {
                (Some(t), _) => next.min(t),
                (None, 0) => next,
                (None, _) => next.min(now + limits.write_timeout),
            };
            tokio::select! {
                // the connection first, its deadlines after: bytes the client sent before a
                // deadline are read (and make it busy) even when this task runs late under
                // load, so a client is judged by what it did, not by the server's delay
                biased;
                r = fut.as_mut() => {
                    if let Err(e) = r {
                        if is_write_timeout(&*e) {
                            ended = Some("write-timeout");
                        }
                        tracing::debug!(%peer, error = %e, "connection ended with an error");
                    }
                    break;
                }
                _ = conn.close.notified(), if closing.is_none() => {
                    // out of the caps at once (given way already, or a slow body's)
                    table.closing(&conn);
                    fut.as_mut().graceful_shutdown();
                    closing = Some(Instant::now());
                }
                // dropped at once: a lagging body's connection, or room for a new socket
                _ = conn.kill.notified() => {
                    tracing::debug!(%peer, "connection dropped: a body too slow, or its socket needed");
                    break;
                }
                _ = stop.changed(), if closing.is_none() => {
                    fut.as_mut().graceful_shutdown();
                    closing = Some(Instant::now());
                }
                // a new response: its deadline is in the next round's `next`
                _ = conn.responded.notified() => {}
                _ = tokio::time::sleep_until(next.into()) => {
                    let now = Instant::now();
                    // a response the client has not let us write for the write timeout:
                    // dropped at once (a graceful close would wait for that very stream)
                    if conn.owed_since().is_some_and(|t| now - t >= limits.write_timeout) {
                        ended = Some("write-timeout");
                        tracing::debug!(%peer, "connection closed: a response the client does not take");
                        break;
                    }
                    match closing {
                        // asked to close and nothing in flight, yet still open (an HTTP/2
                        // client not acknowledging GOAWAY): dropped
                        // or everything in flight waits on a body behind the rate
                        Some(_) => if conn.busy.load(Ordering::Acquire) == 0
                            || conn
                                .evictable_for(now, limits.body_min_rate, limits.pressure_idle)
                                .is_some()
                        {
                            break;
                        },
                        None => {
                            let reason =
                                if conn.idle_for(now).is_some_and(|i| i >= idle_limit) {
                                    "idle"
                                } else if now - conn.opened_at() >= limits.max_age {
                                    "aged"
                                } else {
                                    continue;
                                };
                            // counted as the close begins (the client sees it after)
                            stats.count(reason);
                            table.closing(&conn);
                            fut.as_mut().graceful_shutdown();
                            closing = Some(now);
                        }
                    }
                }
            }
        }
        table.remove(&conn);
        stats.open.dec();
        if let Some(reason) = ended {
            stats.count(reason);
        }
        // the socket closes as `fut` drops at the end of this task, after the lines above:
        // a client that sees its end of the stream finds the count and the slot updated
    });
}

/// Whether a connection error is (caused by) the write timeout.
fn is_write_timeout(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut cur: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(err) = cur {
        if let Some(io) = err.downcast_ref::<std::io::Error>()
            && io.kind() == std::io::ErrorKind::TimedOut
        {
            return true;
        }
        cur = err.source();
    }
    false
}

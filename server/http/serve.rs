//! The accept loop: hyper's connection builder under our limits, whatever the protocol — a cap
//! on open connections and a fair share per peer, where an idle connection gives way to a new
//! one rather than locking it out; idle, age and write deadlines on every connection; a
//! deadline for each request's headers and a bounded head size — with each connection's peer
//! address for the loopback check, and graceful shutdown.

use std::collections::HashMap;
use std::convert::Infallible;
use std::net::IpAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Weak};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::Body;
use axum::extract::ConnectInfo;
use axum::response::IntoResponse;
use hyper::body::Incoming;
use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
use hyper_util::server::conn::auto::Builder;
use hyper_util::service::TowerToHyperService;
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use tokio::net::TcpListener;
use tokio::sync::{Notify, watch};
use tower::ServiceExt;

use super::error::ApiError;
use super::lobby::Lobby;

/// Connection limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnLimits {
    /// Connections open at once. A new connection beyond it closes the longest-idle one; when
    /// none is idle it waits in the kernel's listen backlog.
    pub max_connections: usize,
    /// Connections one peer address may hold (0: a quarter of `max_connections`). Beyond it
    /// the peer's own longest-idle connection gives way; a peer with this many requests in
    /// flight has a new connection refused.
    pub max_connections_per_peer: usize,
    /// Under pressure (at either cap), how long a connection must have been idle to give way,
    /// and how long a connection admitted over the caps may stay idle: a client that connects
    /// and says nothing is closed this soon, one that sends its request at once is served.
    pub pressure_idle: Duration,
    /// A request's headers must arrive within this long of the connection waiting for them.
    pub header_timeout: Duration,
    /// A connection with no request in flight is closed after this long (HTTP/1 and HTTP/2
    /// alike: an HTTP/2 client answering pings is still idle).
    pub idle_timeout: Duration,
    /// A connection older than this is asked to close (HTTP/2 GOAWAY, HTTP/1 `Connection:
    /// close` after its current response); requests in flight finish.
    pub max_age: Duration,
    /// A write the client does not take within this long closes the connection: a client that
    /// stops reading its responses, or an HTTP/2 client that opens no flow-control window for
    /// a response the server has ready.
    pub write_timeout: Duration,
    /// Whether connections are kept alive between requests (HTTP/1.1).
    pub keep_alive: bool,
    /// Largest request head (start line and headers), bytes; a larger one is a 431.
    pub max_header_bytes: usize,
    /// Slowest a request body may arrive on average, bytes a second of the time the server
    /// waits for it (after a grace of `BODY_RATE_GRACE`); a slower body is a 408 and its
    /// connection closed, and under pressure its connection gives way as an idle one would.
    /// 0: no minimum.
    pub body_min_rate: u64,
    /// Longest pause between two reads of a request body (the server waiting, the client
    /// silent); a longer one is a 408 and the connection closed.
    pub body_read_timeout: Duration,
}

/// How long a body may take before its average rate is held to `body_min_rate` (its first
/// bytes, a TCP slow start, a client between its head and its body).
pub const BODY_RATE_GRACE: Duration = Duration::from_secs(2);

impl Default for ConnLimits {
    fn default() -> Self {
        ConnLimits {
            max_connections: 1024,
            max_connections_per_peer: 0,
            pressure_idle: Duration::from_millis(50),
            header_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(10),
            max_age: Duration::from_secs(600),
            write_timeout: Duration::from_secs(10),
            keep_alive: true,
            max_header_bytes: 64 << 10,
            body_min_rate: 1024,
            body_read_timeout: Duration::from_secs(5),
        }
    }
}

impl ConnLimits {
    /// The per-peer cap in force.
    pub fn per_peer(&self) -> usize {
        match self.max_connections_per_peer {
            0 => (self.max_connections / 4).max(1),
            n => n,
        }
    }
}

/// How long a connection asked to close may take before it is dropped (when nothing is in
/// flight on it).
const CLOSE_GRACE: Duration = Duration::from_secs(1);

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct ReasonLabel {
    pub reason: &'static str,
}

/// Connection metrics, registered by `Metrics` and updated by the accept loop.
#[derive(Clone, Default)]
pub struct ConnStats {
    /// Connections open now (falls once a connection is out of the caps).
    pub open: Gauge,
    /// Connections accepted.
    pub accepted: Counter,
    /// Requests in flight (from their head's arrival until their response body is dropped).
    pub in_flight: Gauge,
    /// Connections accepted and waiting in the lobby for a socket of the cap.
    pub waiting: Gauge,
    /// Connections the server closed or refused, by reason: `idle`, `evicted` (gave way to a
    /// new one), `refused` (over the peer's share with none idle), `aged`, `write-timeout`,
    /// `lobby-full` (closed unadmitted: the lobby was full and its peer waited with the most),
    /// `lobby-expired` (waited in the lobby for the header timeout).
    /// A close the client is asked to complete (idle, aged, evicted) counts as it is asked; a
    /// write timeout counts once the connection is out of the caps, so a count seen means the
    /// slot is free.
    pub closed: Family<ReasonLabel, Counter>,
}

impl ConnStats {
    fn count(&self, reason: &'static str) {
        self.closed.get_or_create(&ReasonLabel { reason }).inc();
    }
}

/// One open connection as the accept loop sees it.
struct Conn {
    id: u64,
    ip: IpAddr,
    epoch: Instant,
    /// When it was admitted, ns since `epoch`.
    opened: u64,
    /// Requests in flight (until their response body is dropped).
    busy: AtomicUsize,
    /// When `busy` last fell to 0, ns since `epoch`.
    idle_since: AtomicU64,
    /// Set when the connection was chosen to give way (it no longer counts against the caps).
    closing: AtomicBool,
    /// Admitted over a cap: closed once idle for `pressure_idle`.
    probation: bool,
    /// Wakes the connection's task to close it.
    close: Notify,
    /// Each response body's slot (see `Tracked`).
    owed: Mutex<Vec<Weak<AtomicU64>>>,
    /// Wakes the connection's task when a response body is made, to watch it.
    responded: Notify,
    /// Each request body's progress (see `Metered`).
    bodies: Mutex<Vec<Weak<BodyProgress>>>,
    /// Wakes the connection's task to drop it at once (every socket is taken and this one is
    /// idle or waits on a lagging body).
    kill: Notify,
    /// Set once `kill` was sent (the socket is as good as free).
    killed: AtomicBool,
}

/// A request body's progress as its connection's admission reads it.
struct BodyProgress {
    bytes: AtomicU64,
    /// Time the server has waited for the client before the current wait, ns.
    waited_ns: AtomicU64,
    /// When the current wait began, ns since the connection's epoch (`NOT_OWED`: not waiting).
    waiting_since: AtomicU64,
}

impl BodyProgress {
    /// Whether the body is behind the minimum rate now, having been waited for at least
    /// `min`: its request holds the connection without doing anything a server should wait
    /// for.
    fn lagging(&self, epoch: Instant, now: Instant, rate: u64, min: Duration) -> bool {
        let since = self.waiting_since.load(Ordering::Acquire);
        if since == NOT_OWED || rate == 0 {
            return false;
        }
        let waited = Duration::from_nanos(self.waited_ns.load(Ordering::Acquire))
            + now.saturating_duration_since(epoch + Duration::from_nanos(since));
        waited >= min
            && (self.bytes.load(Ordering::Acquire) as f64) < rate as f64 * waited.as_secs_f64()
    }
}

/// A body slot's value when the body is not waiting for the client.
const NOT_OWED: u64 = u64::MAX;

impl Conn {
    fn opened_at(&self) -> Instant {
        self.epoch + Duration::from_nanos(self.opened)
    }

    /// Since when the longest-waiting response body has had something for the client that the
    /// client has not let the server write (HTTP/2 flow control shut, or a socket not read).
    fn owed_since(&self) -> Option<Instant> {
        let mut owed = self.owed.lock().unwrap_or_else(|e| e.into_inner());
        owed.retain(|w| w.strong_count() > 0);
        owed.iter()
            .filter_map(|w| w.upgrade())
            .map(|a| a.load(Ordering::Acquire))
            .filter(|&ns| ns != NOT_OWED)
            .min()
            .map(|ns| self.epoch + Duration::from_nanos(ns))
    }

    fn idle_for(&self, now: Instant) -> Option<Duration> {
        if self.busy.load(Ordering::Acquire) > 0 {
            return None;
        }
        let since = self.epoch + Duration::from_nanos(self.idle_since.load(Ordering::Acquire));
        Some(now.saturating_duration_since(since))
    }

    /// How idle the connection counts as for admission: idle, or every request in flight a
    /// body behind the minimum rate (counted as idle for `min`: after connections truly idle
    /// longer).
    fn evictable_for(&self, now: Instant, rate: u64, min: Duration) -> Option<Duration> {
        if let Some(idle) = self.idle_for(now) {
            return Some(idle);
        }
        let busy = self.busy.load(Ordering::Acquire);
        let mut bodies = self.bodies.lock().unwrap_or_else(|e| e.into_inner());
        bodies.retain(|w| w.strong_count() > 0);
        let lagging = bodies
            .iter()
            .filter_map(|w| w.upgrade())
            .filter(|b| b.lagging(self.epoch, now, rate, min))
            .count();
        (busy > 0 && lagging >= busy).then_some(min)
    }
}

/// Held by a request from its head's arrival until its response body is dropped.
struct Busy(Arc<Conn>, Gauge);

impl Busy {
    fn new(c: &Arc<Conn>, in_flight: &Gauge) -> Busy {
        c.busy.fetch_add(1, Ordering::AcqRel);
        in_flight.inc();
        Busy(c.clone(), in_flight.clone())
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        let c = &self.0;
        let ns = c.epoch.elapsed().as_nanos() as u64;
        c.idle_since.store(ns, Ordering::Release);
        c.busy.fetch_sub(1, Ordering::AcqRel);
        // the gauge last, as it was raised last: whoever sees it fall sees a connection that
        // admission already counts as idle
        self.1.dec();
    }
}

/// A response body that keeps its request in flight until it is dropped and says when the
/// client is holding it up. Hyper polls a body only when it can send what the body yields: a
/// body not polled since it was made or since it last yielded a frame is waiting for the
/// client (an HTTP/2 window the client never opens leaves a socket that is always writable, so
/// the write timeout never sees it); one that answered `Pending` is waiting for the server
/// (a training stream between events) and is not.
struct Tracked<B> {
    inner: B,
    owed: Arc<AtomicU64>,
    epoch: Instant,
    _busy: Busy,
}

impl<B> Tracked<B> {
    fn new(inner: B, busy: Busy) -> Tracked<B> {
        let c = &busy.0;
        let owed = Arc::new(AtomicU64::new(c.epoch.elapsed().as_nanos() as u64));
        c.owed
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(Arc::downgrade(&owed));
        c.responded.notify_one();
        Tracked {
            inner,
            owed,
            epoch: c.epoch,
            _busy: busy,
        }
    }
}

impl<B: hyper::body::Body + Unpin> hyper::body::Body for Tracked<B> {
    type Data = B::Data;
    type Error = B::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<hyper::body::Frame<B::Data>, B::Error>>> {
        let r = Pin::new(&mut self.inner).poll_frame(cx);
        let owed = match &r {
            // yielded: the client has it to take before hyper polls again
            Poll::Ready(Some(Ok(_))) => self.epoch.elapsed().as_nanos() as u64,
            _ => NOT_OWED,
        };
        self.owed.store(owed, Ordering::Release);
        r
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> hyper::body::SizeHint {
        self.inner.size_hint()
    }
}

/// The open connections, counted overall and per peer (those asked to close not counted).
#[derive(Default)]
struct Inner {
    conns: HashMap<u64, Arc<Conn>>,
    active: usize,
    per_peer: HashMap<IpAddr, usize>,
    next_id: u64,
}

struct Table {
    inner: Mutex<Inner>,
    freed: Notify,
    epoch: Instant,
}

impl Table {
    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Stops counting `c` and wakes its task to close it.
    fn give_way(inner: &mut Inner, c: &Arc<Conn>) {
        if Table::stop_counting(inner, c) {
            c.close.notify_one();
        }
    }

    /// Stops counting `c` against the caps (it is closing); false if it already was.
    fn stop_counting(inner: &mut Inner, c: &Conn) -> bool {
        if c.closing.swap(true, Ordering::AcqRel) {
            return false;
        }
        inner.active -= 1;
        if let Some(n) = inner.per_peer.get_mut(&c.ip) {
            *n -= 1;
        }
        true
    }

    /// A connection closing by itself (idle or aged): it no longer counts, and it can no longer
    /// be picked to give way (which would count it closed twice).
    fn closing(&self, c: &Conn) {
        Table::stop_counting(&mut self.lock(), c);
    }

    /// The longest-idle connection still counted, idle for at least `min` (of `ip` only, if
    /// given).
    fn longest_idle(
        inner: &Inner,
        ip: Option<IpAddr>,
        now: Instant,
        min: Duration,
        rate: u64,
    ) -> Option<Arc<Conn>> {
        inner
            .conns
            .values()
            .filter(|c| !c.closing.load(Ordering::Acquire) && ip.is_none_or(|ip| c.ip == ip))
            .filter_map(|c| Some((c.evictable_for(now, rate, min)?, c)))
            .filter(|(idle, _)| *idle >= min)
            .max_by_key(|(idle, c)| (*idle, std::cmp::Reverse(c.id)))
            .map(|(_, c)| c.clone())
    }

    /// How many of `ip`'s connections have a request in flight that is not a lagging body.
    fn busy_of(inner: &Inner, ip: IpAddr, now: Instant, min: Duration, rate: u64) -> usize {
        inner
            .conns
            .values()
            .filter(|c| {
                c.ip == ip
                    && !c.closing.load(Ordering::Acquire)
                    && c.evictable_for(now, rate, min).is_none()
            })
            .count()
    }

    fn remove(&self, c: &Conn) {
        let mut inner = self.lock();
        if inner.conns.remove(&c.id).is_some() {
            Table::stop_counting(&mut inner, c);
        }
        if inner.per_peer.get(&c.ip) == Some(&0) {
            inner.per_peer.remove(&c.ip);
        }
        drop(inner);
        self.freed.notify_waiters();
    }
}

/// What admission decided for a new connection.
enum Admit {
    Open(Arc<Conn>),
    Refuse,
    Wait,
}

fn admit(table: &Table, limits: &ConnLimits, ip: IpAddr, stats: &ConnStats) -> Admit {
    let now = Instant::now();
    let mut inner = table.lock();
    let max = limits.max_connections.max(1);
    let (min, rate) = (limits.pressure_idle, limits.body_min_rate);
    // connections asked to close, or admitted over the caps, still hold a socket: never more
    // than twice the cap in all
    if inner.conns.len() >= 2 * max {
        // every socket taken: the longest-idle one, or one whose requests all wait on bodies
        // behind the minimum rate, is dropped at once to make room (asked to close, it could
        // keep its socket for as long as its body trickles)
        let victim = inner
            .conns
            .values()
            .filter(|c| !c.killed.load(Ordering::Acquire))
            .filter_map(|c| Some((c.evictable_for(now, rate, min)?, c)))
            .filter(|(idle, _)| *idle >= min)
            .max_by_key(|(idle, c)| (*idle, std::cmp::Reverse(c.id)))
            .map(|(_, c)| c.clone());
        if let Some(c) = victim {
            c.killed.store(true, Ordering::Release);
            Table::stop_counting(&mut inner, &c);
            c.kill.notify_one();
            stats.count("evicted");
        }
        return Admit::Wait;
    }
    let share = limits.per_peer();
    let peer = inner.per_peer.get(&ip).copied().unwrap_or(0);
    if peer >= share && Table::busy_of(&inner, ip, now, min, rate) >= share {
        // the peer's whole share is busy: what it opens now could only take others' room
        stats.count("refused");
        return Admit::Refuse;
    }
    let mut probation = false;
    for (over, of) in [(peer >= share, Some(ip)), (inner.active >= max, None)] {
        if !over {
            continue;
        }
        match Table::longest_idle(&inner, of, now, min, rate) {
            Some(c) => {
                Table::give_way(&mut inner, &c);
                stats.count("evicted");
            }
            // nothing idle long enough to give way (a burst of new connections): admitted
            // anyway, to be closed if it too says nothing for `pressure_idle`
            None => probation = true,
        }
    }
    inner.next_id += 1;
    let opened = table.epoch.elapsed().as_nanos() as u64;
    let c = Arc::new(Conn {
        id: inner.next_id,
        ip,
        epoch: table.epoch,
        opened,
        busy: AtomicUsize::new(0),
        idle_since: AtomicU64::new(opened),
        closing: AtomicBool::new(false),
        probation,
        close: Notify::new(),
        owed: Mutex::new(Vec::new()),
        responded: Notify::new(),
        bodies: Mutex::new(Vec::new()),
        kill: Notify::new(),
        killed: AtomicBool::new(false),
    });
    inner.conns.insert(c.id, c.clone());
    inner.active += 1;
    *inner.per_peer.entry(ip).or_default() += 1;
    Admit::Open(c)
}

/// The size of a request's head as sent in HTTP/1 (start line and header lines).
fn head_bytes<B>(req: &hyper::Request<B>) -> usize {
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
struct Metered {
    inner: Incoming,
    conn: Arc<Conn>,
    progress: Arc<BodyProgress>,
    min_rate: u64,
    gap: Duration,
    /// Time waited for the client before the current wait.
    waited: Duration,
    /// When the current wait began.
    since: Option<Instant>,
    timer: Option<Pin<Box<tokio::time::Sleep>>>,
    failed: bool,
}

impl Metered {
    fn new(inner: Incoming, conn: &Arc<Conn>, limits: &ConnLimits) -> Metered {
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
    fn end_wait(&mut self) {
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
    fn fails_at(&self, since: Instant) -> Instant {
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

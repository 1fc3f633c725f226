//! The accept loop's bookkeeping: the connection limits, each connection's record (its peer,
//! its requests in flight, its body's progress, when it was last busy), the table of open
//! connections by peer and who is admitted at the cap (an idle connection gives way).

use std::collections::HashMap;
use std::net::IpAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Weak};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use tokio::sync::Notify;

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
pub(super) const CLOSE_GRACE: Duration = Duration::from_secs(1);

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
    pub(super) fn count(&self, reason: &'static str) {
        self.closed.get_or_create(&ReasonLabel { reason }).inc();
    }
}

/// One open connection as the accept loop sees it.
pub(super) struct Conn {
    pub(super) id: u64,
    pub(super) ip: IpAddr,
    pub(super) epoch: Instant,
    /// When it was admitted, ns since `epoch`.
    pub(super) opened: u64,
    /// Requests in flight (until their response body is dropped).
    pub(super) busy: AtomicUsize,
    /// When `busy` last fell to 0, ns since `epoch`.
    pub(super) idle_since: AtomicU64,
    /// Set when the connection was chosen to give way (it no longer counts against the caps).
    pub(super) closing: AtomicBool,
    /// Admitted over a cap: closed once idle for `pressure_idle`.
    pub(super) probation: bool,
    /// Wakes the connection's task to close it.
    pub(super) close: Notify,
    /// Each response body's slot (see `Tracked`).
    pub(super) owed: Mutex<Vec<Weak<AtomicU64>>>,
    /// Wakes the connection's task when a response body is made, to watch it.
    pub(super) responded: Notify,
    /// Each request body's progress (see `Metered`).
    pub(super) bodies: Mutex<Vec<Weak<BodyProgress>>>,
    /// Wakes the connection's task to drop it at once (every socket is taken and this one is
    /// idle or waits on a lagging body).
    pub(super) kill: Notify,
    /// Set once `kill` was sent (the socket is as good as free).
    pub(super) killed: AtomicBool,
}

/// A request body's progress as its connection's admission reads it.
pub(super) struct BodyProgress {
    pub(super) bytes: AtomicU64,
    /// Time the server has waited for the client before the current wait, ns.
    pub(super) waited_ns: AtomicU64,
    /// When the current wait began, ns since the connection's epoch (`NOT_OWED`: not waiting).
    pub(super) waiting_since: AtomicU64,
}

impl BodyProgress {
    /// Whether the body is behind the minimum rate now, having been waited for at least
    /// `min`: its request holds the connection without doing anything a server should wait
    /// for.
    pub(super) fn lagging(&self, epoch: Instant, now: Instant, rate: u64, min: Duration) -> bool {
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
pub(super) const NOT_OWED: u64 = u64::MAX;

impl Conn {
    pub(super) fn opened_at(&self) -> Instant {
        self.epoch + Duration::from_nanos(self.opened)
    }

    /// Since when the longest-waiting response body has had something for the client that the
    /// client has not let the server write (HTTP/2 flow control shut, or a socket not read).
    pub(super) fn owed_since(&self) -> Option<Instant> {
        let mut owed = self.owed.lock().unwrap_or_else(|e| e.into_inner());
        owed.retain(|w| w.strong_count() > 0);
        owed.iter()
            .filter_map(|w| w.upgrade())
            .map(|a| a.load(Ordering::Acquire))
            .filter(|&ns| ns != NOT_OWED)
            .min()
            .map(|ns| self.epoch + Duration::from_nanos(ns))
    }

    pub(super) fn idle_for(&self, now: Instant) -> Option<Duration> {
        if self.busy.load(Ordering::Acquire) > 0 {
            return None;
        }
        let since = self.epoch + Duration::from_nanos(self.idle_since.load(Ordering::Acquire));
        Some(now.saturating_duration_since(since))
    }

    /// How idle the connection counts as for admission: idle, or every request in flight a
    /// body behind the minimum rate (counted as idle for `min`: after connections truly idle
    /// longer).
    pub(super) fn evictable_for(&self, now: Instant, rate: u64, min: Duration) -> Option<Duration> {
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
pub(super) struct Busy(Arc<Conn>, Gauge);

impl Busy {
    pub(super) fn new(c: &Arc<Conn>, in_flight: &Gauge) -> Busy {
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
pub(super) struct Tracked<B> {
    pub(super) inner: B,
    pub(super) owed: Arc<AtomicU64>,
    pub(super) epoch: Instant,
    pub(super) _busy: Busy,
}

impl<B> Tracked<B> {
    pub(super) fn new(inner: B, busy: Busy) -> Tracked<B> {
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
pub(super) struct Inner {
    pub(super) conns: HashMap<u64, Arc<Conn>>,
    pub(super) active: usize,
    pub(super) per_peer: HashMap<IpAddr, usize>,
    pub(super) next_id: u64,
}

pub(super) struct Table {
    pub(super) inner: Mutex<Inner>,
    pub(super) freed: Notify,
    pub(super) epoch: Instant,
}

impl Table {
    pub(super) fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Stops counting `c` and wakes its task to close it.
    pub(super) fn give_way(inner: &mut Inner, c: &Arc<Conn>) {
        if Table::stop_counting(inner, c) {
            c.close.notify_one();
        }
    }

    /// Stops counting `c` against the caps (it is closing); false if it already was.
    pub(super) fn stop_counting(inner: &mut Inner, c: &Conn) -> bool {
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
    pub(super) fn closing(&self, c: &Conn) {
        Table::stop_counting(&mut self.lock(), c);
    }

    /// The longest-idle connection still counted, idle for at least `min` (of `ip` only, if
    /// given).
    pub(super) fn longest_idle(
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
    pub(super) fn busy_of(
        inner: &Inner,
        ip: IpAddr,
        now: Instant,
        min: Duration,
        rate: u64,
    ) -> usize {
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

    pub(super) fn remove(&self, c: &Conn) {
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
pub(super) enum Admit {
    Open(Arc<Conn>),
    Refuse,
    Wait,
}

pub(super) fn admit(table: &Table, limits: &ConnLimits, ip: IpAddr, stats: &ConnStats) -> Admit {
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

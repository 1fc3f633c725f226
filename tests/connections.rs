//! Connection hygiene against a real listener (issue 25): idle HTTP/1 and HTTP/2 connections
//! give way to new clients, an idle HTTP/2 connection that answers pings is closed, clients that
//! stop reading lose their connections, request heads are bounded, stalled uploads do not hold
//! up small plans. Every wait is on an event (a response, a closed connection, the server's own
//! counters) under a deadline that only a lockout reaches; no outcome depends on how fast the
//! machine is. Where a test needs time itself to pass (a connection idle for the pressure
//! window), it waits for the server to have the connection first, then for the window.

mod common;

use std::net::SocketAddr;
use std::time::Duration;

use hplsv::http::HttpConfig;
use hplsv::http::serve::{ConnLimits, ConnStats, serve_with};
use hplsv::model::{ModelRegistry, Runtime};
use hplsv::planner::Limits;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Far longer than anything here takes unless a client is locked out.
const LOCKOUT: Duration = Duration::from_secs(20);

/// Limits whose own timeouts never free a slot within the test: only the mechanism under test
/// can. The pressure window too: a connection admitted over the cap stays until the test is
/// done with it, and none is idle long enough to give way unless a test shortens the window.
fn patient(max: usize) -> ConnLimits {
    ConnLimits {
        max_connections: max,
        max_connections_per_peer: max,
        pressure_idle: Duration::from_secs(120),
        header_timeout: Duration::from_secs(120),
        idle_timeout: Duration::from_secs(120),
        max_age: Duration::from_secs(600),
        write_timeout: Duration::from_secs(120),
        // no minimum body rate, and pauses of any length up to the test's end
        body_min_rate: 0,
        body_read_timeout: Duration::from_secs(120),
        ..ConnLimits::default()
    }
}

struct Server {
    addr: SocketAddr,
    stats: ConnStats,
    _stop: tokio::sync::oneshot::Sender<()>,
}

async fn start(limits: ConnLimits, config: HttpConfig) -> Server {
    let maps = common::temp_dir("conn-maps");
    start_on(limits, config, maps).await
}

async fn start_on(limits: ConnLimits, config: HttpConfig, maps: std::path::PathBuf) -> Server {
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(maps),
        connections: limits,
        ..config
    };
    let state = common::state_with(reg, Limits::default(), config);
    let stats = state.metrics.connections.clone();
    let app = hplsv::http::app(state);
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let s = stats.clone();
    tokio::spawn(async move {
        serve_with(listener, app, limits, s, async {
            let _ = rx.await;
        })
        .await
    });
    Server {
        addr,
        stats,
        _stop: tx,
    }
}

/// A connection to `addr` from the loopback address `from` (127.0.0.1 unless a test needs a
/// second client machine: every 127.x address is this machine's, and a peer of its own).
async fn connect_from(from: [u8; 4], addr: SocketAddr, recv_buffer: Option<u32>) -> TcpStream {
    let s = tokio::net::TcpSocket::new_v4().unwrap();
    if let Some(n) = recv_buffer {
        s.set_recv_buffer_size(n).unwrap();
    }
    s.bind(SocketAddr::from((from, 0))).unwrap();
    s.connect(addr).await.unwrap()
}

const HERE: [u8; 4] = [127, 0, 0, 1];
const ELSEWHERE: [u8; 4] = [127, 0, 0, 2];

/// One HTTP/1 request on a new connection; the status and the body, or a panic at LOCKOUT.
async fn request(addr: SocketAddr, head: &str, body: &[u8]) -> (u16, String) {
    request_from(HERE, addr, head, body).await
}

/// `request` from the loopback address `from`.
async fn request_from(from: [u8; 4], addr: SocketAddr, head: &str, body: &[u8]) -> (u16, String) {
    let go = async {
        let mut s = connect_from(from, addr, None).await;
        // a refused connection may be reset under the writes or the read: no answer
        let mut out = Vec::new();
        let sent = async {
            s.write_all(head.as_bytes()).await?;
            s.write_all(body).await?;
            s.read_to_end(&mut out).await
        };
        if let Err(e) = sent.await {
            return (0, e.to_string());
        }
        let text = String::from_utf8_lossy(&out).to_string();
        let status = text
            .split(' ')
            .nth(1)
            .and_then(|c| c.parse().ok())
            .unwrap_or(0);
        (status, text)
    };
    tokio::time::timeout(LOCKOUT, go)
        .await
        .expect("the request was answered before the lockout deadline")
}

const HEALTHZ: &str = "GET /healthz HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n";

async fn healthz(addr: SocketAddr) -> u16 {
    healthz_from(HERE, addr).await
}

async fn healthz_from(from: [u8; 4], addr: SocketAddr) -> u16 {
    request_from(from, addr, HEALTHZ, b"").await.0
}

/// Waits for a condition the server reaches by itself (checked every few ms), or panics at
/// LOCKOUT.
async fn wait_until(mut cond: impl FnMut() -> bool) {
    let deadline = tokio::time::Instant::now() + LOCKOUT;
    while !cond() {
        assert!(
            tokio::time::Instant::now() < deadline,
            "the condition was never reached"
        );
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

fn closed(stats: &ConnStats, reason: &'static str) -> u64 {
    stats
        .closed
        .get_or_create(&hplsv::http::serve::ReasonLabel { reason })
        .get()
}

/// The HTTP/2 connection preface and an empty SETTINGS frame: a prior-knowledge h2c client.
const H2_PREFACE: &[u8] = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\x00\x00\x00\x04\x00\x00\x00\x00\x00";

/// Opens an idle connection: every other one an h2c client that sent its preface and nothing
/// else, the rest clients that never send a byte.
async fn idle_connection(addr: SocketAddr, h2: bool) -> TcpStream {
    let mut s = TcpStream::connect(addr).await.unwrap();
    if h2 {
        s.write_all(H2_PREFACE).await.unwrap();
    }
    s
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn idle_connections_of_either_protocol_give_way_to_a_new_client() {
    let window = Duration::from_millis(100);
    let limits = ConnLimits {
        pressure_idle: window,
        ..patient(16)
    };
    let server = start(limits, HttpConfig::default()).await;
    // every slot: 16 idle connections, half of them HTTP/2
    let mut idle = Vec::new();
    for i in 0..16 {
        idle.push(idle_connection(server.addr, i % 2 == 1).await);
    }
    // the server has them all, then they have been idle for the window: the state is the
    // same on any machine from here on
    wait_until(|| server.stats.accepted.get() == 16).await;
    tokio::time::sleep(window).await;
    // 8 more idle connections and 3 clients: each takes the place of one of the first 16
    // (longest idle first). The previous accept loop let them wait in the backlog until a
    // header timeout (here 120 s) closed an idle one.
    for i in 0..8 {
        idle.push(idle_connection(server.addr, i % 2 == 1).await);
    }
    // eviction is counted as a connection is admitted: once all 24 are, 8 gave way
    wait_until(|| server.stats.accepted.get() == 24).await;
    assert_eq!(closed(&server.stats, "evicted"), 8);
    for _ in 0..3 {
        assert_eq!(healthz(server.addr).await, 200);
    }
    // each client took an idle one's place, or the place of the client before it if that one
    // (`connection: close`) was already gone
    let evicted = closed(&server.stats, "evicted");
    assert!((9..=11).contains(&evicted), "{evicted} evicted");
    assert_eq!(closed(&server.stats, "idle"), 0);
    assert_eq!(closed(&server.stats, "refused"), 0);
    // and those that gave way are really closed: the rest of the idle ones are left
    wait_until(|| server.stats.open.get() == 24 - evicted as i64).await;
    drop(idle);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn connections_admitted_over_a_full_cap_that_say_nothing_are_closed() {
    let limits = ConnLimits {
        pressure_idle: Duration::from_millis(100),
        ..patient(4)
    };
    let config = HttpConfig {
        body_timeout: Duration::from_secs(120),
        ..HttpConfig::default()
    };
    let server = start(limits, config).await;
    // every slot busy on an upload whose body never comes: nothing idle to give way
    let mut busy = Vec::new();
    for _ in 0..4 {
        busy.push(stalled_upload(server.addr).await);
    }
    wait_until(|| server.stats.in_flight.get() == 4).await;
    // two clients of another address that connect and say nothing: admitted over the cap (not
    // kept in the backlog), then closed once silent for the window
    for _ in 0..2 {
        let mut s = connect_from(ELSEWHERE, server.addr, None).await;
        let mut out = Vec::new();
        let end = tokio::time::timeout(LOCKOUT, s.read_to_end(&mut out)).await;
        assert!(
            matches!(end, Ok(Ok(0))),
            "closed without an answer: {end:?}"
        );
    }
    assert_eq!(closed(&server.stats, "idle"), 2);
    assert_eq!(closed(&server.stats, "evicted"), 0);
    assert_eq!(closed(&server.stats, "refused"), 0);
    // the busy ones were not touched
    assert_eq!(server.stats.in_flight.get(), 4);
    wait_until(|| server.stats.open.get() == 4).await;
    drop(busy);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_peer_over_its_share_with_nothing_idle_is_refused_but_others_are_not_locked_out() {
    // one peer (127.0.0.1) may hold 2 connections of 8
    let limits = ConnLimits {
        max_connections_per_peer: 2,
        ..patient(8)
    };
    let server = start(limits, HttpConfig::default()).await;
    // two connections busy on requests whose bodies never come
    let mut busy = Vec::new();
    for _ in 0..2 {
        busy.push(stalled_upload(server.addr).await);
    }
    // the event: the server has both requests in flight
    wait_until(|| server.stats.in_flight.get() == 2).await;
    // a third connection of the same peer is closed at once (nothing idle to give way)
    let (status, text) = request(server.addr, HEALTHZ, b"").await;
    assert_eq!(status, 0, "refused without an answer: {text:?}");
    assert_eq!(closed(&server.stats, "refused"), 1);
    // another client machine is not held to this peer's share
    assert_eq!(healthz_from(ELSEWHERE, server.addr).await, 200);
    // once a busy one ends (the server has closed it), the peer is served again
    drop(busy.pop());
    wait_until(|| server.stats.open.get() == 1).await;
    assert_eq!(healthz(server.addr).await, 200);
    assert_eq!(closed(&server.stats, "refused"), 1);
}

/// A plan request whose body never comes (one byte of 1,000): a connection busy until the body
/// timeout (or, with a minimum rate, until it falls behind it).
async fn stalled_upload(addr: SocketAddr) -> TcpStream {
    stalled_upload_from(HERE, addr).await
}

/// `stalled_upload` from the loopback address `from`.
async fn stalled_upload_from(from: [u8; 4], addr: SocketAddr) -> TcpStream {
    let mut s = connect_from(from, addr, None).await;
    s.write_all(b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\ncontent-length: 1000\r\n\r\n{")
        .await
        .unwrap();
    s
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_idle_http2_connection_that_answers_pings_is_closed() {
    let limits = ConnLimits {
        idle_timeout: Duration::from_millis(1500),
        // pings every 500 ms, which the client answers: keep-alive alone never closes it. The
        // ping's answer has as long (the server's one setting for both): long beside the
        // client's wake-up on a busy machine, where 100 ms was not far off
        header_timeout: Duration::from_millis(500),
        ..patient(16)
    };
    let server = start(limits, HttpConfig::default()).await;
    let tcp = TcpStream::connect(server.addr).await.unwrap();
    let (mut send, conn) =
        hyper::client::conn::http2::Builder::new(hyper_util::rt::TokioExecutor::new())
            .timer(hyper_util::rt::TokioTimer::new())
            .handshake(hyper_util::rt::TokioIo::new(tcp))
            .await
            .unwrap();
    let driver = tokio::spawn(conn);
    let req = hyper::Request::get(format!("http://{}/healthz", server.addr))
        .body(http_body_util::Empty::<bytes::Bytes>::new())
        .unwrap();
    let res = send.send_request(req).await.unwrap();
    assert_eq!(res.status(), 200);
    drop(res);
    // the event: the server ends the connection (the driver returns)
    let ended = tokio::time::timeout(LOCKOUT, driver).await;
    assert!(ended.is_ok(), "the idle h2 connection was closed");
    assert_eq!(closed(&server.stats, "idle"), 1);
}

/// A maps directory holding `big`, a 2048² map: its grid is ~8 MB of JSON, more than the
/// kernel buffers between a server and a client that reads nothing (4 MB of send buffer at
/// most here, and the client's receive buffer is set to 4 KiB), so its response cannot finish.
fn big_map_dir() -> std::path::PathBuf {
    let dir = common::temp_dir("conn-big-map");
    let side = 2048;
    let mut pgm = format!("P5\n{side} {side}\n255\n").into_bytes();
    pgm.resize(pgm.len() + side * side, 254);
    let yaml = "image: big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n";
    let cells = Limits::default().max_cells as u64;
    hplsv::maps::MapStore::open(&dir, cells)
        .unwrap()
        .put("big", yaml, &pgm)
        .unwrap();
    dir
}

/// `n` clients from 127.0.0.1 that each ask for the big map's grid and never read: each
/// connection is busy from its request's arrival until the write timeout closes it.
async fn clients_that_do_not_read(addr: SocketAddr, n: usize) -> Vec<TcpStream> {
    let mut held = Vec::new();
    for _ in 0..n {
        let mut s = connect_from(HERE, addr, Some(4096)).await;
        s.write_all(b"GET /v1/maps/big/grid HTTP/1.1\r\nhost: x\r\n\r\n")
            .await
            .unwrap();
        held.push(s);
    }
    held
}

/// What the server promises while every slot is held by clients that do not read: the peer
/// holding them is refused at once (its whole share is busy), and any other client is served
/// at once, admitted over the cap, without waiting for a slot to free.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn while_clients_that_do_not_read_hold_every_slot_another_client_is_served_at_once() {
    // the write timeout (120 s) never frees a slot within this test
    let server = start_on(patient(4), HttpConfig::default(), big_map_dir()).await;
    let held = clients_that_do_not_read(server.addr, 4).await;
    // the event: all four responses in flight (each stays so until the write timeout)
    wait_until(|| server.stats.in_flight.get() == 4).await;
    let (status, text) = request(server.addr, HEALTHZ, b"").await;
    assert_eq!(
        status, 0,
        "the greedy peer is refused without an answer: {text:?}"
    );
    assert_eq!(closed(&server.stats, "refused"), 1);
    assert_eq!(healthz_from(ELSEWHERE, server.addr).await, 200);
    // served with every slot still held: nothing was closed to make room
    assert_eq!(closed(&server.stats, "write-timeout"), 0);
    assert_eq!(closed(&server.stats, "evicted"), 0);
    assert_eq!(server.stats.in_flight.get(), 4);
    drop(held);
}

/// And once the write timeout has closed them, their peer is served again.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clients_that_stop_reading_lose_their_connections_and_their_peer_is_served_again() {
    let limits = ConnLimits {
        write_timeout: Duration::from_millis(300),
        ..patient(4)
    };
    let server = start_on(limits, HttpConfig::default(), big_map_dir()).await;
    let held = clients_that_do_not_read(server.addr, 4).await;
    // the event: the server closed all four at the write timeout (counted once each is out of
    // the caps, so the slots are free when the count is seen)
    wait_until(|| closed(&server.stats, "write-timeout") == 4).await;
    assert_eq!(server.stats.open.get(), 0);
    assert_eq!(healthz(server.addr).await, 200);
    // each got part of the grid, then the end of its stream
    for mut s in held {
        let mut out = Vec::new();
        let end = tokio::time::timeout(LOCKOUT, s.read_to_end(&mut out))
            .await
            .expect("the stream ended");
        assert!(
            out.starts_with(b"HTTP/1.1 200"),
            "{:?}",
            &out[..out.len().min(64)]
        );
        let body = out
            .split_at(out.windows(4).position(|w| w == b"\r\n\r\n").unwrap() + 4)
            .1;
        assert!(
            end.is_err() || serde_json::from_slice::<serde_json::Value>(body).is_err(),
            "a whole grid of {} bytes was sent to a client that did not read",
            body.len()
        );
    }
    wait_until(|| server.stats.in_flight.get() == 0).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn http2_streams_the_client_gives_no_window_lose_their_connections() {
    // an h2 client that answers pings but opens no flow-control window: the socket is always
    // writable (no write timeout), the response waits forever, and the connection is never
    // idle; one per slot used to lock everyone out
    let limits = ConnLimits {
        write_timeout: Duration::from_millis(1200),
        // pings every 500 ms that the client answers (within as long) before the write timeout
        header_timeout: Duration::from_millis(500),
        ..patient(2)
    };
    let server = start(limits, HttpConfig::default()).await;
    let mut drivers = Vec::new();
    let mut held = Vec::new();
    for _ in 0..2 {
        let tcp = TcpStream::connect(server.addr).await.unwrap();
        let (mut send, conn) =
            hyper::client::conn::http2::Builder::new(hyper_util::rt::TokioExecutor::new())
                .timer(hyper_util::rt::TokioTimer::new())
                .initial_stream_window_size(0)
                .handshake(hyper_util::rt::TokioIo::new(tcp))
                .await
                .unwrap();
        drivers.push(tokio::spawn(conn));
        let req = hyper::Request::get(format!("http://{}/openapi.json", server.addr))
            .body(http_body_util::Empty::<bytes::Bytes>::new())
            .unwrap();
        let res = send.send_request(req).await.unwrap();
        assert_eq!(res.status(), 200);
        // the body is never read: the window stays shut
        held.push((send, res));
    }
    // the event: the server ends both connections (their drivers return)
    for d in drivers {
        let ended = tokio::time::timeout(LOCKOUT, d).await;
        assert!(ended.is_ok(), "the stalled h2 connection was closed");
    }
    assert_eq!(closed(&server.stats, "write-timeout"), 2);
    assert_eq!(healthz(server.addr).await, 200);
    drop(held);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn request_heads_are_bounded_as_documented() {
    let server = start(patient(16), HttpConfig::default()).await;
    let max = ConnLimits::default().max_header_bytes;
    let head = |pad: usize| {
        format!(
            "GET /healthz HTTP/1.1\r\nhost: x\r\nx-pad: {}\r\nconnection: close\r\n\r\n",
            "a".repeat(pad)
        )
    };
    let (ok, _) = request(server.addr, &head(max - 200), b"").await;
    assert_eq!(ok, 200, "a head just under the limit is served");
    let (status, text) = request(server.addr, &head(max + 100), b"").await;
    assert_eq!(status, 431, "{text}");
    assert!(text.contains("application/problem+json"), "{text}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stalled_uploads_do_not_hold_up_a_small_plan() {
    use futures_util::stream;
    use tower::ServiceExt;
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(common::temp_dir("stall-maps")),
        body_timeout: Duration::from_secs(120),
        ..HttpConfig::default()
    };
    let app = common::local_app(common::state_with(reg, Limits::default(), config));
    let max = HttpConfig::default().max_body_bytes;
    // four plans announcing the largest body, whose bytes never come: the whole large budget
    let mut started = Vec::new();
    let mut held = Vec::new();
    for _ in 0..4 {
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let mut tx = Some(tx);
        // signals when the handler first reads the body (it has been admitted), then stalls
        let body = stream::poll_fn(move |_| {
            if let Some(tx) = tx.take() {
                let _ = tx.send(());
            }
            std::task::Poll::<Option<Result<bytes::Bytes, std::io::Error>>>::Pending
        });
        let req = axum::http::Request::post("/v1/plan")
            .header("content-type", "application/json")
            .header("content-length", max.to_string())
            .body(axum::body::Body::from_stream(body))
            .unwrap();
        held.push(tokio::spawn(app.clone().oneshot(req)));
        started.push(rx);
    }
    for rx in started {
        tokio::time::timeout(LOCKOUT, rx)
            .await
            .expect("each large upload was admitted")
            .unwrap();
    }
    let mut small = common::demo_json();
    small["planner"] = serde_json::json!("astar");
    let small = small.to_string();
    // with its length, as any HTTP/1 client sends it
    let req = axum::http::Request::post("/v1/plan")
        .header("content-type", "application/json")
        .header("content-length", small.len().to_string())
        .body(axum::body::Body::from(small))
        .unwrap();
    let res = tokio::time::timeout(LOCKOUT, app.clone().oneshot(req))
        .await
        .expect("the small plan was not held up by the stalled uploads")
        .unwrap();
    assert_eq!(res.status(), 200);
    for h in held {
        h.abort();
    }
}

/// Bodies are charged by the bytes they sent, not by what they declare: 64 small plans whose
/// bodies stop after one byte of the 256 KiB they announce (once the whole small reserve), and
/// four bodies of no declared length that stall (once four times the largest body each), leave
/// room for a small plan and for a 480 KB one.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stalled_bodies_hold_only_what_they_sent() {
    use futures_util::stream;
    use tower::ServiceExt;
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(common::temp_dir("stall-small-maps")),
        body_timeout: Duration::from_secs(120),
        ..HttpConfig::default()
    };
    let state = common::state_with(reg, Limits::default(), config);
    let app = common::local_app(state.clone());
    let mut held = Vec::new();
    let mut started = Vec::new();
    let stalled = |length: Option<usize>| {
        let (tx, rx) = tokio::sync::oneshot::channel::<()>();
        let mut tx = Some(tx);
        let mut sent = false;
        // one byte, then nothing; says when the byte was taken
        let body = stream::poll_fn(move |_| {
            if !sent {
                sent = true;
                return std::task::Poll::Ready(Some(Ok::<_, std::io::Error>(
                    bytes::Bytes::from_static(b"{"),
                )));
            }
            if let Some(tx) = tx.take() {
                let _ = tx.send(());
            }
            std::task::Poll::Pending
        });
        let mut req =
            axum::http::Request::post("/v1/plan").header("content-type", "application/json");
        if let Some(n) = length {
            req = req.header("content-length", n.to_string());
        }
        let req = req.body(axum::body::Body::from_stream(body)).unwrap();
        (req, rx)
    };
    for k in 0..68 {
        let (req, rx) = stalled((k < 64).then_some(hplsv::http::SMALL_BODY_BYTES));
        held.push(tokio::spawn(app.clone().oneshot(req)));
        started.push(rx);
    }
    for rx in started {
        tokio::time::timeout(LOCKOUT, rx)
            .await
            .expect("each stalled body was read from")
            .unwrap();
    }
    assert_eq!(state.small_body_reserve.used(), 68);
    let mut small = common::demo_json();
    small["planner"] = serde_json::json!("astar");
    // and a plan of 480 KB (over the small bodies' size): a 600 × 400 map's cells written out
    let mut big = small.clone();
    big["map"] = serde_json::json!({
        "width": 600, "height": 400, "resolution": 0.1, "origin": {"x": 0.0, "y": 0.0},
        "data": vec![0; 600 * 400],
    });
    let big_text = big.to_string();
    assert!(
        big_text.len() > hplsv::http::SMALL_BODY_BYTES,
        "{}",
        big_text.len()
    );
    for body in [small.to_string(), big_text] {
        let req = axum::http::Request::post("/v1/plan")
            .header("content-type", "application/json")
            .header("content-length", body.len().to_string())
            .body(axum::body::Body::from(body))
            .unwrap();
        let res = tokio::time::timeout(LOCKOUT, app.clone().oneshot(req))
            .await
            .expect("a plan was held up by bodies that stalled")
            .unwrap();
        assert_eq!(res.status(), 200);
    }
    for h in held {
        h.abort();
    }
}

/// A body slower than the minimum rate (here: silent past the read timeout) is a 408, and its
/// connection is closed; a body that keeps coming is read.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_body_that_stops_coming_is_a_408_and_its_connection_closes() {
    let limits = ConnLimits {
        body_read_timeout: Duration::from_millis(300),
        ..patient(16)
    };
    let config = HttpConfig {
        body_timeout: Duration::from_secs(120),
        ..HttpConfig::default()
    };
    let server = start(limits, config).await;
    let mut s = stalled_upload(server.addr).await;
    let mut out = Vec::new();
    tokio::time::timeout(LOCKOUT, s.read_to_end(&mut out))
        .await
        .expect("the stalled body was given up on before the body timeout")
        .unwrap();
    let text = String::from_utf8_lossy(&out);
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("body_timeout"), "{text}");
    assert!(text.contains("too slowly"), "{text}");
    // a body that keeps coming (in two writes) is read on the same server
    let mut plan = common::demo_json();
    plan["planner"] = serde_json::json!("astar");
    let body = plan.to_string();
    let mut s = TcpStream::connect(server.addr).await.unwrap();
    let head = format!(
        "POST /v1/plan HTTP/1.1\r\nhost: x\r\nconnection: close\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).await.unwrap();
    let half = body.len() / 2;
    s.write_all(&body.as_bytes()[..half]).await.unwrap();
    s.write_all(&body.as_bytes()[half..]).await.unwrap();
    let mut out = Vec::new();
    tokio::time::timeout(LOCKOUT, s.read_to_end(&mut out))
        .await
        .unwrap()
        .unwrap();
    let text = String::from_utf8_lossy(&out);
    assert!(text.starts_with("HTTP/1.1 200"), "{text}");
}

/// A server with `limits` (a cap of 4) whose every socket (twice the cap) holds a stalled
/// upload from `from`, once all 8 are in flight.
async fn every_socket_stalled(limits: ConnLimits, from: [u8; 4]) -> (Server, Vec<TcpStream>) {
    assert_eq!(limits.max_connections, 4);
    let config = HttpConfig {
        body_timeout: Duration::from_secs(120),
        ..HttpConfig::default()
    };
    let server = start(limits, config).await;
    let mut held = Vec::new();
    for _ in 0..8 {
        held.push(stalled_upload_from(from, server.addr).await);
    }
    wait_until(|| server.stats.in_flight.get() == 8).await;
    (server, held)
}

/// When every socket is held by requests whose bodies trickle, one of them gives way to a new
/// client as an idle connection would: the socket cap cannot be filled by trickling.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn trickling_requests_give_way_when_every_socket_is_taken() {
    let limits = ConnLimits {
        max_connections_per_peer: 16,
        pressure_idle: Duration::from_millis(50),
        body_min_rate: 1024,
        ..patient(4)
    };
    // each a body that sent one byte
    let (server, held) = every_socket_stalled(limits, HERE).await;
    assert_eq!(healthz_from(ELSEWHERE, server.addr).await, 200);
    assert!(closed(&server.stats, "evicted") >= 1);
    drop(held);
}

/// When every socket is taken and a crowd from one address waits for the next, a client from
/// another address that came after them is admitted first: the server takes connections off the
/// backlog at once and admits the peer holding the fewest, where the kernel's backlog would serve
/// the crowd first (and, full, drop the newcomer's SYN).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_new_peer_is_admitted_before_a_crowd_waiting_for_sockets() {
    const CROWD: [u8; 4] = [127, 0, 0, 11];
    let limits = ConnLimits {
        max_connections_per_peer: 64,
        ..patient(4)
    };
    // each busy with a body that does not come and is behind no rate: nothing can give way
    let (server, mut held) = every_socket_stalled(limits, CROWD).await;
    // the crowd's next 12, each to stall too once admitted, then the newcomer
    let mut crowd = Vec::new();
    for _ in 0..12 {
        crowd.push(stalled_upload_from(CROWD, server.addr).await);
    }
    wait_until(|| server.stats.waiting.get() == 12).await;
    let newcomer = tokio::spawn(healthz_from(ELSEWHERE, server.addr));
    wait_until(|| server.stats.waiting.get() == 13).await;
    // one socket frees: it is the newcomer's
    drop(held.pop());
    assert_eq!(newcomer.await.unwrap(), 200);
    // the crowd only had the socket the newcomer left (nothing else frees one)
    assert!(
        server.stats.waiting.get() >= 11,
        "{}",
        server.stats.waiting.get()
    );
    drop((held, crowd));
}

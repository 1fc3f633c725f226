//! Connection hygiene against a real listener (issue 25): idle HTTP/1 and HTTP/2 connections
//! give way to new clients, an idle HTTP/2 connection that answers pings is closed, clients that
//! stop reading lose their connections, request heads are bounded, stalled uploads do not hold
//! up small plans. Every wait is on an event (a response, a closed connection) under a deadline
//! that only a lockout reaches.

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
/// can.
fn patient(max: usize) -> ConnLimits {
    ConnLimits {
        max_connections: max,
        max_connections_per_peer: max,
        header_timeout: Duration::from_secs(120),
        idle_timeout: Duration::from_secs(120),
        max_age: Duration::from_secs(600),
        write_timeout: Duration::from_secs(120),
        ..ConnLimits::default()
    }
}

struct Server {
    addr: SocketAddr,
    stats: ConnStats,
    _stop: tokio::sync::oneshot::Sender<()>,
}

async fn start(limits: ConnLimits, config: HttpConfig) -> Server {
    let reg = ModelRegistry::empty(Runtime::Unavailable("not needed".into()));
    let config = HttpConfig {
        maps_dir: Some(common::temp_dir("conn-maps")),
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

/// One HTTP/1 request on a new connection; the status and the body, or a panic at LOCKOUT.
async fn request(addr: SocketAddr, head: &str, body: &[u8]) -> (u16, String) {
    let go = async {
        let mut s = TcpStream::connect(addr).await.unwrap();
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

async fn healthz(addr: SocketAddr) -> u16 {
    request(
        addr,
        "GET /healthz HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n",
        b"",
    )
    .await
    .0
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

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn idle_connections_of_either_protocol_give_way_to_a_new_client() {
    let server = start(patient(16), HttpConfig::default()).await;
    // 24 idle connections against 16 slots: 12 that never send a byte, 12 h2c ones that sent
    // their preface and nothing else
    let mut idle = Vec::new();
    for i in 0..24 {
        let mut s = TcpStream::connect(server.addr).await.unwrap();
        if i % 2 == 1 {
            s.write_all(H2_PREFACE).await.unwrap();
        }
        idle.push(s);
    }
    // the previous accept loop let these wait in the backlog until a header timeout (here
    // 120 s) closed an idle one
    for _ in 0..3 {
        assert_eq!(healthz(server.addr).await, 200);
    }
    // and the idle ones over the cap are closed (given way, or idle too long under pressure)
    wait_until(|| closed(&server.stats, "evicted") + closed(&server.stats, "idle") >= 8).await;
    assert!(closed(&server.stats, "refused") == 0);
    drop(idle);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_peer_over_its_share_with_nothing_idle_is_refused_but_others_are_not_locked_out() {
    // one peer (every client here is 127.0.0.1) may hold 2 connections of 8
    let limits = ConnLimits {
        max_connections_per_peer: 2,
        ..patient(8)
    };
    let server = start(limits, HttpConfig::default()).await;
    // two connections busy on requests whose bodies never come
    let mut busy = Vec::new();
    for _ in 0..2 {
        let mut s = TcpStream::connect(server.addr).await.unwrap();
        s.write_all(b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\ncontent-length: 1000\r\n\r\n{")
            .await
            .unwrap();
        busy.push(s);
    }
    // the event: the server has both requests in flight
    wait_until(|| server.stats.in_flight.get() == 2).await;
    // a third connection of the same peer is closed at once (nothing idle to give way)
    let (status, text) = request(
        server.addr,
        "GET /healthz HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n",
        b"",
    )
    .await;
    assert_eq!(status, 0, "refused without an answer: {text:?}");
    assert_eq!(closed(&server.stats, "refused"), 1);
    // once a busy one ends, the peer is served again
    drop(busy.pop());
    let mut ok = false;
    for _ in 0..200 {
        if healthz(server.addr).await == 200 {
            ok = true;
            break;
        }
        // the server has not yet seen the drop: the next attempt waits on its answer again
        tokio::task::yield_now().await;
    }
    assert!(ok, "the peer got a slot back");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_idle_http2_connection_that_answers_pings_is_closed() {
    let limits = ConnLimits {
        idle_timeout: Duration::from_millis(300),
        // pings every 100 ms, which the client answers: keep-alive alone never closes it
        header_timeout: Duration::from_millis(100),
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

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clients_that_stop_reading_lose_their_connections() {
    let limits = ConnLimits {
        write_timeout: Duration::from_millis(300),
        ..patient(4)
    };
    let server = start(limits, HttpConfig::default()).await;
    // every slot: clients that pipeline requests for the OpenAPI document and never read
    let mut stalled = Vec::new();
    let one = "GET /openapi.json HTTP/1.1\r\nhost: x\r\n\r\n".repeat(400);
    for _ in 0..4 {
        let mut s = TcpStream::connect(server.addr).await.unwrap();
        s.write_all(one.as_bytes()).await.unwrap();
        stalled.push(s);
    }
    assert_eq!(healthz(server.addr).await, 200);
    // the clients that stopped reading lose their connections at the write timeout
    wait_until(|| closed(&server.stats, "write-timeout") >= 1).await;
    drop(stalled);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn http2_streams_the_client_gives_no_window_lose_their_connections() {
    // an h2 client that answers pings but opens no flow-control window: the socket is always
    // writable (no write timeout), the response waits forever, and the connection is never
    // idle; one per slot used to lock everyone out
    let limits = ConnLimits {
        write_timeout: Duration::from_millis(300),
        header_timeout: Duration::from_millis(100),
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

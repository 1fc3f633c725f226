//! The HTTP API: one module per resource, each exposing a router, joined with one `AppState`.

pub mod admission;
pub mod auth;
mod conn;
pub mod error;
pub mod extract;
pub mod health;
pub mod lobby;
pub mod maps;
mod metered;
pub mod metrics;
pub mod models;
pub mod openapi;
pub mod ops;
pub mod params;
pub mod plan;
pub mod planners;
pub mod respond;
pub mod scenarios;
pub mod scenes;
pub mod schema;
pub mod serve;
pub mod train;
pub mod train_schema;
pub mod workers;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{StatusCode, Uri};
use tokio::sync::Semaphore;
use tower_http::services::ServeDir;
use tower_http::trace::TraceLayer;
use utoipa_axum::router::OpenApiRouter;

use crate::learn::jobs::{JobLimits, JobManager};
use crate::learn::train::TrainCaps;
use crate::planner::PlanService;
pub use error::{ApiError, Problem};

/// Server settings that are not planning limits.
#[derive(Debug, Clone)]
pub struct HttpConfig {
    /// Largest request body, bytes.
    pub max_body_bytes: usize,
    /// Longest a plan request may take, including waiting for a planning slot.
    pub request_timeout: Duration,
    /// Plans running at once; more wait for a slot.
    pub max_concurrent_plans: usize,
    /// Plans waiting for a slot, in all; beyond it a plan is a 503 with Retry-After.
    pub max_queued_plans: usize,
    /// Plans one peer address may have waiting for a slot.
    pub max_queued_plans_per_peer: usize,
    /// Bytes of large response bodies built and not yet taken by their clients; beyond it a
    /// response is a 503 with Retry-After.
    pub response_budget_bytes: usize,
    /// Directory of the static page served at `/`, if any.
    pub frontend_dir: Option<PathBuf>,
    /// Quotas of training jobs (running, kept, candidate models, disk).
    pub jobs: JobLimits,
    /// Caps on the config a training request may ask for.
    pub train_caps: TrainCaps,
    /// Bearer token that mutating routes require; without one, only loopback clients may write.
    pub admin_token: Option<String>,
    /// Connection limits of the listener.
    pub connections: serve::ConnLimits,
    /// A request body must arrive whole within this long.
    pub body_timeout: Duration,
    /// Directory of the map store (default: `maps` inside the models directory).
    pub maps_dir: Option<PathBuf>,
    /// Origins allowed by CORS (`*` for any); empty: no CORS.
    pub cors_origins: Vec<String>,
    /// Where training job records live (default: `.jobs` in the models directory). Servers
    /// sharing a models directory that all train need one each.
    pub jobs_dir: Option<PathBuf>,
    /// How often the models directory is re-read for models, deletions and default changes
    /// made by other servers sharing it; `None`: never.
    pub models_poll: Option<Duration>,
    /// Whether `/readyz` answers 200 while degraded (hplsv cannot run), for a deployment that
    /// serves the plain planners alone; otherwise a degraded server answers 503.
    pub ready_when_degraded: bool,
}

impl Default for HttpConfig {
    fn default() -> Self {
        HttpConfig {
            max_body_bytes: 32 << 20,
            request_timeout: Duration::from_secs(30),
            max_concurrent_plans: std::thread::available_parallelism().map_or(2, |n| n.get()),
            max_queued_plans: 256,
            max_queued_plans_per_peer: 32,
            response_budget_bytes: 512 << 20,
            frontend_dir: None,
            jobs: JobLimits::default(),
            train_caps: TrainCaps::default(),
            admin_token: None,
            connections: serve::ConnLimits::default(),
            body_timeout: Duration::from_secs(30),
            maps_dir: None,
            cors_origins: Vec::new(),
            models_poll: Some(Duration::from_secs(2)),
            jobs_dir: None,
            ready_when_degraded: false,
        }
    }
}

/// The body budget, bytes: four bodies of the largest size.
pub fn body_budget_bytes(max_body_bytes: usize) -> usize {
    4 * max_body_bytes.max(1)
}

/// A body's first this many bytes come from a reserve of their own (unless it declares more),
/// so large bodies — stalled or not — can never hold up a small plan.
pub const SMALL_BODY_BYTES: usize = 256 << 10;
/// The reserve for small bodies, bytes: 64 of the largest small body.
pub const SMALL_BODY_RESERVE_BYTES: usize = 64 * SMALL_BODY_BYTES;

/// Shared state of every handler.
#[derive(Clone)]
pub struct AppState {
    pub planner: Arc<PlanService>,
    pub config: Arc<HttpConfig>,
    /// Bounds CPU-bound plans to the cores, so a burst queues instead of thrashing; shared
    /// round-robin over the clients, the queue bounded.
    pub plan_slots: Arc<admission::FairSlots>,
    /// Bytes of JSON request bodies read and held at once (4 × the body limit, half of it at
    /// most for one peer), charged as they arrive: beyond it bodies wait unread, which bounds
    /// the memory a burst of large maps takes, while a body that stalls holds only what it sent.
    pub body_budget: Arc<admission::BodyBudget>,
    /// Bytes reserved for bodies' first `SMALL_BODY_BYTES` (a quarter of it at most for one
    /// peer), apart from the budget above: large uploads never take it.
    pub small_body_reserve: Arc<admission::BodyBudget>,
    /// Bytes of large responses built and not yet taken by their clients.
    pub response_budget: Arc<Semaphore>,
    /// Large responses serialised at once (off the async runtime), one per slot.
    pub serialise_slots: Arc<Semaphore>,
    /// The JSON of the stored grids last read, shared by their readers.
    pub grid_json: Arc<respond::GridJson>,
    /// Training jobs.
    pub jobs: Arc<JobManager>,
    /// The threads plans run on, one per slot.
    pub plan_workers: Arc<workers::Workers>,
    /// Stored maps that scenes name.
    pub maps: Arc<crate::maps::MapStore>,
    /// Prometheus metrics.
    pub metrics: Arc<metrics::Metrics>,
}

impl AppState {
    /// State whose training jobs write into the registry's models directory.
    ///
    /// # Panics
    /// When the maps directory cannot be created (a server without its store cannot start).
    pub fn new(planner: PlanService, config: HttpConfig) -> Self {
        let maps_dir = config
            .maps_dir
            .clone()
            .unwrap_or_else(|| planner.registry().dir().join("maps"));
        let maps = crate::maps::MapStore::open(&maps_dir, planner.limits().max_cells as u64)
            .unwrap_or_else(|e| {
                panic!("cannot open the maps directory {}: {e}", maps_dir.display())
            });
        let models_dir = planner.registry().dir().to_path_buf();
        let jobs = JobManager::open_in(
            planner.registry().clone(),
            models_dir.clone(),
            config
                .jobs_dir
                .clone()
                .unwrap_or_else(|| models_dir.join(".jobs")),
            config.jobs,
        );
        let slots = config.max_concurrent_plans.max(1);
        let budget = body_budget_bytes(config.max_body_bytes);
        AppState {
            planner: Arc::new(planner.with_pooled_contexts(slots)),
            plan_slots: admission::FairSlots::new(
                slots,
                config.max_queued_plans,
                config.max_queued_plans_per_peer,
            ),
            body_budget: admission::BodyBudget::new(budget, budget / 2),
            small_body_reserve: admission::BodyBudget::new(
                SMALL_BODY_RESERVE_BYTES,
                SMALL_BODY_RESERVE_BYTES / 4,
            ),
            response_budget: Arc::new(Semaphore::new(respond::budget_units(
                config.response_budget_bytes,
            ))),
            serialise_slots: Arc::new(Semaphore::new(slots)),
            grid_json: Arc::new(respond::GridJson::default()),
            config: Arc::new(config),
            jobs: Arc::new(jobs),
            plan_workers: Arc::new(workers::Workers::new(slots)),
            maps: Arc::new(maps),
            metrics: Arc::new(metrics::Metrics::new()),
        }
    }
}

/// The routes with their OpenAPI description.
pub fn api_router() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(openapi::base())
        .merge(plan::router())
        .merge(params::router())
        .merge(planners::router())
        .merge(models::router())
        .merge(scenes::router())
        .merge(scenarios::router())
        .merge(maps::router())
        .merge(train::router())
        .merge(health::router())
        .merge(metrics::router())
}

async fn not_found(uri: Uri) -> ApiError {
    ApiError::not_found(format!("no resource at {}", uri.path()))
}

async fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method-not-allowed",
        "Method not allowed",
        "this resource does not support that method",
    )
}

/// The whole application: API, OpenAPI document, static page, fallbacks and layers.
///
/// # Panics
/// When the configured CORS origins are not valid (the CLI checks them first).
pub fn app(state: AppState) -> Router {
    let cors = ops::cors(&state.config.cors_origins).unwrap_or_else(|e| panic!("{e}"));
    let (router, mut doc) = api_router().split_for_parts();
    openapi::complete(&mut doc, &state.config.train_caps);
    let doc = Arc::new(doc);
    let mut router = router
        .route(
            "/openapi.json",
            axum::routing::get(move || {
                let doc = doc.clone();
                async move { axum::Json(doc.as_ref().clone()) }
            }),
        )
        .method_not_allowed_fallback(method_not_allowed);
    router = match &state.config.frontend_dir {
        Some(dir) if dir.is_dir() => router.fallback_service(
            ServeDir::new(dir).fallback(axum::routing::any(not_found).with_state(())),
        ),
        _ => router.fallback(not_found),
    };
    let mut router = router
        .layer(DefaultBodyLimit::max(state.config.max_body_bytes))
        // per route (and the fallback), so the route template is known
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            metrics::track,
        ));
    if let Some(cors) = cors {
        router = router.layer(cors);
    }
    // outermost first: the id is settled before the span that logs it opens, and echoed last
    router
        .layer(
            tower::ServiceBuilder::new()
                .layer(axum::middleware::from_fn(ops::sanitise_request_id))
                .layer(tower_http::request_id::SetRequestIdLayer::new(
                    ops::X_REQUEST_ID.clone(),
                    ops::MakeUuid,
                ))
                .layer(
                    TraceLayer::new_for_http()
                        .make_span_with(ops::RequestSpan)
                        .on_response(ops::access_log()),
                )
                .layer(tower_http::request_id::PropagateRequestIdLayer::new(
                    ops::X_REQUEST_ID.clone(),
                )),
        )
        .with_state(state)
}

/// The kernel's listen backlog: connections the kernel completes before the server accepts
/// them (capped by `net.core.somaxconn`). Deeper than tokio's 1,024, so a burst of new
/// connections (a crowd reconnecting at once) waits to be taken into the lobby rather than
/// having its SYNs dropped and retried a second later.
const LISTEN_BACKLOG: u32 = 4096;

/// A listening socket on `addr` with the backlog above (and address reuse, as
/// `TcpListener::bind` sets on Unix).
pub fn listen(addr: SocketAddr) -> std::io::Result<tokio::net::TcpListener> {
    let socket = if addr.is_ipv4() {
        tokio::net::TcpSocket::new_v4()?
    } else {
        tokio::net::TcpSocket::new_v6()?
    };
    #[cfg(unix)]
    socket.set_reuseaddr(true)?;
    socket.bind(addr)?;
    socket.listen(LISTEN_BACKLOG)
}

/// Binds `addr`, says the address it listens on, and serves until Ctrl-C or SIGTERM.
///
/// With `plain_line`, the address is also printed on stdout as `hplsv listening on <url>` (the
/// scripts and tests read it to find the port when binding port 0); without (JSON logs), the
/// `listening` log event's `url` is the only place, so a log collector that merges stdout and
/// stderr sees nothing but JSON objects.
pub async fn serve(addr: SocketAddr, state: AppState, plain_line: bool) -> std::io::Result<()> {
    let listener = listen(addr)?;
    let local = listener.local_addr()?;
    let url = format!("http://{local}");
    if plain_line {
        println!("hplsv listening on {url}");
    }
    tracing::info!(%url, "listening");
    let limits = state.config.connections;
    if let Some(every) = state.config.models_poll {
        let registry = state.planner.registry().clone();
        tokio::spawn(async move {
            let mut tick = tokio::time::interval(every);
            tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
            loop {
                tick.tick().await;
                let r = registry.clone();
                // a directory listing and small reads; a new model's ONNX session opens here too
                let _ = tokio::task::spawn_blocking(move || r.sync()).await;
            }
        });
    }
    let stats = state.metrics.connections.clone();
    serve::serve_with(listener, app(state), limits, stats, shutdown_signal()).await;
    Ok(())
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
    tracing::info!("shutting down");
}

//! The HTTP API: one module per resource, each exposing a router, joined with one `AppState`.

pub mod auth;
pub mod error;
pub mod extract;
pub mod health;
pub mod models;
pub mod openapi;
pub mod plan;
pub mod scenarios;
pub mod scenes;
pub mod serve;
pub mod train;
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
}

impl Default for HttpConfig {
    fn default() -> Self {
        HttpConfig {
            max_body_bytes: 32 << 20,
            request_timeout: Duration::from_secs(30),
            max_concurrent_plans: std::thread::available_parallelism().map_or(2, |n| n.get()),
            frontend_dir: None,
            jobs: JobLimits::default(),
            train_caps: TrainCaps::default(),
            admin_token: None,
            connections: serve::ConnLimits::default(),
            body_timeout: Duration::from_secs(30),
        }
    }
}

/// The plan body budget, KiB: four bodies of the largest size.
pub fn body_budget_kib(max_body_bytes: usize) -> usize {
    (4 * max_body_bytes).div_ceil(1024).max(1)
}

/// Shared state of every handler.
#[derive(Clone)]
pub struct AppState {
    pub planner: Arc<PlanService>,
    pub config: Arc<HttpConfig>,
    /// Bounds CPU-bound plans to the cores, so a burst queues instead of thrashing.
    pub plan_slots: Arc<Semaphore>,
    /// KiB of plan request bodies that may be read and held at once (4 × the body limit), by
    /// declared length: the rest wait unread, which bounds the memory a burst of large maps
    /// takes, while small requests (and slow clients declaring small bodies) barely use it.
    pub plan_body_budget: Arc<Semaphore>,
    /// Training jobs.
    pub jobs: Arc<JobManager>,
    /// The threads plans run on, one per slot.
    pub plan_workers: Arc<workers::Workers>,
}

impl AppState {
    /// State whose training jobs write into the registry's models directory.
    pub fn new(planner: PlanService, config: HttpConfig) -> Self {
        let jobs = JobManager::open(
            planner.registry().clone(),
            planner.registry().dir().to_path_buf(),
            config.jobs,
        );
        let slots = config.max_concurrent_plans.max(1);
        let budget = body_budget_kib(config.max_body_bytes);
        AppState {
            planner: Arc::new(planner.with_pooled_contexts(slots)),
            config: Arc::new(config),
            plan_slots: Arc::new(Semaphore::new(slots)),
            plan_body_budget: Arc::new(Semaphore::new(budget)),
            jobs: Arc::new(jobs),
            plan_workers: Arc::new(workers::Workers::new(slots)),
        }
    }
}

/// The routes with their OpenAPI description.
pub fn api_router() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(openapi::base())
        .merge(plan::router())
        .merge(models::router())
        .merge(scenes::router())
        .merge(scenarios::router())
        .merge(train::router())
        .merge(health::router())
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
pub fn app(state: AppState) -> Router {
    let (router, mut doc) = api_router().split_for_parts();
    openapi::add_scenario_params(&mut doc);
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
    router
        .layer(DefaultBodyLimit::max(state.config.max_body_bytes))
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}

/// Binds `addr`, prints the address it listens on, and serves until Ctrl-C or SIGTERM.
pub async fn serve(addr: SocketAddr, state: AppState) -> std::io::Result<()> {
    let listener = tokio::net::TcpListener::bind(addr).await?;
    let local = listener.local_addr()?;
    // the e2e tests and scripts read this line to find the port when binding port 0
    println!("hplsv listening on http://{local}");
    tracing::info!(%local, "listening");
    let limits = state.config.connections;
    serve::serve_with(listener, app(state), limits, shutdown_signal()).await;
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

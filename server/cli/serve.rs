//! `hplsv serve`: the HTTP server with its limits, caches and admission knobs.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use clap::Args;

use crate::http::serve::ConnLimits;
use crate::http::{self, AppState, HttpConfig};
use crate::learn::jobs::{JobLimits, TrainingPriority};
use crate::learn::train::TrainCaps;
use crate::model::cli::{ModelArgs, registry};
use crate::planner::PlanService;

use super::{LimitArgs, init_tracing};

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on (port 0 picks a free port; the chosen address is printed).
    #[arg(long, env = "HPLSV_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Directory of the static page served at /.
    #[arg(long, env = "HPLSV_FRONTEND_DIR", default_value = "frontend")]
    pub frontend_dir: PathBuf,
    /// Largest request body, bytes.
    #[arg(long, env = "HPLSV_MAX_BODY_BYTES", default_value_t = HttpConfig::default().max_body_bytes)]
    pub max_body_bytes: usize,
    /// Longest a plan request may take, ms, including the wait for a planning slot.
    #[arg(long, env = "HPLSV_REQUEST_TIMEOUT_MS", default_value_t = 30_000)]
    pub request_timeout_ms: u64,
    /// Plans running at once (default: the number of cores).
    #[arg(long, env = "HPLSV_MAX_CONCURRENT_PLANS")]
    pub max_concurrent_plans: Option<usize>,
    /// Plans waiting for a slot, in all; a plan beyond them is a 503 with Retry-After at once.
    #[arg(long, env = "HPLSV_MAX_QUEUED_PLANS", default_value_t = HttpConfig::default().max_queued_plans)]
    pub max_queued_plans: usize,
    /// Plans one client address may have waiting for a slot (a batch counts each of its
    /// plans); beyond them its plans are a 503 with Retry-After. Slots go round the addresses
    /// in turn, so one address's queue never waits in front of another's plans.
    #[arg(long, env = "HPLSV_MAX_QUEUED_PLANS_PER_PEER", default_value_t = HttpConfig::default().max_queued_plans_per_peer)]
    pub max_queued_plans_per_peer: usize,
    /// MiB of large response bodies (plans with cost maps, batches) built and not yet taken by their
    /// clients, in all; a response beyond it is a 503 with Retry-After.
    #[arg(long, env = "HPLSV_RESPONSE_BUDGET_MIB", default_value_t = HttpConfig::default().response_budget_bytes >> 20)]
    pub response_budget_mib: usize,
    /// Slowest a request body may arrive, bytes a second on average (after 2 s); a slower one
    /// is a 408 and its connection is closed. 0: no minimum.
    #[arg(long, env = "HPLSV_BODY_MIN_RATE", default_value_t = ConnLimits::default().body_min_rate)]
    pub body_min_rate: u64,
    /// Longest pause between two parts of a request body, ms; a longer one is a 408 and its
    /// connection is closed.
    #[arg(long, env = "HPLSV_BODY_READ_TIMEOUT_MS", default_value_t = 5_000)]
    pub body_read_timeout_ms: u64,
    /// Training jobs running at once; a further POST /v1/train is a 409. 0: this server does
    /// not train (a plan replica; POST /v1/train is a 503).
    #[arg(long, env = "HPLSV_MAX_TRAINING_JOBS", default_value_t = JobLimits::default().max_running)]
    pub max_training_jobs: usize,
    /// Training job records kept; the oldest finished ones are pruned.
    #[arg(long, env = "HPLSV_MAX_KEPT_JOBS", default_value_t = JobLimits::default().max_kept_jobs)]
    pub max_kept_jobs: usize,
    /// Candidate models (all but the default, stored or training); POST /v1/train is a 409 beyond.
    #[arg(long, env = "HPLSV_MAX_CANDIDATES", default_value_t = JobLimits::default().max_candidates)]
    pub max_candidates: usize,
    /// Bytes the models directory may hold before POST /v1/train is refused (507).
    #[arg(long, env = "HPLSV_MODELS_DISK_BUDGET", default_value_t = JobLimits::default().disk_budget_bytes)]
    pub models_disk_budget: u64,
    /// How training jobs are scheduled: `idle` (Linux's SCHED_IDLE off the first core: plans
    /// never wait for training, and training waits for any other work on the machine) or
    /// `normal` (like any other thread: for a trainer that serves no plans).
    #[arg(long, env = "HPLSV_TRAINING_PRIORITY", default_value = "idle", value_parser = TrainingPriority::NAMES)]
    pub training_priority: String,
    /// Highest `steps` a training request may ask for.
    #[arg(long, env = "HPLSV_MAX_TRAIN_STEPS", default_value_t = TrainCaps::default().max_steps)]
    pub max_train_steps: usize,
    /// Bearer token that training, cancelling, promoting and deleting require. Without it, only
    /// clients on this machine (loopback) may do those; planning and reads are always open.
    #[arg(long, env = "HPLSV_ADMIN_TOKEN", hide_env_values = true)]
    pub admin_token: Option<String>,
    /// Connections open at once; more wait in the listen backlog.
    #[arg(long, env = "HPLSV_MAX_CONNECTIONS", default_value_t = ConnLimits::default().max_connections)]
    pub max_connections: usize,
    /// Connections one client address may hold (0: a quarter of --max-connections); raise it
    /// behind a reverse proxy, whose connections all come from one address.
    #[arg(long, env = "HPLSV_MAX_CONNECTIONS_PER_PEER", default_value_t = ConnLimits::default().max_connections_per_peer)]
    pub max_connections_per_peer: usize,
    /// A request's headers must arrive within this many ms.
    #[arg(long, env = "HPLSV_HEADER_TIMEOUT_MS", default_value_t = 10_000)]
    pub header_timeout_ms: u64,
    /// A connection with no request in flight closes after this many ms (HTTP/1 and HTTP/2).
    #[arg(long, env = "HPLSV_IDLE_TIMEOUT_MS", default_value_t = 10_000)]
    pub idle_timeout_ms: u64,
    /// A connection older than this many ms is asked to close once its requests finish.
    #[arg(long, env = "HPLSV_MAX_CONNECTION_AGE_MS", default_value_t = 600_000)]
    pub max_connection_age_ms: u64,
    /// A response write the client does not take within this many ms closes its connection.
    #[arg(long, env = "HPLSV_WRITE_TIMEOUT_MS", default_value_t = 10_000)]
    pub write_timeout_ms: u64,
    /// A request's body must arrive whole within this many ms (a slower upload is a 408).
    #[arg(long, env = "HPLSV_BODY_TIMEOUT_MS", default_value_t = 30_000)]
    pub body_timeout_ms: u64,
    /// Answer `/readyz` 200 while degraded (no ONNX Runtime or no default model: hplsv cannot
    /// run), for a deployment that serves astar, proxemic and the oracle alone. Without it a
    /// degraded server answers 503, so probes take it out of rotation.
    #[arg(long, env = "HPLSV_READY_WHEN_DEGRADED")]
    pub ready_when_degraded: bool,
    /// Close each connection after one request instead of keeping it alive.
    #[arg(long, env = "HPLSV_NO_KEEP_ALIVE")]
    pub no_keep_alive: bool,
    /// Directory of the map store (PUT /v1/maps); default: `maps` inside the models directory,
    /// so replicas sharing the models directory share the maps too.
    #[arg(long, env = "HPLSV_MAPS_DIR")]
    pub maps_dir: Option<PathBuf>,
    /// Directory of this server's training job records (default: `.jobs` in the models
    /// directory). Servers that share a models directory and all train need one each.
    #[arg(long, env = "HPLSV_JOBS_DIR")]
    pub jobs_dir: Option<PathBuf>,
    /// How often to re-read the models directory for models, deletions and default changes made
    /// by other servers sharing it, ms; 0: never (only this server's own changes are seen).
    #[arg(long, env = "HPLSV_MODELS_POLL_MS", default_value_t = 2000)]
    pub models_poll_ms: u64,
    /// Origins a browser may call the API from (CORS), comma-separated, or `*` for any.
    /// Default: none (no CORS headers; a preflight is a 405).
    #[arg(long, env = "HPLSV_CORS_ORIGIN", value_delimiter = ',')]
    pub cors_origin: Vec<String>,
    /// Log format on stderr: `text` (coloured only on a terminal) or `json` (one object a line).
    #[arg(long, env = "HPLSV_LOG_FORMAT", default_value = "text", value_parser = ["text", "json"])]
    pub log_format: String,
    /// Memory the social cost-map cache may hold, MiB.
    #[arg(long, env = "HPLSV_COST_CACHE_MIB", default_value_t = crate::planner::DEFAULT_CACHE_BYTES >> 20)]
    pub cost_cache_mib: usize,
    /// Memory the maps' inflated static layers and obstacle-aware heuristic fields may hold
    /// together, MiB: plans on a stored map share them; the least recently used are evicted
    /// beyond it.
    #[arg(long, env = "HPLSV_NAV_CACHE_MIB", default_value_t = crate::planner::DEFAULT_NAV_CACHE_BYTES >> 20)]
    pub nav_cache_mib: usize,
    #[command(flatten)]
    pub models: ModelArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Test hook (debug builds only, hidden): plans too large to run on the async runtime wait
    /// for their deadline instead of searching, so tests of timeouts do not depend on how fast
    /// a search is.
    #[cfg(debug_assertions)]
    #[arg(long, hide = true)]
    pub test_stall_searches: bool,
}

/// `hplsv serve`: builds the service and the app and serves until stopped.
pub(super) fn serve(a: ServeArgs) -> Result<(), String> {
    init_tracing("info,tower_http=info", a.log_format == "json");
    http::ops::cors(&a.cors_origin)?;
    let service = PlanService::new(Arc::new(registry(&a.models)), a.limits.limits())
        .with_cache_bytes(a.cost_cache_mib << 20)
        .with_nav_cache_bytes(a.nav_cache_mib << 20);
    #[cfg(debug_assertions)]
    let service = service.with_stalled_searches(a.test_stall_searches);
    let defaults = HttpConfig::default();
    let config = HttpConfig {
        max_body_bytes: a.max_body_bytes,
        request_timeout: Duration::from_millis(a.request_timeout_ms),
        max_concurrent_plans: a
            .max_concurrent_plans
            .unwrap_or(defaults.max_concurrent_plans),
        frontend_dir: Some(a.frontend_dir),
        jobs: JobLimits {
            max_running: a.max_training_jobs,
            max_kept_jobs: a.max_kept_jobs,
            max_candidates: a.max_candidates,
            disk_budget_bytes: a.models_disk_budget,
            priority: TrainingPriority::parse(&a.training_priority)
                .ok_or_else(|| format!("unknown --training-priority {}", a.training_priority))?,
        },
        train_caps: TrainCaps {
            max_steps: a.max_train_steps,
            ..TrainCaps::default()
        },
        admin_token: a.admin_token.clone(),
        connections: ConnLimits {
            max_connections: a.max_connections,
            max_connections_per_peer: a.max_connections_per_peer,
            header_timeout: Duration::from_millis(a.header_timeout_ms.max(1)),
            idle_timeout: Duration::from_millis(a.idle_timeout_ms.max(1)),
            max_age: Duration::from_millis(a.max_connection_age_ms.max(1)),
            write_timeout: Duration::from_millis(a.write_timeout_ms.max(1)),
            keep_alive: !a.no_keep_alive,
            body_min_rate: a.body_min_rate,
            body_read_timeout: Duration::from_millis(a.body_read_timeout_ms.max(1)),
            ..ConnLimits::default()
        },
        max_queued_plans: a.max_queued_plans,
        max_queued_plans_per_peer: a.max_queued_plans_per_peer.max(1),
        response_budget_bytes: a.response_budget_mib.max(1) << 20,
        body_timeout: Duration::from_millis(a.body_timeout_ms.max(1)),
        ready_when_degraded: a.ready_when_degraded,
        cors_origins: a.cors_origin.clone(),
        jobs_dir: a.jobs_dir.clone(),
        models_poll: (a.models_poll_ms > 0).then(|| Duration::from_millis(a.models_poll_ms)),
        maps_dir: Some(
            a.maps_dir
                .clone()
                .unwrap_or_else(|| service.registry().dir().join("maps")),
        ),
    };
    if let Some(dir) = &config.maps_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create the maps directory {}: {e}", dir.display()))?;
    }
    match &a.admin_token {
        Some(t) if t.trim().is_empty() => {
            return Err("--admin-token must not be empty".into());
        }
        Some(t) if t.len() < 16 => {
            tracing::warn!("the admin token is shorter than 16 characters; use a long random one")
        }
        Some(_) => tracing::info!("mutating routes require the admin bearer token"),
        None => tracing::warn!(
            "no --admin-token: training, cancelling, promoting and deleting models are allowed only from loopback clients (and from anything a reverse proxy on this machine forwards)"
        ),
    }
    let state = AppState::new(service, config);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    rt.block_on(http::serve(a.addr, state, a.log_format != "json"))
        .map_err(|e| format!("cannot serve on {}: {e}", a.addr))
}

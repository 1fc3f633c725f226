//! `GET /metrics`: Prometheus metrics of plans (by planner and outcome, latency, expansions, the
//! social cost's time, rows and cache hits, slot waits), HTTP requests by route, and gauges
//! (plans running, training jobs, models, maps) read at scrape time.

use axum::extract::{MatchedPath, Request, State};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use prometheus_client::registry::Registry;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use crate::learn::jobs::JobState;
use crate::planner::{PlanResponse, Reason};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(metrics))
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct PlanLabels {
    pub planner: String,
    pub outcome: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct PlannerLabel {
    pub planner: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct CacheLabel {
    pub result: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct HttpLabels {
    pub method: String,
    pub route: String,
    pub status: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RouteLabel {
    pub route: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct BuildLabels {
    pub version: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct StateLabel {
    pub state: String,
}

fn seconds() -> Histogram {
    // 0.1 ms to ~105 s: past the longest timeout a plan may ask for (30 s by default), so a
    // slow plan on a real map lands in a bucket rather than +Inf
    Histogram::new(exponential_buckets(1e-4, 2.0, 21))
}

fn expansions() -> Histogram {
    // 16 to ~8.4 M
    Histogram::new(exponential_buckets(16.0, 4.0, 10))
}

/// Every metric, registered once per server.
pub struct Metrics {
    registry: Registry,
    pub plans: Family<PlanLabels, Counter>,
    pub plan_seconds: Family<PlannerLabel, Histogram, fn() -> Histogram>,
    pub plan_expansions: Family<PlannerLabel, Histogram, fn() -> Histogram>,
    pub social_cost_seconds: Family<PlannerLabel, Histogram, fn() -> Histogram>,
    pub rows_evaluated: Counter,
    pub cost_cache: Family<CacheLabel, Counter>,
    pub slot_wait_seconds: Histogram,
    pub http_requests: Family<HttpLabels, Counter>,
    pub http_seconds: Family<RouteLabel, Histogram, fn() -> Histogram>,
    plans_running: Gauge,
    training_jobs: Family<StateLabel, Gauge>,
    models_available: Gauge,
    maps_stored: Gauge,
    /// Connection counts the accept loop keeps.
    pub connections: super::serve::ConnStats,
    /// The standard `process_*` metrics (unprefixed, as Prometheus's dashboards expect them).
    process: Registry,
    process_cpu: Gauge<f64, std::sync::atomic::AtomicU64>,
    process_rss: Gauge,
    process_fds: Gauge,
    process_threads: Gauge,
}

impl Default for Metrics {
    fn default() -> Self {
        Self::new()
    }
}

impl Metrics {
    pub fn new() -> Metrics {
        let mut registry = Registry::with_prefix("hplsv");
        let m = Metrics {
            plans: Family::default(),
            plan_seconds: Family::new_with_constructor(seconds),
            plan_expansions: Family::new_with_constructor(expansions),
            social_cost_seconds: Family::new_with_constructor(seconds),
            rows_evaluated: Counter::default(),
            cost_cache: Family::default(),
            slot_wait_seconds: seconds(),
            http_requests: Family::default(),
            http_seconds: Family::new_with_constructor(seconds),
            plans_running: Gauge::default(),
            training_jobs: Family::default(),
            models_available: Gauge::default(),
            maps_stored: Gauge::default(),
            connections: super::serve::ConnStats::default(),
            process: Registry::default(),
            process_cpu: Gauge::default(),
            process_rss: Gauge::default(),
            process_fds: Gauge::default(),
            process_threads: Gauge::default(),
            registry: Registry::default(),
        };
        registry.register(
            "plans",
            "Plans answered, by planner and outcome (found, unreachable, limit, invalid, unavailable: 503 incl. timeouts, error)",
            m.plans.clone(),
        );
        registry.register(
            "plan_duration_seconds",
            "Time to compute a plan (the response's timing_ms), by planner",
            m.plan_seconds.clone(),
        );
        registry.register(
            "plan_expansions",
            "States expanded per plan, by planner",
            m.plan_expansions.clone(),
        );
        registry.register(
            "social_cost_seconds",
            "Time per plan spent on the social cost (preparing tables, featurising, inference), by planner",
            m.social_cost_seconds.clone(),
        );
        registry.register(
            "rows_evaluated",
            "Cell × heading rows of learned social cost evaluated (features written and inferred)",
            m.rows_evaluated.clone(),
        );
        registry.register(
            "cost_cache",
            "Plans whose social cost tables all came from the cache (hit) or not (miss)",
            m.cost_cache.clone(),
        );
        registry.register(
            "plan_slot_wait_seconds",
            "Time a plan waited for a planning slot",
            m.slot_wait_seconds.clone(),
        );
        registry.register(
            "http_requests",
            "HTTP requests by method, route template and status",
            m.http_requests.clone(),
        );
        registry.register(
            "http_request_duration_seconds",
            "HTTP request latency by route template",
            m.http_seconds.clone(),
        );
        registry.register(
            "plans_running",
            "Plans computing now",
            m.plans_running.clone(),
        );
        registry.register(
            "training_jobs",
            "Training jobs kept, by state",
            m.training_jobs.clone(),
        );
        registry.register(
            "models_available",
            "Models that can run now",
            m.models_available.clone(),
        );
        registry.register(
            "maps_stored",
            "Maps in the map store",
            m.maps_stored.clone(),
        );
        registry.register(
            "http_connections_open",
            "HTTP connections open now",
            m.connections.open.clone(),
        );
        registry.register(
            "http_connections_accepted",
            "HTTP connections accepted",
            m.connections.accepted.clone(),
        );
        registry.register(
            "http_requests_in_flight",
            "HTTP requests in flight (until their response body is sent or dropped)",
            m.connections.in_flight.clone(),
        );
        registry.register(
            "http_connections_waiting",
            "HTTP connections accepted and waiting in the lobby for a socket of the cap (the peer holding the fewest connections admitted first)",
            m.connections.waiting.clone(),
        );
        registry.register(
            "http_connections_closed",
            "HTTP connections the server closed or refused, by reason (idle, evicted: gave way to a new one, refused: over the peer's share, aged, write-timeout, lobby-full, lobby-expired)",
            m.connections.closed.clone(),
        );
        let build: Family<BuildLabels, Gauge> = Family::default();
        build
            .get_or_create(&BuildLabels {
                version: env!("CARGO_PKG_VERSION").to_string(),
            })
            .set(1);
        registry.register(
            "build_info",
            "The running build: its version (always 1)",
            build,
        );
        let mut process = Registry::default();
        process.register(
            "process_cpu_seconds_total",
            "User and system CPU time of the process, seconds",
            m.process_cpu.clone(),
        );
        process.register(
            "process_resident_memory_bytes",
            "Resident memory of the process, bytes",
            m.process_rss.clone(),
        );
        process.register(
            "process_open_fds",
            "Open file descriptors of the process",
            m.process_fds.clone(),
        );
        process.register(
            "process_threads",
            "Threads of the process",
            m.process_threads.clone(),
        );
        let start: Gauge<f64, std::sync::atomic::AtomicU64> = Gauge::default();
        start.set(
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0.0, |d| d.as_secs_f64()),
        );
        process.register(
            "process_start_time_seconds",
            "When the server started, seconds since the Unix epoch",
            start,
        );
        Metrics {
            registry,
            process,
            ..m
        }
    }

    /// Reads the process figures (Linux's /proc; left at 0 elsewhere).
    fn read_process(&self) {
        if let Ok(stat) = std::fs::read_to_string("/proc/self/stat") {
            // the fields after the command's closing parenthesis: utime, stime are 12 and 13
            // of them (14th and 15th of the line), num_threads the 18th
            if let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) {
                let f: Vec<&str> = rest.split_whitespace().collect();
                let num = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
                // SAFETY: sysconf has no preconditions
                let tick = unsafe { libc::sysconf(libc::_SC_CLK_TCK) }.max(1) as f64;
                self.process_cpu.set((num(11) + num(12)) / tick);
                self.process_threads.set(num(17) as i64);
            }
        }
        if let Ok(statm) = std::fs::read_to_string("/proc/self/statm")
            && let Some(pages) = statm
                .split_whitespace()
                .nth(1)
                .and_then(|v| v.parse::<i64>().ok())
        {
            // SAFETY: sysconf has no preconditions
            let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1);
            self.process_rss.set(pages * page);
        }
        if let Ok(d) = std::fs::read_dir("/proc/self/fd") {
            self.process_fds.set(d.count() as i64);
        }
    }

    /// Counts one answered plan.
    pub fn plan_answered(&self, planner: &str, res: Result<&PlanResponse, &str>) {
        let outcome = match res {
            Ok(r) => match r.reason {
                Reason::Reached => "found",
                Reason::Unreachable => "unreachable",
                Reason::GoalOccupied => "goal_occupied",
                Reason::Limit => "limit",
            },
            Err(kind) => kind,
        };
        self.plans
            .get_or_create(&PlanLabels {
                planner: planner.to_string(),
                outcome: outcome.to_string(),
            })
            .inc();
        let Ok(r) = res else { return };
        let label = PlannerLabel {
            planner: planner.to_string(),
        };
        self.plan_seconds
            .get_or_create(&label)
            .observe(r.timing_ms / 1e3);
        self.plan_expansions
            .get_or_create(&label)
            .observe(r.expanded as f64);
        self.social_cost_seconds
            .get_or_create(&label)
            .observe(r.cost_map_ms / 1e3);
        self.rows_evaluated.inc_by(r.rows_evaluated);
        self.cost_cache
            .get_or_create(&CacheLabel {
                result: if r.cost_map_cached { "hit" } else { "miss" }.to_string(),
            })
            .inc();
    }
}

/// A method's label: the standard ones by name, any other `other`. HTTP allows any token as a
/// method, and each new one was a new series: 301,100 requests with random methods grew
/// /metrics from 52 KB to 25.6 MB (issue 25).
fn method_label(m: &axum::http::Method) -> &'static str {
    use axum::http::Method;
    match *m {
        Method::GET => "GET",
        Method::HEAD => "HEAD",
        Method::POST => "POST",
        Method::PUT => "PUT",
        Method::DELETE => "DELETE",
        Method::PATCH => "PATCH",
        Method::OPTIONS => "OPTIONS",
        Method::CONNECT => "CONNECT",
        Method::TRACE => "TRACE",
        _ => "other",
    }
}

/// Records every request by route template (bounded: unmatched paths share one label) and
/// method (bounded: [`method_label`]).
pub async fn track(State(st): State<AppState>, req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or("unmatched", |p| p.as_str())
        .to_string();
    let method = method_label(req.method()).to_string();
    let t0 = std::time::Instant::now();
    let res = next.run(req).await;
    st.metrics
        .http_requests
        .get_or_create(&HttpLabels {
            method,
            route: route.clone(),
            status: res.status().as_u16().to_string(),
        })
        .inc();
    st.metrics
        .http_seconds
        .get_or_create(&RouteLabel { route })
        .observe(t0.elapsed().as_secs_f64());
    res
}

/// Prometheus metrics.
///
/// The OpenMetrics text format (`application/openmetrics-text`), every name prefixed `hplsv_`.
#[utoipa::path(
    get,
    path = "/metrics",
    tag = "health",
    responses((status = 200, description = "Metrics in the OpenMetrics text format", body = String, content_type = "application/openmetrics-text",
        example = "# HELP hplsv_plans_running Plans computing now.\n# TYPE hplsv_plans_running gauge\nhplsv_plans_running 0\n# EOF\n"))
)]
async fn metrics(State(st): State<AppState>) -> Response {
    let m = &st.metrics;
    m.plans_running.set(st.planner.running().0 as i64);
    m.models_available.set(
        st.planner
            .registry()
            .list()
            .iter()
            .filter(|x| x.is_available())
            .count() as i64,
    );
    let jobs = st.jobs.list();
    for state in JobState::ALL {
        let n = jobs.iter().filter(|j| j.state == state).count();
        m.training_jobs
            .get_or_create(&StateLabel {
                state: state.name().to_string(),
            })
            .set(n as i64);
    }
    let store = st.maps.clone();
    let maps = tokio::task::spawn_blocking(move || store.count())
        .await
        .unwrap_or(0);
    m.maps_stored.set(maps as i64);
    m.read_process();
    let mut text = String::new();
    use prometheus_client::encoding::text::{encode_eof, encode_registry};
    if let Err(e) = encode_registry(&mut text, &m.registry)
        .and_then(|()| encode_registry(&mut text, &m.process))
        .and_then(|()| encode_eof(&mut text))
    {
        return super::ApiError::internal("cannot encode the metrics", e).into_response();
    }
    (
        [(
            header::CONTENT_TYPE,
            "application/openmetrics-text; version=1.0.0; charset=utf-8",
        )],
        text,
    )
        .into_response()
}

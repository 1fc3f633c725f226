//! Command-line interface: `hplsv serve`, `hplsv plan`, `hplsv openapi`. `main.rs` only parses
//! and calls `run`.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use clap::{Args, Parser, Subcommand};

use crate::http::serve::ConnLimits;
use crate::http::{self, AppState, HttpConfig};
use crate::learn::cli::TrainArgs;
use crate::learn::jobs::{JobLimits, TrainingPriority};
use crate::learn::train::TrainCaps;
use crate::model::ModelRegistry;
use crate::model::cli::{ModelArgs, registry};
use crate::planner::{Limits, PlanRequest, PlanService, PlannerKind};

#[derive(Debug, Parser)]
#[command(
    name = "hplsv",
    version,
    about = "Socially aware path planning with a learned social value (HPLSV)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP server.
    Serve(ServeArgs),
    /// Plan one scene file and print the plan as JSON (the same code path as POST /v1/plan).
    Plan(PlanArgs),
    /// Train a queue model (DQN) and write its ONNX file and card into the models directory.
    Train(TrainArgs),
    /// Evaluate astar, proxemic, oracle and hplsv on the seeded evaluation sets.
    Eval(EvalArgs),
    /// Train a smaller network on a trained model's Q_s (distillation) and write it as a candidate.
    Distill(crate::learn::cli::DistillArgs),
    /// List the installed models, pin the default, or delete a candidate.
    Models(crate::model::cli::ModelsArgs),
    /// Print the OpenAPI document (as committed in openapi/openapi.json).
    Openapi,
    /// Run the ROS 2 node `hplsv_planner`: Nav2's compute_path_to_pose action over DDS.
    Ros(RosArgs),
    /// Send one ComputePathToPose goal to a running node and print its result as JSON.
    RosGoal(RosGoalArgs),
}

/// One goal for `hplsv ros-goal`.
#[derive(Debug, Args)]
pub struct RosGoalArgs {
    /// The goal, `x,y` or `x,y,yaw` (metres, radians) in --frame.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    pub goal: (f64, f64, Option<f64>),
    /// The start, `x,y,yaw`; without it the node takes the robot's pose from TF.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    pub start: Option<(f64, f64, Option<f64>)>,
    /// The frame of --goal and --start.
    #[arg(long, default_value = "map")]
    pub frame: String,
    /// The goal's planner_id (empty: the node's default).
    #[arg(long, default_value = "")]
    pub planner_id: String,
    /// The action's name.
    #[arg(long, default_value = "compute_path_to_pose")]
    pub action: String,
    /// The request/reply mapping of the node's middleware: enhanced (Fast DDS) or cyclone.
    #[arg(long, default_value = "enhanced")]
    pub service_mapping: String,
    /// Seconds to wait for the server and the result.
    #[arg(long, default_value_t = 60.0)]
    pub timeout_s: f64,
    #[command(flatten)]
    pub net: RosNetArgs,
}

/// How a ROS 2 command joins the graph.
#[derive(Debug, Args)]
pub struct RosNetArgs {
    /// The DDS domain (ROS_DOMAIN_ID), 0–232.
    #[arg(long, env = "ROS_DOMAIN_ID", default_value_t = 0)]
    pub domain_id: u16,
    /// Discover and talk over loopback only (ROS_LOCALHOST_ONLY=1).
    #[arg(long, env = "ROS_LOCALHOST_ONLY", value_parser = parse_flag, default_value = "0", action = clap::ArgAction::Set)]
    pub localhost_only: bool,
    /// The node's namespace (for ros-goal: the one the action lives in).
    #[arg(long, env = "HPLSV_ROS_NAMESPACE", default_value = "/")]
    pub namespace: String,
}

impl RosNetArgs {
    fn options(&self) -> Result<crate::ros::node::RosOptions, String> {
        if self.domain_id > 232 {
            return Err(format!("--domain-id {} is above 232", self.domain_id));
        }
        Ok(crate::ros::node::RosOptions {
            domain_id: self.domain_id,
            localhost_only: self.localhost_only,
            namespace: self.namespace.clone(),
        })
    }
}

/// `x,y` or `x,y,yaw`.
fn parse_pose(s: &str) -> Result<(f64, f64, Option<f64>), String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("{t:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err("every value must be finite".into());
    }
    match v[..] {
        [x, y] => Ok((x, y, None)),
        [x, y, yaw] => Ok((x, y, Some(yaw))),
        _ => Err(format!("{s:?}: expected x,y or x,y,yaw")),
    }
}

/// The ROS 2 node's options; its parameters are in a Nav2-style YAML file.
#[derive(Debug, Args)]
pub struct RosArgs {
    /// Parameters file (`hplsv_planner: ros__parameters: …`, docs/ros.md). Default: every
    /// parameter at its default.
    #[arg(long, env = "HPLSV_ROS_PARAMS")]
    pub params_file: Option<PathBuf>,
    #[command(flatten)]
    pub net: RosNetArgs,
    /// Test hook (debug builds only): every plan that is not small waits for its cancel, so a
    /// test can cancel a goal while it plans on a machine of any speed.
    #[cfg(debug_assertions)]
    #[arg(long, hide = true)]
    pub test_stall_searches: bool,
    #[command(flatten)]
    pub models: ModelArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
}

/// ROS's boolean environment values: 1/0, true/false.
fn parse_flag(s: &str) -> Result<bool, String> {
    match s.to_ascii_lowercase().as_str() {
        "1" | "true" | "yes" | "on" => Ok(true),
        "0" | "false" | "no" | "off" | "" => Ok(false),
        _ => Err(format!("{s:?} is not 0/1 or true/false")),
    }
}

/// Limits on what one plan may ask for.
#[derive(Debug, Args)]
pub struct LimitArgs {
    /// Largest map a plan may use, in cells.
    #[arg(long, env = "HPLSV_MAX_CELLS", default_value_t = Limits::default().max_cells)]
    pub max_cells: usize,
    /// Most people a scene may hold.
    #[arg(long, env = "HPLSV_MAX_PEOPLE", default_value_t = Limits::default().max_people)]
    pub max_people: usize,
    /// Highest params.max_expansions a request may set.
    #[arg(long, env = "HPLSV_MAX_EXPANSIONS_LIMIT", default_value_t = Limits::default().max_expansions)]
    pub max_expansions_limit: u64,
    /// Highest params.timeout_ms a request may set.
    #[arg(long, env = "HPLSV_MAX_TIMEOUT_MS", default_value_t = Limits::default().max_timeout_ms)]
    pub max_timeout_ms: u64,
    /// Most cells a social cost table may cover (128 bytes each); a scene whose people and goal
    /// span more is a 413.
    #[arg(long, env = "HPLSV_MAX_SOCIAL_CELLS", default_value_t = Limits::default().max_social_cells)]
    pub max_social_cells: usize,
}

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            max_cells: self.max_cells,
            max_people: self.max_people,
            max_expansions: self.max_expansions_limit,
            max_timeout_ms: self.max_timeout_ms,
            max_social_cells: self.max_social_cells,
        }
    }
}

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

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scene file: a JSON plan request (map, start, goal, people and optionally planner, model,
    /// params). With --map it must not have a map of its own.
    pub scene: PathBuf,
    /// A ROS map_server map (YAML naming a PGM or PNG image) to plan on instead of the scene's.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Directory of stored maps, for a scene whose map is {"name": …} (as the server's --maps-dir).
    #[arg(long, env = "HPLSV_MAPS_DIR")]
    pub maps_dir: Option<PathBuf>,
    /// Also print the path as nav_msgs/Path (and with --cost-map the grid as an OccupancyGrid).
    #[arg(long)]
    pub nav_msgs: bool,
    /// Planner, overriding the file's: astar, proxemic, oracle or hplsv.
    #[arg(long, value_parser = parse_planner)]
    pub planner: Option<PlannerKind>,
    /// Model id for hplsv, overriding the file's.
    #[arg(long)]
    pub model: Option<String>,
    /// Social weight w, overriding the file's.
    #[arg(long)]
    pub w: Option<f64>,
    /// Include the per-cell cost map in the output.
    #[arg(long)]
    pub cost_map: bool,
    #[command(flatten)]
    pub models: ModelArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
}

#[derive(Debug, Args)]
pub struct EvalArgs {
    /// No progress on stderr (a bar on a terminal, a line every 10 s otherwise); the tables on
    /// stdout stay.
    #[arg(long, short)]
    pub quiet: bool,
    /// Model id for hplsv (default: the default model).
    #[arg(long)]
    pub model: Option<String>,
    /// Seed of the evaluation sets.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// Cases per set.
    #[arg(long, default_value_t = 100)]
    pub per_set: usize,
    /// Only this scenario's sets (default: every scenario's).
    #[arg(long)]
    pub scenario: Option<String>,
    /// Planners to run, comma-separated (default: all four).
    #[arg(long, value_delimiter = ',', value_parser = parse_planner)]
    pub planners: Vec<PlannerKind>,
    /// Override hplsv's w.
    #[arg(long)]
    pub w: Option<f64>,
    /// Override hplsv's k_thresh.
    #[arg(long)]
    pub k_thresh: Option<f64>,
    /// Also write the table as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also draw the paper's figures as PNG files into this directory.
    #[arg(long)]
    pub figures: Option<PathBuf>,
    /// Evaluate on people who move instead of the norm sets: a recorded pedestrian file
    /// (`frame id x y`, the ETH/UCY benchmark's format) or `crowd` (the social-force
    /// simulator). Each path is judged against everyone's real future; --per-set cases.
    #[arg(long)]
    pub people: Option<String>,
    /// With --people: the half of the recording cases come from, `dev` (the first, for
    /// tuning) or `test` (the second, for reporting).
    #[arg(long, default_value = "test")]
    pub split: String,
    /// With --people: robot speeds to judge at, m/s, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.8,1.2")]
    pub speeds: Vec<f64>,
    /// With --people: seconds between a recording's rows (10 frames), as the benchmark reads it.
    #[arg(long, default_value_t = crate::scenes::recorded::BENCHMARK_STEP_S)]
    pub step_s: f64,
    /// The held-out cluttered sets instead of the norm sets: queues and talking groups with at
    /// least three people standing about within 3 m who are not in them. Never tuned on.
    #[arg(long, conflicts_with = "people")]
    pub cluttered: bool,
    /// With --people: judge the planners in a closed loop, as a robot uses them: it replans every
    /// --replan-s from where it is with the people it then sees, follows each plan until the
    /// next, and is judged on what it drove (plain A* frozen, and every planner in space-time).
    #[arg(long)]
    pub closed_loop: bool,
    /// With --closed-loop: seconds between replans.
    #[arg(long, default_value_t = 0.5)]
    pub replan_s: f64,
    /// With --closed-loop: replan from scratch every time, without sending the plan being
    /// followed as `previous_path` (which the planner keeps unless a new path is cheaper by
    /// `params.switch_margin`).
    #[arg(long)]
    pub no_keep_previous: bool,
    /// With --closed-loop: an episode that has not arrived after this many seconds times out.
    #[arg(long, default_value_t = 60.0)]
    pub max_episode_s: f64,
    /// With --people: cut cases only from frames with at least this many people in view.
    #[arg(long, default_value_t = 3)]
    pub min_people: usize,
    /// With --people crowd: new groups per second entering the simulated square (default 0.35;
    /// about 2 fills it with 30–50 people).
    #[arg(long)]
    pub crowd_arrivals: Option<f64>,
    /// Plan params (JSON, as a request's `params`). With --people every plan starts from them,
    /// e.g. '{"time_step_s": 0.25, "walkers": {"personal": 0.7}}', the robot a point where they
    /// leave it unset, as in the norm sets; on the norm sets they are hplsv's (e.g.
    /// '{"c_floor": 0}'), with --w and --k-thresh on top.
    #[arg(long)]
    pub params: Option<String>,
    #[command(flatten)]
    pub models: ModelArgs,
}

/// `hplsv eval --people`: every planner, frozen and in space-time, and the clairvoyant bound
/// on cases cut from people who move.
fn eval_people(
    service: &PlanService,
    a: &EvalArgs,
    src: &str,
    planners: &[PlannerKind],
) -> Result<(), String> {
    use crate::learn::people;
    use crate::scenes::recorded::{CaseSpec, Recording, Split, cases};
    if !(a.step_s > 0.0 && a.step_s <= 10.0) {
        return Err(format!("--step-s {} must be in (0, 10]", a.step_s));
    }
    if a.speeds.is_empty() || a.speeds.iter().any(|&v| !(v > 0.0 && v <= 10.0)) {
        return Err("--speeds must be speeds in (0, 10] m/s".into());
    }
    let split = Split::parse(&a.split)?;
    if !(a.replan_s >= crate::learn::people::SAMPLE_S && a.replan_s <= 10.0) {
        return Err(format!("--replan-s {} must be in [0.1, 10]", a.replan_s));
    }
    if !(a.max_episode_s > a.replan_s && a.max_episode_s <= 600.0) {
        return Err(format!(
            "--max-episode-s {} must be above --replan-s and at most 600",
            a.max_episode_s
        ));
    }
    let params: crate::planner::PlanParams = match &a.params {
        Some(j) => serde_json::from_str(j).map_err(|e| format!("--params: {e}"))?,
        None => Default::default(),
    };
    service
        .check_params(&params)
        .map_err(|e| format!("--params: {e}"))?;
    let mut crowd = crate::scenes::crowd::Crowd::default();
    if let Some(r) = a.crowd_arrivals {
        if !(r > 0.0 && r <= 20.0) {
            return Err(format!("--crowd-arrivals {r} must be in (0, 20]"));
        }
        crowd.arrivals_per_s = r;
    }
    // a simulated crowd reacts to the robot: each path is judged against the crowd that saw it
    let (rec, futures) = if src == "crowd" {
        (
            crowd.simulate(a.seed),
            people::Futures::Reacting {
                crowd: &crowd,
                seed: a.seed,
            },
        )
    } else {
        (
            Recording::load(std::path::Path::new(src), a.step_s)?,
            people::Futures::Recorded,
        )
    };
    let spec = CaseSpec {
        cases: a.per_set,
        seed: a.seed,
        split,
        min_people: a.min_people,
        ..CaseSpec::default()
    };
    let cs = cases(&rec, &spec);
    if cs.is_empty() {
        return Err(format!("{src}: no cases could be cut"));
    }
    eprintln!(
        "{}: {} tracks, median speed {:.2} m/s at {} s per row; {} {} cases",
        rec.name,
        rec.tracks.len(),
        rec.median_speed(),
        rec.step_s,
        cs.len(),
        split.name()
    );
    let variants: Vec<people::Variant> = people::Variant::all()
        .into_iter()
        .filter(|v| planners.contains(&v.planner))
        .collect();
    let set = format!("{} {}", rec.name, split.name());
    let knobs = people::Knobs {
        model: a.model.clone(),
        params,
    };
    if a.closed_loop {
        return eval_closed_loop(a, &rec, futures, &set, &cs, &variants, &knobs, service);
    }
    let total = people::plans_needed(cs.len(), &variants, a.speeds.len());
    let mut progress = crate::progress::Progress::new(
        crate::progress::Mode::detect(a.quiet),
        format!("eval {set}"),
        total,
        "plans",
    );
    let rows = people::evaluate_with(
        service,
        &rec,
        futures,
        &set,
        &cs,
        &variants,
        &a.speeds,
        &knobs,
        &mut |done| progress.update(done, String::new),
    );
    progress.finish();
    print!("{}", people::markdown(&rows));
    if let Some(p) = &a.json {
        std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}

/// `hplsv eval --people … --closed-loop`: the table of `learn::closed_loop`.
#[allow(clippy::too_many_arguments)]
fn eval_closed_loop(
    a: &EvalArgs,
    rec: &crate::scenes::recorded::Recording,
    futures: crate::learn::people::Futures<'_>,
    set: &str,
    cs: &[crate::scenes::recorded::Case],
    variants: &[crate::learn::people::Variant],
    knobs: &crate::learn::people::Knobs,
    service: &PlanService,
) -> Result<(), String> {
    use crate::learn::closed_loop;
    // the robot's loop: plain A* frozen (the baseline every row's time is measured against)
    // and every planner in space-time; the clairvoyant bound knows futures no robot sees
    let variants: Vec<crate::learn::people::Variant> = variants
        .iter()
        .copied()
        .filter(|v| !v.clairvoyant && (v.time_aware || v.planner == PlannerKind::Astar))
        .collect();
    let spec = closed_loop::LoopSpec {
        replan_s: a.replan_s,
        max_s: a.max_episode_s,
        keep_previous: !a.no_keep_previous,
        ..Default::default()
    };
    let total = closed_loop::episodes_needed(cs.len(), &variants, a.speeds.len());
    let mut progress = crate::progress::Progress::new(
        crate::progress::Mode::detect(a.quiet),
        format!("eval {set}, closed loop"),
        total,
        "episodes",
    );
    let rows = closed_loop::evaluate(
        service,
        rec,
        futures,
        set,
        cs,
        &variants,
        &a.speeds,
        knobs,
        &spec,
        &mut |done| progress.update(done, String::new),
    );
    progress.finish();
    print!("{}", closed_loop::markdown(&rows));
    if let Some(p) = &a.json {
        std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}

fn parse_planner(s: &str) -> Result<PlannerKind, String> {
    s.parse()
}

/// Logs to stderr at `default` unless RUST_LOG says otherwise. ONNX Runtime's own messages (a
/// few hundred INFO lines per session) are kept to warnings either way.
fn init_tracing(default: &str, json: bool) {
    use std::io::IsTerminal;
    let filter = std::env::var("RUST_LOG")
        .ok()
        .and_then(|v| tracing_subscriber::EnvFilter::try_new(v).ok())
        .unwrap_or_else(|| tracing_subscriber::EnvFilter::new(format!("{default},ort=warn")));
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    let _ = if json {
        builder
            .json()
            .flatten_event(true)
            .with_current_span(true)
            .with_span_list(false)
            .try_init()
    } else {
        builder
            .with_ansi(std::io::stderr().is_terminal())
            .try_init()
    };
}

/// Runs a parsed command. Errors come back as one line for the caller to print.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Serve(a) => {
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
                    priority: TrainingPriority::parse(&a.training_priority).ok_or_else(|| {
                        format!("unknown --training-priority {}", a.training_priority)
                    })?,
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
                cors_origins: a.cors_origin.clone(),
                jobs_dir: a.jobs_dir.clone(),
                models_poll: (a.models_poll_ms > 0)
                    .then(|| Duration::from_millis(a.models_poll_ms)),
                maps_dir: Some(
                    a.maps_dir
                        .clone()
                        .unwrap_or_else(|| service.registry().dir().join("maps")),
                ),
            };
            if let Some(dir) = &config.maps_dir {
                std::fs::create_dir_all(dir).map_err(|e| {
                    format!("cannot create the maps directory {}: {e}", dir.display())
                })?;
            }
            match &a.admin_token {
                Some(t) if t.trim().is_empty() => {
                    return Err("--admin-token must not be empty".into());
                }
                Some(t) if t.len() < 16 => tracing::warn!(
                    "the admin token is shorter than 16 characters; use a long random one"
                ),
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
        Command::Plan(a) => {
            init_tracing("warn", false);
            if a.scene
                .extension()
                .is_some_and(|x| x == "yaml" || x == "yml")
            {
                return Err(format!(
                    "{} looks like a map_server map: plan on it with --map {} SCENE.json (a scene with start, goal and people)",
                    a.scene.display(),
                    a.scene.display()
                ));
            }
            let mut bytes = std::fs::read(&a.scene)
                .map_err(|e| format!("cannot read {}: {e}", a.scene.display()))?;
            let map = match &a.map {
                Some(path) => {
                    // a placeholder name keeps the scene's own parsing (and its errors) as is
                    let mut v: serde_json::Value = serde_json::from_slice(&bytes)
                        .map_err(|e| format!("{}: malformed JSON: {e}", a.scene.display()))?;
                    let obj = v
                        .as_object_mut()
                        .ok_or_else(|| format!("{}: must be a JSON object", a.scene.display()))?;
                    if obj.contains_key("map") {
                        return Err(format!(
                            "{}: has a map of its own; drop it or drop --map",
                            a.scene.display()
                        ));
                    }
                    obj.insert("map".into(), serde_json::json!({"name": "cli-map"}));
                    bytes = serde_json::to_vec(&v).expect("a JSON value serialises");
                    let cells = a.limits.max_cells as u64;
                    Some(
                        crate::mapio::load(path, cells)
                            .map_err(|e| format!("{}: {e}", path.display()))?,
                    )
                }
                None => None,
            };
            let mut req: PlanRequest = http::extract::parse_json(&bytes)
                .map_err(|e| format!("{}: {}", a.scene.display(), e.detail))?;
            if let Some(map) = map {
                req.scene.map = map;
                req.map_name = None;
            } else if let Some(name) = req.map_name.take() {
                let dir = a.maps_dir.as_ref().ok_or_else(|| {
                    format!(
                        "{}: the map is the stored map {name:?}: give --maps-dir (or --map FILE.yaml)",
                        a.scene.display()
                    )
                })?;
                let store = crate::maps::MapStore::open(dir, a.limits.max_cells as u64)
                    .map_err(|e| format!("{}: {e}", dir.display()))?;
                let (map, _) = store
                    .get(&name)
                    .map_err(|e| format!("{}: {e}", dir.display()))?;
                req.scene.map = (*map).clone();
            }
            if a.nav_msgs {
                req.output = crate::planner::OutputFormat::NavMsgs;
            }
            if let Some(p) = a.planner {
                req.planner = p;
            }
            if a.model.is_some() {
                req.model = a.model.clone();
            }
            if a.w.is_some() {
                req.params.w = a.w;
            }
            req.include_cost_map |= a.cost_map;
            // only hplsv needs models and ONNX Runtime; the other planners start instantly
            let models = if req.planner == PlannerKind::Hplsv {
                registry(&a.models)
            } else {
                ModelRegistry::empty(crate::model::Runtime::Unavailable(
                    "not loaded for this planner".into(),
                ))
            };
            let service = PlanService::new(Arc::new(models), a.limits.limits());
            let res = service.plan(&req).map_err(|e| {
                let api = http::ApiError::from(e);
                format!("{}: {}", a.scene.display(), api.detail)
            })?;
            println!(
                "{}",
                serde_json::to_string_pretty(&res).expect("a plan serialises")
            );
            Ok(())
        }
        Command::Train(a) => {
            init_tracing("warn", false);
            crate::learn::cli::train(a)
        }
        Command::Distill(a) => {
            init_tracing("warn", false);
            crate::learn::cli::distill(a)
        }
        Command::Eval(a) => {
            init_tracing("warn", false);
            let service = PlanService::new(Arc::new(registry(&a.models)), Limits::default());
            // on the norm sets --params are hplsv's (the sets fix the other planners' knobs),
            // with --w and --k-thresh on top
            let mut params: crate::planner::PlanParams = match &a.params {
                Some(j) => serde_json::from_str(j).map_err(|e| format!("--params: {e}"))?,
                None => Default::default(),
            };
            params.w = a.w.or(params.w);
            params.k_thresh = a.k_thresh.or(params.k_thresh);
            // every value checked once, up front: a plan with a bad one fails, and the sets
            // would report it as not found
            service
                .check_params(&params)
                .map_err(|e| format!("--params: {e}"))?;
            let mut planners = if a.planners.is_empty() {
                PlannerKind::all()
            } else {
                a.planners.clone()
            };
            if let Some(s) = &a.scenario
                && crate::scenario::by_name(s).is_none()
            {
                return Err(format!(
                    "unknown scenario {s:?} (there are {})",
                    crate::scenario::names().join(", ")
                ));
            }
            if service.registry().default_model().is_none() && a.model.is_none() {
                eprintln!("hplsv: no model installed; evaluating astar, proxemic and oracle only");
                planners.retain(|&p| !p.planner().learned());
            }
            if let Some(src) = &a.people {
                return eval_people(&service, &a, src, &planners);
            }
            if a.closed_loop {
                return Err(
                    "--closed-loop judges people who move: give --people FILE or --people crowd"
                        .into(),
                );
            }
            let sets = if a.cluttered {
                crate::scenes::cluttered_sets_of(a.seed, a.per_set, a.scenario.as_deref())
            } else {
                crate::learn::eval::sets_of(a.seed, a.per_set, a.scenario.as_deref())
            };
            let total: usize = sets.iter().map(|s| s.scenes.len()).sum::<usize>() * planners.len();
            let mut progress = crate::progress::Progress::new(
                crate::progress::Mode::detect(a.quiet),
                "eval",
                total as u64,
                "plans",
            );
            let rows = crate::learn::eval::evaluate_with(
                &service,
                &sets,
                &planners,
                a.model.as_deref(),
                &params,
                &mut |done| progress.update(done, String::new),
            );
            progress.finish();
            print!("{}", crate::learn::eval::markdown(&rows));
            let model = match &a.model {
                Some(id) => service.registry().get(id),
                None => service.registry().default_model(),
            };
            if let Some(m) = model.filter(|m| m.is_available()) {
                let provider =
                    crate::social::hplsv::Hplsv::for_model(&m, m.card.k_s, m.card.c_floor);
                let pricing = crate::learn::eval::entry_pricing(&provider, &sets)?;
                println!(
                    "\nhplsv ({}): how it prices the moves into the zone",
                    m.card.id
                );
                print!("{}", crate::learn::eval::pricing_markdown(&pricing));
            }
            if let Some(dir) = &a.figures {
                let names =
                    crate::learn::figures::write_figures(&service, a.model.as_deref(), dir)?;
                eprintln!("wrote {} into {}", names.join(", "), dir.display());
            }
            if let Some(p) = &a.json {
                std::fs::write(p, serde_json::to_vec_pretty(&rows).expect("rows serialise"))
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            }
            Ok(())
        }
        Command::Models(a) => {
            init_tracing("warn", false);
            crate::model::cli::run(a)
        }
        Command::Openapi => {
            print!("{}", http::openapi::document_json());
            Ok(())
        }
        Command::Ros(a) => ros(a),
        Command::RosGoal(a) => ros_goal(a),
    }
}

/// `hplsv ros`: reads the parameters, checks them on a small plan, and runs the node until
/// SIGINT or SIGTERM.
fn ros(a: RosArgs) -> Result<(), String> {
    // RustDDS logs every unmatched locator at warn; its errors are what an operator needs
    init_tracing("info,rustdds=error,ros2_client=error", false);
    let settings = match &a.params_file {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            crate::ros::params::parse(&text).map_err(|e| format!("{}: {e}", p.display()))?
        }
        None => crate::ros::params::Settings::default(),
    };
    let opts = a.net.options()?;
    let service = PlanService::new(Arc::new(registry(&a.models)), a.limits.limits());
    crate::ros::goal::check_settings(&settings, &service)?;
    #[cfg(debug_assertions)]
    let service = service.with_stalled_searches(a.test_stall_searches);
    let service = Arc::new(service);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    rt.block_on(crate::ros::node::run(service, settings, opts, shutdown()))
}

/// Resolves on SIGINT or SIGTERM.
async fn shutdown() {
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending().await,
        }
    };
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        _ = term => {}
    }
}

/// `hplsv ros-goal`: one goal to a running node; the result as JSON on stdout.
fn ros_goal(a: RosGoalArgs) -> Result<(), String> {
    use crate::ros::msgs::{Header, Point, Pose, PoseStamped, Quaternion};
    init_tracing("warn,rustdds=error,ros2_client=error", false);
    let mapping = match a.service_mapping.as_str() {
        "enhanced" => crate::ros::params::Mapping::Enhanced,
        "cyclone" => crate::ros::params::Mapping::Cyclone,
        m => return Err(format!("--service-mapping {m:?}: enhanced or cyclone")),
    };
    if !(a.timeout_s.is_finite() && a.timeout_s > 0.0) {
        return Err("--timeout-s must be positive".into());
    }
    let stamped = |(x, y, yaw): (f64, f64, Option<f64>)| PoseStamped {
        header: Header {
            frame_id: a.frame.clone(),
            ..Header::default()
        },
        pose: Pose {
            position: Point { x, y, z: 0.0 },
            // no yaw: the all-zero quaternion, which the node reads as "any heading"
            orientation: yaw.map_or(
                Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 0.0,
                },
                Quaternion::from_yaw,
            ),
        },
    };
    let args = crate::ros::client::GoalArgs {
        action: a.action.clone(),
        mapping,
        goal: stamped(a.goal),
        start: a.start.map(stamped),
        planner_id: a.planner_id.clone(),
        timeout: Duration::from_secs_f64(a.timeout_s),
    };
    let opts = a.net.options()?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    let v = rt.block_on(crate::ros::client::send(&opts, &args))?;
    println!("{v}");
    Ok(())
}

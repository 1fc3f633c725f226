//! Command-line interface: `hplsv serve`, `hplsv plan`, `hplsv openapi`. `main.rs` only parses
//! and calls `run`.
//!
//! One file per command family: `serve`, `plan`, `eval`, `ros` (and `ros-goal`); training,
//! distillation and models are `crate::learn::cli`'s and `crate::model::cli`'s.

mod eval;
mod plan;
mod ros;
mod serve;

pub use eval::EvalArgs;
pub use plan::PlanArgs;
pub use ros::{RosArgs, RosGoalArgs, RosNetArgs};
pub use serve::ServeArgs;

use clap::{Args, Parser, Subcommand};

use crate::http::{self};
use crate::learn::cli::TrainArgs;
use crate::planner::{Limits, PlannerKind};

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

pub(super) fn parse_planner(s: &str) -> Result<PlannerKind, String> {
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
        Command::Serve(a) => serve::serve(a),
        Command::Plan(a) => plan::plan(a),
        Command::Train(a) => {
            init_tracing("warn", false);
            crate::learn::cli::train(a)
        }
        Command::Distill(a) => {
            init_tracing("warn", false);
            crate::learn::cli::distill(a)
        }
        Command::Eval(a) => eval::eval(a),
        Command::Models(a) => {
            init_tracing("warn", false);
            crate::model::cli::run(a)
        }
        Command::Openapi => {
            print!("{}", http::openapi::document_json());
            Ok(())
        }
        Command::Ros(a) => ros::ros(a),
        Command::RosGoal(a) => ros::ros_goal(a),
    }
}

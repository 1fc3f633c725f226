//! `hplsv ros` and `hplsv ros-goal`: the ROS 2 node, and one ComputePathToPose goal sent to it.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use clap::Args;

use crate::model::cli::{ModelArgs, registry};
use crate::planner::PlanService;

use super::{LimitArgs, init_tracing, parse_flag};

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

/// `hplsv ros`: reads the parameters, checks them on a small plan, and runs the node until
/// SIGINT or SIGTERM.
pub(super) fn ros(a: RosArgs) -> Result<(), String> {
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
pub(super) fn ros_goal(a: RosGoalArgs) -> Result<(), String> {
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

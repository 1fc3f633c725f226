//! The node's parameters from a Nav2-style YAML file (`hplsv_planner: ros__parameters: …`):
//! the node's own (frames, topics, the default planner) and, under the same names and with
//! the same meanings and checks, every plan parameter of the HTTP API (`robot_radius`,
//! `inflation_radius`, `w`, `queue: {margin}`, …). An unknown name is an error.

use serde::Deserialize;
use serde_json::{Map, Value};

use crate::planner::{PlanParams, PlannerKind};

/// The node's name: the YAML's top-level key and the ROS node name.
pub const NODE_NAME: &str = "hplsv_planner";

/// Which request/reply mapping the action's services use on the wire: the ROS 2 middleware
/// the other side runs (Fast DDS's, the default of Humble and Jazzy, or Cyclone DDS's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mapping {
    /// rmw_fastrtps (and RTI Connext): the request id in the sample's inline QoS.
    Enhanced,
    /// rmw_cyclonedds: the request id in a header before the payload.
    Cyclone,
}

/// Everything the node is configured with.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The planner of a goal whose `planner_id` is empty.
    pub planner: PlannerKind,
    /// The hplsv model (default: each scenario's default model).
    pub model: Option<String>,
    /// The frame plans are made and published in (the map's).
    pub global_frame: String,
    /// The robot's frame: its origin in `global_frame` (by TF) is the start when a goal's
    /// `use_start` is false.
    pub robot_base_frame: String,
    pub map_topic: String,
    /// nav2_msgs/Costmap (e.g. `/global_costmap/costmap_raw`) to plan on as Nav2 costs, not
    /// inflated again, once one has arrived; empty: not subscribed (the node inflates `/map`).
    pub nav2_costmap_topic: String,
    /// people_msgs/People; empty: not subscribed.
    pub people_topic: String,
    /// geometry_msgs/PoseArray of standing people; empty: not subscribed.
    pub people_poses_topic: String,
    /// nav_msgs/Path of every plan.
    pub plan_topic: String,
    /// The plan's cost map as nav_msgs/OccupancyGrid (this name) and nav2_msgs/Costmap (this
    /// name + `_raw`), when `publish_costmap`.
    pub costmap_topic: String,
    pub publish_costmap: bool,
    /// The action's name.
    pub action_name: String,
    pub service_mapping: Mapping,
    /// Stamp with `/clock` (simulated time) instead of the wall clock.
    pub use_sim_time: bool,
    /// People heard longer ago than this (seconds) are forgotten.
    pub people_timeout_s: f64,
    /// Reach the goal in its orientation's heading (false: in any heading, the last pose
    /// still carrying the goal's orientation).
    pub use_goal_orientation: bool,
    /// Whether unknown cells (−1) of the map are traversable.
    pub allow_unknown: bool,
    /// The plan parameters, as the HTTP API's `params`.
    pub params: PlanParams,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            planner: PlannerKind::Hplsv,
            model: None,
            global_frame: "map".into(),
            robot_base_frame: "base_link".into(),
            map_topic: "/map".into(),
            nav2_costmap_topic: String::new(),
            people_topic: "/people".into(),
            people_poses_topic: String::new(),
            plan_topic: "plan".into(),
            costmap_topic: "social_costmap".into(),
            publish_costmap: true,
            action_name: "compute_path_to_pose".into(),
            service_mapping: Mapping::Enhanced,
            use_sim_time: false,
            people_timeout_s: 2.0,
            use_goal_orientation: true,
            allow_unknown: true,
            params: PlanParams::default(),
        }
    }
}

/// The node's own parameter names; every other name is a plan parameter.
const NODE_KEYS: [&str; 17] = [
    "planner",
    "model",
    "global_frame",
    "robot_base_frame",
    "map_topic",
    "nav2_costmap_topic",
    "people_topic",
    "people_poses_topic",
    "plan_topic",
    "costmap_topic",
    "publish_costmap",
    "action_name",
    "service_mapping",
    "use_sim_time",
    "people_timeout_s",
    "use_goal_orientation",
    "allow_unknown",
];

/// Reads a parameters file's text. Errors are one line naming the parameter.
pub fn parse(yaml: &str) -> Result<Settings, String> {
    let doc: Value =
        serde_saphyr::from_str(yaml).map_err(|e| format!("the parameters file: {e}"))?;
    let Value::Object(top) = doc else {
        return Err(format!(
            "the parameters file must map {NODE_NAME} to its parameters"
        ));
    };
    // `hplsv_planner` or `/hplsv_planner` (ROS accepts both); other nodes' sections are theirs
    let node = top
        .iter()
        .find(|(k, _)| k.trim_start_matches('/') == NODE_NAME)
        .map(|(_, v)| v)
        .ok_or_else(|| format!("the parameters file has no {NODE_NAME} section"))?;
    let params = match node {
        Value::Object(m) => match m.get("ros__parameters") {
            Some(Value::Object(p)) if m.len() == 1 => p.clone(),
            _ => {
                return Err(format!(
                    "{NODE_NAME} must hold exactly `ros__parameters`, a mapping"
                ));
            }
        },
        _ => return Err(format!("{NODE_NAME} must be a mapping")),
    };
    settings_of(params)
}

fn settings_of(mut p: Map<String, Value>) -> Result<Settings, String> {
    let mut s = Settings::default();
    let node: Map<String, Value> = NODE_KEYS
        .iter()
        .filter_map(|k| p.remove(*k).map(|v| (k.to_string(), v)))
        .collect();
    for (k, v) in &node {
        let bad = |want: &str| format!("ros__parameters.{k}: must be {want}");
        let text = || {
            v.as_str()
                .map(str::to_string)
                .ok_or_else(|| bad("a string"))
        };
        let flag = || v.as_bool().ok_or_else(|| bad("true or false"));
        match k.as_str() {
            "planner" => {
                let name = text()?;
                s.planner = PlannerKind::by_name(&name).ok_or_else(|| {
                    bad(&format!(
                        "one of {}",
                        crate::planner::planners::names().join(", ")
                    ))
                })?;
            }
            "model" => s.model = Some(text()?).filter(|m| !m.is_empty()),
            "global_frame" => s.global_frame = non_empty(text()?, k)?,
            "robot_base_frame" => s.robot_base_frame = non_empty(text()?, k)?,
            "map_topic" => s.map_topic = non_empty(text()?, k)?,
            "nav2_costmap_topic" => s.nav2_costmap_topic = text()?,
            "people_topic" => s.people_topic = text()?,
            "people_poses_topic" => s.people_poses_topic = text()?,
            "plan_topic" => s.plan_topic = non_empty(text()?, k)?,
            "costmap_topic" => s.costmap_topic = non_empty(text()?, k)?,
            "publish_costmap" => s.publish_costmap = flag()?,
            "action_name" => s.action_name = non_empty(text()?, k)?,
            "service_mapping" => {
                s.service_mapping = serde_json::from_value(v.clone())
                    .map_err(|_| bad("enhanced (Fast DDS) or cyclone (Cyclone DDS)"))?
            }
            "use_sim_time" => s.use_sim_time = flag()?,
            "people_timeout_s" => {
                s.people_timeout_s = v
                    .as_f64()
                    .filter(|t| t.is_finite() && *t > 0.0)
                    .ok_or_else(|| bad("a positive number of seconds"))?
            }
            "use_goal_orientation" => s.use_goal_orientation = flag()?,
            "allow_unknown" => s.allow_unknown = flag()?,
            _ => unreachable!("NODE_KEYS lists every key matched here"),
        }
    }
    // the rest are the HTTP API's plan parameters, read (and refused) by the same code
    s.params =
        serde_json::from_value(Value::Object(p)).map_err(|e| format!("ros__parameters: {e}"))?;
    Ok(s)
}

fn non_empty(v: String, k: &str) -> Result<String, String> {
    if v.is_empty() {
        Err(format!("ros__parameters.{k}: must not be empty"))
    } else {
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_and_plan_parameters_are_read_and_unknown_ones_refused() {
        let s = parse(
            "hplsv_planner:\n  ros__parameters:\n    planner: oracle\n    robot_base_frame: base_footprint\n    service_mapping: cyclone\n    robot_radius: 0.3\n    queue:\n      margin: 0.5\n",
        )
        .unwrap();
        assert_eq!(s.planner, PlannerKind::Oracle);
        assert_eq!(s.robot_base_frame, "base_footprint");
        assert_eq!(s.service_mapping, Mapping::Cyclone);
        assert_eq!(s.params.robot_radius, Some(0.3));
        assert_eq!(s.global_frame, "map");
        let e = parse("hplsv_planner:\n  ros__parameters:\n    planner: navfn\n").unwrap_err();
        assert!(e.contains("ros__parameters.planner"), "{e}");
        let e = parse("other_node:\n  ros__parameters: {}\n").unwrap_err();
        assert!(e.contains("no hplsv_planner section"), "{e}");
        // the example file in the repository parses (`goal`'s tests check it passes the planner)
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/ros/hplsv_planner.yaml"
        ))
        .unwrap();
        assert_eq!(parse(&text).unwrap().params.robot_radius, Some(0.22));
        // other nodes' sections beside ours are theirs
        assert!(parse("controller_server:\n  ros__parameters: {x: 1}\n/hplsv_planner:\n  ros__parameters: {}\n").is_ok());
    }
}

//! A ComputePathToPose action client (`hplsv ros-goal`), as `ros2 action send_goal` is: it
//! waits for the action server, sends one goal and prints its result as JSON. It is the node's
//! own end-to-end check and a tool for a robot's bring-up without a ROS install.

use ros2_client::action::ActionClientQosPolicies;
use ros2_client::qos::{Durability, History, QosProfile};
use ros2_client::{Name, NodeName, NodeOptions, ServiceMapping};
use serde_json::{Value, json};

use super::msgs::{self, *};
use super::node::RosOptions;
use super::params::Mapping;

/// One goal to send.
#[derive(Debug, Clone)]
pub struct GoalArgs {
    pub action: String,
    pub mapping: Mapping,
    pub goal: PoseStamped,
    pub start: Option<PoseStamped>,
    pub planner_id: String,
    pub timeout: std::time::Duration,
}

/// Sends the goal and returns its result: status, error code and message, planning time and
/// the path's poses (x, y, yaw, stamp).
pub async fn send(opts: &RosOptions, args: &GoalArgs) -> Result<Value, String> {
    let context = super::node::join(opts)?;
    let mut node = context
        .new_node(
            NodeName::new(&opts.namespace, "hplsv_goal")
                .map_err(|e| format!("bad namespace: {e:?}"))?,
            NodeOptions::new(),
        )
        .map_err(|e| format!("cannot create the node: {e:?}"))?;
    let spinner = node
        .spinner()
        .map_err(|e| format!("cannot spin the node: {e:?}"))?;
    tokio::spawn(spinner.spin());
    let service = QosProfile::publisher_default()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 });
    let qos = ActionClientQosPolicies {
        goal_service: service.clone(),
        result_service: service.clone(),
        cancel_service: service.clone(),
        feedback_subscription: service.clone(),
        status_subscription: service.clone().durability(Durability::TransientLocal),
    };
    let full = if args.action.starts_with('/') {
        args.action.clone()
    } else {
        format!("{}/{}", opts.namespace.trim_end_matches('/'), args.action)
    };
    let name = Name::parse(&full).map_err(|e| format!("{full:?} is not a ROS name: {e:?}"))?;
    let mapping = match args.mapping {
        Mapping::Enhanced => ServiceMapping::Enhanced,
        Mapping::Cyclone => ServiceMapping::Cyclone,
    };
    let client = node
        .create_action_client::<ComputePathToPoseGoal, ComputePathToPoseResult, ComputePathToPoseFeedback>(
            mapping,
            &name,
            &msgs::compute_path_to_pose(),
            qos,
        )
        .map_err(|e| format!("cannot create the action client: {e:?}"))?;
    let goal = ComputePathToPoseGoal {
        goal: args.goal.clone(),
        start: args.start.clone().unwrap_or_default(),
        planner_id: args.planner_id.clone(),
        use_start: args.start.is_some(),
    };
    let run = async {
        client.goal_client().wait_for_service(&node).await;
        client.result_client().wait_for_service(&node).await;
        let (id, accepted) = client
            .async_send_goal(goal)
            .await
            .map_err(|e| format!("the goal could not be sent: {e:?}"))?;
        if !accepted.accepted {
            return Ok(json!({"accepted": false}));
        }
        let (status, r) = client
            .async_request_result(id)
            .await
            .map_err(|e| format!("the result could not be had: {e:?}"))?;
        let poses: Vec<Value> = r
            .path
            .poses
            .iter()
            .map(|p| {
                json!({
                    "x": p.pose.position.x,
                    "y": p.pose.position.y,
                    "yaw": p.pose.orientation.yaw(),
                    "stamp": p.header.stamp.seconds(),
                })
            })
            .collect();
        Ok::<Value, String>(json!({
            "accepted": true,
            "status": format!("{status:?}").to_lowercase(),
            "error_code": r.error_code,
            "error_msg": r.error_msg,
            "planning_time_s": r.planning_time.as_secs_f64(),
            "frame_id": r.path.header.frame_id,
            "poses": poses,
        }))
    };
    tokio::time::timeout(args.timeout, run)
        .await
        .map_err(|_| format!("no result within {:?}", args.timeout))?
}

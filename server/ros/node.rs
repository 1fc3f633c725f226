//! The ROS 2 node `hplsv_planner`: a drop-in for Nav2's planner server. It answers the
//! `compute_path_to_pose` action (nav2_msgs/action/ComputePathToPose) with the planning core
//! in-process, keeps the map from `/map` (transient-local, as map_server publishes it), the
//! people from people_msgs/People or a PoseArray, the robot's pose from TF, and publishes each
//! plan (`plan`, poses stamped with their arrival times), its cost map (`social_costmap`,
//! `social_costmap_raw`) and `/diagnostics`. Built on ros2-client (RustDDS): no ROS install.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use futures_util::StreamExt;
use ros2_client::action::ActionServerQosPolicies;
use ros2_client::qos::{Durability, History, QosProfile, Reliability, WhenFull};
use ros2_client::{AsyncActionServer, Context, Name, Node, NodeName, NodeOptions, ServiceMapping};

use super::action::*;
use super::goal::{self};
use super::msgs::{self, *};
use super::params::{Mapping, NODE_NAME, Settings};
use crate::planner::PlanService;

/// How the node joins the ROS graph.
#[derive(Debug, Clone)]
pub struct RosOptions {
    /// ROS_DOMAIN_ID.
    pub domain_id: u16,
    /// Discover and talk only over loopback (ROS_LOCALHOST_ONLY).
    pub localhost_only: bool,
    /// The node's namespace ("/" by default).
    pub namespace: String,
}

fn reliable(depth: usize, durability: Durability) -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Wait(std::time::Duration::from_millis(100)),
        })
        .durability(durability)
        .history(History::KeepLast { depth })
}

fn best_effort(depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// A topic or action name resolved against the node's namespace, as rcl does (a relative
/// name lives in the namespace; ros2-client would write the root namespace's as `rt//name`).
fn name(ns: &str, s: &str) -> Result<Name, String> {
    let full = if s.starts_with('/') {
        s.to_string()
    } else {
        format!("{}/{s}", ns.trim_end_matches('/'))
    };
    Name::parse(&full).map_err(|e| format!("{full:?} is not a ROS name: {e:?}"))
}

/// A ROS context on `opts`' domain (loopback only with `localhost_only`).
pub fn join(opts: &RosOptions) -> Result<Context, String> {
    let mut dp = ros2_client::dds::rustdds::DomainParticipantBuilder::new(opts.domain_id);
    if opts.localhost_only {
        dp = dp.with_only_networks([std::net::IpAddr::from([127, 0, 0, 1])]);
    }
    let participant = dp
        .build()
        .map_err(|e| format!("cannot join DDS domain {}: {e:?}", opts.domain_id))?;
    Context::from_domain_participant(participant)
        .map_err(|e| format!("cannot create the ROS context: {e:?}"))
}

/// Runs the node until `stop` resolves.
pub async fn run(
    service: Arc<PlanService>,
    settings: Settings,
    opts: RosOptions,
    stop: impl std::future::Future<Output = ()>,
) -> Result<(), String> {
    let context = join(&opts)?;
    let node_name = NodeName::new(&opts.namespace, NODE_NAME)
        .map_err(|e| format!("bad namespace {:?}: {e:?}", opts.namespace))?;
    let mut node = context
        .new_node(node_name, NodeOptions::new().enable_rosout(true))
        .map_err(|e| format!("cannot create the node: {e:?}"))?;
    let spinner = node
        .spinner()
        .map_err(|e| format!("cannot spin the node: {e:?}"))?;
    tokio::spawn(spinner.spin());

    let world = Arc::new(Mutex::new(World::default()));
    let ns = opts.namespace.clone();
    let topic = |node: &mut Node, n: &str, pkg: &str, ty: &str, qos: &QosProfile| {
        node.create_topic(&name(&ns, n)?, msgs::type_name(pkg, ty), qos)
            .map_err(|e| format!("cannot create topic {n}: {e:?}"))
    };
    macro_rules! subscribe {
        ($ty:ty, $topic:expr, $qos:expr, |$w:ident, $m:ident| $body:block) => {{
            let qos: QosProfile = $qos;
            let t = $topic?;
            let sub = node
                .create_subscription::<$ty>(&t, Some(qos))
                .map_err(|e| format!("cannot subscribe: {e:?}"))?;
            let world = world.clone();
            tokio::spawn(async move {
                let mut s = Box::pin(sub.async_stream());
                while let Some(r) = s.next().await {
                    match r {
                        Ok(($m, _)) => {
                            let mut $w = world.lock().unwrap();
                            $body
                        }
                        Err(e) => tracing::warn!("ros: a message could not be read: {e:?}"),
                    }
                }
            });
        }};
    }

    let map_qos = reliable(1, Durability::TransientLocal);
    let frame = settings.global_frame.clone();
    subscribe!(
        OccupancyGrid,
        topic(
            &mut node,
            &settings.map_topic,
            "nav_msgs",
            "OccupancyGrid",
            &map_qos
        ),
        map_qos.clone(),
        |w, m| {
            match goal::map_of(&m) {
                Ok(spec) => {
                    tracing::info!(
                        "ros: map {}×{} at {} m from {}",
                        spec.width,
                        spec.height,
                        spec.resolution,
                        m.header.frame_id
                    );
                    // plans are made and published in global_frame: a map in another frame
                    // is planned on as it is, and said so
                    if m.header.frame_id.trim_start_matches('/') != frame.trim_start_matches('/') {
                        tracing::warn!(
                            "ros: the map is in frame {:?}, the node plans in {:?} (global_frame)",
                            m.header.frame_id,
                            frame
                        );
                    }
                    w.map = Some(Arc::new(spec));
                    w.maps += 1;
                    w.map_error = None;
                }
                Err(e) => {
                    tracing::warn!("ros: map refused: {e}");
                    w.map_error = Some(e);
                }
            }
        }
    );
    if !settings.nav2_costmap_topic.is_empty() {
        // Nav2's Costmap2DPublisher: costmap_raw reliable, transient-local, depth 1
        let q = reliable(1, Durability::TransientLocal);
        subscribe!(
            Costmap,
            topic(
                &mut node,
                &settings.nav2_costmap_topic,
                "nav2_msgs",
                "Costmap",
                &q
            ),
            q.clone(),
            |w, m| {
                match goal::costmap_of(&m) {
                    Ok((spec, costs)) => {
                        w.costmap = Some((Arc::new(spec), costs));
                        w.costmaps += 1;
                        w.map_error = None;
                    }
                    Err(e) => {
                        tracing::warn!("ros: costmap refused: {e}");
                        w.map_error = Some(e);
                    }
                }
            }
        );
    }
    if !settings.people_topic.is_empty() {
        let q = best_effort(5);
        subscribe!(
            People,
            topic(
                &mut node,
                &settings.people_topic,
                "people_msgs",
                "People",
                &q
            ),
            q.clone(),
            |w, m| {
                w.people = goal::people_of(&m);
                w.people_at = Some(Instant::now());
            }
        );
    }
    if !settings.people_poses_topic.is_empty() {
        let q = best_effort(5);
        subscribe!(
            PoseArray,
            topic(
                &mut node,
                &settings.people_poses_topic,
                "geometry_msgs",
                "PoseArray",
                &q
            ),
            q.clone(),
            |w, m| {
                w.poses = goal::people_of_poses(&m);
                w.poses_at = Some(Instant::now());
            }
        );
    }
    // tf2_ros's listener QoS: /tf reliable, depth 100; /tf_static reliable, transient-local
    let tf_qos = reliable(100, Durability::Volatile);
    subscribe!(
        TfMessage,
        topic(&mut node, "/tf", "tf2_msgs", "TFMessage", &tf_qos),
        tf_qos.clone(),
        |w, m| {
            w.tf.add(&m);
        }
    );
    let static_qos = reliable(100, Durability::TransientLocal);
    subscribe!(
        TfMessage,
        topic(
            &mut node,
            "/tf_static",
            "tf2_msgs",
            "TFMessage",
            &static_qos
        ),
        static_qos.clone(),
        |w, m| {
            w.tf.add(&m);
        }
    );
    if settings.use_sim_time {
        let q = best_effort(1);
        subscribe!(
            Clock,
            topic(&mut node, "/clock", "rosgraph_msgs", "Clock", &q),
            q.clone(),
            |w, m| {
                w.clock = Some(m.clock);
            }
        );
    }

    let pub_qos = QosProfile::publisher_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Wait(std::time::Duration::from_millis(100)),
        })
        .history(History::KeepLast { depth: 1 });
    let latched = pub_qos.clone().durability(Durability::TransientLocal);
    let t = topic(
        &mut node,
        &settings.plan_topic,
        "nav_msgs",
        "Path",
        &pub_qos,
    )?;
    let plan_pub = node
        .create_publisher::<msgs::Path>(&t, Some(pub_qos.clone()))
        .map_err(|e| format!("cannot publish the plan: {e:?}"))?;
    let t = topic(
        &mut node,
        &settings.costmap_topic,
        "nav_msgs",
        "OccupancyGrid",
        &latched,
    )?;
    let grid_pub = node
        .create_publisher::<OccupancyGrid>(&t, Some(latched.clone()))
        .map_err(|e| format!("cannot publish the cost map: {e:?}"))?;
    let raw = format!("{}_raw", settings.costmap_topic);
    let t = topic(&mut node, &raw, "nav2_msgs", "Costmap", &latched)?;
    let costmap_pub = node
        .create_publisher::<Costmap>(&t, Some(latched.clone()))
        .map_err(|e| format!("cannot publish the cost map: {e:?}"))?;
    let t = topic(
        &mut node,
        "/diagnostics",
        "diagnostic_msgs",
        "DiagnosticArray",
        &pub_qos,
    )?;
    let diag_pub = node
        .create_publisher::<DiagnosticArray>(&t, Some(pub_qos.clone()))
        .map_err(|e| format!("cannot publish diagnostics: {e:?}"))?;

    // ROS 2's action QoS: services and feedback volatile, status transient-local
    let service_qos = QosProfile::publisher_default()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 });
    let action_qos = ActionServerQosPolicies {
        goal_service: service_qos.clone(),
        result_service: service_qos.clone(),
        cancel_service: service_qos.clone(),
        feedback_publisher: service_qos.clone().history(History::KeepLast { depth: 1 }),
        status_publisher: QosProfile::publisher_default()
            .durability(Durability::TransientLocal)
            .history(History::KeepLast { depth: 1 }),
    };
    let mapping = match settings.service_mapping {
        Mapping::Enhanced => ServiceMapping::Enhanced,
        Mapping::Cyclone => ServiceMapping::Cyclone,
    };
    let server = AsyncActionServer::new(
        node.create_action_server::<ComputePathToPoseGoal, ComputePathToPoseResult, ComputePathToPoseFeedback>(
            mapping,
            &name(&opts.namespace, &settings.action_name)?,
            &msgs::compute_path_to_pose(),
            action_qos,
        )
        .map_err(|e| format!("cannot serve the action: {e:?}"))?,
    );
    tracing::info!(
        "ros: {} serving {} (domain {}, {:?} mapping)",
        NODE_NAME,
        settings.action_name,
        opts.domain_id,
        settings.service_mapping
    );
    println!("hplsv_planner ready");

    let out = Arc::new(Outputs {
        plan: plan_pub,
        grid: grid_pub,
        costmap: costmap_pub,
        diagnostics: diag_pub,
    });
    let tally = Arc::new(Mutex::new(Tally::default()));
    // /diagnostics at 1 Hz, as diagnostic_updater publishes, and after every goal
    {
        let (out, world, tally, settings) =
            (out.clone(), world.clone(), tally.clone(), settings.clone());
        tokio::spawn(async move {
            let mut tick = tokio::time::interval(std::time::Duration::from_secs(1));
            loop {
                tick.tick().await;
                out.diagnose(&world, &tally.lock().unwrap(), &settings);
            }
        });
    }
    let goals = serve_goals(&server, &service, &settings, &world, &out, &tally);
    tokio::select! {
        r = goals => r,
        _ = stop => Ok(()),
    }
}

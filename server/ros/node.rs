//! The ROS 2 node `hplsv_planner`: a drop-in for Nav2's planner server. It answers the
//! `compute_path_to_pose` action (nav2_msgs/action/ComputePathToPose) with the planning core
//! in-process, keeps the map from `/map` (transient-local, as map_server publishes it), the
//! people from people_msgs/People or a PoseArray, the robot's pose from TF, and publishes each
//! plan (`plan`, poses stamped with their arrival times), its cost map (`social_costmap`,
//! `social_costmap_raw`) and `/diagnostics`. Built on ros2-client (RustDDS): no ROS install.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use futures_util::StreamExt;
use ros2_client::action::{ActionServerQosPolicies, GoalEndStatus};
use ros2_client::qos::{Durability, History, QosProfile, Reliability, WhenFull};
use ros2_client::{AsyncActionServer, Context, Name, Node, NodeName, NodeOptions, ServiceMapping};

use super::goal::{self, GoalInput, Refusal};
use super::msgs::{self, *};
use super::params::{Mapping, NODE_NAME, Settings};
use super::tf::TfTree;
use crate::cancel::Cancel;
use crate::planner::PlanService;
use crate::planner::codes::nav2;
use crate::scene::{MapSpec, Person};

/// How long a finished goal's result waits for the client's get_result request (clients ask
/// right after the goal is accepted, so it is normally already there).
const RESULT_WAIT: std::time::Duration = std::time::Duration::from_secs(10);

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

/// What the node has heard.
#[derive(Default)]
struct World {
    map: Option<Arc<MapSpec>>,
    /// Nav2's costmap (its map and costs), planned on in place of `map` once it has arrived.
    costmap: Option<(Arc<MapSpec>, Arc<[u8]>)>,
    costmaps: u64,
    /// Maps taken in from `/map`, and the last one refused and why.
    maps: u64,
    map_error: Option<String>,
    people: Vec<Person>,
    people_at: Option<Instant>,
    poses: Vec<Person>,
    poses_at: Option<Instant>,
    tf: TfTree,
    clock: Option<Time>,
}

/// Counters for `/diagnostics`.
#[derive(Default)]
struct Tally {
    goals: u64,
    succeeded: u64,
    failed: u64,
    cancelled: u64,
    last_planning_ms: f64,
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

struct Outputs {
    plan: ros2_client::Publisher<msgs::Path>,
    grid: ros2_client::Publisher<OccupancyGrid>,
    costmap: ros2_client::Publisher<Costmap>,
    diagnostics: ros2_client::Publisher<DiagnosticArray>,
}

impl Outputs {
    fn diagnose(&self, world: &Mutex<World>, t: &Tally, s: &Settings) {
        let w = world.lock().unwrap();
        let have = w.map.is_some() || w.costmap.is_some();
        let (level, message) = match (have, &w.map_error) {
            (_, Some(e)) => (2, format!("the last map was refused: {e}")),
            (false, None) => (1, format!("no map yet on {}", s.map_topic)),
            (true, None) => (0, "planning".to_string()),
        };
        let kv = |k: &str, v: String| KeyValue {
            key: k.into(),
            value: v,
        };
        let mut values = vec![
            kv("goals", t.goals.to_string()),
            kv("succeeded", t.succeeded.to_string()),
            kv("failed", t.failed.to_string()),
            kv("cancelled", t.cancelled.to_string()),
            kv("last_planning_ms", format!("{:.3}", t.last_planning_ms)),
            kv("maps_received", w.maps.to_string()),
            kv("costmaps_received", w.costmaps.to_string()),
            kv("people", (w.people.len() + w.poses.len()).to_string()),
        ];
        if s.use_sim_time {
            values.push(kv(
                "sim_time",
                w.clock
                    .map_or("none".into(), |c| format!("{:.3}", c.seconds())),
            ));
        }
        if let Some(m) = &w.map {
            values.push(kv(
                "map",
                format!("{}x{} at {} m", m.width, m.height, m.resolution),
            ));
        }
        let msg = DiagnosticArray {
            header: Header {
                stamp: now(&w, s),
                frame_id: String::new(),
            },
            status: vec![DiagnosticStatus {
                level,
                name: format!("{NODE_NAME}: planner"),
                message,
                hardware_id: String::new(),
                values,
            }],
        };
        drop(w);
        if let Err(e) = self.diagnostics.publish(msg) {
            tracing::warn!("ros: diagnostics not published: {e:?}");
        }
    }
}

/// The node's clock: `/clock` with use_sim_time, else the wall clock.
fn now(w: &World, s: &Settings) -> Time {
    if s.use_sim_time {
        w.clock.unwrap_or_default()
    } else {
        Time::now()
    }
}

/// `pose` (in `frame`) in the global frame.
fn in_global(w: &World, s: &Settings, frame: &str, pose: Pose) -> Result<Pose, Refusal> {
    let frame = frame.trim_start_matches('/');
    if frame.is_empty() || frame == s.global_frame.trim_start_matches('/') {
        return Ok(pose);
    }
    let (t, _) =
        w.tf.lookup(&s.global_frame, frame)
            .map_err(|e| Refusal::new(nav2::TF_ERROR, e.to_string()))?;
    let p = super::tf::compose(
        &t,
        &Transform {
            translation: pose.position,
            rotation: pose.orientation,
        },
    );
    Ok(Pose {
        position: p.translation,
        orientation: p.rotation,
    })
}

/// A goal ready to plan: the request, and its start and goal in the global frame.
struct Prepared {
    req: crate::planner::PlanRequest,
    start: Pose,
    goal: PoseStamped,
}

/// What a goal plans, or why it cannot be planned.
fn prepare(
    g: &ComputePathToPoseGoal,
    s: &Settings,
    world: &Mutex<World>,
) -> Result<Prepared, Refusal> {
    let planner = goal::planner_of(&g.planner_id, s)?;
    let w = world.lock().unwrap();
    let (map, nav2_costs) = match (&w.costmap, &w.map) {
        (Some((m, c)), _) => (m.clone(), Some(c.clone())),
        (None, Some(m)) => (m.clone(), None),
        (None, None) => {
            return Err(Refusal::new(
                nav2::UNKNOWN,
                format!("no map has been received on {}", s.map_topic),
            ));
        }
    };
    let goal_pose = in_global(&w, s, &g.goal.header.frame_id, g.goal.pose)?;
    let start = if g.use_start {
        in_global(&w, s, &g.start.header.frame_id, g.start.pose)?
    } else {
        let (t, _) =
            w.tf.lookup(&s.global_frame, &s.robot_base_frame)
                .map_err(|e| Refusal::new(nav2::TF_ERROR, e.to_string()))?;
        Pose {
            position: t.translation,
            orientation: t.rotation,
        }
    };
    let fresh =
        |at: Option<Instant>| at.is_some_and(|t| t.elapsed().as_secs_f64() <= s.people_timeout_s);
    let mut people = Vec::new();
    if fresh(w.people_at) {
        people.extend(w.people.iter().cloned());
    }
    if fresh(w.poses_at) {
        people.extend(w.poses.iter().cloned());
    }
    let goal_stamped = PoseStamped {
        header: g.goal.header.clone(),
        pose: goal_pose,
    };
    let req = goal::request_of(
        GoalInput {
            map: &map,
            start,
            goal: &goal_stamped,
            people,
            planner,
            nav2_costs,
        },
        s,
    );
    Ok(Prepared {
        req,
        start,
        goal: goal_stamped,
    })
}

/// How one goal ended.
enum Ended {
    /// The plan finished (found or not).
    Planned(
        Box<Result<crate::planner::PlanResponse, crate::planner::PlanError>>,
        f64,
    ),
    /// A cancel request for it was accepted.
    Cancelled,
    /// A newer goal replaced it (Nav2's preemption); the new goal is to be served next.
    Preempted(ros2_client::action::NewGoalHandle<ComputePathToPoseGoal>),
}

async fn serve_goals(
    server: &AsyncActionServer<
        ComputePathToPoseGoal,
        ComputePathToPoseResult,
        ComputePathToPoseFeedback,
    >,
    service: &Arc<PlanService>,
    s: &Settings,
    world: &Arc<Mutex<World>>,
    out: &Outputs,
    tally: &Mutex<Tally>,
) -> Result<(), String> {
    let mut next = None;
    let count = |f: fn(&mut Tally)| f(&mut tally.lock().unwrap());
    loop {
        let handle = match next.take() {
            Some(h) => h,
            None => server
                .receive_new_goal()
                .await
                .map_err(|e| format!("the action's goal service failed: {e:?}"))?,
        };
        let Some(g) = server.get_new_goal(handle.clone()) else {
            continue;
        };
        count(|t| t.goals += 1);
        let accepted = match server.accept_goal(handle).await {
            Ok(a) => a,
            Err(e) => {
                tracing::warn!("ros: a goal could not be accepted: {e:?}");
                continue;
            }
        };
        let Ok(executing) = server.start_executing_goal(accepted).await else {
            continue;
        };
        let id = executing.goal_id();
        let frame = s.global_frame.clone();
        let req = prepare(&g, s, world);
        let t0 = Instant::now();
        let (status, result) = match req {
            Err(r) => {
                count(|t| t.failed += 1);
                let stamp = now(&world.lock().unwrap(), s);
                (
                    GoalEndStatus::Aborted,
                    refused(r, stamp, &frame, t0.elapsed().as_secs_f64()),
                )
            }
            Ok(Prepared { req, start, goal }) => {
                let cancel = Cancel::new();
                let job = {
                    let (service, cancel) = (service.clone(), cancel.clone());
                    tokio::task::spawn_blocking(move || {
                        let t0 = Instant::now();
                        let r = service.plan_with(&req, &cancel);
                        (r, t0.elapsed().as_secs_f64())
                    })
                };
                tokio::pin!(job);
                let ended = loop {
                    tokio::select! {
                        r = &mut job => {
                            let (r, secs) = r.map_err(|e| format!("a plan panicked: {e}"))?;
                            break Ended::Planned(Box::new(r), secs);
                        }
                        c = server.receive_cancel_request() => {
                            let Ok(c) = c else { continue };
                            if c.contains_goal(&id) {
                                cancel.cancel();
                                let _ = server.respond_to_cancel_requests(&c, std::iter::once(id)).await;
                                break Ended::Cancelled;
                            }
                            let _ = server.respond_to_cancel_requests(&c, std::iter::empty()).await;
                        }
                        n = server.receive_new_goal() => {
                            if let Ok(n) = n {
                                cancel.cancel();
                                break Ended::Preempted(n);
                            }
                        }
                    }
                };
                let stamp = now(&world.lock().unwrap(), s);
                match ended {
                    Ended::Planned(r, secs) => {
                        tally.lock().unwrap().last_planning_ms = secs * 1e3;
                        let result = goal::result_of(&r, &start, &goal, stamp, &frame, secs);
                        if result.error_code == nav2::NONE {
                            count(|t| t.succeeded += 1);
                            publish_plan(out, &r, &result);
                            (GoalEndStatus::Succeeded, result)
                        } else {
                            count(|t| t.failed += 1);
                            (GoalEndStatus::Aborted, result)
                        }
                    }
                    Ended::Cancelled => {
                        // the search stops within 1024 expansions; wait so that its CPU ends
                        let _ = (&mut job).await;
                        count(|t| t.cancelled += 1);
                        let r = refused(
                            Refusal::new(nav2::NONE, "cancelled"),
                            stamp,
                            &frame,
                            t0.elapsed().as_secs_f64(),
                        );
                        (GoalEndStatus::Canceled, r)
                    }
                    Ended::Preempted(n) => {
                        let _ = (&mut job).await;
                        count(|t| t.failed += 1);
                        next = Some(n);
                        (
                            GoalEndStatus::Aborted,
                            refused(
                                Refusal::new(nav2::UNKNOWN, "preempted by a newer goal"),
                                stamp,
                                &frame,
                                t0.elapsed().as_secs_f64(),
                            ),
                        )
                    }
                }
            }
        };
        tracing::info!(
            "ros: goal {:?} ended {:?}: error_code {}, {} poses, planned in {:.1} ms",
            id,
            status,
            result.error_code,
            result.path.poses.len(),
            result.planning_time.as_secs_f64() * 1e3
        );
        let sent = tokio::time::timeout(
            RESULT_WAIT,
            server.send_result_response(executing, status, result),
        )
        .await;
        match sent {
            Ok(Ok(())) => {}
            Ok(Err(e)) => tracing::warn!("ros: a result could not be sent: {e:?}"),
            Err(_) => tracing::warn!("ros: no client asked for a result within {RESULT_WAIT:?}"),
        }
        out.diagnose(world, &tally.lock().unwrap(), s);
    }
}

fn refused(r: Refusal, stamp: Time, frame: &str, secs: f64) -> ComputePathToPoseResult {
    ComputePathToPoseResult {
        path: msgs::Path {
            header: Header {
                stamp,
                frame_id: frame.to_string(),
            },
            poses: Vec::new(),
        },
        planning_time: Duration::from_secs_f64(secs),
        error_code: r.code,
        error_msg: r.message,
    }
}

fn publish_plan(
    out: &Outputs,
    r: &Result<crate::planner::PlanResponse, crate::planner::PlanError>,
    result: &ComputePathToPoseResult,
) {
    if let Err(e) = out.plan.publish(result.path.clone()) {
        tracing::warn!("ros: the plan was not published: {e:?}");
    }
    let Ok(resp) = r else { return };
    let Some(nav) = &resp.nav_msgs else { return };
    if let Some(g) = &nav.occupancy_grid {
        let _ = out.grid.publish(g.clone().into());
    }
    if let Some(c) = &nav.costmap {
        let _ = out.costmap.publish(c.clone().into());
    }
}

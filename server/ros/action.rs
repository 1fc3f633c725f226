//! The node's `compute_path_to_pose` action: each goal read against what the node has heard
//! (`World`: the map or Nav2's costmap, the people, TF), planned off the async runtime, answered
//! with Nav2's result and error codes, and its plan, cost map and diagnostics published.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use ros2_client::AsyncActionServer;
use ros2_client::action::GoalEndStatus;

use super::goal::{self, GoalInput, Refusal};
use super::msgs::{self, *};
use super::params::{NODE_NAME, Settings};
use super::tf::TfTree;
use crate::cancel::Cancel;
use crate::planner::PlanService;
use crate::planner::codes::nav2;
use crate::scene::{MapSpec, Person};

/// How long a finished goal's result waits for the client's get_result request (clients ask
/// right after the goal is accepted, so it is normally already there).
pub(super) const RESULT_WAIT: std::time::Duration = std::time::Duration::from_secs(10);

/// What the node has heard.
#[derive(Default)]
pub(super) struct World {
    pub(super) map: Option<Arc<MapSpec>>,
    /// Nav2's costmap (its map and costs), planned on in place of `map` once it has arrived.
    pub(super) costmap: Option<(Arc<MapSpec>, Arc<[u8]>)>,
    pub(super) costmaps: u64,
    /// Maps taken in from `/map`, and the last one refused and why.
    pub(super) maps: u64,
    pub(super) map_error: Option<String>,
    pub(super) people: Vec<Person>,
    pub(super) people_at: Option<Instant>,
    pub(super) poses: Vec<Person>,
    pub(super) poses_at: Option<Instant>,
    pub(super) tf: TfTree,
    pub(super) clock: Option<Time>,
}

/// Counters for `/diagnostics`.
#[derive(Default)]
pub(super) struct Tally {
    pub(super) goals: u64,
    pub(super) succeeded: u64,
    pub(super) failed: u64,
    pub(super) cancelled: u64,
    pub(super) last_planning_ms: f64,
}

pub(super) struct Outputs {
    pub(super) plan: ros2_client::Publisher<msgs::Path>,
    pub(super) grid: ros2_client::Publisher<OccupancyGrid>,
    pub(super) costmap: ros2_client::Publisher<Costmap>,
    pub(super) diagnostics: ros2_client::Publisher<DiagnosticArray>,
}

impl Outputs {
    pub(super) fn diagnose(&self, world: &Mutex<World>, t: &Tally, s: &Settings) {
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
pub(super) fn now(w: &World, s: &Settings) -> Time {
    if s.use_sim_time {
        w.clock.unwrap_or_default()
    } else {
        Time::now()
    }
}

/// `pose` (in `frame`) in the global frame.
pub(super) fn in_global(w: &World, s: &Settings, frame: &str, pose: Pose) -> Result<Pose, Refusal> {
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
pub(super) struct Prepared {
    pub(super) req: crate::planner::PlanRequest,
    pub(super) start: Pose,
    pub(super) goal: PoseStamped,
}

/// What a goal plans, or why it cannot be planned.
pub(super) fn prepare(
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
pub(super) enum Ended {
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

pub(super) async fn serve_goals(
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

pub(super) fn refused(r: Refusal, stamp: Time, frame: &str, secs: f64) -> ComputePathToPoseResult {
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

pub(super) fn publish_plan(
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

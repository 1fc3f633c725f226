//! What the node hears turned into a plan request, and a plan turned into a ComputePathToPose
//! result: pure functions of messages and settings, so they are tested without DDS.

use super::msgs::{
    ComputePathToPoseResult, Costmap, Duration, Header, OccupancyGrid, People, Pose, PoseArray,
    PoseStamped, Quaternion, Time,
};
use super::params::Settings;
use crate::planner::codes::{FailureCode, nav2};
use crate::planner::ros::{RosOptions, occupancy_of, pose_states};
use crate::planner::{OutputFormat, PlanError, PlanRequest, PlanResponse, PlannerKind};
use crate::scene::{Goal, MapSpec, Origin, Person, Pose as PlanPose, Scene, WALKING_MIN_SPEED};

/// A goal that cannot be planned, with the Nav2 code it ends with.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    pub code: u16,
    pub message: String,
}

impl Refusal {
    pub fn new(code: u16, message: impl Into<String>) -> Self {
        Refusal {
            code,
            message: message.into(),
        }
    }
}

/// A `/map` message as the planner's map. The grid's origin must not be rotated (the
/// planner's maps are axis-aligned, as map_server's always are).
pub fn map_of(g: &OccupancyGrid) -> Result<MapSpec, String> {
    let o = &g.info.origin;
    let yaw = o.orientation.yaw();
    if yaw.abs() > 1e-6 {
        return Err(format!(
            "the map's origin is rotated ({yaw:.4} rad); only axis-aligned maps are supported"
        ));
    }
    let cells = g.info.width as usize * g.info.height as usize;
    if g.data.len() != cells {
        return Err(format!(
            "the map's data holds {} cells; width × height is {cells}",
            g.data.len()
        ));
    }
    if !(g.info.resolution.is_finite() && g.info.resolution > 0.0) {
        return Err(format!(
            "the map's resolution is {}; it must be positive",
            g.info.resolution
        ));
    }
    Ok(MapSpec {
        width: g.info.width,
        height: g.info.height,
        resolution: g.info.resolution as f64,
        origin: Origin {
            x: o.position.x,
            y: o.position.y,
            yaw: None,
        },
        data: Some(g.data.clone()),
    })
}

/// A nav2_msgs/Costmap as the planner's map and its Nav2 costs: the map's occupancy is the
/// costs through Nav2's cost → occupancy table (for the outputs), and the costs are the static
/// layer as they are (no second inflation).
pub fn costmap_of(c: &Costmap) -> Result<(MapSpec, std::sync::Arc<[u8]>), String> {
    let g = OccupancyGrid {
        header: c.header.clone(),
        info: super::msgs::MapMetaData {
            map_load_time: c.metadata.map_load_time,
            resolution: c.metadata.resolution,
            width: c.metadata.size_x,
            height: c.metadata.size_y,
            origin: c.metadata.origin,
        },
        data: c.data.iter().map(|&v| occupancy_of(v)).collect(),
    };
    let map = map_of(&g).map_err(|e| e.replace("the map", "the costmap"))?;
    Ok((map, c.data.clone().into()))
}

/// people_msgs/People as the planner's people. people_msgs carries no facing: a person's yaw
/// is their tag `yaw` (radians) when they have one, else the direction they walk in (when they
/// walk, as the planner counts walking), else 0.
pub fn people_of(p: &People) -> Vec<Person> {
    p.people
        .iter()
        .map(|q| {
            let tagged = q
                .tagnames
                .iter()
                .zip(&q.tags)
                .find(|(n, _)| n.as_str() == "yaw")
                .and_then(|(_, v)| v.trim().parse::<f64>().ok())
                .filter(|y| y.is_finite());
            let (vx, vy) = (q.velocity.x, q.velocity.y);
            let yaw = tagged.unwrap_or(if vx.hypot(vy) >= WALKING_MIN_SPEED {
                vy.atan2(vx)
            } else {
                0.0
            });
            Person {
                x: q.position.x,
                y: q.position.y,
                yaw,
                vx,
                vy,
                id: (!q.name.is_empty()).then(|| q.name.chars().take(128).collect()),
            }
        })
        .collect()
}

/// geometry_msgs/PoseArray as standing people facing their poses' yaw.
pub fn people_of_poses(p: &PoseArray) -> Vec<Person> {
    p.poses
        .iter()
        .map(|q| Person {
            x: q.position.x,
            y: q.position.y,
            yaw: q.orientation.yaw(),
            vx: 0.0,
            vy: 0.0,
            id: None,
        })
        .collect()
}

/// Whether a quaternion is all zeros: an unset orientation (a heading-free goal).
fn unset(q: &Quaternion) -> bool {
    q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0
}

/// The planner a goal's `planner_id` names ("" is the node's default).
pub fn planner_of(id: &str, settings: &Settings) -> Result<PlannerKind, Refusal> {
    if id.is_empty() {
        return Ok(settings.planner);
    }
    PlannerKind::by_name(id).ok_or_else(|| {
        Refusal::new(
            nav2::INVALID_PLANNER,
            format!(
                "unknown planner_id {id:?}; one of {}",
                crate::planner::planners::names().join(", ")
            ),
        )
    })
}

/// What a goal plans on: the map, the start and goal already in the map's frame, the people.
pub struct GoalInput<'a> {
    pub map: &'a MapSpec,
    pub start: Pose,
    pub goal: &'a PoseStamped,
    pub people: Vec<Person>,
    pub planner: PlannerKind,
    /// Nav2's costmap of `map`'s cells, when the node plans on it rather than on `/map`.
    pub nav2_costs: Option<std::sync::Arc<[u8]>>,
}

/// The plan request of a goal.
pub fn request_of(inp: GoalInput<'_>, settings: &Settings) -> PlanRequest {
    let g = &inp.goal.pose;
    let yaw =
        (settings.use_goal_orientation && !unset(&g.orientation)).then(|| g.orientation.yaw());
    PlanRequest {
        scene: Scene {
            map: inp.map.clone(),
            start: PlanPose {
                x: inp.start.position.x,
                y: inp.start.position.y,
                yaw: inp.start.orientation.yaw(),
            },
            goal: Goal {
                x: g.position.x,
                y: g.position.y,
                yaw,
            },
            people: inp.people,
            allow_unknown: settings.allow_unknown,
        },
        planner: inp.planner,
        // the node's model is hplsv's: a goal for another planner carries none (it would be refused)
        model: settings
            .model
            .clone()
            .filter(|_| inp.planner == PlannerKind::Hplsv),
        params: settings.params.clone(),
        include_cost_map: settings.publish_costmap,
        output: if settings.publish_costmap {
            OutputFormat::NavMsgs
        } else {
            OutputFormat::Poses
        },
        ros: settings.publish_costmap.then(|| RosOptions {
            frame_id: Some(settings.global_frame.clone()),
            costmap: true,
            layer: Some("hplsv".into()),
            ..RosOptions::default()
        }),
        previous_path: Vec::new(),
        map_name: None,
        nav2_costs: inp.nav2_costs,
    }
}

/// The plan's path as nav_msgs/Path: the start pose itself, a pose per move, the goal pose
/// (as the HTTP API's `nav_msgs` output has them), each stamped with when the robot is there:
/// `stamp` plus the pose's arrival time.
pub fn path_of(
    resp: &PlanResponse,
    start: &Pose,
    goal: &PoseStamped,
    stamp: Time,
    frame: &str,
) -> super::msgs::Path {
    let header = Header {
        stamp,
        frame_id: frame.to_string(),
    };
    let cells: Vec<(u64, u64)> = resp
        .path
        .iter()
        .map(|p| (p.x.to_bits(), p.y.to_bits()))
        .collect();
    let picked = pose_states(&cells, false);
    let last = picked.len().saturating_sub(1);
    let poses = picked
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let p = resp.path[i];
            let pose = if k == 0 {
                *start
            } else if k == last {
                // the goal pose itself, with its orientation when it has one
                let g = &goal.pose;
                let orientation = if unset(&g.orientation) {
                    Quaternion::from_yaw(p.yaw)
                } else {
                    g.orientation
                };
                Pose {
                    position: super::msgs::Point {
                        x: g.position.x,
                        y: g.position.y,
                        z: 0.0,
                    },
                    orientation,
                }
            } else {
                Pose {
                    position: super::msgs::Point {
                        x: p.x,
                        y: p.y,
                        z: 0.0,
                    },
                    orientation: Quaternion::from_yaw(p.yaw),
                }
            };
            PoseStamped {
                header: Header {
                    stamp: stamp.plus(resp.times.get(i).copied().unwrap_or(0.0)),
                    frame_id: frame.to_string(),
                },
                pose,
            }
        })
        .collect();
    super::msgs::Path { header, poses }
}

/// The result of a plan: a path with error_code 0, or the Nav2 code of why there is none.
pub fn result_of(
    plan: &Result<PlanResponse, PlanError>,
    start: &Pose,
    goal: &PoseStamped,
    stamp: Time,
    frame: &str,
    planning_s: f64,
) -> ComputePathToPoseResult {
    let planning_time = Duration::from_secs_f64(planning_s);
    let failed = |code: FailureCode, msg: String| ComputePathToPoseResult {
        path: super::msgs::Path {
            header: Header {
                stamp,
                frame_id: frame.to_string(),
            },
            poses: Vec::new(),
        },
        planning_time,
        error_code: code.nav2(),
        error_msg: format!("{}: {msg}", code.name()),
    };
    match plan {
        Ok(r) => match FailureCode::of_reason(r.reason) {
            None => ComputePathToPoseResult {
                path: path_of(r, start, goal, stamp, frame),
                planning_time,
                error_code: nav2::NONE,
                error_msg: String::new(),
            },
            Some(code) => failed(
                code,
                format!(
                    "no path found ({:?} after {} expansions)",
                    r.reason, r.expanded
                ),
            ),
        },
        Err(e) => failed(FailureCode::of_error(e), e.to_string()),
    }
}

/// Checks the plan parameters as a plan would: plans once on a small free map with them, so a
/// bad value (an unknown name, a value out of bounds, hplsv without a model) stops the node at
/// start with the one-line error a plan request would get, not at its first goal.
pub fn check_settings(s: &Settings, service: &crate::planner::PlanService) -> Result<(), String> {
    use super::msgs::{Point, Pose, PoseStamped};
    let map = crate::scene::MapSpec {
        width: 40,
        height: 40,
        resolution: 0.1,
        origin: crate::scene::Origin {
            x: 0.0,
            y: 0.0,
            yaw: None,
        },
        data: None,
    };
    let at = |x: f64, y: f64| Pose {
        position: Point { x, y, z: 0.0 },
        ..Pose::default()
    };
    let goal = PoseStamped {
        pose: at(3.5, 3.5),
        ..PoseStamped::default()
    };
    let req = request_of(
        GoalInput {
            map: &map,
            start: at(0.5, 0.5),
            goal: &goal,
            people: Vec::new(),
            planner: s.planner,
            nav2_costs: None,
        },
        s,
    );
    match service.plan(&req) {
        Ok(_) => Ok(()),
        // a robot too large for the little map is not a bad parameter
        Err(crate::planner::PlanError::Scene(e)) if e.code.is_some() => Ok(()),
        Err(e) => Err(format!("ros__parameters: {e}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_checked_by_the_planners_own_checks() {
        use super::super::params::parse;
        // plan parameters are checked by the planner's own checks, as a request's are
        let service = crate::planner::PlanService::new(
            std::sync::Arc::new(crate::model::ModelRegistry::empty(
                crate::model::Runtime::Unavailable("test".into()),
            )),
            crate::planner::Limits::default(),
        );
        let astar = |extra: &str| {
            parse(&format!(
                "hplsv_planner:\n  ros__parameters:\n    planner: astar\n{extra}"
            ))
            .unwrap()
        };
        check_settings(&astar("    robot_radius: 0.3\n"), &service).unwrap();
        let e = check_settings(&astar("    robot_radiu: 0.3\n"), &service).unwrap_err();
        assert!(e.contains("robot_radiu"), "{e}");
        let e = check_settings(&astar("    robot_radius: -1.0\n"), &service).unwrap_err();
        assert!(e.contains("robot_radius"), "{e}");
        // hplsv with no model installed cannot serve its default planner
        let e = check_settings(&Settings::default(), &service).unwrap_err();
        assert!(e.contains("no model"), "{e}");
        // the example file in the repository passes the planner's checks
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/ros/hplsv_planner.yaml"
        ))
        .unwrap();
        let mut example = parse(&text).unwrap();
        example.planner = PlannerKind::Astar; // no model in this test's registry
        check_settings(&example, &service).unwrap();
    }
    use crate::ros::msgs::{MapMetaData, Person as RosPerson, Point};
    use crate::ros::params::Settings;

    #[test]
    fn a_map_message_becomes_the_planners_map_and_bad_ones_are_refused() {
        let mut g = OccupancyGrid {
            header: Header::default(),
            info: MapMetaData {
                map_load_time: Time::default(),
                resolution: 0.05,
                width: 3,
                height: 2,
                origin: Pose {
                    position: Point {
                        x: -1.0,
                        y: 2.0,
                        z: 0.0,
                    },
                    orientation: Quaternion::default(),
                },
            },
            data: vec![0, 100, -1, 0, 0, 65],
        };
        let m = map_of(&g).unwrap();
        assert_eq!(
            (m.width, m.height, m.origin.x, m.origin.y),
            (3, 2, -1.0, 2.0)
        );
        assert!((m.resolution - 0.05).abs() < 1e-7);
        assert_eq!(m.data.as_deref(), Some(&[0, 100, -1, 0, 0, 65][..]));
        g.data.pop();
        assert!(map_of(&g).unwrap_err().contains("5 cells"));
        g.data.push(0);
        g.info.origin.orientation = Quaternion::from_yaw(0.3);
        assert!(map_of(&g).unwrap_err().contains("rotated"));
    }

    #[test]
    fn people_face_their_tag_or_where_they_walk() {
        let person = |vx: f64, vy: f64, tag: Option<&str>| RosPerson {
            name: "p".into(),
            position: Point {
                x: 1.0,
                y: 2.0,
                z: 0.0,
            },
            velocity: Point {
                x: vx,
                y: vy,
                z: 0.0,
            },
            reliability: 1.0,
            tagnames: tag.iter().map(|_| "yaw".to_string()).collect(),
            tags: tag.iter().map(|t| t.to_string()).collect(),
        };
        let p = people_of(&People {
            header: Header::default(),
            people: vec![
                person(0.0, 1.0, None),
                person(0.0, 0.0, None),
                person(0.0, 1.0, Some("3.0")),
            ],
        });
        assert!((p[0].yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!((p[0].vx, p[0].vy), (0.0, 1.0));
        assert_eq!(p[1].yaw, 0.0);
        assert_eq!(p[2].yaw, 3.0);
        assert_eq!(p[0].id.as_deref(), Some("p"));
    }

    #[test]
    fn a_paths_stamps_are_its_poses_arrival_times() {
        let service = crate::planner::PlanService::new(
            std::sync::Arc::new(crate::model::ModelRegistry::empty(
                crate::model::Runtime::Unavailable("test".into()),
            )),
            crate::planner::Limits::default(),
        );
        let map = MapSpec {
            width: 60,
            height: 40,
            resolution: 0.1,
            origin: Origin {
                x: 0.0,
                y: 0.0,
                yaw: None,
            },
            data: None,
        };
        let at = |x: f64, y: f64, yaw: f64| Pose {
            position: Point { x, y, z: 0.0 },
            orientation: Quaternion::from_yaw(yaw),
        };
        let start = at(0.5, 0.5, 0.0);
        let goal = PoseStamped {
            pose: at(5.0, 3.5, 1.0),
            ..PoseStamped::default()
        };
        let settings = Settings {
            planner: PlannerKind::Astar,
            ..Settings::default()
        };
        let req = request_of(
            GoalInput {
                map: &map,
                start,
                goal: &goal,
                people: Vec::new(),
                planner: PlannerKind::Astar,
                nav2_costs: None,
            },
            &settings,
        );
        let resp = service.plan(&req).unwrap();
        assert!(resp.found && resp.path.len() > 10);
        let stamp = Time {
            sec: 100,
            nanosec: 500_000_000,
        };
        let path = path_of(&resp, &start, &goal, stamp, "map");
        let n = path.poses.len();
        assert!(n > 5);
        assert_eq!(path.poses[0].pose, start);
        assert_eq!(path.poses[0].header.stamp, stamp);
        assert_eq!(path.poses[n - 1].pose.position, goal.pose.position);
        let t = |p: &PoseStamped| p.header.stamp.seconds() - stamp.seconds();
        let last = *resp.times.last().unwrap();
        assert!((t(&path.poses[n - 1]) - last).abs() < 1e-6);
        // every pose between is a move's: stamped with the time the lattice path enters its cell
        for p in &path.poses[1..n - 1] {
            let k = resp
                .path
                .iter()
                .position(|q| q.x == p.pose.position.x && q.y == p.pose.position.y)
                .expect("a pose of the lattice path");
            assert!(
                (t(p) - resp.times[k]).abs() < 1e-6,
                "{} vs {}",
                t(p),
                resp.times[k]
            );
        }
        let stamps: Vec<f64> = path.poses.iter().map(t).collect();
        assert!(stamps.windows(2).all(|w| w[1] >= w[0]) && stamps[n - 1] > 0.0);
    }

    #[test]
    fn every_failure_has_a_nav2_code_and_only_success_has_none() {
        for c in crate::planner::codes::ALL {
            assert_ne!(c.nav2(), nav2::NONE, "{c:?}");
        }
        assert_eq!(FailureCode::StartOccupied.nav2(), 205);
        assert_eq!(FailureCode::GoalOccupied.nav2(), 206);
        assert_eq!(FailureCode::NoPath.nav2(), 208);
    }
}

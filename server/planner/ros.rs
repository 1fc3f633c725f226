//! ROS-shaped output: the path as nav_msgs/Path JSON (header, stamped poses with quaternions,
//! first pose the start pose itself), and the plan's cost map as a nav_msgs/OccupancyGrid
//! (int8, Nav2's costmap→occupancy translation) and on request as a nav2_msgs/Costmap (uint8
//! Nav2 costs), so a ROS node can publish a response with a field-for-field copy.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::costmap::INSCRIBED;
use crate::grid::{Geometry, Grid};
use crate::lattice::{State, yaw_of};
use crate::scene::{Goal, MapSpec, Pose};

/// Longest `frame_id`, bytes.
pub const MAX_FRAME_ID_BYTES: usize = 256;
/// Nav2's cost values (nav2_costmap_2d/cost_values.hpp).
pub const LETHAL: u8 = 254;
pub const NO_INFORMATION: u8 = 255;
/// Highest social cost value: below INSCRIBED_INFLATED_OBSTACLE (253), so a controller never
/// reads a social cost as a collision.
pub const MAX_SOCIAL: u8 = 252;

/// The shapes the response carries.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum OutputFormat {
    /// `path` as `[{x, y, yaw}]` and `cost_map` as floats (default).
    #[default]
    Poses,
    /// Also `nav_msgs`: the path as nav_msgs/Path and the cost map as an OccupancyGrid.
    NavMsgs,
}

/// A ROS time (builtin_interfaces/Time: int32 sec, uint32 nanosec).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"sec": 1765670400, "nanosec": 0}))]
pub struct Time {
    /// Seconds since the epoch (negative before it, as ROS allows).
    #[schema(example = 1765670400, minimum = -2147483648i64, maximum = 2147483647)]
    pub sec: i32,
    /// Nanoseconds within the second.
    #[schema(example = 0, minimum = 0, maximum = 999999999)]
    pub nanosec: u32,
}

crate::strict::objects_only!(Time, "a stamp {sec, nanosec}", serialize);

impl Time {
    /// The wall clock.
    pub fn now() -> Time {
        let d = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        Time {
            sec: d.as_secs().min(i32::MAX as u64) as i32,
            nanosec: d.subsec_nanos(),
        }
    }
}

/// Options of the ROS-shaped output (`output: "nav_msgs"`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"frame_id": "map", "turns_in_place": false}))]
pub struct RosOptions {
    /// `header.frame_id` of the path and the grid. Default `map`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = "map", min_length = 1, max_length = 256)]
    pub frame_id: Option<String>,
    /// `header.stamp`. Default: the server's clock when the plan ends.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stamp: Option<Time>,
    /// Keep the lattice's turn-in-place states as poses. Default false: a pose per move (each
    /// carrying its heading), the start pose and the goal pose.
    #[serde(default)]
    #[schema(example = false)]
    pub turns_in_place: bool,
    /// With `include_cost_map`, also the cost map as a nav2_msgs/Costmap (uint8 Nav2 costs).
    /// Default false (the nav_msgs/OccupancyGrid alone).
    #[serde(default)]
    #[schema(example = false)]
    pub costmap: bool,
    /// `metadata.layer` of the nav2_msgs/Costmap. Default `hplsv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = "hplsv", min_length = 1, max_length = 256)]
    pub layer: Option<String>,
}

crate::strict::objects_only!(RosOptions, "an object of ROS output options", serialize);

impl RosOptions {
    /// Checks the frame id (a field name for the error, and why).
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if let Some(f) = &self.frame_id
            && (f.is_empty()
                || f.len() > MAX_FRAME_ID_BYTES
                || f.chars().any(|c| c.is_control() || c.is_whitespace()))
        {
            return Err((
                "ros.frame_id",
                format!(
                    "must be 1 to {MAX_FRAME_ID_BYTES} bytes without spaces or control characters"
                ),
            ));
        }
        if let Some(l) = &self.layer
            && (l.is_empty() || l.len() > MAX_FRAME_ID_BYTES || l.chars().any(|c| c.is_control()))
        {
            return Err((
                "ros.layer",
                format!("must be 1 to {MAX_FRAME_ID_BYTES} bytes without control characters"),
            ));
        }
        if let Some(t) = self.stamp
            && t.nanosec > 999_999_999
        {
            return Err((
                "ros.stamp.nanosec",
                "must be below 1,000,000,000".to_string(),
            ));
        }
        Ok(())
    }
}

/// std_msgs/Header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Header {
    pub stamp: Time,
    /// The frame the poses are in.
    #[schema(example = "map")]
    pub frame_id: String,
}

/// geometry_msgs/Point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"x": 1.0, "y": 2.0, "z": 0.0}))]
pub struct Point {
    /// Metres.
    #[schema(example = 1.0)]
    pub x: f64,
    /// Metres.
    #[schema(example = 2.0)]
    pub y: f64,
    /// Metres (always 0: plans are planar).
    #[schema(example = 0.0)]
    pub z: f64,
}

/// geometry_msgs/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}))]
pub struct Quaternion {
    /// Always 0 (a rotation about +z).
    #[schema(example = 0.0)]
    pub x: f64,
    /// Always 0 (a rotation about +z).
    #[schema(example = 0.0)]
    pub y: f64,
    /// sin(yaw / 2).
    #[schema(example = 0.0)]
    pub z: f64,
    /// cos(yaw / 2).
    #[schema(example = 1.0)]
    pub w: f64,
}

impl Quaternion {
    /// The rotation by `yaw` about +z.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        let (s, c) = (yaw / 2.0).sin_cos();
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// The yaw of a rotation about +z.
    pub fn yaw(&self) -> f64 {
        2.0 * self.z.atan2(self.w)
    }
}

/// geometry_msgs/Pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"position": {"x": 1.0, "y": 2.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}))]
pub struct RosPose {
    pub position: Point,
    pub orientation: Quaternion,
}

impl RosPose {
    pub fn planar(x: f64, y: f64, yaw: f64) -> RosPose {
        RosPose {
            position: Point { x, y, z: 0.0 },
            orientation: Quaternion::from_yaw(yaw),
        }
    }
}

/// geometry_msgs/PoseStamped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: RosPose,
}

/// nav_msgs/Path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NavPath {
    pub header: Header,
    /// The start pose itself, a pose per move (cell centre, heading), and the goal pose (the
    /// goal's position, its yaw when given, otherwise the last heading). Empty when no path
    /// was found.
    #[schema(example = json!([{"header": {"stamp": {"sec": 1765670400, "nanosec": 0}, "frame_id": "map"}, "pose": {"position": {"x": 2.5, "y": 2.5, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}]))]
    pub poses: Vec<PoseStamped>,
}

/// nav_msgs/MapMetaData.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct MapMetaData {
    pub map_load_time: Time,
    /// Metres per cell.
    #[schema(example = 0.05)]
    pub resolution: f32,
    /// Cells along x.
    #[schema(example = 200)]
    pub width: u32,
    /// Cells along y.
    #[schema(example = 120)]
    pub height: u32,
    /// The pose of cell (0, 0)'s lower-left corner.
    pub origin: RosPose,
}

/// nav_msgs/OccupancyGrid: the plan's cost map in occupancy values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct OccupancyGrid {
    pub header: Header,
    pub info: MapMetaData,
    /// int8 −1..=100, row-major from the bottom row like `map.data`: each cell's Nav2 cost
    /// through Nav2's Costmap2DPublisher table (0 → 0, 1..=252 → 1 + 97·(c − 1)/251, 253
    /// inscribed → 99, 254 lethal → 100, 255 unknown → −1).
    #[schema(example = json!([0, 49, 99, 100, -1]))]
    pub data: Vec<i8>,
}

/// nav2_msgs/CostmapMetaData.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CostmapMetaData {
    pub map_load_time: Time,
    pub update_time: Time,
    /// The layer's name.
    #[schema(example = "hplsv")]
    pub layer: String,
    /// Metres per cell.
    #[schema(example = 0.05)]
    pub resolution: f32,
    /// Cells along x.
    #[schema(example = 200)]
    pub size_x: u32,
    /// Cells along y.
    #[schema(example = 120)]
    pub size_y: u32,
    /// The pose of cell (0, 0)'s lower-left corner.
    pub origin: RosPose,
}

/// nav2_msgs/Costmap: the plan's cost map in Nav2 cost values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Costmap {
    pub header: Header,
    pub metadata: CostmapMetaData,
    /// uint8, row-major from the bottom row: each cell's Nav2 cost, the higher of its
    /// inflation cost and its social cost (scaled to 0..=252), 253 within the robot's radius
    /// of an obstacle, 254 obstacles and people, 255 unknown.
    #[schema(example = json!([0, 126, 253, 254, 255]))]
    pub data: Vec<u8>,
}

/// The ROS-shaped part of a response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NavMsgsOut {
    pub path: NavPath,
    /// With `include_cost_map`: the cost map as a nav_msgs/OccupancyGrid.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub occupancy_grid: Option<OccupancyGrid>,
    /// With `include_cost_map` and `ros.costmap`: the cost map as a nav2_msgs/Costmap.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub costmap: Option<Costmap>,
}

/// Nav2's cost → occupancy translation (nav2_costmap_2d's Costmap2DPublisher).
pub fn occupancy_of(cost: u8) -> i8 {
    match cost {
        0 => 0,
        INSCRIBED => 99,
        LETHAL => 100,
        NO_INFORMATION => -1,
        c => (1 + (97 * (c as i32 - 1)) / 251) as i8,
    }
}

/// A social cost in [0, 1] as a Nav2 cost value.
pub fn social_value(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * MAX_SOCIAL as f32).round() as u8
}

/// Which lattice state each pose of [`path_poses`] stands for, given each state's cell: the
/// start (0), each state a move enters (and with `turns_in_place` each turn's), and the last.
/// Read with the response's `times` it gives each pose's arrival time.
pub fn pose_states<C: PartialEq>(cells: &[C], turns_in_place: bool) -> Vec<usize> {
    let n = cells.len();
    if n == 0 {
        return Vec::new();
    }
    let mut out = vec![0];
    for k in 1..n.saturating_sub(1) {
        if turns_in_place || cells[k - 1] != cells[k] {
            out.push(k);
        }
    }
    out.push(n - 1);
    out
}

/// The path's poses: start pose, a pose per move (and per turn with `turns_in_place`), goal pose.
pub fn path_poses(
    geo: &Geometry,
    start: Pose,
    goal: Goal,
    states: &[State],
    turns_in_place: bool,
) -> Vec<RosPose> {
    let cells: Vec<(usize, usize)> = states.iter().map(|s| (s.i, s.j)).collect();
    let picked = pose_states(&cells, turns_in_place);
    let last = picked.len().saturating_sub(1);
    picked
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            if k == 0 {
                RosPose::planar(start.x, start.y, start.yaw)
            } else if k == last {
                RosPose::planar(
                    goal.x,
                    goal.y,
                    goal.yaw.unwrap_or_else(|| yaw_of(states[i].h)),
                )
            } else {
                let c = geo.center(states[i].i, states[i].j);
                RosPose::planar(c.x, c.y, yaw_of(states[i].h))
            }
        })
        .collect()
}

/// Everything `nav_msgs` needs beyond the plan's own figures.
pub struct NavInput<'a> {
    pub map: &'a MapSpec,
    pub geo: &'a Geometry,
    pub grid: &'a Grid,
    pub start: Pose,
    pub goal: Goal,
    pub states: &'a [State],
    /// Entering costs per cell, when the cost map was asked for.
    pub costs: Option<&'a [f32]>,
}

/// The ROS-shaped output.
pub fn nav_msgs(opts: &RosOptions, inp: &NavInput<'_>) -> NavMsgsOut {
    let header = Header {
        stamp: opts.stamp.unwrap_or_else(Time::now),
        frame_id: opts.frame_id.clone().unwrap_or_else(|| "map".to_string()),
    };
    let poses = path_poses(
        inp.geo,
        inp.start,
        inp.goal,
        inp.states,
        opts.turns_in_place,
    )
    .into_iter()
    .map(|pose| PoseStamped {
        header: header.clone(),
        pose,
    })
    .collect();
    let nav2 = inp.costs.map(|costs| {
        let cell = inp.grid.costs();
        costs
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                if inp.map.data.as_ref().is_some_and(|d| d[k] < 0) && cell[k] < INSCRIBED {
                    NO_INFORMATION
                } else {
                    cell[k].max(social_value(c))
                }
            })
            .collect::<Vec<u8>>()
    });
    let origin = RosPose::planar(inp.map.origin.x, inp.map.origin.y, 0.0);
    let resolution = inp.map.resolution as f32;
    let occupancy_grid = nav2.as_ref().map(|d| OccupancyGrid {
        header: header.clone(),
        info: MapMetaData {
            map_load_time: header.stamp,
            resolution,
            width: inp.map.width,
            height: inp.map.height,
            origin,
        },
        data: d.iter().map(|&c| occupancy_of(c)).collect(),
    });
    let costmap = nav2.filter(|_| opts.costmap).map(|data| Costmap {
        header: header.clone(),
        metadata: CostmapMetaData {
            map_load_time: header.stamp,
            update_time: header.stamp,
            layer: opts.layer.clone().unwrap_or_else(|| "hplsv".to_string()),
            resolution,
            size_x: inp.map.width,
            size_y: inp.map.height,
            origin,
        },
        data,
    });
    NavMsgsOut {
        path: NavPath { header, poses },
        occupancy_grid,
        costmap,
    }
}

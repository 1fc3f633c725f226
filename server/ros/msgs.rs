//! The ROS 2 messages the node reads and writes, as CDR-serialisable structs: each field in
//! its .msg order with its .msg type, so RustDDS's serde CDR encoding is the ROS wire format
//! (Jazzy; the message definitions are quoted from common_interfaces, nav2_msgs and
//! people_msgs). The planner's JSON shapes (`planner::ros`) convert into these.

use ros2_client::{ActionTypeName, MessageTypeName};
use serde::{Deserialize, Serialize};

use crate::planner::ros as json;

/// builtin_interfaces/Time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// Seconds as a float (ROS time; may be simulated time).
    pub fn seconds(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }

    /// The time `s` seconds (≥ 0) after this one.
    pub fn plus(&self, s: f64) -> Time {
        let ns = (self.nanosec as i128) + (s.max(0.0) * 1e9).round() as i128;
        let sec = self.sec as i128 + ns.div_euclid(1_000_000_000);
        Time {
            sec: sec.clamp(i32::MIN as i128, i32::MAX as i128) as i32,
            nanosec: ns.rem_euclid(1_000_000_000) as u32,
        }
    }

    /// The wall clock.
    pub fn now() -> Time {
        json::Time::now().into()
    }
}

impl From<json::Time> for Time {
    fn from(t: json::Time) -> Self {
        Time {
            sec: t.sec,
            nanosec: t.nanosec,
        }
    }
}

/// builtin_interfaces/Duration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

impl Duration {
    pub fn from_secs_f64(s: f64) -> Duration {
        let t = Time::default().plus(s);
        Duration {
            sec: t.sec,
            nanosec: t.nanosec,
        }
    }

    pub fn as_secs_f64(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

/// std_msgs/Header.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

/// geometry_msgs/Point (also the layout of geometry_msgs/Vector3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// geometry_msgs/Vector3.
pub type Vector3 = Point;

/// geometry_msgs/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    pub fn from_yaw(yaw: f64) -> Quaternion {
        json::Quaternion::from_yaw(yaw).into()
    }

    /// The rotation about +z of this quaternion (its projection on the plane: roll and pitch
    /// are dropped, as a planar planner must).
    pub fn yaw(&self) -> f64 {
        let (x, y, z, w) = (self.x, self.y, self.z, self.w);
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }

    /// `self · o`.
    pub fn mul(&self, o: &Quaternion) -> Quaternion {
        let (a, b) = (self, o);
        Quaternion {
            w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        }
    }

    /// `v` rotated by this (unit) quaternion.
    pub fn rotate(&self, v: Point) -> Point {
        let q = self;
        let p = Quaternion {
            x: v.x,
            y: v.y,
            z: v.z,
            w: 0.0,
        };
        let conj = Quaternion {
            x: -q.x,
            y: -q.y,
            z: -q.z,
            w: q.w,
        };
        let r = q.mul(&p).mul(&conj);
        Point {
            x: r.x,
            y: r.y,
            z: r.z,
        }
    }
}

impl From<json::Quaternion> for Quaternion {
    fn from(q: json::Quaternion) -> Self {
        Quaternion {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        }
    }
}

/// geometry_msgs/Pose.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

impl From<json::RosPose> for Pose {
    fn from(p: json::RosPose) -> Self {
        Pose {
            position: Point {
                x: p.position.x,
                y: p.position.y,
                z: p.position.z,
            },
            orientation: p.orientation.into(),
        }
    }
}

/// geometry_msgs/PoseStamped.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}

/// geometry_msgs/PoseArray.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseArray {
    pub header: Header,
    pub poses: Vec<Pose>,
}

/// geometry_msgs/Transform.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// geometry_msgs/TransformStamped.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub transform: Transform,
}

/// tf2_msgs/TFMessage (`/tf`, `/tf_static`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    pub transforms: Vec<TransformStamped>,
}

/// nav_msgs/MapMetaData.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MapMetaData {
    pub map_load_time: Time,
    pub resolution: f32,
    pub width: u32,
    pub height: u32,
    pub origin: Pose,
}

/// nav_msgs/OccupancyGrid.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OccupancyGrid {
    pub header: Header,
    pub info: MapMetaData,
    pub data: Vec<i8>,
}

impl From<json::OccupancyGrid> for OccupancyGrid {
    fn from(g: json::OccupancyGrid) -> Self {
        OccupancyGrid {
            header: g.header.into(),
            info: MapMetaData {
                map_load_time: g.info.map_load_time.into(),
                resolution: g.info.resolution,
                width: g.info.width,
                height: g.info.height,
                origin: g.info.origin.into(),
            },
            data: g.data,
        }
    }
}

impl From<json::Header> for Header {
    fn from(h: json::Header) -> Self {
        Header {
            stamp: h.stamp.into(),
            frame_id: h.frame_id,
        }
    }
}

/// nav_msgs/Path.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    pub header: Header,
    pub poses: Vec<PoseStamped>,
}

/// nav2_msgs/CostmapMetaData.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CostmapMetaData {
    pub map_load_time: Time,
    pub update_time: Time,
    pub layer: String,
    pub resolution: f32,
    pub size_x: u32,
    pub size_y: u32,
    pub origin: Pose,
}

/// nav2_msgs/Costmap.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Costmap {
    pub header: Header,
    pub metadata: CostmapMetaData,
    pub data: Vec<u8>,
}

impl From<json::Costmap> for Costmap {
    fn from(c: json::Costmap) -> Self {
        Costmap {
            header: c.header.into(),
            metadata: CostmapMetaData {
                map_load_time: c.metadata.map_load_time.into(),
                update_time: c.metadata.update_time.into(),
                layer: c.metadata.layer,
                resolution: c.metadata.resolution,
                size_x: c.metadata.size_x,
                size_y: c.metadata.size_y,
                origin: c.metadata.origin.into(),
            },
            data: c.data,
        }
    }
}

/// people_msgs/Person.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Person {
    pub name: String,
    pub position: Point,
    pub velocity: Point,
    pub reliability: f64,
    pub tagnames: Vec<String>,
    pub tags: Vec<String>,
}

/// people_msgs/People.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct People {
    pub header: Header,
    pub people: Vec<Person>,
}

/// diagnostic_msgs/KeyValue.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    pub key: String,
    pub value: String,
}

/// diagnostic_msgs/DiagnosticStatus (`level` is a `byte`: OK 0, WARN 1, ERROR 2, STALE 3).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    pub level: u8,
    pub name: String,
    pub message: String,
    pub hardware_id: String,
    pub values: Vec<KeyValue>,
}

/// diagnostic_msgs/DiagnosticArray.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    pub header: Header,
    pub status: Vec<DiagnosticStatus>,
}

/// nav2_msgs/action/ComputePathToPose, Jazzy: the goal.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputePathToPoseGoal {
    pub goal: PoseStamped,
    pub start: PoseStamped,
    pub planner_id: String,
    /// If false, the robot's current pose (TF) is the start.
    pub use_start: bool,
}

/// nav2_msgs/action/ComputePathToPose, Jazzy: the result.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputePathToPoseResult {
    pub path: Path,
    pub planning_time: Duration,
    pub error_code: u16,
    pub error_msg: String,
}

/// nav2_msgs/action/ComputePathToPose: the feedback, an empty message (IDL's placeholder
/// member for a struct without fields).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputePathToPoseFeedback {
    pub structure_needs_at_least_one_member: u8,
}

impl ros2_client::Message for Time {}
impl ros2_client::Message for OccupancyGrid {}
impl ros2_client::Message for Path {}
impl ros2_client::Message for Costmap {}
impl ros2_client::Message for People {}
impl ros2_client::Message for PoseArray {}
impl ros2_client::Message for TfMessage {}
impl ros2_client::Message for DiagnosticArray {}
impl ros2_client::Message for ComputePathToPoseGoal {}
impl ros2_client::Message for ComputePathToPoseResult {}
impl ros2_client::Message for ComputePathToPoseFeedback {}

/// The ROS type names (`package`, `type`) of the topics and the action.
pub fn type_name(package: &str, name: &str) -> MessageTypeName {
    MessageTypeName::new(package, name)
}

/// nav2_msgs/action/ComputePathToPose.
pub fn compute_path_to_pose() -> ActionTypeName {
    ActionTypeName::new("nav2_msgs", "ComputePathToPose")
}

/// rosgraph_msgs/Clock (`/clock`, simulated time).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}

impl ros2_client::Message for Clock {}

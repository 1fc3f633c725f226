//! The JSON scene (map, start, goal, people) in metres and radians, ROS conventions, and its validation.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

mod map_input;
pub use map_input::{MapInput, MapInputSchema, MapRef};

/// Largest |coordinate| of any position, metres: far beyond any building, small enough that
/// cell arithmetic stays exact in f64.
pub const MAX_COORD_M: f64 = 1.0e6;
/// Largest |yaw|, radians (any angle is accepted modulo 2π; this only refuses nonsense).
pub const MAX_YAW_RAD: f64 = 100.0;
/// Finest and coarsest map resolution, metres per cell.
pub const MIN_RESOLUTION_M: f64 = 1.0e-3;
pub const MAX_RESOLUTION_M: f64 = 100.0;
/// Largest map side, cells (the cell limit bounds the product too).
pub const MAX_SIDE_CELLS: u32 = 1 << 20;
/// Longest person id, bytes.
pub const MAX_ID_BYTES: usize = 128;

/// The map's origin: the world pose of the lower-left corner of cell (0, 0). Also accepted as
/// map_server's `[x, y, yaw]` (or `[x, y]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
#[schema(example = json!({"x": 0.0, "y": 0.0}))]
pub struct Origin {
    /// x in metres, map frame.
    #[schema(example = 0.0, minimum = -1.0e6, maximum = 1.0e6)]
    pub x: f64,
    /// y in metres, map frame.
    #[schema(example = 0.0, minimum = -1.0e6, maximum = 1.0e6)]
    pub y: f64,
    /// Rotation of the map about its origin, radians (ROS map_server's third origin value).
    /// Rotated maps are not supported yet: only 0 is accepted, anything else is a 422 rather
    /// than silently planning in the wrong frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = 0.0, minimum = 0.0, maximum = 0.0)]
    pub yaw: Option<f64>,
}

impl Origin {
    pub fn at(x: f64, y: f64) -> Self {
        Origin { x, y, yaw: None }
    }
}

/// The object form's fields (unknown ones are refused).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OriginFields {
    x: f64,
    y: f64,
    #[serde(default)]
    yaw: Option<f64>,
}

impl<'de> Deserialize<'de> for Origin {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{Error, MapAccess, SeqAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Origin;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an origin: {\"x\": …, \"y\": …} or map_server's [x, y, yaw]")
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<Origin, A::Error> {
                let o = OriginFields::deserialize(serde::de::value::MapAccessDeserializer::new(m))?;
                Ok(Origin {
                    x: o.x,
                    y: o.y,
                    yaw: o.yaw,
                })
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<Origin, A::Error> {
                let x = s
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(0, &self))?;
                let y = s
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(1, &self))?;
                let yaw = s.next_element()?;
                if s.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(A::Error::invalid_length(4, &self));
                }
                Ok(Origin { x, y, yaw })
            }
        }
        d.deserialize_any(V)
    }
}

/// The array form of an origin in the OpenAPI document.
fn origin_schema() -> utoipa::openapi::schema::Schema {
    use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, OneOfBuilder, Ref, Type};
    OneOfBuilder::new()
        .item(Ref::from_schema_name("Origin"))
        .item(
            ArrayBuilder::new()
                .description(Some("map_server's [x, y, yaw]: metres, metres, radians (yaw 0)"))
                .items(
                    ObjectBuilder::new()
                        .schema_type(Type::Number)
                        .minimum(Some(-1.0e6))
                        .maximum(Some(1.0e6)),
                )
                .min_items(Some(2))
                .max_items(Some(3)),
        )
        .description(Some(
            "World position of the lower-left corner of cell (0,0): an object or map_server's [x, y, yaw]",
        ))
        .build()
        .into()
}

/// A world pose: position in metres, yaw in radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"x": 3.5, "y": 3.5, "yaw": 0.0}))]
pub struct Pose {
    /// x in metres, map frame.
    #[schema(example = 3.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub x: f64,
    /// y in metres, map frame.
    #[schema(example = 3.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub y: f64,
    /// Heading in radians, counter-clockwise from +x (ROS REP 103).
    #[schema(example = 0.0, minimum = -100.0, maximum = 100.0)]
    pub yaw: f64,
}

crate::strict::objects_only!(Pose, "a pose {x, y, yaw}", serialize);

impl Pose {
    /// Its numbers within the schema's bounds (coordinates and heading), each error naming
    /// `field.x`, `field.y` or `field.yaw`: what a start is held to, for any pose a request sends.
    pub fn check(&self, field: &str) -> Result<(), SceneError> {
        coord(&format!("{field}.x"), self.x)?;
        coord(&format!("{field}.y"), self.y)?;
        yaw(&format!("{field}.yaw"), self.yaw)
    }
}

/// The goal: a position and, optionally, the heading the robot must end in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"x": 15.5, "y": 15.5}))]
pub struct Goal {
    /// x in metres, map frame.
    #[schema(example = 15.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub x: f64,
    /// y in metres, map frame.
    #[schema(example = 15.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub y: f64,
    /// Optional final heading in radians; when given, the goal is reached only in the lattice
    /// heading nearest to it, otherwise in any heading.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = 1.57, minimum = -100.0, maximum = 100.0)]
    pub yaw: Option<f64>,
}

crate::strict::objects_only!(Goal, "a goal {x, y, yaw?}", serialize);

/// Largest |velocity component| of a person, m/s: faster than anyone runs indoors.
pub const MAX_SPEED_MPS: f64 = 10.0;

/// A person: position, the direction they face and, optionally, their velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"x": 15.5, "y": 17.5, "yaw": 1.57, "id": "p1"}))]
pub struct Person {
    /// x in metres, map frame.
    #[schema(example = 15.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub x: f64,
    /// y in metres, map frame.
    #[schema(example = 17.5, minimum = -1.0e6, maximum = 1.0e6)]
    pub y: f64,
    /// The direction the person faces, radians counter-clockwise from +x.
    #[schema(example = 1.57, minimum = -100.0, maximum = 100.0)]
    pub yaw: f64,
    /// Velocity along x, m/s, map frame (a tracker's estimate). Default 0: standing.
    #[serde(default, skip_serializing_if = "is_zero")]
    #[schema(example = 0.0, minimum = -10.0, maximum = 10.0)]
    pub vx: f64,
    /// Velocity along y, m/s, map frame. Default 0: standing.
    #[serde(default, skip_serializing_if = "is_zero")]
    #[schema(example = 0.0, minimum = -10.0, maximum = 10.0)]
    pub vy: f64,
    /// Optional caller-chosen identifier, echoed back in nothing but kept for the caller's bookkeeping.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = "p1", max_length = 128)]
    pub id: Option<String>,
}

crate::strict::objects_only!(Person, "a person {x, y, yaw, vx?, vy?, id?}", serialize);

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// People moving faster than this (m/s) are walking: they neither queue nor stand in a group,
/// and their own frame follows their velocity.
pub const WALKING_MIN_SPEED: f64 = 0.2;

impl Person {
    /// A person standing at (x, y) facing `yaw`.
    pub fn at(x: f64, y: f64, yaw: f64) -> Person {
        Person {
            x,
            y,
            yaw,
            vx: 0.0,
            vy: 0.0,
            id: None,
        }
    }

    pub fn position(&self) -> crate::geometry::Vec2 {
        crate::geometry::Vec2::new(self.x, self.y)
    }

    pub fn velocity(&self) -> crate::geometry::Vec2 {
        crate::geometry::Vec2::new(self.vx, self.vy)
    }

    pub fn speed(&self) -> f64 {
        self.vx.hypot(self.vy)
    }

    /// Whether the person is walking (faster than [`WALKING_MIN_SPEED`]) rather than standing:
    /// the one definition the features and every norm read.
    pub fn is_walking(&self) -> bool {
        self.speed() > WALKING_MIN_SPEED
    }
}

/// Occupancy map, laid out as ROS nav_msgs/OccupancyGrid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"width": 30, "height": 30, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}}))]
pub struct MapSpec {
    /// Width in cells (along x).
    #[schema(example = 30, minimum = 1, maximum = 1048576)]
    pub width: u32,
    /// Height in cells (along y).
    #[schema(example = 30, minimum = 1, maximum = 1048576)]
    pub height: u32,
    /// Cell size in metres per cell, 0.001 to 100.
    #[schema(example = 1.0, minimum = 0.001, maximum = 100.0)]
    pub resolution: f64,
    /// World position of the lower-left corner of cell (0,0). Cell (i, j) has its centre at
    /// origin + ((i+0.5)·r, (j+0.5)·r).
    #[serde(default = "Origin::zero")]
    #[schema(schema_with = origin_schema)]
    pub origin: Origin,
    /// Optional occupancy, row-major from the bottom row (index i + j·width): −1 unknown,
    /// 0..100 occupancy, ≥ 65 is an obstacle. Absent means an all-free map.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null), schema_with = occupancy_schema)]
    pub data: Option<Vec<i8>>,
}

crate::strict::objects_only!(
    MapSpec,
    "a map {width, height, resolution, origin?, data?}",
    serialize
);

fn occupancy_schema() -> utoipa::openapi::schema::Array {
    use utoipa::openapi::KnownFormat;
    use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, SchemaFormat, SchemaType, Type};
    ArrayBuilder::new()
        .schema_type(SchemaType::from_iter([Type::Array, Type::Null]))
        .description(Some(
            "Optional occupancy, row-major from the bottom row (index i + j·width): −1 unknown, 0..100 occupancy, ≥ 65 is an obstacle. Absent means an all-free map.",
        ))
        // null: a valid example must fit the example map's 30×30, too long to show here
        .examples([serde_json::Value::Null])
        .items(
            ObjectBuilder::new()
                .schema_type(Type::Integer)
                .format(Some(SchemaFormat::KnownFormat(KnownFormat::Int32)))
                .minimum(Some(-1))
                .maximum(Some(100)),
        )
        .build()
}

impl Origin {
    fn zero() -> Self {
        Origin::at(0.0, 0.0)
    }
}

impl MapSpec {
    /// The stand-in for a stored map a request names, until the store supplies it: 0×0, which
    /// validation refuses, so it can never be planned on.
    pub fn unresolved() -> MapSpec {
        MapSpec {
            width: 0,
            height: 0,
            resolution: 1.0,
            origin: Origin::zero(),
            data: None,
        }
    }
}

/// A scene: the map, the robot's start, its goal and the people around it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct Scene {
    /// The occupancy map.
    pub map: MapSpec,
    /// Start pose; its heading is snapped to the nearest of the 8 lattice headings.
    pub start: Pose,
    /// Goal position and optional heading.
    pub goal: Goal,
    /// People in the scene; every person is a physical obstacle for every planner.
    #[serde(default)]
    #[schema(example = json!([{"x": 15.5, "y": 17.5, "yaw": 1.57}, {"x": 15.5, "y": 19.5, "yaw": 1.57}]))]
    pub people: Vec<Person>,
    /// Whether unknown cells (−1) are traversable. Default true.
    #[serde(default = "default_true")]
    #[schema(example = true)]
    pub allow_unknown: bool,
}

crate::strict::objects_only!(
    Scene,
    "a scene {map, start, goal, people?, allow_unknown?}",
    serialize
);

fn default_true() -> bool {
    true
}

/// Occupancy value from which a cell is an obstacle (nav2's default occupied threshold 0.65).
pub const OCCUPIED_THRESHOLD: i8 = 65;
/// Default radius within which a person blocks cells, metres.
pub const DEFAULT_PERSON_RADIUS: f64 = 0.25;

/// A scene that failed validation: which field, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct SceneError {
    /// Dotted path of the offending field, e.g. `start.x` or `map.data`.
    pub field: String,
    /// What is wrong with it.
    pub message: String,
    /// For the failures a robot acts on (Nav2's START_OCCUPIED and the like): which one.
    pub code: Option<SceneCode>,
}

/// The scene failures a caller handles by code rather than by reading the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneCode {
    /// The start lies outside the map.
    StartOffMap,
    /// The goal lies outside the map.
    GoalOffMap,
    /// The start lies in a blocked cell (an obstacle or within robot_radius of one).
    StartOccupied,
    /// The goal lies in a blocked cell and no free cell within the tolerance can be reached.
    GoalOccupied,
}

impl SceneError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError {
            field: field.into(),
            message: message.into(),
            code: None,
        }
    }

    /// The same error, marked as the failure `code`.
    pub fn coded(mut self, code: SceneCode) -> Self {
        self.code = Some(code);
        self
    }
}

fn finite(field: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::new(field, "must be a finite number"))
    }
}

fn within(field: &str, v: f64, bound: f64, unit: &str) -> Result<(), SceneError> {
    finite(field, v)?;
    if v.abs() <= bound {
        Ok(())
    } else {
        Err(SceneError::new(
            field,
            format!("must be between −{bound} and {bound} {unit}"),
        ))
    }
}

fn coord(field: &str, v: f64) -> Result<(), SceneError> {
    within(field, v, MAX_COORD_M, "m")
}

fn yaw(field: &str, v: f64) -> Result<(), SceneError> {
    within(field, v, MAX_YAW_RAD, "rad")
}

/// A borrowed scene: what validation and the grid read, without copying the map (a plan
/// request holds its scene's parts and is planned through this view).
#[derive(Debug, Clone, Copy)]
pub struct SceneRef<'a> {
    pub map: &'a MapSpec,
    pub start: Pose,
    pub goal: Goal,
    pub people: &'a [Person],
    pub allow_unknown: bool,
}

impl Scene {
    /// The scene as a borrowed view.
    pub fn view(&self) -> SceneRef<'_> {
        SceneRef {
            map: &self.map,
            start: self.start,
            goal: self.goal,
            people: &self.people,
            allow_unknown: self.allow_unknown,
        }
    }

    /// See [`SceneRef::validate_numbers`].
    pub fn validate_numbers(&self) -> Result<(), SceneError> {
        self.view().validate_numbers()
    }
}

impl SceneRef<'_> {
    /// Checks everything that does not need the grid: finite numbers, positive resolution,
    /// data length. Geometry checks (start/goal on the map and free) happen in `Grid::build`.
    pub fn validate_numbers(&self) -> Result<(), SceneError> {
        let m = self.map;
        if m.width == 0 {
            return Err(SceneError::new("map.width", "must be at least 1"));
        }
        if m.height == 0 {
            return Err(SceneError::new("map.height", "must be at least 1"));
        }
        for (field, side) in [("map.width", m.width), ("map.height", m.height)] {
            if side > MAX_SIDE_CELLS {
                return Err(SceneError::new(
                    field,
                    format!("must be at most {MAX_SIDE_CELLS}"),
                ));
            }
        }
        finite("map.resolution", m.resolution)?;
        if !(MIN_RESOLUTION_M..=MAX_RESOLUTION_M).contains(&m.resolution) {
            return Err(SceneError::new(
                "map.resolution",
                format!("must be between {MIN_RESOLUTION_M} and {MAX_RESOLUTION_M} m per cell"),
            ));
        }
        coord("map.origin.x", m.origin.x)?;
        coord("map.origin.y", m.origin.y)?;
        if let Some(y) = m.origin.yaw {
            finite("map.origin.yaw", y)?;
            if y != 0.0 {
                return Err(SceneError::new(
                    "map.origin.yaw",
                    "rotated maps are not supported: give the map in a frame whose axes are the grid's (origin yaw 0)",
                ));
            }
        }
        if let Some(d) = &m.data {
            let cells = m.width as u64 * m.height as u64;
            if d.len() as u64 != cells {
                return Err(SceneError::new(
                    "map.data",
                    format!("has {} values but width·height is {}", d.len(), cells),
                ));
            }
            if let Some(k) = d.iter().position(|&v| !(-1..=100).contains(&v)) {
                return Err(SceneError::new(
                    format!("map.data[{k}]"),
                    "must be −1 (unknown) or 0..100",
                ));
            }
        }
        coord("start.x", self.start.x)?;
        coord("start.y", self.start.y)?;
        yaw("start.yaw", self.start.yaw)?;
        coord("goal.x", self.goal.x)?;
        coord("goal.y", self.goal.y)?;
        if let Some(y) = self.goal.yaw {
            yaw("goal.yaw", y)?;
        }
        for (k, p) in self.people.iter().enumerate() {
            coord(&format!("people[{k}].x"), p.x)?;
            coord(&format!("people[{k}].y"), p.y)?;
            yaw(&format!("people[{k}].yaw"), p.yaw)?;
            within(&format!("people[{k}].vx"), p.vx, MAX_SPEED_MPS, "m/s")?;
            within(&format!("people[{k}].vy"), p.vy, MAX_SPEED_MPS, "m/s")?;
            if p.id.as_ref().is_some_and(|id| id.len() > MAX_ID_BYTES) {
                return Err(SceneError::new(
                    format!("people[{k}].id"),
                    format!("must be at most {MAX_ID_BYTES} bytes"),
                ));
            }
        }
        Ok(())
    }
}

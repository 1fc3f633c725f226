//! Stage 0 of a plan, what it is asked: the request's types (a scene plus the planner and its
//! knobs), its batch of plans on one scene, and the paper's point robot.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::kind::PlannerKind;
use super::knobs::PlanParams;
pub use super::ros::{OutputFormat, RosOptions};
use crate::scene::{Goal, MapInput, MapInputSchema, Person, Pose, Scene, SceneRef};

impl PlanParams {
    /// The paper's robot, a point on the lattice it was trained on: no radius, no inflation,
    /// reverse moves at the forward cost, the goal cell or nothing, and the paper's optimal A*
    /// (ε = 0). The evaluation sets are judged with it (they are the training's scenes), so
    /// their figures are the models'.
    pub fn point_robot() -> PlanParams {
        PlanParams {
            robot_radius: Some(0.0),
            inflation_radius: Some(0.0),
            reverse_penalty: Some(1.0),
            cost_travel_multiplier: Some(0.0),
            goal_tolerance: Some(0.0),
            suboptimality: Some(0.0),
            ..PlanParams::default()
        }
    }

    /// These params with the point robot's motion and footprint where they leave them unset.
    pub fn or_point_robot(mut self) -> PlanParams {
        let p = PlanParams::point_robot();
        self.robot_radius = self.robot_radius.or(p.robot_radius);
        self.inflation_radius = self.inflation_radius.or(p.inflation_radius);
        self.reverse_penalty = self.reverse_penalty.or(p.reverse_penalty);
        self.cost_travel_multiplier = self.cost_travel_multiplier.or(p.cost_travel_multiplier);
        self.goal_tolerance = self.goal_tolerance.or(p.goal_tolerance);
        self.suboptimality = self.suboptimality.or(p.suboptimality);
        self
    }
}

/// A plan request: a [`Scene`] plus the options of one plan. On the wire the scene's fields and
/// the options sit side by side in one object (`{"map": …, "start": …, "planner": …}`), exactly
/// as `GET /v1/scenes/{name}` returns a scene, so a scene becomes a request by adding options.
///
/// Read through its wire form, [`PlanRequestSchema`], the one list of its fields (it is also the
/// OpenAPI schema): `#[serde(flatten)]` of the scene would buffer the whole body, `map.data`
/// included, as untyped values before typing it, and could not refuse unknown fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "PlanRequestSchema")]
pub struct PlanRequest {
    /// The scene: map, start, goal, people, allow_unknown.
    #[serde(flatten)]
    pub scene: Scene,
    /// Planner: astar, proxemic, oracle or hplsv (default).
    pub planner: PlannerKind,
    /// Model id for hplsv; default: each scenario's default model. Other planners refuse it (422).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Optional knobs.
    pub params: PlanParams,
    /// Also return the per-cell social cost map.
    pub include_cost_map: bool,
    /// Which shapes the response carries (`nav_msgs` adds ROS-shaped path and grid).
    pub output: OutputFormat,
    /// Options of the ROS-shaped output.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ros: Option<RosOptions>,
    /// The path the robot is following, to keep while it is still good (see the wire field).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub previous_path: Vec<Pose>,
    /// When the scene named a stored map (`"map": {"name": …}`): its name, until the map store
    /// puts the map into `scene.map` (`resolve_map`). A request still naming a map cannot plan.
    #[serde(skip)]
    pub map_name: Option<String>,
    /// In-process callers only (the ROS node reading Nav2's costmap): the map's cells as Nav2
    /// costs (nav2_msgs/Costmap data, row-major like `map.data`), used as the static layer as
    /// they are — no second inflation: 254 lethal, 253 inscribed, 1–252 a cost to cross, 255
    /// unknown (free with `allow_unknown`, lethal without). Not on the wire.
    #[serde(skip)]
    pub nav2_costs: Option<std::sync::Arc<[u8]>>,
}

// The fields of the wire forms, each stated once: a plan request is a scene's fields and one
// plan's options side by side; a batch is the scene's fields and a list of options.
/// Declares a wire struct whose body starts with the field groups it names — `scene;` (map,
/// start, goal, people, allow_unknown) and/or `options;` (planner, model, params,
/// include_cost_map, output, ros) — followed by its own fields.
macro_rules! plan_wire {
    ($(#[$m:meta])* struct $name:ident { $($body:tt)* }) => {
        plan_wire!(@munch [$(#[$m])*] $name [] $($body)*);
    };
    (@munch [$($m:tt)*] $name:ident [$($acc:tt)*] scene; $($rest:tt)*) => {
        plan_wire!(@munch [$($m)*] $name [$($acc)*
            /// The occupancy map, or the name of a stored map (`{"name": "lobby"}`, see `PUT /v1/maps/{name}`).
            #[schema(value_type = MapInputSchema)]
            map: MapInput,
            /// Start pose; its heading is snapped to the nearest of the 8 lattice headings.
            start: Pose,
            /// Goal position and optional heading.
            goal: Goal,
            /// People in the scene; each is an obstacle for every planner.
            #[serde(default)]
            #[schema(example = json!([{"x": 15.5, "y": 17.5, "yaw": 1.57}, {"x": 15.5, "y": 19.5, "yaw": 1.57}]))]
            people: Vec<Person>,
            /// Whether unknown cells (−1) are traversable. Default true.
            #[serde(default = "default_allow_unknown")]
            #[schema(example = true)]
            allow_unknown: bool,
        ] $($rest)*);
    };
    (@munch [$($m:tt)*] $name:ident [$($acc:tt)*] options; $($rest:tt)*) => {
        plan_wire!(@munch [$($m)*] $name [$($acc)*
            /// Planner: astar, proxemic, oracle or hplsv (default).
            #[serde(default)]
            planner: PlannerKind,
            /// Model id for hplsv; default: each scenario's default model. Other planners refuse it (422).
            #[serde(default)]
            #[schema(example = "queue-v8")]
            model: Option<String>,
            /// Optional knobs.
            #[serde(default)]
            params: PlanParams,
            /// Also return the per-cell social cost map.
            #[serde(default)]
            #[schema(example = false)]
            include_cost_map: bool,
            /// `poses` (default) or `nav_msgs`: also the path as nav_msgs/Path and, with
            /// `include_cost_map`, the cost as a nav_msgs/OccupancyGrid in Nav2 cost values.
            #[serde(default)]
            output: OutputFormat,
            /// Options of the `nav_msgs` output: frame id, stamp, turn-in-place poses.
            #[serde(default, deserialize_with = "present")]
            #[schema(value_type = RosOptions)]
            ros: Option<RosOptions>,
            /// The path the robot is following, as an earlier response gave it (its `path`, at
            /// most 200,000 poses, each on the map): the plan keeps what is left of it, from the pose
            /// at the start, while it is still free and a new path is not cheaper by
            /// `params.switch_margin` (`kept_previous` says which), so that a robot replanning
            /// in a loop does not swap between near-equal paths. Empty (default): always new.
            #[serde(default)]
            #[schema(example = json!([]))]
            previous_path: Vec<Pose>,
        ] $($rest)*);
    };
    (@munch [$($m:tt)*] $name:ident [$($acc:tt)*] $($rest:tt)*) => {
        $($m)*
        pub struct $name { $($acc)* $($rest)* }
    };
}

/// Gives a type parsed through a wire struct that struct's OpenAPI schema, under the type's
/// own name: what is documented is what is parsed.
macro_rules! wire_schema {
    ($t:ident, $wire:ident) => {
        impl utoipa::PartialSchema for $t {
            fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
                <$wire as utoipa::PartialSchema>::schema()
            }
        }

        impl utoipa::ToSchema for $t {
            fn name() -> std::borrow::Cow<'static, str> {
                stringify!($t).into()
            }

            fn schemas(
                schemas: &mut Vec<(
                    String,
                    utoipa::openapi::RefOr<utoipa::openapi::schema::Schema>,
                )>,
            ) {
                <$wire as utoipa::ToSchema>::schemas(schemas)
            }
        }
    };
}

// The wire form of `PlanRequest` and its OpenAPI schema: each value is typed as it is read
// (`map.data` goes straight into its i8s).
plan_wire! {
    /// A plan request: a scene (map, start, goal, people, allow_unknown) plus the options of one
    /// plan, side by side in one object. Unknown fields are a 422.
    #[derive(Deserialize, ToSchema)]
    #[serde(remote = "Self", deny_unknown_fields)]
    #[schema(as = PlanRequest)]
    struct PlanRequestSchema {
        scene;
        options;
    }
}

crate::strict::objects_only!(
    PlanRequestSchema,
    "a plan request: a scene's fields and the plan's options"
);

fn default_allow_unknown() -> bool {
    true
}

/// A field that may be absent but, when given, is not null.
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

impl From<PlanRequestSchema> for PlanRequest {
    fn from(w: PlanRequestSchema) -> PlanRequest {
        let mut req = scene_request(w.map, w.start, w.goal, w.people, w.allow_unknown);
        req.set_options(&PlanOptions {
            planner: w.planner,
            model: w.model,
            params: w.params,
            include_cost_map: w.include_cost_map,
            output: w.output,
            ros: w.ros,
            previous_path: w.previous_path,
        });
        req
    }
}

/// A request for a wire scene with every option at its default (a named map stays a name).
fn scene_request(
    map: MapInput,
    start: Pose,
    goal: Goal,
    people: Vec<Person>,
    allow_unknown: bool,
) -> PlanRequest {
    let (map, map_name) = match map {
        MapInput::Inline(m) => (m, None),
        MapInput::Named(n) => (crate::scene::MapSpec::unresolved(), Some(n)),
    };
    let scene = Scene {
        map,
        start,
        goal,
        people,
        allow_unknown,
    };
    PlanRequest {
        map_name,
        ..PlanRequest::from_scene(scene, PlannerKind::default())
    }
}

plan_wire! {
    /// One plan's options in a batch: a plan request's fields other than the scene's. Unknown
    /// fields are a 422.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
    #[serde(remote = "Self", deny_unknown_fields)]
    #[schema(example = json!({"planner": "hplsv", "params": {"w": 10.0}, "include_cost_map": true}))]
    struct PlanOptions {
        options;
    }
}

/// The fields of one plan's options, as the wire names them (`PlanOptions`'s, which the
/// OpenAPI test compares with this): a batch names a bad one under `plans[i]`.
pub const PLAN_OPTION_FIELDS: [&str; 7] = [
    "planner",
    "model",
    "params",
    "include_cost_map",
    "output",
    "ros",
    "previous_path",
];

crate::strict::objects_only!(
    PlanOptions,
    "one plan's options {planner?, model?, params?, include_cost_map?, output?, ros?, previous_path?}",
    serialize
);

/// The most plans one batch may ask for: every built-in planner, each twice (say, with and
/// without the cost map).
pub const MAX_BATCH_PLANS: usize = 8;

plan_wire! {
    /// A batch of plans on one scene: the scene's fields, as in a plan request, and `plans`,
    /// the options of each plan. The scene (and its map) is sent and read once for all of them.
    /// Unknown fields are a 422.
    #[derive(Deserialize, ToSchema)]
    #[serde(remote = "Self", deny_unknown_fields)]
    #[schema(as = PlanBatch)]
    struct PlanBatchSchema {
        scene;
        /// The plans, in the order the response lists them (1 to 8).
        #[serde(deserialize_with = "batch_plans")]
        #[schema(schema_with = batch_plans_schema)]
        plans: Vec<PlanOptions>,
    }
}

crate::strict::objects_only!(
    PlanBatchSchema,
    "a batch of plans: a scene's fields and `plans`, a list of plan options"
);

/// `plans`, refused (naming the field) unless it has 1 to [`MAX_BATCH_PLANS`] items.
fn batch_plans<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<PlanOptions>, D::Error> {
    let plans = Vec::<PlanOptions>::deserialize(d)?;
    if plans.is_empty() || plans.len() > MAX_BATCH_PLANS {
        return Err(serde::de::Error::custom(format!(
            "{} plans; a batch has 1 to {MAX_BATCH_PLANS}",
            plans.len()
        )));
    }
    Ok(plans)
}

/// `plans`: 1 to [`MAX_BATCH_PLANS`] plan options (the bound `batch_plans` checks).
fn batch_plans_schema() -> utoipa::openapi::schema::Array {
    use utoipa::openapi::schema::ArrayBuilder;
    ArrayBuilder::new()
        .items(utoipa::openapi::Ref::from_schema_name("PlanOptions"))
        .min_items(Some(1))
        .max_items(Some(MAX_BATCH_PLANS))
        .description(Some(format!(
            "The plans, in the order the response lists them (1 to {MAX_BATCH_PLANS})."
        )))
        .examples([serde_json::json!([
            {"planner": "astar"},
            {"planner": "hplsv", "include_cost_map": true}
        ])])
        .build()
}

/// A batch of plans on one scene: `base` is the scene (its options unused), each of `plans`
/// one plan's options (1 to [`MAX_BATCH_PLANS`] of them when read from the wire).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanBatch {
    pub base: PlanRequest,
    pub plans: Vec<PlanOptions>,
}

impl<'de> Deserialize<'de> for PlanBatch {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = <PlanBatchSchema as Deserialize>::deserialize(d)?;
        Ok(PlanBatch {
            base: scene_request(w.map, w.start, w.goal, w.people, w.allow_unknown),
            plans: w.plans,
        })
    }
}

wire_schema!(PlanBatch, PlanBatchSchema);

impl PlanBatch {
    /// The request of plan `i`: the scene with that plan's options.
    pub fn request(&self, i: usize) -> PlanRequest {
        let mut req = self.base.clone();
        req.set_options(&self.plans[i]);
        req
    }
}

wire_schema!(PlanRequest, PlanRequestSchema);

impl PlanRequest {
    /// A request for `scene` with everything else at its default.
    pub fn from_scene(scene: Scene, planner: PlannerKind) -> Self {
        PlanRequest {
            scene,
            planner,
            model: None,
            params: PlanParams::default(),
            include_cost_map: false,
            output: OutputFormat::Poses,
            ros: None,
            previous_path: Vec::new(),
            map_name: None,
            nav2_costs: None,
        }
    }

    /// Sets every option of one plan (planner, model, params, cost map, output) from `o`.
    pub fn set_options(&mut self, o: &PlanOptions) {
        self.planner = o.planner;
        self.model = o.model.clone();
        self.params = o.params.clone();
        self.include_cost_map = o.include_cost_map;
        self.output = o.output;
        self.ros = o.ros.clone();
        self.previous_path = o.previous_path.clone();
    }

    /// The request's scene as a borrowed view (no copy of the map).
    pub fn view(&self) -> SceneRef<'_> {
        self.scene.view()
    }
}

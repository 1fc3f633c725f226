//! The plan knobs (`params.*`), each declared once: its type, default, range, unit, the
//! planners that read it and its documentation. From the one declaration come the request
//! type's field and schema (`PlanParams`), the range in the OpenAPI document and in the 422
//! check, the default the check applies, and `GET /v1/params`, which the page reads its
//! defaults from. A knob's default in words (`said`) is one the plan decides (a model card's,
//! a planner's); a number's default is the constant the core uses, named here.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::kind::PlannerKind;
use super::params::{DEFAULT_SWITCH_MARGIN, MAX_REUSE_WITHIN_M};
use crate::range::Range;
use crate::scene::SceneError;
use crate::social::proxemic::ProxemicParams;

/// `params.layers`: an array of the registered scenarios' names (the parser's own list).
fn layers_schema() -> utoipa::openapi::schema::Array {
    use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, SchemaType, Type};
    ArrayBuilder::new()
        .schema_type(SchemaType::from_iter([Type::Array, Type::Null]))
        .items(
            ObjectBuilder::new()
                .schema_type(Type::String)
                .enum_values(Some(crate::scenario::names())),
        )
        .description(Some(
            "The scenarios whose layers apply, in any order. Default: every registered one (see\n`GET /v1/scenarios`).",
        ))
        .examples([serde_json::json!(["queue", "groups"])])
        .build()
}

/// Which navigation heuristic the search uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
#[schema(example = "obstacle_aware")]
pub enum HeuristicKind {
    /// The 2-D cost-to-goal over the cells the robot fits in (lazy, cached per map and goal),
    /// raised near the goal to the exact free-space lattice cost, turns and reverse moves
    /// included (a table per resolution and motion).
    #[default]
    ObstacleAware,
    /// The 2-D cost-to-goal alone, without the turn table: what the table saves, measured.
    ObstacleAware2d,
    /// The straight-line distance.
    Euclidean,
}

impl HeuristicKind {
    /// Whether the search reads the 2-D field.
    pub fn uses_field(self) -> bool {
        !matches!(self, HeuristicKind::Euclidean)
    }

    /// Whether the search reads the turn table.
    pub fn uses_turns(self) -> bool {
        self == HeuristicKind::ObstacleAware
    }
}

/// A knob's default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum KnobDefault {
    Number(f64),
    Integer(u64),
    Flag(bool),
    /// A string knob's value (an enum's).
    Text(&'static str),
    /// Decided by the plan (a model card's, a planner's), in words.
    #[serde(skip)]
    Said(&'static str),
}

/// Which planners read a knob: said by the planners' traits, so that a planner registered later
/// reads the knobs of its kind without an edit here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Readers {
    /// Every planner (the search's, the robot's).
    Every,
    /// The planners that add a social cost (`Planner::social`).
    Social,
    /// The learned planners (`Planner::learned`).
    Learned,
    /// The planners named.
    Only(&'static [&'static str]),
}

impl Readers {
    /// Whether `planner` reads the knob.
    pub fn reads(self, planner: PlannerKind) -> bool {
        let p = planner.planner();
        match self {
            Readers::Every => true,
            Readers::Social => p.social(),
            Readers::Learned => p.learned(),
            Readers::Only(names) => names.contains(&p.name()),
        }
    }

    /// The registered planners that read the knob, in registry order.
    pub fn planners(self) -> Vec<PlannerKind> {
        PlannerKind::all()
            .into_iter()
            .filter(|&p| self.reads(p))
            .collect()
    }
}

/// Every planner.
pub const ALL: Readers = Readers::Every;
/// The planners with a social cost.
pub const SOCIAL: Readers = Readers::Social;
/// hplsv, and any other learned planner.
pub const HPLSV: Readers = Readers::Learned;
/// The proxemic baseline alone.
pub const PROXEMIC: Readers = Readers::Only(&[super::planners::proxemic::NAME]);

/// One knob as declared.
#[derive(Debug, Clone, Copy)]
pub struct Knob {
    pub name: &'static str,
    /// Its JSON type: `number`, `integer`, `boolean` or `string`.
    pub kind: &'static str,
    pub default: KnobDefault,
    /// The values it may take (numbers); for integers, the schema's bounds (a request is held
    /// to the server's own caps).
    pub range: Option<Range>,
    /// Its unit, or "" for none.
    pub unit: &'static str,
    pub read_by: Readers,
    /// Its documentation, as the schema gives it.
    pub doc: &'static str,
    /// Whether a plan's `params` echo carries it (its declaration's `echo` clause).
    pub echoed: bool,
}

impl Knob {
    /// The value given when it is in range, or the default; a 422 naming `params.<name>`
    /// beyond the range. For a number knob with a number default.
    pub fn number(&self, v: Option<f64>) -> Result<f64, SceneError> {
        let KnobDefault::Number(d) = self.default else {
            panic!("params.{} has no number default", self.name);
        };
        Ok(self.checked(v)?.unwrap_or(d))
    }

    /// The value given when it is in range (or absent); a 422 naming `params.<name>` beyond.
    pub fn checked(&self, v: Option<f64>) -> Result<Option<f64>, SceneError> {
        let r = self
            .range
            .unwrap_or_else(|| panic!("params.{} has no range", self.name));
        r.check(&format!("params.{}", self.name), v)
    }

    /// A flag's value, or its default.
    pub fn flag(&self, v: Option<bool>) -> bool {
        let KnobDefault::Flag(d) = self.default else {
            panic!("params.{} is not a flag", self.name);
        };
        v.unwrap_or(d)
    }

    /// An integer knob's default.
    pub fn integer_default(&self) -> u64 {
        let KnobDefault::Integer(d) = self.default else {
            panic!("params.{} has no integer default", self.name);
        };
        d
    }
}

/// The JSON type of a knob's Rust type.
pub trait KnobType {
    const KIND: &'static str;
}
impl KnobType for f64 {
    const KIND: &'static str = "number";
}
impl KnobType for u64 {
    const KIND: &'static str = "integer";
}
impl KnobType for bool {
    const KIND: &'static str = "boolean";
}
impl KnobType for HeuristicKind {
    const KIND: &'static str = "string";
}

pub const fn number(x: f64) -> KnobDefault {
    KnobDefault::Number(x)
}
pub const fn integer(x: u64) -> KnobDefault {
    KnobDefault::Integer(x)
}
pub const fn flag(x: bool) -> KnobDefault {
    KnobDefault::Flag(x)
}
pub const fn text(x: &'static str) -> KnobDefault {
    KnobDefault::Text(x)
}
pub const fn said(x: &'static str) -> KnobDefault {
    KnobDefault::Said(x)
}
pub const fn closed(min: f64, max: f64) -> Option<Range> {
    Some(Range::closed(min, max))
}
pub const fn above(min: f64, max: f64) -> Option<Range> {
    Some(Range::above(min, max))
}

/// Declares knobs: the struct of their `Option` fields (documented, with their schema
/// examples) followed by the fields after `..` as written, a `knob::<name>` constant for each,
/// `$list`, every one in order, and the echo struct: for each knob with an `echo` clause a
/// field of that type carrying the clause's doc and attributes, in declaration order, followed
/// by the echo struct's own fields after `..`. A knob without one is not echoed (the reason
/// beside its declaration).
#[macro_export]
#[doc(hidden)]
macro_rules! hplsv_knobs {
    (@echoed) => { false };
    (@echoed $t:ty) => { true };
    (
        $(#[$smeta:meta])*
        pub struct $S:ident / $list:ident / $module:ident {
            $(
                $(#[doc = $doc:literal])*
                $name:ident: $ty:ty = $default:expr, range $range:expr, unit $unit:literal,
                    example $ex:literal, read_by $readers:expr
                    $(, echo $ety:ty { $(#[$ea:meta])* })?;
            )*
            ..
            $($extra:tt)*
        }
        $(#[$umeta:meta])*
        pub struct $U:ident {
            ..
            $($uextra:tt)*
        }
    ) => {
        $(#[$smeta])*
        pub struct $S {
            $(
                $(#[doc = $doc])*
                #[schema(example = $ex)]
                pub $name: Option<$ty>,
            )*
            $($extra)*
        }

        $(#[$umeta])*
        pub struct $U {
            $($(
                $(#[$ea])*
                pub $name: $ety,
            )?)*
            $($uextra)*
        }

        /// Each knob's declaration by name.
        #[allow(non_upper_case_globals)]
        pub mod $module {
            #[allow(unused_imports)]
            use super::*;
            $(
                pub const $name: $crate::planner::Knob = $crate::planner::Knob {
                    name: stringify!($name),
                    kind: <$ty as $crate::planner::KnobType>::KIND,
                    default: $default,
                    range: $range,
                    unit: $unit,
                    read_by: $readers,
                    doc: concat!($($doc, "\n"),*),
                    echoed: $crate::hplsv_knobs!(@echoed $($ety)?),
                };
            )*
        }

        /// Every knob, in declaration order.
        pub const $list: &[$crate::planner::Knob] = &[$($module::$name),*];
    };
}

hplsv_knobs! {
    /// Optional knobs of one plan; every one has a documented default. Each scenario's own knobs
    /// are the object `params.<scenario>` (e.g. `params.queue.margin`); any other field is a 422.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
    #[schema(example = json!({"w": 10.0, "k_thresh": 0.5, "queue": {"margin": 0.5}}))]
    pub struct PlanParams / KNOBS / knob {
        /// Weight of the social objective. Default: the model card's for hplsv, 100 for oracle, 5 for proxemic.
        w: f64 = said("the model card's for hplsv, 100 for oracle, 5 for proxemic"), range closed(0.0, 1.0e6), unit "", example 10.0, read_by SOCIAL, echo f64 {
            /// Social weight.
            #[schema(example = 10.0)]
        };
        /// Social heuristic threshold: h_s = c_s when c_s > k_thresh, in place of the heuristic's
        /// per-cell floor of the social cost. Default: off (the floor guides the search), but for
        /// hplsv's space-time plans, where the model card's is used.
        k_thresh: f64 = said("off (the floor guides the search), but for hplsv's space-time plans, the model card's"), range closed(0.0, 1.0), unit "", example 0.5, read_by SOCIAL, echo Option<f64> {
            /// Social heuristic threshold, or null when off.
            #[schema(example = 0.5)]
        };
        // not echoed: each model's own is in `models` (the card's, or the request's)
        /// Penalty per zone step the model was trained with (hplsv only). Default: the model card's.
        k_s: f64 = said("the model card's"), range above(0.0, 1000.0), unit "", example 1.0, read_by HPLSV;
        // below 1: a floor of 1 would price nothing, which `planner: "astar"` says more plainly
        /// The learned cost's noise floor (hplsv only): c_s is max(0, c − c_floor)/(1 − c_floor) of
        /// the model's c, so the faint cost a network leaves round people neither lengthens paths
        /// nor widens the search. Default: the lowest of the model cards'.
        c_floor: f64 = said("the lowest of the model cards'"), range closed(0.0, 0.9), unit "", example 0.03, read_by HPLSV, echo Option<f64> {
            /// The learned cost's noise floor (hplsv only; null for the other planners).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            #[schema(example = 0.03)]
        };
        // 0: the map's own resolution; above 2 m a cell is wider than any norm's zone
        /// The resolution hplsv's learned layer is computed at, metres, whatever the map's: the
        /// networks are evaluated once per cell of this social grid within the people's reach, and
        /// each map cell reads the social cell it lies in, so a finer map costs no more rows. 0, or
        /// a map as coarse: the map's own cells. Default 0.2.
        social_resolution: f64 = number(crate::planner::DEFAULT_SOCIAL_RESOLUTION), range closed(0.0, 2.0), unit "m", example 0.2, read_by HPLSV, echo Option<f64> {
            /// The resolution the learned layers were computed at, metres (hplsv's lattice plans only;
            /// absent for the other planners and space-time plans).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            #[schema(example = 0.2)]
        };
        /// Cost of one 45° in-place turn, metres of travel. Default 0.01.
        turn_cost: f64 = number(crate::lattice::DEFAULT_TURN_COST), range closed(0.0, 100.0), unit "m", example 0.01, read_by ALL, echo f64 {
            /// Turn cost, metres.
            #[schema(example = 0.01)]
        };
        /// A person is an obstacle disk of this radius, metres, inflated like any obstacle.
        /// Default 0.25.
        person_radius: f64 = number(crate::scene::DEFAULT_PERSON_RADIUS), range closed(0.0, 10.0), unit "m", example 0.25, read_by ALL, echo f64 {
            /// Person radius, metres.
            #[schema(example = 0.25)]
        };
        /// The robot's radius, metres (a circular footprint): a cell whose centre is within it of
        /// an obstacle cell's centre (or of a person's disk) is lethal, so no path puts the robot
        /// over an occupied cell. 0 plans for a point. Default 0.22 (a TurtleBot3-sized robot).
        robot_radius: f64 = number(crate::costmap::DEFAULT_ROBOT_RADIUS), range closed(0.0, 5.0), unit "m", example 0.22, read_by ALL, echo f64 {
            /// Robot radius, metres.
            #[schema(example = 0.22)]
        };
        /// Nav2's inflation radius, metres: beyond `robot_radius` a cell's cost decays out to this
        /// distance from the nearest obstacle; farther cells cost nothing. Default 0.55.
        inflation_radius: f64 = number(crate::costmap::DEFAULT_INFLATION_RADIUS), range closed(0.0, 10.0), unit "m", example 0.55, read_by ALL, echo f64 {
            /// Inflation radius, metres.
            #[schema(example = 0.55)]
        };
        /// Nav2's `cost_scaling_factor`, 1/m: a cell d metres from an obstacle costs
        /// 252·exp(−factor·(d − robot_radius)) in Nav2 values. Default 3.
        cost_scaling_factor: f64 = number(crate::costmap::DEFAULT_COST_SCALING_FACTOR), range closed(0.0, 100.0), unit "1/m", example 3.0, read_by ALL, echo f64 {
            /// Inflation decay, 1/m.
            #[schema(example = 3.0)]
        };
        /// How much the inflation cost weighs (Smac 2D's `cost_travel_multiplier`): a move into a
        /// cell of Nav2 cost c costs its length × (1 + multiplier·c/252) metres-equivalent, so a
        /// move beside a wall at the robot's radius costs up to 3× its length. 0 ignores the
        /// inflation (the lethal cells still block). Default 2.
        cost_travel_multiplier: f64 = number(crate::lattice::DEFAULT_COST_TRAVEL_MULTIPLIER), range closed(0.0, 100.0), unit "", example 2.0, read_by ALL, echo f64 {
            /// Weight of the inflation cost in a move's cost.
            #[schema(example = 2.0)]
        };
        /// Multiplier on a reverse move's cost (as Smac's `reverse_penalty`). Default 3: reversing
        /// is taken only where it saves three times its length.
        reverse_penalty: f64 = number(crate::lattice::DEFAULT_REVERSE_PENALTY), range closed(1.0, 100.0), unit "", example 3.0, read_by ALL, echo f64 {
            /// Multiplier on reverse moves.
            #[schema(example = 3.0)]
        };
        /// Whether the robot may drive backwards at all. Default true.
        allow_reverse: bool = flag(true), range None, unit "", example true, read_by ALL, echo bool {
            /// Whether reverse moves were allowed.
            #[schema(example = true)]
        };
        /// Goal tolerance in x/y, metres (Nav2's GetPlan `tolerance`): when the goal cell is
        /// blocked for the robot or cannot be reached, the reachable free cell nearest the goal
        /// within this distance is the goal instead. 0: the goal cell or nothing. Default 0.25.
        goal_tolerance: f64 = number(crate::planner::DEFAULT_GOAL_TOLERANCE), range closed(0.0, 10.0), unit "m", example 0.25, read_by ALL, echo f64 {
            /// Goal x/y tolerance, metres.
            #[schema(example = 0.25)]
        };
        /// Goal yaw tolerance, radians, with a goal `yaw`: lattice headings (45° apart) within it
        /// of the goal's heading also count as arrived. Default 0 (the goal's heading exactly).
        yaw_tolerance: f64 = number(0.0), range closed(0.0, 3.15), unit "rad", example 0.8, read_by ALL, echo f64 {
            /// Goal yaw tolerance, radians.
            #[schema(example = 0.0)]
        };
        /// The navigation heuristic: `obstacle_aware` (default), the 2-D cost-to-goal around
        /// walls raised near the goal to the free-space lattice cost with its turns,
        /// `obstacle_aware_2d`, the 2-D cost-to-goal alone, or `euclidean`, the straight line.
        /// All are consistent lower bounds and give paths within the same bound; the straight
        /// line expands many more states on maps with walls.
        heuristic: HeuristicKind = text("obstacle_aware"), range None, unit "", example "obstacle_aware", read_by ALL, echo HeuristicKind {
            /// The navigation heuristic.
        };
        // beyond 1 the path may cost twice the optimum: a robot would rather wait for a better one
        /// ε of the bounded-suboptimal search: the path's `cost` is at most (1 + ε) × the optimal
        /// cost (for astar, proxemic and the oracle; hplsv's learned heuristic makes no such
        /// promise, at ε = 0 either), found after far fewer expansions on large maps. The
        /// response's `lower_bound` says how near the optimum this plan came. 0: the optimal
        /// search. Default 0.01.
        suboptimality: f64 = number(crate::search::DEFAULT_SUBOPTIMALITY), range closed(0.0, 1.0), unit "", example 0.01, read_by ALL, echo f64 {
            /// ε of the bounded-suboptimal search.
            #[serde(default)]
            #[schema(example = 0.01)]
        };
        // the schema's bounds; a request is held to the server's own cap (`Limits`)
        /// Expansion cap; a search that reaches it ends with reason `limit`. Default 8,000,000.
        max_expansions: u64 = integer(crate::search::DEFAULT_MAX_EXPANSIONS), range closed(1.0, 5.0e7), unit "", example 1000000, read_by ALL, echo u64 {
            /// Expansion cap.
            #[schema(example = 8000000)]
        };
        // (as max_expansions)
        /// Search time cap in ms; a search that reaches it ends with reason `limit`. Default 5000.
        timeout_ms: u64 = integer(crate::search::DEFAULT_TIMEOUT_MS), range closed(1.0, 30000.0), unit "ms", example 2000, read_by ALL, echo u64 {
            /// Search time cap, ms.
            #[schema(example = 5000)]
        };
        // the proxemic layer's shape is not echoed: the cost map (`include_cost_map`) shows it
        /// Proxemic peak cost, normalised (1 = lethal). Default 77/254.
        proxemic_amplitude: f64 = number(ProxemicParams::DEFAULT.amplitude), range above(0.0, 1.0), unit "", example 0.303, read_by PROXEMIC;
        /// Proxemic Gaussian variance, m². Default 0.25.
        proxemic_covariance: f64 = number(ProxemicParams::DEFAULT.covariance), range above(0.0, 100.0), unit "m²", example 0.25, read_by PROXEMIC;
        /// Proxemic cutoff, normalised. Default 10/254.
        proxemic_cutoff: f64 = number(ProxemicParams::DEFAULT.cutoff), range above(0.0, 1.0), unit "", example 0.039, read_by PROXEMIC;
        /// Proxemic velocity factor (ROS ProxemicLayer `factor`): in front of a moving person the
        /// Gaussian's variance along their velocity is covariance·(1 + |v|·factor). Default 5.
        proxemic_factor: f64 = number(ProxemicParams::DEFAULT.factor), range closed(0.0, 100.0), unit "", example 5.0, read_by PROXEMIC;
        /// Lets hplsv reuse a learned cost's table built for people who have since moved a little:
        /// a table cached for the same map, goal, model and number of people, each of them within
        /// this many metres of where they are now (their yaw within the same number in radians,
        /// their velocity within it in m/s), is read instead of a new one being evaluated. The plan
        /// is then priced for the people where they stood when that table was built;
        /// `cost_map_reused_within_m` in the response says how far they have moved since. For a
        /// robot whose perception jitters by centimetres. Default: off (every table is exact).
        reuse_within_m: f64 = said("off (every table is exact)"), range closed(0.0, MAX_REUSE_WITHIN_M), unit "m", example 0.05, read_by HPLSV, echo Option<f64> {
            /// How far people may have moved for a cached learned table to be reused, metres; absent
            /// when off.
            #[serde(skip_serializing_if = "Option::is_none")]
            #[schema(example = 0.05)]
        };
        /// With `previous_path`: how much cheaper (a share of its cost) a new path must be than what
        /// is left of the previous one for the plan to switch to it, in [0, 1]; 0 takes the cheaper.
        /// Default 0.3.
        switch_margin: f64 = number(DEFAULT_SWITCH_MARGIN), range closed(0.0, 1.0), unit "", example 0.3, read_by ALL, echo f64 {
            /// The share by which a new path must be cheaper than the previous one's rest.
            #[serde(default)]
            #[schema(example = 0.3)]
        };
        // floors that keep every time finite (Schemathesis sent 5e-324 rad/s: times of infinity)
        /// The robot's speed along a move, m/s: each pose's time in the response follows from it,
        /// and with people walking, where they will be when the robot arrives. Default 0.8.
        robot_speed: f64 = number(crate::lattice::DEFAULT_ROBOT_SPEED), range closed(0.01, 10.0), unit "m/s", example 0.8, read_by ALL, echo f64 {
            /// Robot speed, m/s.
            #[serde(default = "default_speed")]
            #[schema(example = 0.8)]
        };
        // (as robot_speed's floor)
        /// The robot's in-place turn rate, rad/s. Default 1.5 (a 45° turn in 0.52 s).
        turn_rate: f64 = number(crate::lattice::DEFAULT_TURN_RATE), range closed(0.01, 100.0), unit "rad/s", example 1.5, read_by ALL, echo f64 {
            /// In-place turn rate, rad/s.
            #[serde(default = "default_turn_rate")]
            #[schema(example = 1.5)]
        };
        /// Whether a scene with people walking (faster than 0.2 m/s) is planned in space-time:
        /// people are predicted forward at their velocity, each state is priced for the people
        /// where they will be when the robot arrives, walkers block the cells they will be in
        /// rather than where they stand now, and the robot may wait. Default true. A scene with
        /// nobody walking is planned exactly as without it.
        time_aware: bool = flag(true), range None, unit "", example true, read_by ALL, echo bool {
            /// Whether the plan was made in space-time (people walking and `time_aware`).
            #[serde(default)]
            #[schema(example = false)]
        };
        // the three time knobs are echoed under `params.time` (`TimeUsed`), a space-time plan's
        /// Whether a space-time plan may wait a `time_step_s` where it stands. Default true.
        allow_wait: bool = flag(true), range None, unit "", example true, read_by ALL;
        /// How far ahead people are predicted in a space-time plan, seconds; after it the scene
        /// stays as predicted for then. Default 6.
        prediction_horizon_s: f64 = number(crate::planner::DEFAULT_PREDICTION_HORIZON_S), range closed(0.0, 30.0), unit "s", example 6.0, read_by ALL;
        /// The time step of a space-time plan, seconds: people are predicted every step, and a
        /// wait lasts one. Default 0.5.
        time_step_s: f64 = number(crate::planner::DEFAULT_TIME_STEP_S), range closed(0.05, 5.0), unit "s", example 0.5, read_by ALL;
        ..
        /// The scenarios whose layers apply, in any order. Default: every registered one (see
        /// `GET /v1/scenarios`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        #[schema(schema_with = layers_schema)]
        pub layers: Option<Vec<String>>,
        /// `params.<scenario>`: each scenario's knobs, typed by its own schema. Collected here so
        /// that a field that is neither a knob above nor a registered scenario is refused by name.
        #[serde(flatten)]
        #[schema(ignore)]
        pub scenarios: crate::scenario::LayerParams,
    }

    /// The parameters the plan actually used, after defaults.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
    #[schema(example = json!({"w": 10.0, "k_thresh": 0.5, "turn_cost": 0.01, "person_radius": 0.25, "robot_radius": 0.22, "inflation_radius": 0.55, "cost_scaling_factor": 3.0, "cost_travel_multiplier": 2.0, "reverse_penalty": 3.0, "allow_reverse": true, "goal_tolerance": 0.25, "yaw_tolerance": 0.0, "heuristic": "obstacle_aware", "max_expansions": 8000000, "timeout_ms": 5000}))]
    pub struct ParamsUsed {
        ..
        /// With a space-time plan: whether waits were allowed, the prediction horizon and the time
        /// step, seconds, and the predictor.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub time: Option<TimeUsed>,
    }
}

fn default_speed() -> f64 {
    crate::lattice::DEFAULT_ROBOT_SPEED
}

fn default_turn_rate() -> f64 {
    crate::lattice::DEFAULT_TURN_RATE
}

/// A space-time plan's time knobs after defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"allow_wait": true, "prediction_horizon_s": 6.0, "time_step_s": 0.5, "predictor": "constant_velocity"}))]
pub struct TimeUsed {
    /// Whether the robot could wait.
    #[schema(example = true)]
    pub allow_wait: bool,
    /// Prediction horizon, seconds.
    #[schema(example = 6.0)]
    pub prediction_horizon_s: f64,
    /// Time step, seconds.
    #[schema(example = 0.5)]
    pub time_step_s: f64,
    /// How people were predicted.
    #[schema(example = "constant_velocity")]
    pub predictor: String,
}

/// Every bounded knob with its range, for the OpenAPI document.
pub fn bounds() -> Vec<(&'static str, Range)> {
    KNOBS
        .iter()
        .filter_map(|k| Some((k.name, k.range?)))
        .collect()
}

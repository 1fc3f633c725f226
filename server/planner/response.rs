//! What a plan answers, the types stage 7 (`respond`) fills: the path, its figures, each
//! scenario's reading, the parameters used, the cost map and the ROS messages.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::kind::PlannerKind;
use super::knobs::ParamsUsed;
use crate::scene::Pose;

/// Why a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
#[schema(example = "reached")]
pub enum Reason {
    /// The goal was reached.
    Reached,
    /// `max_expansions` or `timeout_ms` ran out first.
    Limit,
    /// No path exists.
    Unreachable,
    /// No path exists because a person stands where the robot would stand at the goal, and no
    /// free cell within `goal_tolerance` can be reached (Nav2's GOAL_OCCUPIED): wait for them
    /// to move, or ask for a goal further off.
    #[serde(rename = "goal_occupied")]
    GoalOccupied,
}

/// The per-cell social cost of entering each cell: for every free cell, the maximum c_s over
/// the forward/backward moves into it from free neighbouring states (turns enter no cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"width": 2, "height": 1, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}, "data": [0.0, 1.0], "people_cells": []}))]
pub struct CostMapOut {
    /// Width in cells.
    #[schema(example = 30)]
    pub width: u32,
    /// Height in cells.
    #[schema(example = 30)]
    pub height: u32,
    /// Metres per cell, as the map's.
    #[schema(example = 1.0)]
    pub resolution: f64,
    /// The map's origin.
    pub origin: crate::scene::Origin,
    /// Costs in [0, 1], row-major from the bottom row like `map.data`.
    #[schema(example = json!([0.0, 1.0]))]
    pub data: Vec<f32>,
    /// The cells people block for the robot (a person's own cell, their disk of
    /// `person_radius` and the robot's radius round it) that the map and its inflation alone
    /// leave free, as indices into `data`, ascending: empty with nobody on the map, and a cell a
    /// wall already blocks is not listed. The search cannot enter them, so their cost is 0 here;
    /// the nav_msgs `costmap` marks them 254, like obstacles.
    #[schema(example = json!([496, 497]))]
    pub people_cells: Vec<u32>,
}

fn layer_params_schema() -> utoipa::openapi::Object {
    utoipa::openapi::ObjectBuilder::new()
        .description(Some(
            "The scenario's parameters after defaults (its `params.<scenario>` fields), and what it read (e.g. the groups found).",
        ))
        .examples([serde_json::json!({"link_distance": 2.5, "margin": 1.0, "entry_half_width": 0.5})])
        // each scenario's own keys (its `params.<scenario>` schema, plus what it read)
        .additional_properties(Some(utoipa::openapi::schema::AdditionalProperties::FreeForm(true)))
        .build()
}

/// How one scenario read the scene: who it involves, its zone and the path's violations of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"scenario": "queue", "members": [0, 1], "violations": 0, "violation_poses": [], "zone_cells": [464, 465], "params": {"link_distance": 2.5, "margin": 1.0, "entry_half_width": 0.5}}))]
pub struct LayerOut {
    /// The scenario.
    #[schema(example = "queue")]
    pub scenario: String,
    /// Indices into `people` of those it involves: queue members nearest the goal first,
    /// group members, walkers.
    #[schema(example = json!([0, 1]))]
    pub members: Vec<usize>,
    /// Path states whose cell centre lies in this scenario's zone (the goal cell excepted).
    #[schema(example = 0)]
    pub violations: usize,
    /// Where the path breaks this scenario's norm: indices into `path` of the poses
    /// `violations` counts (in a space-time plan, each against the zone of its time step).
    #[serde(default)]
    #[schema(example = json!([]))]
    pub violation_poses: Vec<u32>,
    /// The zone as cells: indices `i + j·width` (like `map.data`) of the cells whose centre
    /// lies in it, the goal cell excepted: the cells `violations` counts.
    #[schema(example = json!([464, 465]))]
    pub zone_cells: Vec<u32>,
    /// The scenario's parameters after defaults.
    #[schema(schema_with = layer_params_schema)]
    pub params: serde_json::Value,
    /// This layer's own per-cell social cost, with `include_cost_map` and a planner that
    /// prices layers apart (oracle, and hplsv with one model per scenario).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    pub cost_map: Option<Vec<f32>>,
}

/// Where the scene's people are predicted to be at one time step of a space-time plan, and
/// what the plan read of the scene then: each scenario's zone and, with `include_cost_map`,
/// the social cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"t": 0.5, "people": [{"x": 3.4, "y": 2.0}, null], "zones": [{"scenario": "walkers", "zone_cells": [464, 465]}]}))]
pub struct PredictionOut {
    /// Seconds from the plan's start.
    #[schema(example = 0.5)]
    pub t: f64,
    /// Each person of the scene, in order, at that time; null where the predictor lost them.
    #[schema(example = json!([{"x": 3.4, "y": 2.0}, null]))]
    pub people: Vec<Option<PointOut>>,
    /// Each scenario's zone at this time step, in the order of `layers`: the zones a pose
    /// of this time step is counted against.
    #[serde(default)]
    #[schema(example = json!([{"scenario": "walkers", "zone_cells": [464, 465]}]))]
    pub zones: Vec<ZoneOut>,
    /// With `include_cost_map`: the social cost of entering each cell at this time step, as
    /// `cost_map.data` is for the first (row-major from the map's origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    pub cost_map: Option<Vec<f32>>,
}

/// One scenario's zone at one time step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"scenario": "walkers", "zone_cells": [464, 465]}))]
pub struct ZoneOut {
    /// The scenario.
    #[schema(example = "walkers")]
    pub scenario: String,
    /// The zone's cells, indices `i + j·width`, the goal cell excepted (as `layers[].zone_cells`).
    #[schema(example = json!([464, 465]))]
    pub zone_cells: Vec<u32>,
}

/// A point in the map frame, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"x": 3.4, "y": 2.0}))]
pub struct PointOut {
    /// x, metres.
    #[schema(example = 3.4)]
    pub x: f64,
    /// y, metres.
    #[schema(example = 2.0)]
    pub y: f64,
}

/// A plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PlanResponse {
    /// Whether a path to the goal was found.
    #[schema(example = true)]
    pub found: bool,
    /// With `previous_path`: whether `path` is what was left of it (kept: no new path was
    /// cheaper by `params.switch_margin`), not a new one.
    #[serde(default)]
    #[schema(example = false)]
    pub kept_previous: bool,
    /// The objective the path costs, g_n + w·g_s at the goal (0 when none was found): what the
    /// search minimised, and what `previous_cost` is weighed against.
    #[serde(default)]
    #[schema(example = 14.2)]
    pub cost: f64,
    /// A lower bound on the optimal cost of a path to this goal, from what the search left
    /// open (0 when none was found): the optimum lies between it and `cost`, so
    /// `cost / lower_bound` is how far from the optimum this plan may be, at most
    /// 1 + `params.suboptimality` for astar, proxemic and the oracle (1 at ε = 0).
    #[serde(default)]
    #[schema(example = 12.31)]
    pub lower_bound: f64,
    /// With `previous_path`: what is left of it priced as this plan prices paths (its `cost`),
    /// or absent when it could not be kept (it leaves the start, runs into something now in
    /// the way, or ends elsewhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(example = 12.4)]
    pub previous_cost: Option<f64>,
    /// Why the search ended.
    pub reason: Reason,
    /// The planner used.
    pub planner: PlannerKind,
    /// The model used (hplsv only): the first of `models`.
    #[schema(example = "queue-v8")]
    pub model: Option<String>,
    /// Every model used (hplsv only): each applied scenario's default, or the one named.
    #[serde(default)]
    #[schema(example = json!(["queue-v8"]))]
    pub models: Vec<String>,
    /// One pose per lattice state from start to goal: the cell centre and the heading.
    /// Consecutive poses differ by exactly one action, or are equal: a wait (space-time plans
    /// only).
    #[schema(example = json!([{"x": 15.5, "y": 13.5, "yaw": 1.57}, {"x": 15.5, "y": 14.5, "yaw": 1.57}]))]
    pub path: Vec<Pose>,
    /// When the robot is at each pose of `path`, seconds from the start, at `params.robot_speed`
    /// and `params.turn_rate` (and a wait's time step).
    #[serde(default)]
    #[schema(example = json!([0.0, 1.25]))]
    pub times: Vec<f64>,
    /// How many waits the path makes (space-time plans only; otherwise 0).
    #[serde(default)]
    #[schema(example = 0)]
    pub waits: usize,
    /// A space-time plan's predictions of the people, one per time step from 0 to the horizon.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    #[schema(example = json!([{"t": 0.0, "people": [{"x": 3.0, "y": 2.0}]}, {"t": 0.5, "people": [{"x": 3.4, "y": 2.0}]}]))]
    pub predictions: Vec<PredictionOut>,
    /// Path length in metres: the sum of the lengths of the path's segments, pose to pose
    /// (turns in place and waits add none).
    #[schema(example = 12.07)]
    pub length_m: f64,
    /// The navigation part of `cost`, g_n: each move's length times its inflation factor
    /// (`cost_travel_multiplier`; × `reverse_penalty` backwards), plus the turns' cost (and a
    /// space-time plan's waits'), in metres of travel; 0 when no path was found. `cost` is this
    /// plus w·`social_cost`.
    #[serde(default)]
    #[schema(example = 13.9)]
    pub travel_cost: f64,
    /// g_s at the goal: the summed social cost c_s along the path (unweighted).
    #[schema(example = 0.0)]
    pub social_cost: f64,
    /// Path states whose cell centre lies in the zone of any layer (the goal cell excepted).
    #[schema(example = 0)]
    pub violations: usize,
    /// States expanded by the search.
    #[schema(example = 2310)]
    pub expanded: u64,
    /// Cells the obstacle-aware heuristic's backward search closed for this plan, to learn
    /// that the start can reach the goal and to guide the search (0 when its field for this
    /// map and goal already held them, or with the straight-line heuristic).
    #[schema(example = 800)]
    pub heuristic_cells: u64,
    /// When the goal cell was blocked for the robot or out of reach and `goal_tolerance` chose
    /// another: how far that cell's centre (the path's end) is from the requested goal, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 0.07)]
    pub goal_moved_m: Option<f64>,
    /// Total planning time, ms.
    #[schema(example = 1.9)]
    pub timing_ms: f64,
    /// Time spent on the social cost, ms: preparing (or fetching) its table — a learned layer
    /// is computed whole before the search — and, for a space-time plan, filling the tiles the
    /// search read (evaluated where the search goes, during it).
    #[schema(example = 0.2)]
    pub cost_map_ms: f64,
    /// Of `cost_map_ms`, the time writing the learned layers' rows (their features), ms, summed
    /// over the threads that wrote them (a plan running alone computes its layers on every
    /// core, so this and `inference_ms` can add up to more than `cost_map_ms`); 0 for the
    /// planners that learn nothing, when everything came from the cache, and for the tiles of
    /// a space-time plan.
    #[serde(default)]
    #[schema(example = 0.05)]
    pub features_ms: f64,
    /// Of `cost_map_ms`, the time running the learned layers' networks, ms, summed over the
    /// threads that ran them as `features_ms` is; 0 as for `features_ms`.
    #[serde(default)]
    #[schema(example = 0.1)]
    pub inference_ms: f64,
    /// Cells of the learned layers' social grids evaluated for this plan (each one row, or one
    /// row per heading for a state layout); 0 as for `features_ms`.
    #[serde(default)]
    #[schema(example = 64)]
    pub social_cells: u64,
    /// Time spent in the search, less the time filling the social cost's tiles, ms.
    #[schema(example = 1.5)]
    pub search_ms: f64,
    /// Whether every social cost the plan read was already in the cache (nothing was evaluated).
    #[schema(example = true)]
    pub cost_map_cached: bool,
    /// With `params.reuse_within_m`, when a table built for people elsewhere was reused: the
    /// farthest any person has moved since, metres. Absent when every table is exact.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 0.03)]
    pub cost_map_reused_within_m: Option<f64>,
    /// Rows of the learned social cost evaluated for this plan (features written and inferred):
    /// what a cold plan paid for. A model of a state layout takes one row per (cell, heading),
    /// one of the `people-cell` layout one per cell. 0 for the planners that learn nothing and
    /// when everything came from the cache.
    #[schema(example = 512)]
    pub rows_evaluated: u64,
    /// Each applied scenario's reading of the scene, in layer order.
    #[schema(example = json!([{"scenario": "queue", "members": [0, 1], "violations": 0, "zone_cells": [464, 465], "params": {"link_distance": 2.5, "margin": 1.0, "entry_half_width": 0.5}}]))]
    pub layers: Vec<LayerOut>,
    /// hplsv only: the scenarios judged here whose norm no model priced, because no default
    /// model covers them (their violations still count in `layers`); set one with
    /// `PUT /v1/models/default`, or name a `model`. Absent when every one was priced.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    #[schema(example = json!(["walkers"]))]
    pub unpriced_layers: Vec<String>,
    /// Parameters after defaults.
    pub params: ParamsUsed,
    /// The per-cell social cost map, with `include_cost_map`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_map: Option<CostMapOut>,
    /// With `output: "nav_msgs"`: the path as nav_msgs/Path and, with `include_cost_map`, the
    /// cost map as a nav_msgs/OccupancyGrid in Nav2 cost values.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nav_msgs: Option<super::ros::NavMsgsOut>,
}

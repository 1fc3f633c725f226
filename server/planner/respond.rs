//! Stage 7 of a plan: the response — the path as poses, the figures, each layer's reading
//! (members, violations, zone cells, parameters, its own cost map) and the parameters used.

use super::check::Checked;
use super::choose::Chosen;
use super::keep::Costs;
use super::knobs::ParamsUsed;
use super::request::PlanRequest;
use super::response::{CostMapOut, LayerOut, PlanResponse, PredictionOut, Reason, ZoneOut};
use super::scene::ReadScene;
use crate::grid::Grid;
use crate::lattice::yaw_of;
use crate::scenario::count_violations;
use crate::scene::Pose;
use crate::search::{Outcome, SearchResult};

/// How long the plan took, and its search.
pub(super) struct Timing {
    pub total_ms: f64,
    pub search_ms: f64,
}

/// A space-time plan's time: each pose's time, the zones of the time step each pose falls in
/// (its violations are counted against them), and what the people were predicted to do.
pub(super) struct TimeOut<'a> {
    pub times: Vec<f64>,
    pub waits: usize,
    /// Each time step's reading of the scene, in the same layer order as the plan's.
    pub layers: &'a [&'a crate::scenario::Layers],
    /// Each pose's time step.
    pub slices: Vec<usize>,
    pub predictions: Vec<super::response::PredictionOut>,
    pub used: super::knobs::TimeUsed,
}

/// What the navigation half found: the heuristic's work and where the path ends.
pub(super) struct Navigation {
    pub heuristic_cells: u64,
    pub goal_cell: (usize, usize),
    pub goal_moved_m: Option<f64>,
    /// Whether the path is the rest of the request's `previous_path`, and that rest's cost.
    pub kept_previous: bool,
    pub previous_cost: Option<f64>,
}

/// The cells of the map that violate the scenario's zone, as `map.data` indices.
fn zone_cells(
    geo: &crate::grid::Geometry,
    social: &dyn crate::scenario::Zone,
    goal_cell: (usize, usize),
) -> Vec<u32> {
    let Some((lo, hi)) = social.bounds() else {
        return Vec::new();
    };
    crate::grid::CellRect::covering(geo, lo, hi, 1)
        .iter()
        .filter(|&(i, j)| crate::scenario::violates_at(geo, social, goal_cell, i, j))
        .map(|(i, j)| geo.index(i, j) as u32)
        .collect()
}

/// Whether a person the plan read as standing (at time 0) takes the goal from the robot.
fn goal_taken(req: &PlanRequest, checked: &Checked) -> bool {
    let g = (req.scene.goal.x, req.scene.goal.y);
    req.scene.people.iter().any(|p| {
        crate::costmap::person_blocks(&checked.footprint, checked.person_radius, (p.x, p.y), g)
    })
}

#[allow(clippy::too_many_arguments)]
pub(super) fn response(
    req: &PlanRequest,
    grid: &Grid,
    scene: &ReadScene<'_>,
    chosen: &Chosen,
    checked: &Checked,
    costs: &Costs,
    result: &SearchResult,
    timing: Timing,
    nav: Navigation,
    time: Option<TimeOut<'_>>,
) -> PlanResponse {
    let geo = &scene.geo;
    let goal_cell = scene.goal_cell;
    let layers = &scene.layers;
    // a pose breaks a layer's norm where that layer's zone is when the robot is there: the
    // indices of the poses that do (all layers, or one)
    let violations_of = |layer: Option<usize>| -> Vec<u32> {
        result
            .path
            .iter()
            .enumerate()
            .filter(|&(n, s)| {
                let at = match &time {
                    None => layers,
                    Some(t) => t.layers[t.slices[n]],
                };
                let one = |z: &dyn crate::scenario::Zone| {
                    crate::scenario::violates_at(geo, z, goal_cell, s.i, s.j)
                };
                match layer {
                    None => at.layers.iter().any(|z| one(z.as_ref())),
                    Some(l) => one(at.layers[l].as_ref()),
                }
            })
            .map(|(n, _)| n as u32)
            .collect()
    };
    let violations = violations_of(None).len();
    debug_assert_eq!(
        time.is_none()
            .then(|| count_violations(geo, layers, goal_cell, &result.path)),
        time.is_none().then_some(violations),
        "the poses marked are the ones counted"
    );
    let cost_map = req.include_cost_map.then(|| CostMapOut {
        width: req.scene.map.width,
        height: req.scene.map.height,
        resolution: req.scene.map.resolution,
        origin: req.scene.map.origin,
        data: match &costs.map {
            Some(m) => m.entering_costs(geo, grid.blocked()),
            None => vec![0.0; geo.cells()],
        },
        people_cells: grid.people_cells().to_vec(),
    });
    let nav_msgs = (req.output == super::ros::OutputFormat::NavMsgs).then(|| {
        // a goal moved within its tolerance ends the path at the cell the robot reaches
        let goal = match nav.goal_moved_m {
            Some(_) => {
                let c = geo.center(nav.goal_cell.0, nav.goal_cell.1);
                crate::scene::Goal {
                    x: c.x,
                    y: c.y,
                    yaw: req.scene.goal.yaw,
                }
            }
            None => req.scene.goal,
        };
        super::ros::nav_msgs(
            &req.ros.clone().unwrap_or_default(),
            &super::ros::NavInput {
                map: &req.scene.map,
                geo,
                grid,
                start: req.scene.start,
                goal,
                states: &result.path,
                costs: cost_map.as_ref().map(|c| c.data.as_slice()),
            },
        )
    });
    let path: Vec<Pose> = result
        .path
        .iter()
        .map(|s| {
            let c = geo.center(s.i, s.j);
            Pose {
                x: c.x,
                y: c.y,
                yaw: yaw_of(s.h),
            }
        })
        .collect();
    // what `length_m` says it is: every test's plan is held to it
    debug_assert!(
        (path
            .windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
            .sum::<f64>()
            - result.length)
            .abs()
            < 1e-6 * (1.0 + result.length),
        "length_m is not the path's length"
    );
    let layer_out = layers
        .layers
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let poses = violations_of(Some(k));
            LayerOut {
                scenario: l.scenario().to_string(),
                members: l.members(),
                violations: poses.len(),
                violation_poses: poses,
                zone_cells: zone_cells(geo, l.as_ref(), goal_cell),
                params: l.params_used(),
                // a layer's own cost, where a part prices it (alone or with others)
                cost_map: req
                    .include_cost_map
                    .then(|| {
                        chosen
                            .parts
                            .iter()
                            .zip(&costs.parts)
                            .find(|(part, _)| {
                                part.layers.as_ref().is_some_and(|ks| ks.contains(&k))
                            })
                            .map(|(_, m)| m.map().entering_costs(geo, grid.blocked()))
                    })
                    .flatten(),
            }
        })
        .collect();
    let predictions = time
        .as_ref()
        .map(|t| {
            t.predictions
                .iter()
                .zip(t.layers)
                .map(|(p, at)| PredictionOut {
                    zones: at
                        .layers
                        .iter()
                        .map(|l| ZoneOut {
                            scenario: l.scenario().to_string(),
                            zone_cells: zone_cells(geo, l.as_ref(), goal_cell),
                        })
                        .collect(),
                    ..p.clone()
                })
                .collect()
        })
        .unwrap_or_default();
    PlanResponse {
        found: result.outcome == Outcome::Reached,
        cost: match result.outcome {
            Outcome::Reached => result.cost,
            _ => 0.0,
        },
        lower_bound: match result.outcome {
            Outcome::Reached => result.lower_bound,
            _ => 0.0,
        },
        kept_previous: nav.kept_previous,
        previous_cost: nav.previous_cost,
        reason: match result.outcome {
            Outcome::Reached => Reason::Reached,
            Outcome::Limit => Reason::Limit,
            Outcome::Unreachable if nav.goal_moved_m.is_none() && goal_taken(req, checked) => {
                Reason::GoalOccupied
            }
            Outcome::Unreachable => Reason::Unreachable,
            Outcome::Cancelled => unreachable!("a cancelled plan is an error, not a response"),
        },
        planner: req.planner,
        model: chosen.models.first().map(|m| m.card.id.clone()),
        models: chosen.models.iter().map(|m| m.card.id.clone()).collect(),
        path,
        times: match &time {
            Some(t) => t.times.clone(),
            None => checked.clock.times(&result.path, geo.resolution, 0.0),
        },
        waits: time.as_ref().map_or(0, |t| t.waits),
        length_m: result.length,
        travel_cost: match result.outcome {
            Outcome::Reached => result.nav_cost,
            _ => 0.0,
        },
        social_cost: result.social_cost,
        violations,
        expanded: result.expanded,
        heuristic_cells: nav.heuristic_cells,
        goal_moved_m: nav.goal_moved_m,
        timing_ms: timing.total_ms,
        cost_map_ms: costs.ms,
        search_ms: timing.search_ms,
        cost_map_cached: costs.cached,
        cost_map_reused_within_m: costs.reused_within_m,
        rows_evaluated: costs.rows,
        features_ms: costs.features_ms,
        inference_ms: costs.inference_ms,
        social_cells: costs.cells,
        layers: layer_out,
        unpriced_layers: chosen.unpriced.clone(),
        params: ParamsUsed {
            w: chosen.w,
            k_thresh: chosen.k_thresh,
            c_floor: chosen.c_floor,
            social_resolution: time
                .is_none()
                .then(|| {
                    chosen
                        .social_resolution
                        .map(|r| crate::social::layer::resolution(r, geo.resolution))
                })
                .flatten(),
            turn_cost: checked.turn_cost,
            person_radius: checked.person_radius,
            robot_radius: checked.footprint.robot_radius,
            inflation_radius: checked.footprint.inflation_radius,
            cost_scaling_factor: checked.footprint.cost_scaling_factor,
            cost_travel_multiplier: checked.motion.cost_travel_multiplier,
            reverse_penalty: checked.motion.reverse_penalty,
            allow_reverse: checked.motion.allow_reverse,
            goal_tolerance: checked.goal_tolerance,
            yaw_tolerance: checked.yaw_tolerance,
            heuristic: checked.heuristic,
            suboptimality: checked.suboptimality,
            max_expansions: checked.max_expansions,
            timeout_ms: checked.timeout_ms,
            reuse_within_m: checked.reuse_within_m,
            switch_margin: checked.switch_margin,
            robot_speed: checked.clock.speed,
            turn_rate: checked.clock.turn_rate,
            time_aware: time.is_some(),
            time: time.as_ref().map(|t| t.used.clone()),
        },
        predictions,
        cost_map,
        nav_msgs,
    }
}

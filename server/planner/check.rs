//! Stage 1 of a plan: every value of the request checked, and its sizes against the limits,
//! before any work is done; what it yields (`Checked`) is the search's knobs after defaults.

use std::time::{Duration, Instant};

use super::planners::SocialKnobs;
use super::{
    HeuristicKind, Limits, PlanError, PlanParams, PlanRequest, PlannerKind, choose, knob, params,
};
use crate::cancel::Cancel;
use crate::costmap::Footprint;
use crate::lattice::{Clock, Motion};
use crate::scenario::LayerParams;
use crate::scene::SceneError;

/// What step 1 checked: the search's knobs after defaults, and the planners'.
pub(super) struct Checked {
    pub(super) turn_cost: f64,
    pub(super) person_radius: f64,
    pub(super) footprint: Footprint,
    pub(super) motion: Motion,
    pub(super) goal_tolerance: f64,
    pub(super) yaw_tolerance: f64,
    pub(super) heuristic: HeuristicKind,
    pub(super) suboptimality: f64,
    pub(super) max_expansions: u64,
    pub(super) timeout_ms: u64,
    pub(super) reuse_within_m: Option<f64>,
    pub(super) switch_margin: f64,
    pub(super) knobs: SocialKnobs,
    pub(super) clock: Clock,
    pub(super) time: TimeKnobs,
    /// The scenarios' `params.<scenario>` (the planners' own objects taken out).
    pub(super) scenario_params: LayerParams,
}

/// The space-time knobs after defaults.
#[derive(Debug, Clone, Copy)]
pub(super) struct TimeKnobs {
    pub(super) aware: bool,
    pub(super) allow_wait: bool,
    pub(super) horizon_s: f64,
    pub(super) step_s: f64,
}

impl TimeKnobs {
    /// Time steps predicted: 0, step, …, up to the horizon.
    pub(super) fn slices(&self) -> usize {
        (self.horizon_s / self.step_s + 1e-9).floor() as usize + 1
    }
}

impl Checked {
    /// The token a plan's stages stop at: its caller's `cancel`, and the plan's own
    /// `timeout_ms` from `t0`.
    pub(super) fn budget(&self, cancel: &Cancel, t0: Instant) -> Cancel {
        cancel.within(t0 + Duration::from_millis(self.timeout_ms))
    }
}

/// Checks plan params alone, as stage 1 checks a request's (the same code, on a one-cell
/// scene): for callers that plan many scenes with one set of params, such as `hplsv eval`,
/// so that a bad value is one error up front rather than every plan failing.
pub(super) fn check_params(params: &PlanParams, limits: &Limits) -> Result<(), PlanError> {
    let mut req: PlanRequest = serde_json::from_value(serde_json::json!({
        "map": {"width": 1, "height": 1, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}},
        "start": {"x": 0.5, "y": 0.5, "yaw": 0.0},
        "goal": {"x": 0.5, "y": 0.5},
    }))
    .expect("a one-cell scene parses");
    req.params = params.clone();
    check(&req, limits).map(|_| ())
}

/// Stage 1: the request's sizes and knobs, before any work is done.
pub(super) fn check(req: &PlanRequest, limits: &Limits) -> Result<Checked, PlanError> {
    if let Some(name) = &req.map_name {
        return Err(SceneError::new(
                "map.name",
                format!("the stored map {name:?} was not looked up: plan it through the HTTP API (or the CLI's --map)"),
            )
            .into());
    }
    req.view().validate_numbers()?;
    if let Some(ros) = &req.ros {
        ros.validate()
            .map_err(|(field, message)| SceneError::new(field, message))?;
    }
    // a model only hplsv reads: accepted by another planner it would look used (and any
    // string, a megabyte included, would pass)
    if req.model.is_some() && !req.planner.planner().learned() {
        return Err(SceneError::new(
                "model",
                format!(
                    "model: only a learned planner (hplsv) reads a model; {} does not (leave model out)",
                    req.planner.name()
                ),
            )
            .into());
    }
    // every value is checked before the sizes: a request with a bad value is told about it
    // (422), however large its map
    let knobs = choose::knobs(req)?;
    // `params.<name>` is a planner's own knobs (checked by it) or a scenario's
    let mut scenario_params = req.params.scenarios.clone();
    scenario_params.retain(|k, _| PlannerKind::by_name(k).is_none());
    for (k, v) in &req.params.scenarios {
        if let Some(p) = PlannerKind::by_name(k) {
            p.planner().check_params(v)?;
        }
    }
    crate::scenario::check_params(req.params.layers.as_deref(), &scenario_params)?;
    let p = &req.params;
    let turn_cost = knob::turn_cost.number(p.turn_cost)?;
    let person_radius = knob::person_radius.number(p.person_radius)?;
    let footprint = Footprint {
        robot_radius: knob::robot_radius.number(p.robot_radius)?,
        inflation_radius: knob::inflation_radius.number(p.inflation_radius)?,
        cost_scaling_factor: knob::cost_scaling_factor.number(p.cost_scaling_factor)?,
    };
    let motion = Motion {
        turn_cost,
        reverse_penalty: knob::reverse_penalty.number(p.reverse_penalty)?,
        allow_reverse: knob::allow_reverse.flag(p.allow_reverse),
        cost_travel_multiplier: knob::cost_travel_multiplier.number(p.cost_travel_multiplier)?,
    };
    let goal_tolerance = knob::goal_tolerance.number(p.goal_tolerance)?;
    let yaw_tolerance = knob::yaw_tolerance.number(p.yaw_tolerance)?;
    let max_expansions = p.max_expansions.unwrap_or(
        knob::max_expansions
            .integer_default()
            .min(limits.max_expansions),
    );
    if max_expansions == 0 || max_expansions > limits.max_expansions {
        return Err(SceneError::new(
            "params.max_expansions",
            format!("must be from 1 to {}", limits.max_expansions),
        )
        .into());
    }
    let timeout_ms = p.timeout_ms.unwrap_or(
        knob::timeout_ms
            .integer_default()
            .min(limits.max_timeout_ms),
    );
    if timeout_ms == 0 || timeout_ms > limits.max_timeout_ms {
        return Err(SceneError::new(
            "params.timeout_ms",
            format!("must be from 1 to {}", limits.max_timeout_ms),
        )
        .into());
    }
    let clock = Clock {
        speed: knob::robot_speed.number(p.robot_speed)?,
        turn_rate: knob::turn_rate.number(p.turn_rate)?,
    };
    let time = TimeKnobs {
        aware: knob::time_aware.flag(p.time_aware),
        allow_wait: knob::allow_wait.flag(p.allow_wait),
        horizon_s: knob::prediction_horizon_s.number(p.prediction_horizon_s)?,
        step_s: knob::time_step_s.number(p.time_step_s)?,
    };
    if time.slices() > params::MAX_TIME_STEPS + 1 {
        return Err(SceneError::new(
            "params.time_step_s",
            format!(
                "predicts {} steps over params.prediction_horizon_s; at most {} are allowed",
                time.slices() - 1,
                params::MAX_TIME_STEPS
            ),
        )
        .into());
    }
    let cells = req.scene.map.width as u64 * req.scene.map.height as u64;
    if cells > limits.max_cells as u64 {
        return Err(PlanError::TooLarge {
            field: "map".into(),
            message: format!("{cells} cells exceed the limit of {}", limits.max_cells),
        });
    }
    if req.scene.people.len() > limits.max_people {
        return Err(PlanError::TooLarge {
            field: "people".into(),
            message: format!(
                "{} people exceed the limit of {}",
                req.scene.people.len(),
                limits.max_people
            ),
        });
    }
    check_previous_path(req)?;
    Ok(Checked {
        turn_cost,
        person_radius,
        footprint,
        motion,
        goal_tolerance,
        yaw_tolerance,
        heuristic: p.heuristic.unwrap_or_default(),
        suboptimality: knob::suboptimality.number(p.suboptimality)?,
        max_expansions,
        timeout_ms,
        reuse_within_m: knob::reuse_within_m.checked(p.reuse_within_m)?,
        switch_margin: knob::switch_margin.number(p.switch_margin)?,
        knobs,
        clock,
        time,
        scenario_params,
    })
}

/// `previous_path`: at most [`params::MAX_PREVIOUS_POSES`] poses (a 413), each within the
/// schema's bounds and on the map (a 422 naming it): a path the robot follows lies on the map
/// it was planned on.
fn check_previous_path(req: &PlanRequest) -> Result<(), PlanError> {
    let path = &req.previous_path;
    if path.len() > params::MAX_PREVIOUS_POSES {
        return Err(PlanError::TooLarge {
            field: "previous_path".into(),
            message: format!(
                "{} poses exceed the limit of {}",
                path.len(),
                params::MAX_PREVIOUS_POSES
            ),
        });
    }
    // a named map was resolved into the scene before `check` (which refuses a name left unread)
    let geo = crate::grid::Geometry::of(&req.scene.map);
    for (k, p) in path.iter().enumerate() {
        let field = format!("previous_path[{k}]");
        p.check(&field)?;
        if geo.cell_at(p.x, p.y).is_none() {
            return Err(SceneError::new(field, "is off the map").into());
        }
    }
    Ok(())
}

//! Stage 5 of a plan: the search on the lattice with the combined cost — where it ends (the goal
//! or the nearest free cell within the tolerance), its heuristic (the obstacle-aware field or
//! Euclidean), the search itself on a pooled context, the path being followed kept unless the
//! new one is cheaper by the margin; its tables then go to `keep` (`Searched`).

use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::check::Checked;
use super::choose::Chosen;
use super::costs::Prepared;
use super::keep::{self, Costs};
use super::navigation::{GoalChoice, NavCache};
use super::scene::ReadScene;
use super::{PlanError, PlanRequest, PlanService, previous};
use crate::cancel::Cancel;
use crate::grid::Grid;
use crate::heuristic::{Euclidean, FieldHeuristic, Heuristic, WithTurns};
use crate::lattice::{Lattice, State, heading_of};
use crate::scene::SceneError;
use crate::search::{
    GoalSpec, NoSocial, Outcome, SearchContext, SearchParams, SearchResult, astar_with,
};
use crate::social::ProviderError;
use crate::social::lazy::{LazyCosts, PlanCosts};

/// Search contexts above this many bytes are freed after use rather than pooled: a 2048² map's
/// context is 512 MB, and one such request should not pin that memory for good.
const POOLED_CONTEXT_MAX_BYTES: usize = 160 << 20;

/// Search contexts kept for reuse: one per search that can run at once.
pub(super) struct Contexts {
    pub pool: Mutex<Vec<SearchContext>>,
    pub max_pooled: usize,
}

/// Stage 5's result: the search's (or the kept path's) result, what its heuristic and goal
/// choice came to, and the costs it read.
pub(super) struct Searched {
    pub result: SearchResult,
    pub heuristic_cells: u64,
    pub search_ms: f64,
    pub goal: GoalChoice,
    /// Whether the path is the rest of the request's `previous_path`, and that rest's cost.
    pub kept_previous: bool,
    pub previous_cost: Option<f64>,
    pub costs: Costs,
}

/// Stage 5 on the lattice: the search with the prepared tables (none when the plan's time ran
/// out while they were built: the search then ends at once, at its limit), the previous path
/// kept or not, and the tables kept (whole when the response returns cost maps).
#[allow(clippy::too_many_arguments)]
pub(super) fn search(
    svc: &PlanService,
    req: &PlanRequest,
    grid: &Grid,
    layer_key: u64,
    scene: &ReadScene<'_>,
    chosen: &Chosen,
    checked: &Checked,
    prepared: Prepared,
    mut out_of_time: bool,
    budget: &Cancel,
    cancel: &Cancel,
    t0: Instant,
) -> Result<Searched, PlanError> {
    let layer = (prepared.ms, prepared.built);
    let (parts, keys): (Vec<LazyCosts>, Vec<(Vec<u8>, bool)>) = prepared.parts.into_iter().unzip();
    let social_floor = social_floor(&parts, chosen, &scene.geo);
    let mut plan_costs =
        PlanCosts::new(parts, budget.clone()).with_running(svc.costs.running.clone());
    let t_search = Instant::now();
    let goal = goal_for(
        &svc.nav,
        req,
        grid,
        scene,
        checked,
        &social_floor,
        layer_key,
    )?;
    let (result, heuristic_cells) = if out_of_time {
        (SearchResult::cut_off(0), 0)
    } else {
        let lattice = Lattice::with_motion(grid, checked.motion);
        let (start, spec) = ends(req, scene, checked, &goal);
        let params = search_params(chosen, checked, cancel, t0);
        svc.contexts
            .search(&lattice, start, spec, &goal, &mut plan_costs, &params)
    };
    // the search fills the tiles it reads: that time is the cost map's, not the search's
    let fill_in_search = plan_costs.fill_time;
    let search_ms = (t_search.elapsed().saturating_sub(fill_in_search)).as_secs_f64() * 1e3;
    // the plan's time ran out while a learned table was filled: the search's limit
    let filled_out = matches!(plan_costs.error(), Some(ProviderError::Cancelled))
        || result.outcome == Outcome::Cancelled;
    let result = if (out_of_time || filled_out) && !cancel.is_cancelled() {
        let _ = plan_costs.take_error();
        out_of_time = true;
        SearchResult::cut_off(result.expanded)
    } else {
        result
    };
    if let Some(e) = plan_costs.take_error() {
        if matches!(e, ProviderError::Cancelled) {
            // cancelled while filling: the tiles filled before are good for the next try
            keep::keep(&svc.costs, plan_costs, keys, layer, false);
        }
        return Err(e.into());
    }
    if result.outcome == Outcome::Cancelled {
        // the tiles filled so far are good for the next try: keep them
        keep::keep(&svc.costs, plan_costs, keys, layer, false);
        return Err(PlanError::Cancelled);
    }
    // the path being followed, kept unless the new one is cheaper by the margin
    let (start, spec) = ends(req, scene, checked, &goal);
    let previous =
        previous::rest(&req.previous_path, &scene.geo, start, &spec, false).and_then(|rest| {
            let lattice = Lattice::with_motion(grid, checked.motion);
            crate::search::price(&lattice, &rest, &mut plan_costs, chosen.w)
        });
    let previous_cost = previous.as_ref().map(|p| p.cost);
    let (result, kept_previous) = match previous {
        Some(old) if previous::keeps(&result, old.cost, checked.switch_margin) => (
            SearchResult {
                expanded: result.expanded,
                // what the new search found of the optimum holds whichever path is kept
                lower_bound: result.lower_bound.min(old.cost),
                ..old
            },
            true,
        ),
        _ => (result, false),
    };
    if let Some(e) = plan_costs.take_error() {
        return Err(e.into());
    }
    // a plan out of its time fills nothing more (its cost map is what was built)
    let whole = req.include_cost_map && !out_of_time;
    if whole {
        plan_costs.fill_all()?;
    }
    let mut costs = keep::keep(&svc.costs, plan_costs, keys, layer, whole);
    costs.reused_within_m = prepared.reused_within_m;
    // cached: every table came from the cache and nothing more had to be evaluated
    costs.cached &= prepared.all_hit;
    Ok(Searched {
        result,
        heuristic_cells,
        search_ms,
        goal,
        kept_previous,
        previous_cost,
        costs,
    })
}

/// Where the search ends: the goal cell, or the nearest within the tolerance (a 422 when
/// none will do). `social_floor` as for `NavCache::choose_goal`.
pub(super) fn goal_for(
    nav: &NavCache,
    req: &PlanRequest,
    grid: &Grid,
    scene: &ReadScene<'_>,
    checked: &Checked,
    social_floor: &[(usize, f32)],
    layer_key: u64,
) -> Result<GoalChoice, PlanError> {
    let mut goal = nav
        .choose_goal(
            grid,
            &checked.motion,
            checked.heuristic.uses_field(),
            (req.scene.goal.x, req.scene.goal.y),
            scene.goal_cell,
            scene.start_cell,
            checked.goal_tolerance,
            social_floor,
            layer_key,
        )
        .ok_or_else(|| {
            SceneError::new(
                "goal",
                "lies in a blocked cell (an obstacle or within robot_radius of one) and no free cell within params.goal_tolerance can be reached",
            )
            .coded(crate::scene::SceneCode::GoalOccupied)
        })?;
    if checked.heuristic.uses_turns() {
        let (_, spec) = ends(req, scene, checked, &goal);
        goal.turns = Some(nav.turn_table(grid.geometry.resolution, &checked.motion, &spec));
    }
    Ok(goal)
}

impl Contexts {
    /// One search on a pooled context, with the goal's heuristic: the field (shared by the
    /// plans to this goal, which take turns with it) or Euclidean; and the cells the field
    /// closed for it.
    pub(super) fn search(
        &self,
        lattice: &Lattice<'_>,
        start: State,
        spec: GoalSpec,
        goal: &GoalChoice,
        costs: &mut PlanCosts,
        params: &SearchParams,
    ) -> (SearchResult, u64) {
        let mut ctx = self
            .pool
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pop()
            .unwrap_or_default();
        let (result, cells) = match &goal.field {
            Some(field) => {
                // the field is this (grid, goal)'s: plans to the same goal take turns with it
                let mut f = field.lock().unwrap_or_else(|p| p.into_inner());
                let before = goal.closed_before.min(f.closed);
                let mut fh = WithTurns {
                    inner: FieldHeuristic {
                        field: &mut f,
                        grid: lattice.grid,
                        motion: lattice.motion,
                    },
                    table: goal.turns.as_deref(),
                    goal: goal.cell,
                };
                let r = run(&mut ctx, lattice, start, spec, costs, &mut fh, params);
                let cells = f.closed - before;
                (r, cells)
            }
            None => {
                let mut e = Euclidean {
                    goal: goal.cell,
                    resolution: lattice.grid.geometry.resolution,
                };
                (
                    run(&mut ctx, lattice, start, spec, costs, &mut e, params),
                    0,
                )
            }
        };
        let mut pool = self.pool.lock().unwrap_or_else(|p| p.into_inner());
        // keep a context per concurrent search, not one per request ever seen, and none so big
        // that keeping it would hold a huge map's memory after its request
        if pool.len() < self.max_pooled && ctx.bytes() <= POOLED_CONTEXT_MAX_BYTES {
            pool.push(ctx);
        }
        (result, cells)
    }
}

/// The search's start state and goal, the same for the lattice and the space-time search.
pub(super) fn ends(
    req: &PlanRequest,
    scene: &ReadScene<'_>,
    checked: &Checked,
    goal: &GoalChoice,
) -> (State, GoalSpec) {
    let start = State {
        i: scene.start_cell.0,
        j: scene.start_cell.1,
        h: heading_of(req.scene.start.yaw),
    };
    let spec = GoalSpec {
        i: goal.cell.0,
        j: goal.cell.1,
        heading: req.scene.goal.yaw.map(heading_of),
        // the tolerance in whole 45° steps (a hair's margin: π/4 itself is one step)
        heading_slack: ((checked.yaw_tolerance + 1e-9) / std::f64::consts::FRAC_PI_4) as usize,
    };
    (start, spec)
}

/// The search's knobs, the same for the lattice and the space-time search; its time is what
/// is left of the plan's `timeout_ms` since the plan began at `t0`.
pub(super) fn search_params(
    chosen: &Chosen,
    checked: &Checked,
    cancel: &Cancel,
    t0: Instant,
) -> SearchParams {
    SearchParams {
        w: chosen.w,
        k_thresh: chosen.k_thresh,
        max_expansions: checked.max_expansions,
        timeout: Duration::from_millis(checked.timeout_ms).saturating_sub(t0.elapsed()),
        cancel: cancel.clone(),
        suboptimality: checked.suboptimality,
    }
}

/// What the heuristic field may charge for the social cost of entering each cell: for a
/// planner with no social heuristic of its own (the oracle, proxemic) whose tables are whole,
/// w × the least c_s of any move into the cell, the higher over the parts (the search adds
/// their max per move). Empty for hplsv, whose h_s already speaks for the social cost and whose
/// tables are filled as the search goes.
fn social_floor(
    parts: &[LazyCosts],
    chosen: &Chosen,
    geo: &crate::grid::Geometry,
) -> Vec<(usize, f32)> {
    if chosen.k_thresh.is_some()
        || chosen.w <= 0.0
        || parts.is_empty()
        || !parts.iter().all(|p| p.is_complete())
    {
        return Vec::new();
    }
    let mut by_cell = std::collections::BTreeMap::<usize, f32>::new();
    for p in parts {
        for (k, c) in p.map().min_entering_costs(geo) {
            let e = by_cell.entry(k).or_insert(0.0);
            *e = e.max(c);
        }
    }
    // rounded down, so that f32 arithmetic never lifts the bound above what the search pays
    let w = chosen.w as f32;
    by_cell
        .into_iter()
        .map(|(k, c)| (k, (c * w) * (1.0 - 1e-6)))
        .collect()
}

/// One search with heuristic `h`: plain A* when no social cost is added.
fn run<H: Heuristic>(
    ctx: &mut SearchContext,
    lattice: &Lattice<'_>,
    start: State,
    spec: GoalSpec,
    costs: &mut PlanCosts,
    h: &mut H,
    params: &SearchParams,
) -> SearchResult {
    if costs.parts().is_empty() {
        astar_with(ctx, lattice, start, spec, &mut NoSocial, h, params)
    } else {
        astar_with(ctx, lattice, start, spec, costs, h, params)
    }
}

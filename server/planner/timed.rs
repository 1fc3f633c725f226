//! A plan in space-time, for scenes where people walk: the people predicted at every time step,
//! each step's scene priced as the planner prices any scene (the oracle's zones, the proxemic
//! layer, the learned costs, all reading the people where they will be then), walkers blocking
//! the cells they will be in rather than where they stand now, and the space-time search.

use std::collections::HashSet;

use std::time::{Duration, Instant};

use super::check::Checked;
use super::costs::Prepared;
use super::keep;
use super::respond::{self, TimeOut};
use super::scene::{ReadScene, robot_grid};
use super::search::{ends, goal_for, search_params};
use super::{
    PlanError, PlanRequest, PlanResponse, PlanService, PointOut, PredictionOut, TimeUsed, choose,
    previous,
};
use crate::cancel::Cancel;
use crate::grid::Vec2;
use crate::heuristic::{Euclidean, FieldHeuristic, WithTurns};
use crate::lattice::Lattice;
use crate::predict::Predictor;
use crate::scenario::Layers;
use crate::scene::Person;
use crate::search::Outcome;
use crate::social::lazy::{LazyCosts, PlanCosts};
use crate::social::{LayerStats, ProviderError};
use crate::spacetime::{TimedCost, TimedParams, TimedResult, astar_timed, price_timed};

type CellSet = HashSet<usize, foldhash::fast::FixedState>;

/// How near a walker must come (in this time step or the next) for a wait to be worth trying,
/// metres: a few strides.
const WAIT_NEAR_M: f64 = 2.5;
/// Time matters within this distance of where a walker is or will be in the next
/// [`AHEAD_S`] seconds (their zone, and room to go round it), metres.
const TIME_NEAR_M: f64 = 2.5;
const AHEAD_S: f64 = 2.0;

/// Every time step's social cost and the cells its walkers take.
struct StepCosts {
    steps: Vec<PlanCosts>,
    occupied: Vec<CellSet>,
    /// Where each step's walkers are, and where they will be [`AHEAD_S`] later.
    walkers: Vec<Vec<(Vec2, Vec2)>>,
    geo: crate::grid::Geometry,
    width: usize,
}

impl TimedCost for StepCosts {
    #[inline]
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize, slice: usize) -> f32 {
        let c = &mut self.steps[slice];
        if c.parts().is_empty() {
            0.0
        } else {
            crate::search::TransitionCost::cost(c, i, j, h, a)
        }
    }

    #[inline]
    fn occupied(&self, i: usize, j: usize, slice: usize) -> bool {
        let o = &self.occupied[slice];
        !o.is_empty() && o.contains(&(i + j * self.width))
    }

    fn stopped(&self) -> bool {
        self.steps
            .iter()
            .any(crate::search::TransitionCost::stopped)
    }

    fn may_wait(&self, i: usize, j: usize, slice: usize) -> bool {
        let c = self.geo.center(i, j);
        let near = |k: usize| {
            self.walkers
                .get(k)
                .is_some_and(|w| w.iter().any(|(p, _)| (p - c).norm() <= WAIT_NEAR_M))
        };
        near(slice) || near(slice + 1)
    }

    fn time_matters(&self, i: usize, j: usize, slice: usize) -> bool {
        let c = self.geo.center(i, j);
        let near = |k: usize| {
            self.walkers.get(k).is_some_and(|w| {
                w.iter()
                    .any(|(p, q)| crate::grid::dist_to_segment(c, *p, *q) <= TIME_NEAR_M)
            })
        };
        near(slice) || near(slice + 1)
    }
}

/// The cells whose centres lie within `r` of a point (never `except`).
fn disc(geo: &crate::grid::Geometry, at: Vec2, r: f64, except: &[usize], out: &mut CellSet) {
    let lo = at - Vec2::new(r, r);
    let hi = at + Vec2::new(r, r);
    for (i, j) in crate::grid::CellRect::covering(geo, lo, hi, 1).iter() {
        let k = geo.index(i, j);
        if (geo.center(i, j) - at).norm() <= r && !except.contains(&k) {
            out.insert(k);
        }
    }
}

/// A request whose scene has people walking, planned in space-time with `predictor`: the
/// same stages as a lattice plan (`scene`, `choose`, `costs`, `search`, `respond`) for every
/// time step.
pub(super) fn plan_timed(
    svc: &PlanService,
    req: &PlanRequest,
    checked: &Checked,
    cancel: &Cancel,
    t0: Instant,
    predictor: &dyn Predictor,
) -> Result<PlanResponse, PlanError> {
    // walkers are where they will be, not obstacles where they stand now
    let standing: Vec<Person> = req
        .scene
        .people
        .iter()
        .filter(|p| !p.is_walking())
        .cloned()
        .collect();
    let view = crate::scene::SceneRef {
        people: &standing,
        ..req.view()
    };
    let (grid, layer_key) = robot_grid(&svc.nav, req, view, checked)?;
    let time = checked.time;
    let n = time.slices();
    // the last step holds for every time after the horizon: priced for the people as
    // predicted then, but no walker blocks a cell in it (a walker's predicted place then is
    // no place to keep clear for ever — they will have walked on)
    let beyond = |k: usize| n > 1 && k == n - 1;
    let predicted: Vec<Vec<Person>> = (0..n)
        .map(|k| {
            predictor
                .predict(&req.scene.people, k as f64 * time.step_s)
                .into_iter()
                .flatten()
                .collect()
        })
        .collect();
    let scenes = predicted
        .iter()
        .enumerate()
        .map(|(k, people)| {
            ReadScene::with_people(req, checked, &grid, people, k as f64 * time.step_s)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut chosen = choose::choose(req, &checked.knobs, &scenes[0].layers, &svc.registry)?;
    chosen.k_thresh = chosen.k_thresh.or(chosen.timed_k_thresh);
    let geo = grid.geometry;
    let start_idx = geo.index(scenes[0].start_cell.0, scenes[0].start_cell.1);
    let goal_idx = geo.index(scenes[0].goal_cell.0, scenes[0].goal_cell.1);
    let r = checked.person_radius + checked.footprint.robot_radius;
    let mut steps = Vec::with_capacity(n);
    let mut keys0 = Vec::new();
    let mut prepare_ms = 0.0;
    let mut occupied = Vec::with_capacity(n);
    let mut walkers = Vec::with_capacity(n);
    // the plan's own time covers the tables of every step, as the search (see plan_running)
    let budget = checked.budget(cancel, t0);
    let mut out_of_time = false;
    for (k, scene) in scenes.iter().enumerate() {
        let prepared = if out_of_time {
            Prepared::none()
        } else {
            match svc
                .costs
                .prepare(&chosen, scene, checked.reuse_within_m, false, &budget)
            {
                Ok(p) => p,
                Err(PlanError::Cancelled) if !cancel.is_cancelled() => {
                    out_of_time = true;
                    Prepared::none()
                }
                Err(e) => return Err(e),
            }
        };
        prepare_ms += prepared.ms;
        let (parts, keys): (Vec<LazyCosts>, Vec<(Vec<u8>, bool)>) =
            prepared.parts.into_iter().unzip();
        if k == 0 {
            keys0 = keys;
        }
        steps.push(PlanCosts::new(parts, budget.clone()).with_running(svc.running.clone()));
        // the robot may always stay where it starts (a walker coming its way goes round a
        // robot that stands still; otherwise a walker passing over the start would leave it
        // nowhere to be), and the goal is never taken
        let except: &[usize] = &[start_idx, goal_idx];
        let mut cells = CellSet::default();
        let here: Vec<(Vec2, Vec2)> = scene
            .people
            .iter()
            .filter(|p| p.is_walking())
            .map(|p| (p.position(), p.position() + p.velocity() * AHEAD_S))
            .collect();
        if !beyond(k) {
            for &(p, _) in &here {
                disc(&geo, p, r, except, &mut cells);
            }
        }
        occupied.push(cells);
        walkers.push(here);
    }
    let t_search = Instant::now();
    // no floor of the social cost for the heuristic: it changes with time
    let goal = goal_for(&svc.nav, req, &grid, &scenes[0], checked, &[], layer_key)?;
    let lattice = Lattice::with_motion(&grid, checked.motion);
    let (start, spec) = ends(req, &scenes[0], checked, &goal);
    let params = TimedParams {
        search: search_params(&chosen, checked, cancel, t0),
        clock: checked.clock,
        slice_s: time.step_s,
        slices: n,
        allow_wait: time.allow_wait,
    };
    let mut costs = StepCosts {
        steps,
        occupied,
        walkers,
        geo,
        width: geo.width,
    };
    let (timed, heuristic_cells) = match &goal.field {
        _ if out_of_time => (TimedResult::cut_off(0), 0),
        Some(field) => {
            let mut f = field.lock().unwrap_or_else(|p| p.into_inner());
            let before = goal.closed_before.min(f.closed);
            let mut fh = WithTurns {
                inner: FieldHeuristic {
                    field: &mut f,
                    grid: &grid,
                    motion: checked.motion,
                },
                table: goal.turns.as_deref(),
                goal: goal.cell,
            };
            let r = astar_timed(&lattice, start, spec, &mut costs, &mut fh, &params);
            let cells = f.closed - before;
            (r, cells)
        }
        None => {
            let mut e = Euclidean {
                goal: goal.cell,
                resolution: geo.resolution,
            };
            (
                astar_timed(&lattice, start, spec, &mut costs, &mut e, &params),
                0,
            )
        }
    };
    // the plan's time ran out while a step's learned table was filled: the search's limit
    let filled_out = costs
        .steps
        .iter()
        .any(|c| matches!(c.error(), Some(ProviderError::Cancelled)))
        || timed.result.outcome == Outcome::Cancelled;
    let timed = if (out_of_time || filled_out) && !cancel.is_cancelled() {
        for c in &mut costs.steps {
            let _ = c.take_error();
        }
        out_of_time = true;
        TimedResult::cut_off(timed.result.expanded)
    } else {
        timed
    };
    // the path being followed, kept unless the new one is cheaper by the margin (its waits
    // are a space-time path's own)
    let previous = match timed.result.outcome {
        _ if out_of_time => None,
        Outcome::Cancelled => None,
        _ => previous::rest(&req.previous_path, &geo, start, &spec, true)
            .and_then(|rest| price_timed(&lattice, &rest, &mut costs, &params)),
    };
    let previous_cost = previous.as_ref().map(|p| p.result.cost);
    let (timed, kept_previous) = match previous {
        Some(old) if previous::keeps(&timed.result, old.result.cost, checked.switch_margin) => {
            let expanded = timed.result.expanded;
            let mut old = old;
            old.result.expanded = expanded;
            // what the new search found of the optimum holds whichever path is kept
            old.result.lower_bound = timed.result.lower_bound.min(old.result.cost);
            (old, true)
        }
        _ => (timed, false),
    };
    let fill: Duration = costs.steps.iter().map(|c| c.fill_time).sum();
    let search_ms = t_search.elapsed().saturating_sub(fill).as_secs_f64() * 1e3;
    let mut rows = 0;
    let mut first = None;
    // a plan out of its time fills nothing more
    let whole = req.include_cost_map && !out_of_time && timed.result.outcome != Outcome::Cancelled;
    // with cost maps asked for, each later step's social cost too (the slider's time on the
    // page): every table of the step filled, then their max, as the first step's `cost_map`
    let mut step_maps = Vec::with_capacity(n);
    for (k, mut c) in costs.steps.into_iter().enumerate() {
        if let Some(e) = c.take_error() {
            return Err(e.into());
        }
        if k == 0 {
            rows += c.rows;
            first = Some(c);
            continue;
        }
        if whole {
            c.fill_all()?;
            step_maps.push(match keep::combined(c.parts()) {
                Some(m) => m.entering_costs(&geo, grid.blocked()),
                None => vec![0.0; geo.cells()],
            });
        }
        rows += c.rows;
        prepare_ms += c.fill_time.as_secs_f64() * 1e3;
    }
    if timed.result.outcome == Outcome::Cancelled {
        return Err(PlanError::Cancelled);
    }
    let mut first = first.expect("at least one time step");
    if whole {
        first.fill_all()?;
    }
    // the first step's tables are the scene as it is now: worth keeping for a replan
    let mut kept = keep::keep(
        &svc.costs,
        first,
        keys0,
        (prepare_ms, LayerStats::default()),
        whole,
    );
    kept.rows = rows;
    kept.cached = rows == 0 && kept.cached;
    let layers: Vec<&Layers> = scenes.iter().map(|s| &s.layers).collect();
    let mut later_maps = step_maps.into_iter();
    let predictions = predicted
        .iter()
        .enumerate()
        .map(|(k, _)| PredictionOut {
            t: k as f64 * time.step_s,
            people: predictor
                .predict(&req.scene.people, k as f64 * time.step_s)
                .into_iter()
                .map(|p| p.map(|p| PointOut { x: p.x, y: p.y }))
                .collect(),
            // the zones are the response's to draw (respond.rs)
            zones: Vec::new(),
            // the first step's is the response's `cost_map`, filled below from the kept tables
            cost_map: if k == 0 { None } else { later_maps.next() },
        })
        .collect();
    Ok(respond::response(
        req,
        &grid,
        &scenes[0],
        &chosen,
        checked,
        &kept,
        &timed.result,
        respond::Timing {
            total_ms: t0.elapsed().as_secs_f64() * 1e3,
            search_ms,
        },
        respond::Navigation {
            heuristic_cells,
            goal_cell: goal.cell,
            goal_moved_m: goal.moved_m,
            kept_previous,
            previous_cost,
        },
        Some(TimeOut {
            times: timed.times,
            waits: timed.waits,
            layers: &layers,
            slices: timed.slices,
            predictions,
            used: TimeUsed {
                allow_wait: time.allow_wait,
                prediction_horizon_s: time.horizon_s,
                time_step_s: time.step_s,
                predictor: predictor.name().to_string(),
            },
        }),
    ))
}

//! Evaluation: every planner on seeded scene sets that mirror the paper's experiments (the
//! 30×30 demo, a 100×100 map, 0.2 m continuous scenes) plus rotated and bent queues, a walled
//! room and continuous scenes at both ends of the 0.1–1 m range, each from many starts; a table
//! per set and planner.

use std::path::Path;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::train::TrainConfig;
use crate::grid::Vec2;
use crate::model::{Model, ModelRegistry, Runtime, runtime};
use crate::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use crate::scenario::Zone;
use crate::scene::Scene;

pub use crate::scenes::{EvalSet, sets, sets_of};

/// One row of the table: a planner on a set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[schema(as = EvalRow, example = json!({"set": "demo 30×30", "planner": "hplsv", "cases": 40, "found_pct": 100.0, "cut_pct": 0.0, "length_vs_oracle": 1.01, "missed_vs_oracle": 0, "length_vs_astar": 1.15, "expanded_vs_oracle": 1.9, "mean_expanded": 220.0, "mean_ms": 0.4}))]
pub struct Row {
    /// The evaluation set.
    #[schema(example = "demo 30×30")]
    pub set: String,
    /// The planner.
    #[schema(example = "hplsv")]
    pub planner: String,
    /// Cases in the set.
    #[schema(example = 40)]
    pub cases: usize,
    /// Share of cases with a path, %.
    #[schema(example = 100.0)]
    pub found_pct: f64,
    /// Share of found paths that enter the zone of any of the set's layers, %.
    #[schema(example = 0.0)]
    pub cut_pct: f64,
    /// Mean path length over the oracle's, on cases both found.
    #[schema(example = 1.01)]
    pub length_vs_oracle: f64,
    /// Cases where the oracle found a path and this planner did not.
    #[schema(example = 0)]
    pub missed_vs_oracle: usize,
    /// Mean path length over plain A*'s, on cases both found.
    #[schema(example = 1.15)]
    pub length_vs_astar: f64,
    /// Mean expansions over the oracle's, on cases both found: whether the social heuristic
    /// narrows the search as much as the exact cost does.
    #[schema(example = 1.9)]
    pub expanded_vs_oracle: f64,
    /// Mean states expanded per case.
    #[schema(example = 220.0)]
    pub mean_expanded: f64,
    /// Mean planning time per case, ms.
    #[schema(example = 0.4)]
    pub mean_ms: f64,
}

/// The violations of a plan counted by the set's own layers (a plan that applied more layers
/// reports theirs too).
fn set_violations(r: &crate::planner::PlanResponse, layers: &[&str]) -> usize {
    r.layers
        .iter()
        .filter(|l| layers.contains(&l.scenario.as_str()))
        .map(|l| l.violations)
        .sum()
}

/// Plans every case of every set with every planner.
pub fn evaluate(
    service: &PlanService,
    sets: &[EvalSet],
    planners: &[PlannerKind],
    model: Option<&str>,
    hplsv_params: &crate::planner::PlanParams,
) -> Vec<Row> {
    evaluate_with(service, sets, planners, model, hplsv_params, &mut |_| {})
}

/// `evaluate`, calling `on_plan` with the number of plans done after each one (of
/// sets × planners × cases).
pub fn evaluate_with(
    service: &PlanService,
    sets: &[EvalSet],
    planners: &[PlannerKind],
    model: Option<&str>,
    hplsv_params: &crate::planner::PlanParams,
    on_plan: &mut dyn FnMut(u64),
) -> Vec<Row> {
    let mut done = 0u64;
    let mut rows = Vec::new();
    for set in sets {
        let runs: Vec<Vec<Option<crate::planner::PlanResponse>>> = planners
            .iter()
            .map(|&p| {
                set.scenes
                    .iter()
                    .map(|s| {
                        let mut req = PlanRequest::from_scene(s.clone(), p);
                        if p == PlannerKind::Hplsv {
                            req.model = model.map(str::to_string);
                            req.params = hplsv_params.clone();
                        }
                        // the sets are the training's scenes: judged for the robot trained
                        // on them, a point (docs/results.md)
                        req.params = req.params.or_point_robot();
                        // judged by the zones as they are at the frame (the training's reward),
                        // so planned for that frame: people who move are `--people`'s to judge
                        req.params.time_aware = Some(false);
                        // the set's own layers judge it, and the planners apply those alone —
                        // but hplsv without a named model prices every norm everywhere, as a
                        // request that names no layers gets it: its networks decide where their
                        // norms apply (judged below by the set's layers only)
                        if !(p == PlannerKind::Hplsv && model.is_none()) {
                            req.params.layers =
                                Some(set.layers.iter().map(|l| l.to_string()).collect());
                        }
                        let r = service.plan(&req).ok();
                        done += 1;
                        on_plan(done);
                        r
                    })
                    .collect()
            })
            .collect();
        let oracle = planners.iter().position(|&p| p == PlannerKind::Oracle);
        let astar = planners.iter().position(|&p| p == PlannerKind::Astar);
        // mean of mine/theirs over the cases both found, of a figure of a plan
        let ratio_to = |mine: &[Option<crate::planner::PlanResponse>],
                        theirs: Option<usize>,
                        fig: fn(&crate::planner::PlanResponse) -> f64| {
            let Some(t) = theirs else { return f64::NAN };
            let (mut sum, mut n) = (0.0, 0usize);
            for (m, t) in mine.iter().zip(&runs[t]) {
                if let (Some(m), Some(t)) = (m, t)
                    && m.found
                    && t.found
                    && fig(t) > 0.0
                {
                    sum += fig(m) / fig(t);
                    n += 1;
                }
            }
            if n > 0 { sum / n as f64 } else { f64::NAN }
        };
        for (k, &p) in planners.iter().enumerate() {
            let r = &runs[k];
            let n = r.len().max(1) as f64;
            let found: Vec<&crate::planner::PlanResponse> =
                r.iter().flatten().filter(|x| x.found).collect();
            let nf = found.len().max(1) as f64;
            let missed = oracle.map_or(0, |o| {
                r.iter()
                    .zip(&runs[o])
                    .filter(|(m, t)| {
                        t.as_ref().is_some_and(|t| t.found) && !m.as_ref().is_some_and(|m| m.found)
                    })
                    .count()
            });
            rows.push(Row {
                set: set.name.clone(),
                planner: p.name().into(),
                cases: r.len(),
                found_pct: 100.0 * found.len() as f64 / n,
                cut_pct: 100.0
                    * found
                        .iter()
                        .filter(|x| set_violations(x, &set.layers) > 0)
                        .count() as f64
                    / nf,
                length_vs_oracle: ratio_to(r, oracle, |x| x.length_m),
                missed_vs_oracle: missed,
                length_vs_astar: ratio_to(r, astar, |x| x.length_m),
                expanded_vs_oracle: ratio_to(r, oracle, |x| x.expanded as f64),
                mean_expanded: found.iter().map(|x| x.expanded as f64).sum::<f64>() / nf,
                mean_ms: found.iter().map(|x| x.timing_ms).sum::<f64>() / nf,
            });
        }
    }
    rows
}

/// The rows as a Markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| set | planner | cases | found % | cut % | length vs oracle | length vs astar | missed vs oracle | expansions | expansions vs oracle | plan ms |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {:.1} | {:.1} | {:.3} | {:.3} | {} | {:.0} | {:.2} | {:.2} |\n",
            r.set,
            r.planner,
            r.cases,
            r.found_pct,
            r.cut_pct,
            r.length_vs_oracle,
            r.length_vs_astar,
            r.missed_vs_oracle,
            r.mean_expanded,
            r.expanded_vs_oracle,
            r.mean_ms
        ));
    }
    s
}

/// How a provider prices the moves that enter the queue zone, at one resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PricingRow {
    /// Map resolution, m/cell.
    pub resolution: f64,
    /// Forward/backward moves from a free cell outside the zone into a free zone cell.
    pub moves: usize,
    /// Share of them priced c_s < 0.5, %.
    pub below_half_pct: f64,
    /// Share of them priced c_s < 0.2, %.
    pub below_fifth_pct: f64,
    pub mean_cost: f64,
}

/// How `provider` prices every move into the queue zone (the goal cell excepted) on the distinct
/// scenes of `sets`, by resolution. A perfect Q_s prices them all at 1; the planner is only
/// tempted into the zone where one is priced low, so this reads a model's weak spots without
/// depending on which starts the sets happen to have.
pub fn entry_pricing(
    provider: &dyn crate::social::CostProvider,
    sets: &[EvalSet],
) -> Result<Vec<PricingRow>, String> {
    use crate::lattice::{Action, HEADINGS, State, apply};
    use crate::scenario::violates_at;
    use crate::social::BuildInput;
    // resolution in µm (a sortable key) → (moves, < 0.5, < 0.2, sum of c_s)
    let mut by_res: std::collections::BTreeMap<u64, (usize, usize, usize, f64)> =
        Default::default();
    let mut last: Option<&Scene> = None;
    for (set, scene) in sets
        .iter()
        .flat_map(|s| s.scenes.iter().map(move |c| (s, c)))
    {
        // the sets give each scene several starts in a row; the table is the same for all
        if last
            .is_some_and(|l| l.map == scene.map && l.people == scene.people && l.goal == scene.goal)
        {
            continue;
        }
        last = Some(scene);
        let grid = crate::grid::Grid::build(scene.view(), crate::scene::DEFAULT_PERSON_RADIUS)
            .map_err(|e| e.to_string())?;
        let geo = grid.geometry;
        let goal = Vec2::new(scene.goal.x, scene.goal.y);
        let goal_cell = geo.cell_at(goal.x, goal.y).ok_or("goal off the map")?;
        let social = crate::scenario::Layers::only(
            &crate::scenario::SceneInput {
                goal,
                people: &scene.people,
                geometry: &geo,
                ahead_s: 0.0,
            },
            &set.layers,
        );
        let map = provider
            .build(&BuildInput {
                geometry: &geo,
                goal,
                goal_cell,
                people: &scene.people,
                social: &social,
                limits: Default::default(),
            })
            .map_err(|e| e.to_string())?;
        let in_zone = |i, j| violates_at(&geo, &social, goal_cell, i, j);
        let free = |i, j| !grid.is_blocked(geo.index(i, j));
        let e = by_res
            .entry((geo.resolution * 1e6).round() as u64)
            .or_default();
        // the cells round the zone, not the provider's region: the moves counted are the same
        // whatever the provider (one that prices nothing has no region at all)
        let Some((lo, hi)) = social.bounds() else {
            continue;
        };
        for (i, j) in crate::grid::CellRect::covering(&geo, lo, hi, 2).iter() {
            if !free(i, j) || in_zone(i, j) {
                continue;
            }
            for h in 0..HEADINGS {
                for a in [Action::Forward, Action::Backward] {
                    let Some(n) = apply(State { i, j, h }, a, geo.width, geo.height) else {
                        continue;
                    };
                    if !free(n.i, n.j) || !in_zone(n.i, n.j) {
                        continue;
                    }
                    let c = map.at(i, j, h, a.index());
                    e.0 += 1;
                    e.1 += usize::from(c < 0.5);
                    e.2 += usize::from(c < 0.2);
                    e.3 += f64::from(c);
                }
            }
        }
    }
    Ok(by_res
        .into_iter()
        .filter(|(_, e)| e.0 > 0)
        .map(|(r, (n, half, fifth, sum))| PricingRow {
            resolution: r as f64 / 1e6,
            moves: n,
            below_half_pct: 100.0 * half as f64 / n as f64,
            below_fifth_pct: 100.0 * fifth as f64 / n as f64,
            mean_cost: sum / n as f64,
        })
        .collect())
}

/// The pricing rows as a Markdown table.
pub fn pricing_markdown(rows: &[PricingRow]) -> String {
    let mut s = String::from(
        "| resolution (m) | moves into the zone | priced < 0.5 % | priced < 0.2 % | mean c_s |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {:.2} | {:.2} | {:.3} |\n",
            r.resolution, r.moves, r.below_half_pct, r.below_fifth_pct, r.mean_cost
        ));
    }
    s
}

/// A service with one model from ONNX bytes (for evaluating a model that is not installed).
pub fn service_with(
    card: crate::model::ModelCard,
    onnx: &[u8],
    rt: &Runtime,
) -> Result<PlanService, String> {
    let reg = ModelRegistry::empty(rt.clone());
    let id = card.id.clone();
    reg.insert(Model::from_bytes(card, onnx, rt).map_err(|e| e.to_string())?);
    reg.set_default(&id).map_err(|e| e.to_string())?;
    Ok(PlanService::new(Arc::new(reg), Limits::default()))
}

/// The evaluation recorded in a fresh model's card: a seeded subset of every set.
pub fn card_evaluation(cfg: &TrainConfig, onnx: &[u8], dylib: Option<&Path>) -> serde_json::Value {
    card_evaluation_with(cfg, onnx, &runtime::init(&runtime::resolve_dylib(dylib)))
}

/// [`card_evaluation`] with a runtime already at hand (the server's).
pub fn card_evaluation_with(cfg: &TrainConfig, onnx: &[u8], rt: &Runtime) -> serde_json::Value {
    if let Some(why) = rt.unavailable_reason() {
        return serde_json::json!({"skipped": format!("ONNX Runtime unavailable: {why}")});
    }
    let mut card = crate::learn::card::placeholder_card(cfg);
    card.onnx = "memory".into();
    let svc = match service_with(card, onnx, rt) {
        Ok(s) => s,
        Err(e) => return serde_json::json!({"skipped": e}),
    };
    // the sets of the scenarios the model was trained on
    let sets: Vec<EvalSet> = cfg
        .scenario_names()
        .into_iter()
        .flat_map(|s| sets_of(7, 40, Some(s)))
        .collect();
    let rows = evaluate(
        &svc,
        &sets,
        &PlannerKind::all(),
        Some(&cfg.id),
        &Default::default(),
    );
    serde_json::json!({"command": "hplsv eval (seed 7, 40 cases per set)", "rows": rows})
}

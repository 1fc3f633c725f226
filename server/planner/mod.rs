//! One plan request → one plan response: validation, the cost-map cache, the search and the
//! summary figures. The CLI and the HTTP API both call `PlanService::plan`. The API types are in
//! `api`, the knobs' range checks in `params`, the cache in `cache`.

mod api;
mod cache;
mod check;
mod choose;
pub mod codes;
mod costs;
mod kind;
pub mod knobs;
mod navigation;
mod params;
pub mod planners;
mod previous;
mod respond;
pub mod ros;
mod timed;

pub use api::*;
use cache::{CostCache, put_f64};
use check::Checked;
use choose::Chosen;
pub use kind::PlannerKind;
pub use knobs::{
    HeuristicKind, KNOBS, Knob, KnobDefault, KnobType, PlanParams, Readers, bounds as param_bounds,
    knob,
};
pub use navigation::{DEFAULT_NAV_CACHE_BYTES, NavStats};
use navigation::{GoalChoice, NavCache};

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::cancel::Cancel;
use crate::costmap::Footprint;
use crate::grid::{Grid, Vec2};
use crate::heuristic::{Euclidean, FieldHeuristic, WithTurns};
use crate::lattice::{Clock, Lattice, Motion, State, heading_of};
use crate::model::{ModelError, ModelRegistry};
use crate::scenario::{Layers, SceneInput, Zone};
use crate::scene::SceneError;
use crate::search::{
    GoalSpec, NoSocial, Outcome, SearchContext, SearchParams, SearchResult, astar_with,
};
use crate::social::lazy::{LazyCosts, PlanCosts};
use crate::social::{
    BuildInput, BuildLimits, CostProvider, LayerStats, ProviderError, SocialCostMap,
};

pub use planners::hplsv::DEFAULT_SOCIAL_RESOLUTION;
pub use planners::oracle::DEFAULT_W_ORACLE;
pub use planners::proxemic::DEFAULT_W_PROXEMIC;

/// Default goal tolerance in x/y, metres.
pub const DEFAULT_GOAL_TOLERANCE: f64 = 0.25;
/// Default prediction horizon of a space-time plan, seconds: about how far constant velocity
/// still says something about a walker (a few strides).
pub const DEFAULT_PREDICTION_HORIZON_S: f64 = 6.0;
/// Default time step of a space-time plan, seconds: a walker moves 0.6 m in one at 1.2 m/s.
pub const DEFAULT_TIME_STEP_S: f64 = 0.5;

/// Step 2: the scene on its grid, read by the scenarios' layers.
struct ReadScene<'r> {
    geo: crate::grid::Geometry,
    goal: Vec2,
    goal_cell: (usize, usize),
    start_cell: (usize, usize),
    people: &'r [crate::scene::Person],
    /// Seconds ahead of now this reading is (a space-time plan's predicted scenes).
    ahead_s: f64,
    layers: Layers,
}

impl<'r> ReadScene<'r> {
    fn new(req: &'r PlanRequest, grid: &Grid) -> Result<ReadScene<'r>, PlanError> {
        Self::with_people(req, grid, &req.scene.people, 0.0)
    }

    /// The scene with its people replaced, as predicted `ahead_s` seconds from now.
    fn with_people(
        req: &'r PlanRequest,
        grid: &Grid,
        people: &'r [crate::scene::Person],
        ahead_s: f64,
    ) -> Result<ReadScene<'r>, PlanError> {
        let geo = grid.geometry;
        let goal_cell = geo
            .cell_at(req.scene.goal.x, req.scene.goal.y)
            .expect("checked by Grid::build");
        let start_cell = geo
            .cell_at(req.scene.start.x, req.scene.start.y)
            .expect("checked by Grid::build");
        let goal = Vec2::new(req.scene.goal.x, req.scene.goal.y);
        let input = SceneInput {
            goal,
            people,
            geometry: &geo,
            ahead_s,
        };
        let layers = Layers::analyse(&input, req.params.layers.as_deref(), &req.params.scenarios)?;
        Ok(ReadScene {
            geo,
            goal,
            goal_cell,
            start_cell,
            people,
            ahead_s,
            layers,
        })
    }

    fn input(&self) -> SceneInput<'_> {
        SceneInput {
            goal: self.goal,
            people: self.people,
            geometry: &self.geo,
            ahead_s: self.ahead_s,
        }
    }
}

/// Step 4's result: each part's table as the search will read it (from the cache or new) and the
/// cache key to put it back under.
struct Prepared {
    /// Each part's table, with its cache key and whether it came from the cache.
    parts: Vec<(LazyCosts, (Vec<u8>, bool))>,
    /// Every part's table came from the cache.
    all_hit: bool,
    /// The farthest a person moved since a reused table was built.
    reused_within_m: Option<f64>,
    /// What the learned layers built for this plan took.
    built: LayerStats,
    ms: f64,
}

impl Prepared {
    /// No tables: what a plan whose time ran out while they were built searches with (its
    /// search ends at once, at its limit).
    fn none() -> Prepared {
        Prepared {
            parts: Vec::new(),
            all_hit: false,
            reused_within_m: None,
            built: LayerStats::default(),
            ms: 0.0,
        }
    }
}

/// One part's table as `cost_map` found it: the table, its cache key, how far the people moved
/// since it was built (a table reused within `reuse_within_m`), and whether it came from the cache.
struct Fetched {
    costs: LazyCosts,
    key: Vec<u8>,
    moved: Option<f64>,
    hit: bool,
    built: LayerStats,
}

/// What the plan's social costs came to: each part's table (whole when the response returns cost
/// maps), their max (likewise), the rows evaluated and the time spent on them.
struct Costs {
    parts: Vec<LazyCosts>,
    map: Option<Arc<SocialCostMap>>,
    /// Nothing had to be evaluated: every cost the plan read was in the cache.
    cached: bool,
    reused_within_m: Option<f64>,
    rows: u64,
    /// Cells the learned layers evaluated (on their social grids), and the time writing their
    /// rows and running the networks.
    cells: u64,
    features_ms: f64,
    inference_ms: f64,
    ms: f64,
}

/// Configurable limits on what one plan may ask for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest map, in cells.
    pub max_cells: usize,
    /// Most people in a scene.
    pub max_people: usize,
    /// Highest `max_expansions` a request may set.
    pub max_expansions: u64,
    /// Highest `timeout_ms` a request may set.
    pub max_timeout_ms: u64,
    /// Most cells a social cost table may cover (128 bytes each); a larger region is a 413.
    pub max_social_cells: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            // a 200 × 200 m floor at 0.05 m (4000²) fits; memory is bounded by what a plan
            // touches and the navigation cache's budget, not by refusing the map
            max_cells: 4096 * 4096,
            max_people: 256,
            max_expansions: 50_000_000,
            max_timeout_ms: 30_000,
            max_social_cells: 1 << 20,
        }
    }
}

/// Why a plan could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error("{field}: {message}")]
    TooLarge { field: String, message: String },
    #[error("unknown model {0:?}")]
    UnknownModel(String),
    #[error("no model is installed for planner hplsv; train one or use another planner")]
    NoModel,
    #[error(transparent)]
    Model(ModelError),
    /// The caller cancelled the plan, or its deadline passed, before it finished.
    #[error("the plan was cancelled before it finished")]
    Cancelled,
}

impl From<ProviderError> for PlanError {
    fn from(e: ProviderError) -> Self {
        match e {
            ProviderError::Model(m) => PlanError::Model(m),
            e @ ProviderError::RegionTooLarge { .. } => PlanError::TooLarge {
                field: "people".into(),
                message: e.to_string(),
            },
            ProviderError::Cancelled => PlanError::Cancelled,
        }
    }
}

/// The largest search space (lattice states) of a plan that may run on an async worker.
pub const SMALL_PLAN_STATES: u64 = 8_192;

/// Default budget of the cost-map cache.
pub const DEFAULT_CACHE_BYTES: usize = 256 << 20;

/// Search contexts above this many bytes are freed after use rather than pooled: a 2048² map's
/// context is 512 MB, and one such request should not pin that memory for good.
const POOLED_CONTEXT_MAX_BYTES: usize = 160 << 20;

/// The planning service: models, the cost-map cache and reusable search contexts.
pub struct PlanService {
    registry: Arc<ModelRegistry>,
    cache: Mutex<CostCache>,
    nav: NavCache,
    contexts: Mutex<Vec<SearchContext>>,
    /// Most contexts kept for reuse: one per search that can run at once.
    max_pooled_contexts: usize,
    limits: Limits,
    /// Plans computing now (shared with their cost tables, which infer on every core while a
    /// plan runs alone), and the most there have been at once.
    running: Arc<AtomicUsize>,
    running_peak: AtomicUsize,
    /// Plans that stopped because their cancel fired (deadline, or the client went away).
    cancelled: AtomicU64,
    /// Whether a plan running alone computes its learned layers on every core
    /// (`social::layer`); off, on its own thread.
    parallel_layers: bool,
    /// Test hook (debug builds): plans that are not small wait for their cancel instead of
    /// searching, so a test holds a planning slot until a deadline on a machine of any speed.
    #[cfg(debug_assertions)]
    stall_searches: bool,
}

/// Counts a plan as running while it lives.
struct Running<'a>(&'a AtomicUsize);

impl Drop for Running<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Relaxed);
    }
}

impl PlanService {
    pub fn new(registry: Arc<ModelRegistry>, limits: Limits) -> Self {
        PlanService {
            registry,
            cache: Mutex::new(CostCache::new(DEFAULT_CACHE_BYTES)),
            nav: NavCache::new(navigation::DEFAULT_NAV_CACHE_BYTES),
            contexts: Mutex::new(Vec::new()),
            max_pooled_contexts: 4,
            limits,
            running: Arc::new(AtomicUsize::new(0)),
            running_peak: AtomicUsize::new(0),
            cancelled: AtomicU64::new(0),
            parallel_layers: true,
            #[cfg(debug_assertions)]
            stall_searches: false,
        }
    }

    /// Whether a plan running alone computes its learned layers (one per norm's model) on
    /// every core — the default: a robot's lone replan is not held to one core while the others
    /// idle — or on its own thread (the same tables, bit for bit: what a plan costs on one
    /// core). With other plans running, each computes its layers on its own thread.
    pub fn with_parallel_layers(mut self, parallel: bool) -> Self {
        self.parallel_layers = parallel;
        self
    }

    /// Test hook, in debug builds only: every plan that is not [small](Self::is_small) waits
    /// until its cancel fires (its deadline, or its client going away) and ends as cancelled,
    /// as a search too long for its deadline would, however fast the machine. Small plans run
    /// as usual, so the same server still answers them.
    #[cfg(debug_assertions)]
    pub fn with_stalled_searches(mut self, stall: bool) -> Self {
        self.stall_searches = stall;
        self
    }

    /// Plans that stopped early because their cancel fired: how a client (or a test) knows an
    /// abandoned search really ended instead of running to completion.
    pub fn cancelled(&self) -> u64 {
        self.cancelled.load(Ordering::Relaxed)
    }

    /// Plans computing now, and the most that ever ran at once (so a load test can check that
    /// abandoned plans never outnumber the slots).
    pub fn running(&self) -> (usize, usize) {
        (
            self.running.load(Ordering::Relaxed),
            self.running_peak.load(Ordering::Relaxed),
        )
    }

    /// Caps the cost-map cache at `bytes`.
    pub fn with_cache_bytes(self, bytes: usize) -> Self {
        self.cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .set_max_bytes(bytes);
        self
    }

    /// Caps what the maps' static layers and heuristic fields may hold together at `bytes`
    /// (the least recently used are evicted beyond it).
    pub fn with_nav_cache_bytes(mut self, bytes: usize) -> Self {
        self.nav = NavCache::new(bytes);
        self
    }

    /// What the static-layer and heuristic-field caches hold, and how often a plan found its
    /// map's static layer built.
    pub fn nav_stats(&self) -> navigation::NavStats {
        self.nav.stats()
    }

    /// Keeps at most `n` search contexts for reuse: the number of plans that run at once.
    pub fn with_pooled_contexts(mut self, n: usize) -> Self {
        self.max_pooled_contexts = n.max(1);
        self
    }

    pub fn registry(&self) -> &Arc<ModelRegistry> {
        &self.registry
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Whether a plan is bounded so tightly that it may run on an async worker: a search space
    /// of at most [`SMALL_PLAN_STATES`] states and no learned cost to evaluate (the oracle's and
    /// proxemic's tables are a few microseconds on such a map). At ~100 ns an expansion that is
    /// under a millisecond, less than the thread hand-off it saves is worth under load.
    pub fn is_small(&self, req: &PlanRequest) -> bool {
        let states = req.scene.map.width as u64 * req.scene.map.height as u64 * 8;
        states <= SMALL_PLAN_STATES && !req.planner.planner().learned()
    }

    /// The grid a request plans on: its map's inflated static layer (cached) with its people,
    /// for the robot its params describe. For tools that check paths against it.
    pub fn robot_grid(&self, req: &PlanRequest) -> Result<Grid, PlanError> {
        let checked = self.check(req)?;
        Ok(self
            .nav
            .grid(
                req.view(),
                checked.person_radius,
                checked.footprint,
                req.nav2_costs.as_deref(),
            )?
            .0)
    }

    /// Forgets every goal and scene planned so far (the heuristic fields and the social cost
    /// tables), keeping what belongs to the maps (static layers, landmarks, turn tables): the
    /// next plans are to new goals on prepared maps. For benchmarks.
    pub fn forget_goals(&self) {
        self.nav.forget_goals();
        self.cache.lock().unwrap_or_else(|p| p.into_inner()).clear();
    }

    /// Waits for the landmark builds the plans so far started (on threads of their own) to
    /// end: what a benchmark does between measurements, so that one plan's background work
    /// does not share the cores with the next one's.
    pub fn settle(&self) {
        self.nav.settle();
    }

    /// Prepares a request's map for the plans that will follow on it: its static layer and
    /// its landmarks built and cached (plans build both themselves when they are missing; the
    /// landmarks, after the first plan asks, on a thread of their own). For a map just stored,
    /// and for benchmarks that measure plans on a stored map.
    pub fn prepare_map(&self, req: &PlanRequest) -> Result<(), PlanError> {
        let checked = self.check(req)?;
        let (grid, key) = self.nav.grid(
            req.view(),
            checked.person_radius,
            checked.footprint,
            req.nav2_costs.as_deref(),
        )?;
        if checked.heuristic.uses_field() {
            self.nav
                .landmarks(key, grid.geometry, &checked.motion, true);
        }
        Ok(())
    }

    /// Plans one request. CPU-bound: call it off the async runtime.
    pub fn plan(&self, req: &PlanRequest) -> Result<PlanResponse, PlanError> {
        self.plan_with(req, &Cancel::new())
    }

    /// Plans one request, stopping with `PlanError::Cancelled` soon after `cancel` fires (the
    /// search checks it every 1024 expansions, cost-map building once per inference batch).
    pub fn plan_with(&self, req: &PlanRequest, cancel: &Cancel) -> Result<PlanResponse, PlanError> {
        self.plan_predicted(req, cancel, &crate::predict::ConstantVelocity)
    }

    /// Plans one request with `predictor` saying where walking people will be (for a
    /// space-time plan; a scene with nobody walking does not ask it).
    pub fn plan_predicted(
        &self,
        req: &PlanRequest,
        cancel: &Cancel,
        predictor: &dyn crate::predict::Predictor,
    ) -> Result<PlanResponse, PlanError> {
        let now = self.running.fetch_add(1, Ordering::Relaxed) + 1;
        self.running_peak.fetch_max(now, Ordering::Relaxed);
        let _running = Running(&self.running);
        let res = self.plan_running(req, cancel, predictor);
        if matches!(res, Err(PlanError::Cancelled)) {
            self.cancelled.fetch_add(1, Ordering::Relaxed);
        }
        res
    }

    /// The plan itself, counted as running by `plan_with`.
    fn plan_running(
        &self,
        req: &PlanRequest,
        cancel: &Cancel,
        predictor: &dyn crate::predict::Predictor,
    ) -> Result<PlanResponse, PlanError> {
        let t0 = Instant::now();
        // the steps of a plan, each a function of its own: check, read the scene, choose the
        // costs, price the scene, search, report
        let checked = self.check(req)?;
        #[cfg(debug_assertions)]
        if self.stall_searches && !self.is_small(req) {
            // as often as the search looks at its cancel, and no busier: a test hook
            while !cancel.is_cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            return Err(PlanError::Cancelled);
        }
        if checked.time.aware && crate::predict::anyone_walking(&req.scene.people) {
            return self.plan_timed(req, &checked, cancel, t0, predictor);
        }
        // a view, not a copy of the scene: a 2048² map's data is not copied per request; its
        // inflated static layer comes from the cache after the first plan on the map
        let (grid, layer_key) = self.nav.grid(
            req.view(),
            checked.person_radius,
            checked.footprint,
            req.nav2_costs.as_deref(),
        )?;
        let scene = ReadScene::new(req, &grid)?;
        let chosen = choose::choose(req, &checked.knobs, &scene.layers, &self.registry)?;
        // the plan's own time, `timeout_ms`, covers every stage from here on: the costs' build
        // and their filling stop at it too (as the search does), and the plan then ends as a
        // search cut off by its limit, not later
        let budget = checked.budget(cancel, t0);
        let mut out_of_time = false;
        let prepared =
            match self.social_costs(&chosen, &scene, checked.reuse_within_m, true, &budget) {
                Ok(p) => p,
                Err(PlanError::Cancelled) if !cancel.is_cancelled() => {
                    out_of_time = true;
                    Prepared::none()
                }
                Err(e) => return Err(e),
            };
        let layer = (prepared.ms, prepared.built);
        let (parts, keys): (Vec<LazyCosts>, Vec<(Vec<u8>, bool)>) =
            prepared.parts.into_iter().unzip();
        let social_floor = social_floor(&parts, &chosen, &scene.geo);
        let mut plan_costs =
            PlanCosts::new(parts, budget.clone()).with_running(self.running.clone());
        let t_search = Instant::now();
        let goal = self.goal_for(req, &grid, &scene, &checked, &social_floor, layer_key)?;
        let (result, heuristic_cells) = if out_of_time {
            (SearchResult::cut_off(0), 0)
        } else {
            self.search_scene(
                req,
                &grid,
                &scene,
                &chosen,
                &checked,
                &goal,
                &mut plan_costs,
                cancel,
                t0,
            )
        };
        // the search fills the tiles it reads: that time is the cost map's, not the search's
        let fill_in_search = plan_costs.fill_time;
        let search_ms = (t_search.elapsed().saturating_sub(fill_in_search)).as_secs_f64() * 1e3;
        // the plan's time ran out while a learned table was filled: the search's limit
        let filled_out = matches!(plan_costs.error(), Some(ProviderError::Cancelled))
            || result.outcome == Outcome::Cancelled;
        let (result, out_of_time) = if (out_of_time || filled_out) && !cancel.is_cancelled() {
            let _ = plan_costs.take_error();
            (SearchResult::cut_off(result.expanded), true)
        } else {
            (result, out_of_time)
        };
        if let Some(e) = plan_costs.take_error() {
            if matches!(e, ProviderError::Cancelled) {
                // cancelled while filling: the tiles filled before are good for the next try
                self.keep_costs(plan_costs, keys, layer, false);
            }
            return Err(e.into());
        }
        if result.outcome == Outcome::Cancelled {
            // the tiles filled so far are good for the next try: keep them
            self.keep_costs(plan_costs, keys, layer, false);
            return Err(PlanError::Cancelled);
        }
        // the path being followed, kept unless the new one is cheaper by the margin
        let (start, spec) = ends(req, &scene, &checked, &goal);
        let previous = previous::rest(&req.previous_path, &scene.geo, start, &spec, false)
            .and_then(|rest| {
                let lattice = Lattice::with_motion(&grid, checked.motion);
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
        let mut costs = self.keep_costs(plan_costs, keys, layer, whole);
        costs.reused_within_m = prepared.reused_within_m;
        // cached: every table came from the cache and nothing more had to be evaluated
        costs.cached &= prepared.all_hit;
        Ok(respond::response(
            req,
            &grid,
            &scene,
            &chosen,
            &checked,
            &costs,
            &result,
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
            None,
        ))
    }

    /// Step 5: the search on the lattice with the combined cost, and the heuristic cells its
    /// field closed for it.
    #[allow(clippy::too_many_arguments)]
    fn search_scene(
        &self,
        req: &PlanRequest,
        grid: &Grid,
        scene: &ReadScene<'_>,
        chosen: &Chosen,
        checked: &Checked,
        goal: &GoalChoice,
        costs: &mut PlanCosts,
        cancel: &Cancel,
        t0: Instant,
    ) -> (SearchResult, u64) {
        let lattice = Lattice::with_motion(grid, checked.motion);
        let (start, spec) = ends(req, scene, checked, goal);
        let params = search_params(chosen, checked, cancel, t0);
        self.search(&lattice, start, spec, goal, costs, &params)
    }

    /// Where the search ends: the goal cell, or the nearest within the tolerance (a 422 when
    /// none will do). `social_floor` as for `NavCache::choose_goal`.
    #[allow(clippy::too_many_arguments)]
    fn goal_for(
        &self,
        req: &PlanRequest,
        grid: &Grid,
        scene: &ReadScene<'_>,
        checked: &Checked,
        social_floor: &[(usize, f32)],
        layer_key: u64,
    ) -> Result<GoalChoice, PlanError> {
        let mut goal = self
            .nav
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
            goal.turns = Some(self.nav.turn_table(
                grid.geometry.resolution,
                &checked.motion,
                &spec,
            ));
        }
        Ok(goal)
    }

    fn search(
        &self,
        lattice: &Lattice<'_>,
        start: State,
        spec: GoalSpec,
        goal: &GoalChoice,
        costs: &mut PlanCosts,
        params: &SearchParams,
    ) -> (SearchResult, u64) {
        let mut ctx = self
            .contexts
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
        let mut pool = self.contexts.lock().unwrap_or_else(|p| p.into_inner());
        // keep a context per concurrent search, not one per request ever seen, and none so big
        // that keeping it would hold a huge map's memory after its request
        if pool.len() < self.max_pooled_contexts && ctx.bytes() <= POOLED_CONTEXT_MAX_BYTES {
            pool.push(ctx);
        }
        (result, cells)
    }
}

/// The search's start state and goal, the same for the lattice and the space-time search.
fn ends(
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
fn search_params(chosen: &Chosen, checked: &Checked, cancel: &Cancel, t0: Instant) -> SearchParams {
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
fn run<H: crate::heuristic::Heuristic>(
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

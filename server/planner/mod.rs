//! One plan request → one plan response, in stages, each a file of its own that takes and
//! returns named types: `request` (what is asked) → `check` (`Checked`) → `scene` (the robot's
//! grid and `ReadScene`) → `choose` (`Chosen`, from the request's planner in `planners`) →
//! `costs` (`Prepared`) → `search` (`Searched`, its tables handed to `keep`: `Costs`) →
//! `respond` (`PlanResponse`, the types in `response`). A scene with people walking goes from `check` to `timed`, the
//! same stages in space-time. `PlanService` holds what the stages share between plans (the
//! models, the cost cache, the maps' layers and fields, the search contexts); the CLI, the HTTP
//! API and the ROS node all call `PlanService::plan`.

mod cache;
mod check;
mod choose;
pub mod codes;
mod costs;
mod keep;
mod kind;
pub mod knobs;
mod navigation;
mod params;
pub mod planners;
mod previous;
mod request;
mod respond;
mod response;
pub mod ros;
mod scene;
mod search;
mod timed;

use cache::CostCache;
use costs::{CostStore, Prepared};
pub use kind::PlannerKind;
pub use knobs::{
    HeuristicKind, KNOBS, Knob, KnobDefault, KnobType, ParamsUsed, PlanParams, Readers, TimeUsed,
    bounds as param_bounds, knob,
};
use navigation::NavCache;
pub use navigation::{DEFAULT_NAV_CACHE_BYTES, NavStats};
pub use request::*;
pub use response::*;
use scene::ReadScene;
use search::Contexts;

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use crate::cancel::Cancel;
use crate::grid::Grid;
use crate::model::{ModelError, ModelRegistry};
use crate::scene::SceneError;
use crate::social::ProviderError;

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

/// The planning service: models, the cost-map cache and reusable search contexts.
pub struct PlanService {
    registry: Arc<ModelRegistry>,
    /// The social cost tables (stage 4) and their cache.
    costs: CostStore,
    /// The maps' static layers, heuristic fields and turn tables (stages 2 and 5).
    nav: NavCache,
    /// Search contexts kept for reuse (stage 5).
    contexts: Contexts,
    limits: Limits,
    /// Plans computing now (shared with their cost tables, which infer on every core while a
    /// plan runs alone), and the most there have been at once.
    running: Arc<AtomicUsize>,
    running_peak: AtomicUsize,
    /// Plans that stopped because their cancel fired (deadline, or the client went away).
    cancelled: AtomicU64,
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
        let running = Arc::new(AtomicUsize::new(0));
        PlanService {
            registry,
            costs: CostStore {
                cache: Mutex::new(CostCache::new(DEFAULT_CACHE_BYTES)),
                running: running.clone(),
                parallel_layers: true,
                max_social_cells: limits.max_social_cells,
            },
            nav: NavCache::new(navigation::DEFAULT_NAV_CACHE_BYTES),
            contexts: Contexts {
                pool: Mutex::new(Vec::new()),
                max_pooled: 4,
            },
            limits,
            running,
            running_peak: AtomicUsize::new(0),
            cancelled: AtomicU64::new(0),
            #[cfg(debug_assertions)]
            stall_searches: false,
        }
    }

    /// Whether a plan running alone computes its learned layers (one per norm's model) on
    /// every core — the default: a robot's lone replan is not held to one core while the others
    /// idle — or on its own thread (the same tables, bit for bit: what a plan costs on one
    /// core). With other plans running, each computes its layers on its own thread.
    pub fn with_parallel_layers(mut self, parallel: bool) -> Self {
        self.costs.parallel_layers = parallel;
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
        self.costs
            .cache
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
        self.contexts.max_pooled = n.max(1);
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
        let checked = check::check(req, &self.limits)?;
        Ok(scene::robot_grid(&self.nav, req, req.view(), &checked)?.0)
    }

    /// Forgets every goal and scene planned so far (the heuristic fields and the social cost
    /// tables), keeping what belongs to the maps (static layers, landmarks, turn tables): the
    /// next plans are to new goals on prepared maps. For benchmarks.
    pub fn forget_goals(&self) {
        self.nav.forget_goals();
        self.costs
            .cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clear();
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
        let checked = check::check(req, &self.limits)?;
        let (grid, key) = scene::robot_grid(&self.nav, req, req.view(), &checked)?;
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

    /// Checks plan params alone, as a plan's first stage checks a request's: for callers that
    /// plan many scenes with one set of params, such as `hplsv eval`, so that a bad value is
    /// one error up front rather than every plan failing.
    pub fn check_params(&self, params: &PlanParams) -> Result<(), PlanError> {
        check::check_params(params, &self.limits)
    }

    /// The plan itself, counted as running by `plan_with`: its stages in order, each in the
    /// file named after it — check, scene, choose, costs, search, respond (a scene with people
    /// walking goes from check to `timed`, the same stages in space-time).
    fn plan_running(
        &self,
        req: &PlanRequest,
        cancel: &Cancel,
        predictor: &dyn crate::predict::Predictor,
    ) -> Result<PlanResponse, PlanError> {
        let t0 = Instant::now();
        let checked = check::check(req, &self.limits)?;
        #[cfg(debug_assertions)]
        if self.stall_searches && !self.is_small(req) {
            // as often as the search looks at its cancel, and no busier: a test hook
            while !cancel.is_cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            return Err(PlanError::Cancelled);
        }
        if checked.time.aware && crate::predict::anyone_walking(&req.scene.people) {
            return timed::plan_timed(self, req, &checked, cancel, t0, predictor);
        }
        let (grid, layer_key) = scene::robot_grid(&self.nav, req, req.view(), &checked)?;
        let scene = ReadScene::new(req, &checked, &grid)?;
        let chosen = choose::choose(req, &checked.knobs, &scene.layers, &self.registry)?;
        // the plan's own time, `timeout_ms`, covers every stage from here on: the costs' build
        // and their filling stop at it too (as the search does), and the plan then ends as a
        // search cut off by its limit, not later
        let budget = checked.budget(cancel, t0);
        let (prepared, out_of_time) =
            match self
                .costs
                .prepare(&chosen, &scene, checked.reuse_within_m, true, &budget)
            {
                Ok(p) => (p, false),
                Err(PlanError::Cancelled) if !cancel.is_cancelled() => (Prepared::none(), true),
                Err(e) => return Err(e),
            };
        let searched = search::search(
            self,
            req,
            &grid,
            layer_key,
            &scene,
            &chosen,
            &checked,
            prepared,
            out_of_time,
            &budget,
            cancel,
            t0,
        )?;
        Ok(respond::response(
            req,
            &grid,
            &scene,
            &chosen,
            &checked,
            &searched.costs,
            &searched.result,
            respond::Timing {
                total_ms: t0.elapsed().as_secs_f64() * 1e3,
                search_ms: searched.search_ms,
            },
            respond::Navigation {
                heuristic_cells: searched.heuristic_cells,
                goal_cell: searched.goal.cell,
                goal_moved_m: searched.goal.moved_m,
                kept_previous: searched.kept_previous,
                previous_cost: searched.previous_cost,
            },
            None,
        ))
    }
}

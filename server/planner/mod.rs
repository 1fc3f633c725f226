//! One plan request → one plan response: validation, the cost-map cache, the search and the
//! summary figures. The CLI and the HTTP API both call `PlanService::plan`. The API types are in
//! `api`, the knobs' range checks in `params`, the cache in `cache`.

mod api;
mod cache;
mod choose;
mod params;
mod respond;

pub use api::*;
use cache::{CostCache, put_f64};
use choose::{Chosen, Knobs};
use params::nonneg;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::cancel::Cancel;
use crate::grid::{Grid, Vec2};
use crate::lattice::{DEFAULT_TURN_COST, Lattice, State, heading_of};
use crate::model::{ModelError, ModelRegistry};
use crate::scenario::{Layers, SceneInput, SocialScene};
use crate::scene::{DEFAULT_PERSON_RADIUS, SceneError};
use crate::search::{
    DEFAULT_MAX_EXPANSIONS, DEFAULT_TIMEOUT_MS, GoalSpec, NoSocial, Outcome, SearchContext,
    SearchParams, SearchResult, astar,
};
use crate::social::{BuildInput, BuildLimits, CostProvider, ProviderError, SocialCostMap};

/// Default social weight of the oracle: high enough that any detour a queue allows beats
/// entering the zone, while a start inside the zone still finds its way out.
pub const DEFAULT_W_ORACLE: f64 = 100.0;
/// Default social weight of the proxemic baseline.
pub const DEFAULT_W_PROXEMIC: f64 = 5.0;

/// What step 1 checked: the search's knobs after defaults, and the planners'.
struct Checked {
    turn_cost: f64,
    person_radius: f64,
    max_expansions: u64,
    timeout_ms: u64,
    knobs: Knobs,
}

/// Step 2: the scene on its grid, read by the scenarios' layers.
struct ReadScene<'r> {
    geo: crate::grid::Geometry,
    goal: Vec2,
    goal_cell: (usize, usize),
    start_cell: (usize, usize),
    people: &'r [crate::scene::Person],
    layers: Layers,
}

impl<'r> ReadScene<'r> {
    fn new(req: &'r PlanRequest, grid: &Grid) -> Result<ReadScene<'r>, PlanError> {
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
            people: &req.scene.people,
            geometry: &geo,
        };
        let layers = Layers::analyse(&input, req.params.layers.as_deref(), &req.params.scenarios)?;
        Ok(ReadScene {
            geo,
            goal,
            goal_cell,
            start_cell,
            people: &req.scene.people,
            layers,
        })
    }

    fn input(&self) -> SceneInput<'_> {
        SceneInput {
            goal: self.goal,
            people: self.people,
            geometry: &self.geo,
        }
    }
}

/// Step 4's result: each part's cost map, their max, whether all came from the cache.
struct Costs {
    parts: Vec<Arc<SocialCostMap>>,
    map: Option<Arc<SocialCostMap>>,
    cached: bool,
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
            max_cells: 4_194_304,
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

/// Default budget of the cost-map cache.
pub const DEFAULT_CACHE_BYTES: usize = 256 << 20;

/// Search contexts above this many bytes are freed after use rather than pooled: a 2048² map's
/// context is 512 MB, and one such request should not pin that memory for good.
const POOLED_CONTEXT_MAX_BYTES: usize = 160 << 20;

/// The planning service: models, the cost-map cache and reusable search contexts.
pub struct PlanService {
    registry: Arc<ModelRegistry>,
    cache: Mutex<CostCache>,
    contexts: Mutex<Vec<SearchContext>>,
    /// Most contexts kept for reuse: one per search that can run at once.
    max_pooled_contexts: usize,
    limits: Limits,
    /// Plans computing now, and the most there have been at once.
    running: AtomicUsize,
    running_peak: AtomicUsize,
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
            contexts: Mutex::new(Vec::new()),
            max_pooled_contexts: 4,
            limits,
            running: AtomicUsize::new(0),
            running_peak: AtomicUsize::new(0),
        }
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

    /// Plans one request. CPU-bound: call it off the async runtime.
    pub fn plan(&self, req: &PlanRequest) -> Result<PlanResponse, PlanError> {
        self.plan_with(req, &Cancel::new())
    }

    /// Plans one request, stopping with `PlanError::Cancelled` soon after `cancel` fires (the
    /// search checks it every 1024 expansions, cost-map building once per inference batch).
    pub fn plan_with(&self, req: &PlanRequest, cancel: &Cancel) -> Result<PlanResponse, PlanError> {
        let now = self.running.fetch_add(1, Ordering::Relaxed) + 1;
        self.running_peak.fetch_max(now, Ordering::Relaxed);
        let _running = Running(&self.running);
        let t0 = Instant::now();
        // the steps of a plan, each a function of its own: check, read the scene, choose the
        // costs, price the scene, search, report
        let checked = self.check(req)?;
        // a view, not a copy of the scene: a 2048² map's data is not copied per request
        let grid = Grid::build(req.view(), checked.person_radius)?;
        let scene = ReadScene::new(req, &grid)?;
        let chosen = self.choose(req, &checked.knobs, &scene.layers)?;
        let costs = self.social_costs(&chosen, &scene, cancel)?;
        let t_search = Instant::now();
        let result = self.search_scene(req, &grid, &scene, &chosen, &checked, &costs, cancel);
        let search_ms = t_search.elapsed().as_secs_f64() * 1e3;
        if result.outcome == Outcome::Cancelled {
            return Err(PlanError::Cancelled);
        }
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
        ))
    }

    /// Step 1: the request's sizes and knobs, before any work is done.
    fn check(&self, req: &PlanRequest) -> Result<Checked, PlanError> {
        req.view().validate_numbers()?;
        // every value is checked before the sizes: a request with a bad value is told about it
        // (422), however large its map
        let knobs = self.knobs(req)?;
        crate::scenario::check_params(req.params.layers.as_deref(), &req.params.scenarios)?;
        let p = &req.params;
        let turn_cost = nonneg("turn_cost", p.turn_cost, 100.0)?.unwrap_or(DEFAULT_TURN_COST);
        let person_radius =
            nonneg("person_radius", p.person_radius, 10.0)?.unwrap_or(DEFAULT_PERSON_RADIUS);
        let max_expansions = p
            .max_expansions
            .unwrap_or(DEFAULT_MAX_EXPANSIONS.min(self.limits.max_expansions));
        if max_expansions == 0 || max_expansions > self.limits.max_expansions {
            return Err(SceneError::new(
                "params.max_expansions",
                format!("must be from 1 to {}", self.limits.max_expansions),
            )
            .into());
        }
        let timeout_ms = p
            .timeout_ms
            .unwrap_or(DEFAULT_TIMEOUT_MS.min(self.limits.max_timeout_ms));
        if timeout_ms == 0 || timeout_ms > self.limits.max_timeout_ms {
            return Err(SceneError::new(
                "params.timeout_ms",
                format!("must be from 1 to {}", self.limits.max_timeout_ms),
            )
            .into());
        }
        let cells = req.scene.map.width as u64 * req.scene.map.height as u64;
        if cells > self.limits.max_cells as u64 {
            return Err(PlanError::TooLarge {
                field: "map".into(),
                message: format!(
                    "{cells} cells exceed the limit of {}",
                    self.limits.max_cells
                ),
            });
        }
        if req.scene.people.len() > self.limits.max_people {
            return Err(PlanError::TooLarge {
                field: "people".into(),
                message: format!(
                    "{} people exceed the limit of {}",
                    req.scene.people.len(),
                    self.limits.max_people
                ),
            });
        }
        Ok(Checked {
            turn_cost,
            person_radius,
            max_expansions,
            timeout_ms,
            knobs,
        })
    }

    /// Step 4: every part's cost map (cached per part), and their max.
    fn social_costs(
        &self,
        chosen: &Chosen,
        scene: &ReadScene<'_>,
        cancel: &Cancel,
    ) -> Result<Costs, PlanError> {
        let t = Instant::now();
        let mut parts = Vec::with_capacity(chosen.parts.len());
        let mut cached = !chosen.parts.is_empty();
        for part in &chosen.parts {
            let sub;
            let layers = match &part.layers {
                Some(ks) => {
                    sub = scene.layers.subset(ks);
                    &sub
                }
                None => &scene.layers,
            };
            let (m, c) = self.cost_map(
                part.provider.as_ref(),
                &scene.geo,
                scene.goal_cell,
                &scene.input(),
                layers,
                cancel,
            )?;
            cached &= c;
            parts.push(m);
        }
        let map = match parts.len() {
            0 => None,
            1 => Some(parts[0].clone()),
            _ => Some(Arc::new(SocialCostMap::max_of(
                &parts.iter().map(|m| m.as_ref()).collect::<Vec<_>>(),
            ))),
        };
        Ok(Costs {
            parts,
            map,
            cached,
            ms: t.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// Step 5: the search on the lattice with the combined cost.
    #[allow(clippy::too_many_arguments)]
    fn search_scene(
        &self,
        req: &PlanRequest,
        grid: &Grid,
        scene: &ReadScene<'_>,
        chosen: &Chosen,
        checked: &Checked,
        costs: &Costs,
        cancel: &Cancel,
    ) -> SearchResult {
        let lattice = Lattice::new(grid, checked.turn_cost);
        let start = State {
            i: scene.start_cell.0,
            j: scene.start_cell.1,
            h: heading_of(req.scene.start.yaw),
        };
        let goal = GoalSpec {
            i: scene.goal_cell.0,
            j: scene.goal_cell.1,
            heading: req.scene.goal.yaw.map(heading_of),
        };
        let params = SearchParams {
            w: chosen.w,
            k_thresh: chosen.k_thresh,
            max_expansions: checked.max_expansions,
            timeout: Duration::from_millis(checked.timeout_ms),
            cancel: cancel.clone(),
        };
        self.search(&lattice, start, goal, costs.map.as_deref(), &params)
    }

    /// One part's cost map, from the cache or built. The key is what the provider says it
    /// depends on, the geometry, the goal and the people, and — for the providers that read
    /// zones — the layers' parameters after defaults.
    fn cost_map(
        &self,
        provider: &dyn CostProvider,
        geo: &crate::grid::Geometry,
        goal_cell: (usize, usize),
        input: &SceneInput<'_>,
        layers: &Layers,
        cancel: &Cancel,
    ) -> Result<(Arc<SocialCostMap>, bool), PlanError> {
        // obstacles are not part of the key: no provider reads them, so painting a wall reuses the map
        let mut key = Vec::with_capacity(128 + input.people.len() * 40);
        provider.cache_key(&mut key);
        key.push(0);
        key.extend_from_slice(&(geo.width as u64).to_le_bytes());
        key.extend_from_slice(&(geo.height as u64).to_le_bytes());
        for v in [
            geo.resolution,
            geo.origin.x,
            geo.origin.y,
            input.goal.x,
            input.goal.y,
        ] {
            put_f64(&mut key, v);
        }
        // the zones only key the tables that are built from them, each scenario saying what
        // its zone depends on
        if provider.reads_zone() {
            layers.cache_key(&mut key);
        }
        for p in input.people {
            for v in [p.x, p.y, p.yaw, p.vx, p.vy] {
                put_f64(&mut key, v);
            }
        }
        if let Some(m) = self
            .cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&key)
        {
            return Ok((m, true));
        }
        let map = Arc::new(provider.build(&BuildInput {
            geometry: geo,
            goal: input.goal,
            goal_cell,
            people: input.people,
            social: layers,
            limits: BuildLimits {
                max_region_cells: self.limits.max_social_cells,
                cancel: cancel.clone(),
            },
        })?);
        self.cache
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .put(key, map.clone());
        Ok((map, false))
    }

    fn search(
        &self,
        lattice: &Lattice<'_>,
        start: State,
        goal: GoalSpec,
        map: Option<&SocialCostMap>,
        params: &SearchParams,
    ) -> SearchResult {
        let mut ctx = self
            .contexts
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pop()
            .unwrap_or_default();
        let result = match map {
            Some(m) => astar(&mut ctx, lattice, start, goal, m, params),
            None => astar(&mut ctx, lattice, start, goal, &NoSocial, params),
        };
        let mut pool = self.contexts.lock().unwrap_or_else(|p| p.into_inner());
        // keep a context per concurrent search, not one per request ever seen, and none so big
        // that keeping it would hold a huge map's memory after its request
        if pool.len() < self.max_pooled_contexts && ctx.bytes() <= POOLED_CONTEXT_MAX_BYTES {
            pool.push(ctx);
        }
        result
    }
}

//! The planners, registered like the norms: each is one file with a [`Planner`] (its name, what
//! it reads and the social cost it adds) and one line in [`builtin`]. Requests, the CLI, the
//! evaluator and the page (`GET /v1/planners`) all read the list from here.
//!
//! A planner decides only the social part of a plan — which cost tables the search combines
//! (max per move), with which weight and thresholds; the grid, the motion model, the search and
//! the response are the pipeline's, the same for every planner.

pub mod astar;
pub mod hplsv;
pub mod oracle;
pub mod proxemic;

use std::sync::Arc;

use crate::model::{Model, ModelRegistry};
use crate::registry::Registry;
use crate::scenario::Layers;
use crate::social::CostProvider;
use crate::social::proxemic::ProxemicParams;

use super::{PlanError, PlanRequest};

/// The planner a request that names none gets.
pub const DEFAULT: &str = hplsv::NAME;

/// Every built-in planner, in the order the page and the evaluator list them. The one
/// registration line of a new planner.
pub fn builtin() -> &'static [&'static dyn Planner] {
    &[
        &astar::Astar,
        &proxemic::ProxemicPlanner,
        &oracle::OraclePlanner,
        &hplsv::HplsvPlanner,
    ]
}

/// The built-in planners, then those registered at run time (by an application embedding the
/// library, or a test).
static REGISTRY: Registry<dyn Planner> = Registry::new(builtin);

/// Registers a planner beside the built-in ones, for every service of this process: what an
/// application that embeds hplsv (or a test) does with a planner of its own. Names are unique.
pub fn register(planner: &'static dyn Planner) -> Result<(), String> {
    let name = planner.name();
    let valid = !name.is_empty()
        && name.len() <= 32
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-');
    if !valid {
        return Err(format!(
            "planner name {name:?}: 1–32 of a–z, 0–9, '_' and '-'"
        ));
    }
    // `params.<name>` is its own knobs' object, beside the scenarios' and the plan knobs
    if crate::scenario::by_name(name).is_some()
        || name == "layers"
        || super::KNOBS.iter().any(|k| k.name == name)
    {
        return Err(format!("planner name {name:?} is a key of params already"));
    }
    REGISTRY
        .add(planner, |x| x.name())
        .map_err(|e| format!("planner {e}"))
}

/// Every registered planner: the built-in ones, then those registered at run time.
pub fn all() -> Vec<&'static dyn Planner> {
    REGISTRY.all()
}

/// The registered planner called `name`.
pub fn by_name(name: &str) -> Option<&'static dyn Planner> {
    REGISTRY.find(|p| p.name() == name)
}

/// The registered planners' names, in order.
pub fn names() -> Vec<&'static str> {
    all().iter().map(|p| p.name()).collect()
}

/// A planner: the social cost a plan adds to the search's objective, f = g_n + h_n + w(g_s + h_s).
pub trait Planner: Send + Sync {
    /// Its name in requests (`planner`), responses and the CLI.
    fn name(&self) -> &'static str;
    /// One line on what it adds, as `GET /v1/planners` says it.
    fn summary(&self) -> &'static str;
    /// Whether it adds a social cost at all: the knobs of the social cost (`w`, `k_thresh`)
    /// are read by the planners that do.
    fn social(&self) -> bool {
        true
    }
    /// Whether it evaluates a learned model: a request may name one (`model`), and its plans
    /// are never small enough for an async worker (a network to run, however small the map).
    fn learned(&self) -> bool {
        false
    }
    /// The schema of its own knobs, `params.<name>`, when it has any (as a scenario's
    /// `params.<scenario>`); the document lists it under `PlanParams`.
    fn params_schema(&self) -> Option<utoipa::openapi::RefOr<utoipa::openapi::schema::Schema>> {
        None
    }
    /// Checks its own knobs, `params.<name>` (every request's, whichever planner it asks for:
    /// a bad value is an error, not something that waits to bite when the planner changes).
    /// A planner without knobs of its own refuses the object.
    fn check_params(&self, _params: &serde_json::Value) -> Result<(), PlanError> {
        Err(crate::scene::SceneError::new(
            format!("params.{}", self.name()),
            format!("the {} planner takes no knobs of its own", self.name()),
        )
        .into())
    }
    /// The social costs it adds for a scene read into its layers.
    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError>;
}

/// What a planner chooses its costs from: the request, its knobs checked, the scene read into
/// the norms' layers, and the installed models.
pub struct ChooseInput<'a> {
    pub req: &'a PlanRequest,
    pub knobs: &'a SocialKnobs,
    /// Its own knobs, `params.<name>`, checked by `Planner::check_params` (None: not given).
    pub own: Option<&'a serde_json::Value>,
    pub layers: &'a Layers,
    pub models: &'a Arc<ModelRegistry>,
}

/// The social cost's knobs of a request, checked (each whichever planner reads it: a bad
/// value is an error, not something that waits to bite when the planner changes).
#[derive(Debug, Clone, Copy)]
pub struct SocialKnobs {
    pub w: Option<f64>,
    pub k_thresh: Option<f64>,
    pub k_s: Option<f64>,
    pub c_floor: Option<f64>,
    pub social_resolution: Option<f64>,
    pub proxemic: ProxemicParams,
}

/// One social cost a plan adds: a provider and the layers it prices (`None`: all of them,
/// as one — proxemic reads people, not layers).
pub struct Part {
    pub provider: Box<dyn CostProvider>,
    pub layers: Option<Vec<usize>>,
}

/// What a planner chose: the costs the search combines and how it weighs them.
pub struct Chosen {
    /// The costs to combine (max per transition); empty for plain A*.
    pub parts: Vec<Part>,
    /// The scenarios judged whose norm no model prices (no default model covers them), said
    /// in the response rather than skipped silently.
    pub unpriced: Vec<String>,
    pub models: Vec<Arc<Model>>,
    pub w: f64,
    pub k_thresh: Option<f64>,
    /// A learned cost's noise floor; `None` for the other planners.
    pub c_floor: Option<f64>,
    /// The resolution the learned layers are computed at; `None` for the other planners.
    pub social_resolution: Option<f64>,
    /// The social heuristic's threshold a space-time search uses when the request names none:
    /// its tables change with time, so no per-cell floor can guide it (the cards' for hplsv).
    pub timed_k_thresh: Option<f64>,
}

impl Chosen {
    /// Costs of `parts` weighed by `w`, with the request's `k_thresh` and nothing learned: what
    /// a planner with hand-made costs chooses.
    pub fn plain(parts: Vec<Part>, w: f64, k_thresh: Option<f64>) -> Chosen {
        Chosen {
            parts,
            unpriced: Vec::new(),
            models: Vec::new(),
            w,
            k_thresh,
            c_floor: None,
            social_resolution: None,
            timed_k_thresh: None,
        }
    }
}

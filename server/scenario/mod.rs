//! Social norms as runtime rules, layered like Nav2's costmap layers: each scenario is one module
//! that says which states break its norm (the zone: the virtual obstacle of its reward, and its
//! oracle), with its typed parameters and its violation report. A scene is read by every
//! registered scenario at once, and the layers combine: a state violates the scene when it
//! violates any layer.
//!
//! A norm's scene data (its training generator, evaluation sets and example scenes) lives beside
//! it in `crate::scenes`; how a state is described to a learned model is `crate::features`'s,
//! which reads only the goal and the people. Adding a scenario is its module here, its data
//! module there and one line in each registry ([`all`], `crate::scenes::all`).

pub mod groups;
pub mod queue;
pub mod walkers;

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::features::ZoneReader;
use crate::grid::{Geometry, Vec2};
use crate::lattice::State;
use crate::range::{self, Range};
use crate::scene::{Person, SceneError};

/// Every built-in scenario, in layer order. The one registration line of a new scenario.
pub fn builtin() -> &'static [&'static dyn Scenario] {
    &[
        &queue::QueueScenario,
        &groups::GroupScenario,
        &walkers::WalkerScenario,
    ]
}

/// The built-in scenarios, then those registered at run time (by an application embedding the
/// library, or a test).
static REGISTRY: crate::registry::Registry<dyn Scenario> = crate::registry::Registry::new(builtin);

/// Registers a scenario after the built-in ones, for every plan of this process (its scene
/// data goes to `crate::scenes::register`). Names are unique.
pub fn register(scenario: &'static dyn Scenario) -> Result<(), String> {
    let name = scenario.name();
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_lowercase() || c == '_') {
        return Err(format!("scenario name {name:?}: a–z and '_'"));
    }
    // `layers` is a key of `params` beside the scenarios' own objects (a name a plan knob has
    // is refused by `params.<name>` parsing as that knob's)
    if name == "layers" {
        return Err(format!("scenario name {name:?} is a key of params already"));
    }
    REGISTRY
        .add(scenario, |x| x.name())
        .map_err(|e| format!("scenario {e}"))
}

/// Every registered scenario, in layer order: the built-in ones, then those registered at
/// run time.
pub fn all() -> Vec<&'static dyn Scenario> {
    REGISTRY.all()
}

/// Looks a scenario up by name.
pub fn by_name(name: &str) -> Option<&'static dyn Scenario> {
    REGISTRY.find(|s| s.name() == name)
}

/// The registered scenarios' names, in layer order.
pub fn names() -> Vec<&'static str> {
    all().into_iter().map(|s| s.name()).collect()
}

/// What a scenario reads of a scene: the goal, the people and the map's geometry.
#[derive(Debug, Clone, Copy)]
pub struct SceneInput<'a> {
    pub goal: Vec2,
    pub people: &'a [Person],
    pub geometry: &'a Geometry,
    /// How far in the future this reading is, seconds: 0 for the scene as it is; a space-time
    /// plan reads its predicted scenes at their times, and a zone around predicted people may
    /// widen with it (the prediction's uncertainty).
    pub ahead_s: f64,
}

/// One scenario's reading of a concrete scene: its zone (where a state breaks the norm) and
/// who it involves.
pub trait Zone: Send + Sync {
    /// The scenario's name.
    fn scenario(&self) -> &'static str;
    /// Whether a world point lies where the scenario's norm is broken (the virtual obstacle).
    fn violates(&self, p: Vec2) -> bool;
    /// Axis-aligned world box (min, max) outside of which `violates` is always false;
    /// `None` when nothing is ever violated.
    fn bounds(&self) -> Option<(Vec2, Vec2)>;
    /// Indices into the scene's `people` of those the scenario involves (queue members in
    /// order, group members, walkers).
    fn members(&self) -> Vec<usize>;
    /// The parameters this reading used, after defaults, as the response reports them.
    fn params_used(&self) -> serde_json::Value;
    /// The zone as the zone-reading ablation's features read it (only the queue's has one).
    fn zone_reader(&self) -> Option<Arc<dyn ZoneReader>> {
        None
    }
    /// Appends what this reading's zone depends on besides the scene (its parameters after
    /// defaults) to a cost-map cache key, for the providers that read zones.
    fn cache_key(&self, key: &mut Vec<u8>) {
        key.extend_from_slice(self.scenario().as_bytes());
        key.push(0);
        key.extend_from_slice(self.params_used().to_string().as_bytes());
        key.push(0);
    }
}

/// A social scenario: a norm's runtime rule.
///
/// ```
/// use hplsv::grid::{Geometry, Vec2};
/// use hplsv::scenario::{SceneInput, by_name};
/// use hplsv::scene::Person;
///
/// let queue = by_name("queue").unwrap();
/// let geometry = Geometry { width: 40, height: 40, resolution: 0.1, origin: Vec2::zeros() };
/// // two people queueing above the goal at (2, 2), facing away from it
/// let people = [Person::at(2.0, 2.8, 1.57), Person::at(2.0, 3.6, 1.57)];
/// let input = SceneInput { goal: Vec2::new(2.0, 2.0), people: &people, geometry: &geometry, ahead_s: 0.0 };
/// let zone = queue.analyse(&input, None).unwrap();
/// assert_eq!(zone.members(), vec![0, 1]);
/// // beside the queue is its zone; the end of the line is not, nor far away
/// assert!(zone.violates(Vec2::new(2.3, 3.0)));
/// assert!(!zone.violates(Vec2::new(2.0, 4.8)));
/// assert!(!zone.violates(Vec2::new(0.5, 0.5)));
/// // its knobs are typed: an unknown one is an error naming the field
/// let e = queue.analyse(&input, Some(&serde_json::json!({"margn": 1}))).err().unwrap();
/// assert_eq!(e.field, "params.queue.margn");
/// ```
pub trait Scenario: Send + Sync {
    /// Its name: the key of `params.<name>`, of model cards' `scenario` and of reports.
    fn name(&self) -> &'static str;
    /// One line on the norm.
    fn description(&self) -> &'static str;
    /// The OpenAPI schema of `params.<name>`.
    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema>;
    /// Reads a scene under this scenario with its `params.<name>` (None: every default).
    /// Bad parameters are an error naming the field, e.g. `params.queue.margin`.
    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, SceneError>;
}

/// Parses a scenario's `params.<name>` object into its typed parameters (unknown fields are
/// errors), naming the field on failure.
pub fn parse_params<T: serde::de::DeserializeOwned + Default>(
    name: &str,
    params: Option<&serde_json::Value>,
) -> Result<T, SceneError> {
    // null is not an object: the document gives `params.<name>` as one
    match params {
        None => Ok(T::default()),
        Some(v) => serde_path_to_error::deserialize(v.clone()).map_err(|e| {
            // the field itself (`params.queue.bogus`), not its parent object
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            let mut field = format!("params.{name}");
            if path != "." {
                field = format!("{field}.{path}");
            }
            if let Some(unknown) = inner
                .strip_prefix("unknown field `")
                .and_then(|r| r.split('`').next())
                && !field.ends_with(unknown)
            {
                field = format!("{field}.{unknown}");
            }
            SceneError::new(field, inner)
        }),
    }
}

/// `params.<scenario>.<field>` when it is in its range in `bounds` (or absent), else a 422
/// naming it. The same table documents the range in the scenario's schema ([`schema_with`]).
pub fn param(
    scenario: &str,
    bounds: &[(&str, Range)],
    field: &str,
    v: Option<f64>,
) -> Result<Option<f64>, SceneError> {
    range::of(bounds, field).check(&format!("params.{scenario}.{field}"), v)
}

/// A scenario's params schema with the ranges of `bounds` written in.
pub fn schema_with<T: utoipa::PartialSchema>(
    bounds: &[(&str, Range)],
) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
    let mut s = T::schema();
    range::document(&mut s, bounds);
    s
}

/// Every scenario's `params.<name>`, as a request sends them.
pub type LayerParams = BTreeMap<String, serde_json::Value>;

/// The scenarios `params.layers` names (`None`: every registered one), or a 422 naming the
/// first unknown entry.
fn chosen(which: Option<&[String]>) -> Result<Vec<&'static dyn Scenario>, SceneError> {
    let Some(names) = which else {
        return Ok(all());
    };
    names
        .iter()
        .enumerate()
        .map(|(k, n)| {
            by_name(n).ok_or_else(|| {
                SceneError::new(
                    format!("params.layers[{k}]"),
                    format!("unknown scenario {n:?}; there are {}", names_joined()),
                )
            })
        })
        .collect()
}

fn names_joined() -> String {
    names().join(", ")
}

/// The scenario of `params.<k>`, or a 422: a field that is neither a planner knob nor a
/// scenario.
fn params_owner(k: &str) -> Result<&'static dyn Scenario, SceneError> {
    by_name(k).ok_or_else(|| {
        SceneError::new(
            format!("params.{k}"),
            format!(
                "unknown field: not a planner knob nor a scenario ({})",
                names_joined()
            ),
        )
    })
}

/// An empty scene, to check a scenario's parameters before any scene is read.
fn check_input<R>(f: impl FnOnce(&SceneInput<'_>) -> R) -> R {
    let geometry = Geometry {
        width: 1,
        height: 1,
        resolution: 1.0,
        origin: Vec2::zeros(),
    };
    f(&SceneInput {
        goal: Vec2::zeros(),
        people: &[],
        geometry: &geometry,
        ahead_s: 0.0,
    })
}

/// Checks a request's `params.layers` and every `params.<scenario>` object — of the layers it
/// applies and of those it does not — before any work: a typo is a 422 whatever else the request
/// asks for.
pub fn check_params(which: Option<&[String]>, params: &LayerParams) -> Result<(), SceneError> {
    chosen(which)?;
    check_input(|empty| {
        for (k, v) in params {
            params_owner(k)?.analyse(empty, Some(v))?;
        }
        Ok(())
    })
}

/// A scene read by several scenarios at once: the combined zone is the union of the layers'.
pub struct Layers {
    pub layers: Vec<std::sync::Arc<dyn Zone>>,
}

impl Layers {
    /// Reads a scene with the named scenarios (`None`: every registered one), each with its own
    /// parameters. Parameters of a scenario that is not applied are checked too; a parameter
    /// object for a scenario that is not registered is an error.
    pub fn analyse(
        input: &SceneInput<'_>,
        which: Option<&[String]>,
        params: &LayerParams,
    ) -> Result<Layers, SceneError> {
        let chosen = chosen(which)?;
        check_input(|empty| {
            for (k, v) in params {
                let s = params_owner(k)?;
                // the applied ones are read (and so checked) below, with the scene
                if !chosen.iter().any(|c| c.name() == s.name()) {
                    s.analyse(empty, Some(v))?;
                }
            }
            Ok::<(), SceneError>(())
        })?;
        let layers = chosen
            .into_iter()
            .map(|s| {
                s.analyse(input, params.get(s.name()))
                    .map(std::sync::Arc::from)
            })
            .collect::<Result<_, _>>()?;
        Ok(Layers { layers })
    }

    /// Every registered scenario with its defaults.
    pub fn defaults(input: &SceneInput<'_>) -> Layers {
        Layers::analyse(input, None, &LayerParams::new()).expect("defaults are valid")
    }

    /// Only the named scenarios, with their defaults.
    pub fn only(input: &SceneInput<'_>, names: &[&str]) -> Layers {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        Layers::analyse(input, Some(&names), &LayerParams::new()).expect("registered scenarios")
    }

    /// The layers at these indices.
    pub fn subset(&self, indices: &[usize]) -> Layers {
        Layers {
            layers: indices.iter().map(|&k| self.layers[k].clone()).collect(),
        }
    }

    /// The layer of a scenario, if it was read.
    pub fn layer(&self, name: &str) -> Option<&dyn Zone> {
        self.layers
            .iter()
            .find(|l| l.scenario() == name)
            .map(|l| l.as_ref())
    }
}

impl Zone for Layers {
    fn scenario(&self) -> &'static str {
        "layers"
    }

    fn violates(&self, p: Vec2) -> bool {
        self.layers.iter().any(|l| l.violates(p))
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        self.layers
            .iter()
            .filter_map(|l| l.bounds())
            .reduce(|(lo, hi), (l2, h2)| (lo.inf(&l2), hi.sup(&h2)))
    }

    fn members(&self) -> Vec<usize> {
        let mut m: Vec<usize> = self.layers.iter().flat_map(|l| l.members()).collect();
        m.sort_unstable();
        m.dedup();
        m
    }

    fn params_used(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.layers
                .iter()
                .map(|l| (l.scenario().to_string(), l.params_used()))
                .collect(),
        )
    }

    fn zone_reader(&self) -> Option<Arc<dyn ZoneReader>> {
        self.layers.iter().find_map(|l| l.zone_reader())
    }

    fn cache_key(&self, key: &mut Vec<u8>) {
        for l in &self.layers {
            l.cache_key(key);
        }
    }
}

/// The zone test of a path state: its cell centre lies in the scenario's zone and it is not the goal cell.
pub fn violates_at(
    input_geo: &Geometry,
    social: &dyn Zone,
    goal_cell: (usize, usize),
    i: usize,
    j: usize,
) -> bool {
    (i, j) != goal_cell && social.violates(input_geo.center(i, j))
}

/// How many path states violate the scenario's zone (paper's queue cut count).
pub fn count_violations(
    geo: &Geometry,
    social: &dyn Zone,
    goal_cell: (usize, usize),
    path: &[State],
) -> usize {
    path.iter()
        .filter(|s| violates_at(geo, social, goal_cell, s.i, s.j))
        .count()
}

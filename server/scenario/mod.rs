//! Social scenarios as pluggable units: each one says which states break its norm (the zone the
//! oracle and the trainer's reward use). How a state is described to a learned model is not a
//! scenario's business: `crate::features` reads only the goal and the people.
//!
//! The planner and the cost providers only see the `Scenario`/`SocialScene` traits; a new
//! scenario (conversation groups, passers-by) is a new implementation, not a branch in the search.

pub mod queue;

use crate::grid::{Geometry, Vec2};
use crate::scene::Person;

/// One scenario's reading of a concrete scene.
pub trait SocialScene: Send + Sync {
    /// Whether a world point lies where the scenario's norm is broken (the virtual obstacle).
    fn violates(&self, p: Vec2) -> bool;
    /// Axis-aligned world box (min, max) outside of which `violates` is always false;
    /// `None` when nothing is ever violated.
    fn bounds(&self) -> Option<(Vec2, Vec2)>;
    /// Writes the zone-reading ablation's features (`queue-ego` v5) of an agent at `pos` facing
    /// `yaw` into `out`. They contain the zone's own edges, so a model on them reads the answer:
    /// kept to measure that upper bound, never the input of a learned model (`crate::features`).
    fn zone_features(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]);
    /// Indices into the scene's `people` of those the scenario involves, in its order.
    fn members(&self) -> Vec<usize>;
}

/// A social scenario: its name, and how it reads a scene into its zone.
pub trait Scenario: Send + Sync {
    fn name(&self) -> &'static str;
    fn analyse(
        &self,
        goal: Vec2,
        people: &[Person],
        geometry: &Geometry,
        params: &ScenarioParams,
    ) -> Box<dyn SocialScene>;
}

/// Scenario knobs a request may set; `None` means the scenario's documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ScenarioParams {
    pub link_distance: Option<f64>,
    pub margin: Option<f64>,
    pub entry_half_width: Option<f64>,
}

/// Looks a scenario up by name.
pub fn by_name(name: &str) -> Option<&'static dyn Scenario> {
    match name {
        queue::NAME => Some(&queue::QueueScenario),
        _ => None,
    }
}

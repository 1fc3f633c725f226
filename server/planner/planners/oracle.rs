//! The oracle: each norm's known zone as its cost, 1 per transition into it — the cost the
//! learned layer is trained to approximate.

use super::{ChooseInput, Chosen, Part, Planner};
use crate::planner::PlanError;
use crate::social::oracle::Oracle;

pub const NAME: &str = "oracle";

/// Default social weight of the oracle: high enough that any detour a queue allows beats
/// entering the zone, while a start inside the zone still finds its way out.
pub const DEFAULT_W_ORACLE: f64 = 100.0;

pub struct OraclePlanner;

impl Planner for OraclePlanner {
    fn name(&self) -> &'static str {
        NAME
    }

    fn summary(&self) -> &'static str {
        "The known norms' cost: 1 per transition into a norm's zone."
    }

    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError> {
        let k = input.knobs;
        // one part per layer: each layer's cost map is its own zone
        let parts = (0..input.layers.layers.len())
            .map(|l| Part {
                provider: Box::new(Oracle),
                layers: Some(vec![l]),
            })
            .collect();
        Ok(Chosen::plain(
            parts,
            k.w.unwrap_or(DEFAULT_W_ORACLE),
            k.k_thresh,
        ))
    }
}

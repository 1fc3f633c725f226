//! Plain A*: no social cost (the paper's "traditional A*"), the baseline every other planner's
//! path is measured against.

use super::{ChooseInput, Chosen, Planner};
use crate::planner::PlanError;

pub const NAME: &str = "astar";

pub struct Astar;

impl Planner for Astar {
    fn name(&self) -> &'static str {
        NAME
    }

    fn summary(&self) -> &'static str {
        "Plain A*, c_s = 0 (the paper's traditional A*)."
    }

    fn social(&self) -> bool {
        false
    }

    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError> {
        let k = input.knobs;
        Ok(Chosen::plain(Vec::new(), k.w.unwrap_or(0.0), k.k_thresh))
    }
}

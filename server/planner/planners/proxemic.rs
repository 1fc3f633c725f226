//! The proxemic baseline: ROS ProxemicLayer Gaussians around people, whatever norm they follow.

use super::{ChooseInput, Chosen, Part, Planner};
use crate::planner::PlanError;
use crate::social::proxemic::Proxemic;

pub const NAME: &str = "proxemic";

/// Default social weight of the proxemic baseline.
pub const DEFAULT_W_PROXEMIC: f64 = 5.0;

pub struct ProxemicPlanner;

impl Planner for ProxemicPlanner {
    fn name(&self) -> &'static str {
        NAME
    }

    fn summary(&self) -> &'static str {
        "ROS ProxemicLayer Gaussians around people."
    }

    fn choose(&self, input: &ChooseInput<'_>) -> Result<Chosen, PlanError> {
        let k = input.knobs;
        let parts = vec![Part {
            provider: Box::new(Proxemic { params: k.proxemic }),
            layers: None,
        }];
        Ok(Chosen::plain(
            parts,
            k.w.unwrap_or(DEFAULT_W_PROXEMIC),
            k.k_thresh,
        ))
    }
}

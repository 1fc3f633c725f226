//! The planners by name: which social cost a plan adds.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Which social cost the planner adds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
#[schema(example = "hplsv")]
pub enum PlannerKind {
    /// Plain A*, c_s = 0 (the paper's "traditional A*").
    Astar,
    /// ROS ProxemicLayer Gaussians around people.
    Proxemic,
    /// The known queue cost: 1 per transition into the queue zone.
    Oracle,
    /// The learned social value Q_s of an ONNX model (the paper's method).
    #[default]
    Hplsv,
}

impl PlannerKind {
    pub const ALL: [PlannerKind; 4] = [
        PlannerKind::Astar,
        PlannerKind::Proxemic,
        PlannerKind::Oracle,
        PlannerKind::Hplsv,
    ];

    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Astar => "astar",
            PlannerKind::Proxemic => "proxemic",
            PlannerKind::Oracle => "oracle",
            PlannerKind::Hplsv => "hplsv",
        }
    }
}

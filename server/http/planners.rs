//! `GET /v1/planners`: the registered planners (`crate::planner::planners`) — their names, what
//! each adds, which are learned and which is the default — so that a client (the page, the
//! generated clients) lists them from the server rather than from a copy.

use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use crate::planner::{PlannerKind, planners};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list_planners))
}

/// One registered planner.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PlannerInfo {
    /// Its name, as a request's `planner` gives it.
    #[schema(example = "oracle")]
    pub name: PlannerKind,
    /// What it adds to the search's objective.
    #[schema(example = "The known norms' cost: 1 per transition into a norm's zone.")]
    pub summary: &'static str,
    /// Whether it adds a social cost (reads `w`, `k_thresh`).
    #[schema(example = true)]
    pub social: bool,
    /// Whether it evaluates a learned model (reads `model`; needs ONNX Runtime and a model).
    #[schema(example = false)]
    pub learned: bool,
}

/// The registered planners, in the order a client lists them.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PlannersInfo {
    /// Every registered planner: the built-in ones, then any an embedding application added.
    #[schema(example = json!([{"name": "astar", "summary": "Plain A*, c_s = 0 (the paper's traditional A*).",
        "social": false, "learned": false}]))]
    pub planners: Vec<PlannerInfo>,
    /// The planner of a request that names none.
    #[schema(example = "hplsv")]
    pub default: PlannerKind,
}

/// List the planners.
///
/// Every registered planner with what it adds and whether it is learned, and the default one.
#[utoipa::path(
    get,
    path = "/v1/planners",
    tag = "plan",
    responses((status = 200, description = "The registered planners", body = PlannersInfo))
)]
async fn list_planners() -> Json<PlannersInfo> {
    Json(PlannersInfo {
        planners: planners::all()
            .into_iter()
            .map(|p| PlannerInfo {
                name: PlannerKind::by_name(p.name()).expect("a registered planner"),
                summary: p.summary(),
                social: p.social(),
                learned: p.learned(),
            })
            .collect(),
        default: PlannerKind::default(),
    })
}

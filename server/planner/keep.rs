//! Stage 6 of a plan: its social cost tables back into the cache after the search — new ones,
//! and cached ones that grew, so that a replan on the same scene reads them again — and, with
//! cost maps asked for, the whole tables and their max (`Costs`).

use std::sync::Arc;

use super::costs::CostStore;
use crate::social::lazy::{LazyCosts, PlanCosts};
use crate::social::{LayerStats, SocialCostMap};

/// What the plan's social costs came to: each part's table (whole when the response returns cost
/// maps), their max (likewise), the rows evaluated and the time spent on them.
pub(super) struct Costs {
    pub parts: Vec<LazyCosts>,
    pub map: Option<Arc<SocialCostMap>>,
    /// Nothing had to be evaluated: every cost the plan read was in the cache.
    pub cached: bool,
    pub reused_within_m: Option<f64>,
    pub rows: u64,
    /// Cells the learned layers evaluated (on their social grids), and the time writing their
    /// rows and running the networks.
    pub cells: u64,
    pub features_ms: f64,
    pub inference_ms: f64,
    pub ms: f64,
}

/// The plan's social cost map from its parts' whole tables: the one, or their max (none
/// without parts). A space-time plan's later steps are combined the same way.
pub(super) fn combined(parts: &[LazyCosts]) -> Option<Arc<SocialCostMap>> {
    match parts {
        [] => None,
        [one] => Some(one.map().clone()),
        _ => Some(Arc::new(SocialCostMap::max_of(
            &parts.iter().map(|m| m.map().as_ref()).collect::<Vec<_>>(),
        ))),
    }
}

/// After the search: new tables, and cached ones that grew, go back into the cache (a replan on the same
/// scene reads them again); with cost maps asked for, the whole tables and their max.
pub(super) fn keep(
    store: &CostStore,
    plan_costs: PlanCosts,
    keys: Vec<(Vec<u8>, bool)>,
    prepared: (f64, LayerStats),
    whole: bool,
) -> Costs {
    let (prepare_ms, built) = prepared;
    let (rows, fill) = (plan_costs.rows + built.rows, plan_costs.fill_time);
    let mut parts = Vec::with_capacity(keys.len());
    {
        let mut cache = store.cache.lock().unwrap_or_else(|p| p.into_inner());
        for ((part, grown), (key, hit)) in plan_costs.into_parts().zip(keys) {
            // a new table, or a cached one that filled tiles: worth keeping
            if grown || !hit {
                cache.put(key, part.clone());
            }
            parts.push(part);
        }
    }
    let map = if whole { combined(&parts) } else { None };
    Costs {
        cached: rows == 0 && !parts.is_empty(),
        reused_within_m: None,
        parts,
        map,
        rows,
        cells: built.cells,
        features_ms: built.features.as_secs_f64() * 1e3,
        inference_ms: built.inference.as_secs_f64() * 1e3,
        ms: prepare_ms + fill.as_secs_f64() * 1e3,
    }
}

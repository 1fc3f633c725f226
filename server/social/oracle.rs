//! The oracle provider: the known queue social cost, c_s = 1 for a transition into a zone cell.

use super::{BuildInput, CostProvider, ProviderError, SocialCostMap};
use crate::grid::CellRect;
use crate::scenario::violates_at;

/// c_s = 1 for a transition whose destination cell is in the scenario's zone, else 0.
/// This is the training reward's cost, so what a perfect Q_s would yield.
#[derive(Debug, Clone, Copy, Default)]
pub struct Oracle;

impl CostProvider for Oracle {
    fn name(&self) -> &'static str {
        "oracle"
    }

    fn cache_key(&self, key: &mut Vec<u8>) {
        key.extend_from_slice(b"oracle");
    }

    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError> {
        let Some((lo, hi)) = input.social.bounds() else {
            return Ok(SocialCostMap::empty());
        };
        let geo = input.geometry;
        // one cell of padding: the states next to the zone are the ones whose moves enter it
        let region = CellRect::covering(geo, lo, hi, 1);
        input.limits.check_region(region)?;
        let inner = CellRect::covering(geo, lo, hi, 0);
        let mut zone = vec![false; inner.cells()];
        for (k, (i, j)) in inner.iter().enumerate() {
            zone[k] = violates_at(geo, input.social, input.goal_cell, i, j);
        }
        Ok(SocialCostMap::from_cell_costs(
            geo,
            region,
            |i, j| match inner.local(i, j) {
                Some(k) if zone[k] => 1.0,
                _ => 0.0,
            },
        ))
    }
}

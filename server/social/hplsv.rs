//! The HPLSV provider (paper §3.4): c_s(s) = 1 − Q̂_s(s⁻, a_{s⁻→s}) from a learned Q_s model,
//! evaluated in large batches over the states near the scenario's zone.

use std::sync::Arc;

use super::{BuildInput, CellRect, CostProvider, ProviderError, SocialCostMap};
use crate::grid::Vec2;
use crate::lattice::{ACTIONS, HEADINGS, yaw_of};
use crate::model::QsModel;

/// c_s from Q_s: Q̂_s = clamp(1 + Q_s/k_s, 0, 1) is 1 minus the expected discounted number
/// of zone penalties capped at 1, so c_s = 1 − Q̂_s = clamp(−Q_s/k_s, 0, 1).
#[inline]
pub fn cost_from_q(q: f32, k_s: f32) -> f32 {
    1.0 - (1.0 + q / k_s).clamp(0.0, 1.0)
}

pub struct Hplsv {
    pub model: Arc<dyn QsModel>,
    /// Identifies the model and its version in cache keys.
    pub model_key: String,
    pub k_s: f64,
    pub horizon_m: f64,
    pub feature_dim: usize,
}

impl CostProvider for Hplsv {
    fn name(&self) -> &'static str {
        "hplsv"
    }

    fn cache_key(&self, key: &mut Vec<u8>) {
        key.extend_from_slice(b"hplsv");
        key.extend_from_slice(self.model_key.as_bytes());
        key.push(0);
        key.extend_from_slice(&self.k_s.to_bits().to_le_bytes());
        key.extend_from_slice(&self.horizon_m.to_bits().to_le_bytes());
    }

    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError> {
        let Some((lo, hi)) = input.social.bounds() else {
            return Ok(SocialCostMap::empty());
        };
        let geo = input.geometry;
        let hz = Vec2::new(self.horizon_m, self.horizon_m);
        let region = CellRect::covering(geo, lo - hz, hi + hz, 1);
        let dim = self.feature_dim;
        let rows = region.cells() * HEADINGS;
        let mut obs = vec![0.0f32; rows * dim];
        for (local, (i, j)) in region.iter().enumerate() {
            let pos = geo.center(i, j);
            for h in 0..HEADINGS {
                let row = local * HEADINGS + h;
                input.social.features(
                    pos,
                    yaw_of(h),
                    geo.resolution,
                    &mut obs[row * dim..(row + 1) * dim],
                );
            }
        }
        let q = self.model.q_values(&obs, rows)?;
        let k_s = self.k_s as f32;
        let mut map = SocialCostMap::new(region);
        for (c, &qv) in map.costs.iter_mut().zip(&q) {
            *c = cost_from_q(qv, k_s);
        }
        debug_assert_eq!(map.costs.len(), rows * ACTIONS);
        Ok(map)
    }
}

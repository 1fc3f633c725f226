//! The HPLSV provider (paper §3.4): c_s(s) = 1 − Q̂_s(s⁻, a_{s⁻→s}) from a learned Q_s model,
//! evaluated in large batches over the states near the goal and the people. The model's rows are
//! written from the goal and the people alone (`crate::features`); only the zone-reading ablation
//! layout reads the scenario's zone.

use std::sync::Arc;

use super::{BuildInput, CellRect, CostProvider, ProviderError, SocialCostMap};
use crate::features::{Layout, PeopleEgo};
use crate::grid::{Geometry, Vec2};
use crate::lattice::{ACTIONS, Action, HEADINGS, State, apply, yaw_of};
use crate::model::QsModel;
use crate::scenario::SocialScene;
use crate::scenario::queue::Queue;

/// c_s from Q_s: Q̂_s = clamp(1 + Q_s/k_s, 0, 1) is 1 minus the expected discounted number
/// of zone penalties capped at 1, so c_s = 1 − Q̂_s = clamp(−Q_s/k_s, 0, 1).
#[inline]
pub fn cost_from_q(q: f32, k_s: f32) -> f32 {
    1.0 - (1.0 + q / k_s).clamp(0.0, 1.0)
}

/// Sets c_s = 0 on every transition that ends in the goal cell. Reaching the goal ends the
/// episode and the goal cell never violates the zone, so the value Q_s is trained towards there
/// is exactly r_s = 0; the network only approximates it, and at fine resolutions its blur over
/// the zone right beside the goal charged the last step 0.1–0.2, enough to make short plans
/// loop rather than enter.
fn zero_into_goal(map: &mut SocialCostMap, geo: &Geometry, goal_cell: (usize, usize)) {
    let (gi, gj) = goal_cell;
    for j in gj.saturating_sub(1)..=(gj + 1).min(geo.height - 1) {
        for i in gi.saturating_sub(1)..=(gi + 1).min(geo.width - 1) {
            let Some(local) = map.region.local(i, j) else {
                continue;
            };
            for h in 0..HEADINGS {
                let s = State { i, j, h };
                let costs = map.slot(local, h);
                for a in Action::ALL {
                    if apply(s, a, geo.width, geo.height).is_some_and(|n| (n.i, n.j) == goal_cell) {
                        costs[a.index()] = 0.0;
                    }
                }
            }
        }
    }
}

/// The queue layer of a scene's layers (or the queue itself).
fn queue_layer(social: &dyn crate::scenario::SocialScene) -> Option<&Queue> {
    if let Some(q) = social.as_any().downcast_ref::<Queue>() {
        return Some(q);
    }
    social
        .as_any()
        .downcast_ref::<crate::scenario::Layers>()?
        .layer(crate::scenario::queue::NAME)?
        .as_any()
        .downcast_ref::<Queue>()
}

/// How far ahead (seconds of walking) of each person the v2 region reaches: beyond any
/// scenario's look-ahead, so that a cost the model puts on a walker's path is not cut off.
const WALK_AHEAD_S: f64 = 3.0;

/// Cells whose rows are written and inferred together: 16,384 rows, ~9 MB of features at D = 140.
const BATCH_CELLS: usize = 2048;

/// Writes the feature row of an agent at a position facing a yaw.
type RowWriter<'a> = &'a dyn Fn(Vec2, f64, &mut [f32]);

pub struct Hplsv {
    pub model: Arc<dyn QsModel>,
    /// Identifies the model and its version in cache keys.
    pub model_key: String,
    pub k_s: f64,
    pub horizon_m: f64,
    pub feature_dim: usize,
    /// What the model's rows are written from.
    pub layout: Layout,
}

impl Hplsv {
    /// The provider of an installed model, with the card's horizon and `k_s`.
    pub fn for_model(model: &Arc<crate::model::Model>, k_s: f64) -> Hplsv {
        let card = &model.card;
        Hplsv {
            model: model.clone(),
            model_key: format!("{}@{:016x}", card.id, model.revision),
            k_s,
            horizon_m: card.horizon_m,
            feature_dim: card.features.dim,
            layout: card.layout(),
        }
    }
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

    fn reads_zone(&self) -> bool {
        self.layout.reads_zone()
    }

    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError> {
        let geo = input.geometry;
        // what the rows are written from: the goal and the people, or (the ablation only) the
        // scenario's zone; and the region around them where c_s can be non-zero
        let people;
        let (lo, hi, write): (Vec2, Vec2, RowWriter<'_>) = match self.layout {
            Layout::PeopleEgo => {
                people = PeopleEgo::new(input.goal, input.people);
                let (lo, hi) = people.bounds();
                (lo, hi, &|p, yaw, out| {
                    people.write(p, yaw, geo.resolution, out)
                })
            }
            Layout::PeopleEgoV2 | Layout::PeopleEgoV3 => {
                people = PeopleEgo::new(input.goal, input.people);
                let (lo, hi) = people.bounds();
                // a walker's cost lies ahead of them: the region reaches where they will be
                let (lo, hi) = input.people.iter().fold((lo, hi), |(lo, hi), p| {
                    let ahead = p.position() + p.velocity() * WALK_AHEAD_S;
                    (lo.inf(&ahead), hi.sup(&ahead))
                });
                if self.layout == Layout::PeopleEgoV3 {
                    (lo, hi, &|p, yaw, out| {
                        people.write_v3(p, yaw, geo.resolution, out)
                    })
                } else {
                    (lo, hi, &|p, yaw, out| {
                        people.write_v2(p, yaw, geo.resolution, out)
                    })
                }
            }
            Layout::QueueZone => {
                // the ablation reads the queue layer's own zone
                let Some(queue) = queue_layer(input.social) else {
                    return Ok(SocialCostMap::empty());
                };
                let Some((lo, hi)) = queue.bounds() else {
                    return Ok(SocialCostMap::empty());
                };
                (lo, hi, &move |p, yaw, out| {
                    queue.zone_features(p, yaw, geo.resolution, out)
                })
            }
        };
        let hz = Vec2::new(self.horizon_m, self.horizon_m);
        let region = CellRect::covering(geo, lo - hz, hi + hz, 1);
        input.limits.check_region(region)?;
        let dim = self.feature_dim;
        let k_s = self.k_s as f32;
        let mut map = SocialCostMap::new(region);
        // rows are written and inferred a batch of cells at a time, so the feature matrix never
        // exists whole (a long queue on a large map would be gigabytes) and a cancelled request
        // stops after at most one batch
        let cells: Vec<(usize, usize)> = region.iter().collect();
        let mut obs = vec![0.0f32; BATCH_CELLS.min(cells.len()) * HEADINGS * dim];
        for (b, batch) in cells.chunks(BATCH_CELLS).enumerate() {
            if input.limits.cancel.is_cancelled() {
                return Err(ProviderError::Cancelled);
            }
            let rows = batch.len() * HEADINGS;
            for (k, &(i, j)) in batch.iter().enumerate() {
                let pos = geo.center(i, j);
                for h in 0..HEADINGS {
                    let row = k * HEADINGS + h;
                    write(pos, yaw_of(h), &mut obs[row * dim..(row + 1) * dim]);
                }
            }
            let q = self.model.q_values(&obs[..rows * dim], rows)?;
            let first = b * BATCH_CELLS * HEADINGS * ACTIONS;
            for (c, &qv) in map.costs[first..first + rows * ACTIONS].iter_mut().zip(&q) {
                *c = cost_from_q(qv, k_s);
            }
        }
        zero_into_goal(&mut map, geo, input.goal_cell);
        Ok(map)
    }
}

//! The HPLSV provider (paper §3.4): c_s(s) = 1 − Q̂_s(s⁻, a_{s⁻→s}) from a learned Q_s model,
//! evaluated a tile at a time where the search reads it, or as a layer in one pass, over the
//! states near the goal and the people (`super::tiles` writes and infers a tile). The model's
//! rows are written from the goal and the people alone (`crate::features`); only the
//! zone-reading ablation layout reads the scenario's zone.

use std::sync::Arc;

use super::lazy::{LazyCosts, whole};
use super::tiles::{HplsvTiles, Reach, Rows};
use super::{BuildInput, CostProvider, LayerStats, ProviderError, SocialCostMap};
use crate::features::{Layout, PeopleEgo};
use crate::grid::CellRect;
use crate::model::QsModel;

pub struct Hplsv {
    pub model: Arc<dyn QsModel>,
    /// Identifies the model and its version in cache keys.
    pub model_key: String,
    pub k_s: f64,
    /// The noise floor of c_s (see [`above_floor`]).
    pub c_floor: f64,
    pub horizon_m: f64,
    pub feature_dim: usize,
    /// What the model's rows are written from.
    pub layout: Layout,
}

impl Hplsv {
    /// The provider of an installed model, with the card's horizon, `k_s` and noise floor.
    pub fn for_model(model: &Arc<crate::model::Model>, k_s: f64, c_floor: f64) -> Hplsv {
        let card = &model.card;
        Hplsv {
            model: model.clone(),
            model_key: format!("{}@{:016x}", card.id, model.revision),
            k_s,
            c_floor,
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
        key.extend_from_slice(&self.c_floor.to_bits().to_le_bytes());
    }

    fn reads_zone(&self) -> bool {
        self.layout.reads_zone()
    }

    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError> {
        whole(self.prepare(input)?, input.limits.cancel.clone())
    }

    /// The region's table, each tile featurised and inferred when the search first reads it.
    fn prepare(&self, input: &BuildInput<'_>) -> Result<LazyCosts, ProviderError> {
        let Some((region, tiles)) = self.source(input)? else {
            return Ok(LazyCosts::complete(SocialCostMap::empty()));
        };
        Ok(LazyCosts::on_demand(region, Arc::new(tiles)))
    }

    /// The whole table in one batched pass at the social resolution (see [`super::layer`]).
    fn layer(
        &self,
        input: &BuildInput<'_>,
        social_resolution: f64,
        solo: bool,
    ) -> Result<(SocialCostMap, LayerStats), ProviderError> {
        let Some((region, tiles)) = self.source(input)? else {
            return Ok((SocialCostMap::empty(), LayerStats::default()));
        };
        super::layer::build(tiles, region, input, social_resolution, solo)
    }
}

impl Hplsv {
    /// What fills this scene's table and the region it covers; `None` when nothing can cost
    /// anything (nobody there, or the ablation's scene has no zone).
    fn source(
        &self,
        input: &BuildInput<'_>,
    ) -> Result<Option<(CellRect, HplsvTiles)>, ProviderError> {
        let geo = input.geometry;
        // what the rows are written from: the goal and the people, or (the ablation only) the
        // scenario's zone; and the region around them where c_s can be non-zero
        let (reach, rows) = match self.layout {
            Layout::PeopleEgo
            | Layout::PeopleEgoV2
            | Layout::PeopleEgoV3
            | Layout::PeopleEgoV4
            | Layout::PeopleCell
            | Layout::PeopleSet => {
                let version = self.layout.blocks().expect("a people-ego layout");
                // nobody there: every norm is about people, so no state can cost anything
                let Some(reach) = Reach::of(version, input.goal, input.people, self.horizon_m)
                else {
                    return Ok(None);
                };
                let people = PeopleEgo::new(input.goal, input.people);
                let rows = match self.layout {
                    Layout::PeopleCell => Rows::Cell(people),
                    Layout::PeopleSet => Rows::Set(people),
                    _ => Rows::People(people, version),
                };
                (reach, rows)
            }
            Layout::QueueZone => {
                // the ablation reads the queue layer's own zone
                let Some(reader) = input.social.zone_reader() else {
                    return Ok(None);
                };
                let Some((lo, hi)) = reader.bounds() else {
                    return Ok(None);
                };
                (Reach::zone_box(lo, hi, self.horizon_m), Rows::Zone(reader))
            }
        };
        let (lo, hi) = reach.bounds();
        let region = CellRect::covering(geo, lo, hi, 1);
        input.limits.check_region(region)?;
        Ok(Some((
            region,
            HplsvTiles {
                model: self.model.clone(),
                k_s: self.k_s as f32,
                c_floor: self.c_floor as f32,
                dim: self.feature_dim,
                geo: *geo,
                goal_cell: Some(input.goal_cell),
                rows,
                reach,
            },
        )))
    }
}

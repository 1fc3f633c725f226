//! Social cost providers (one trait for all): each turns a scene into a table of c_s per
//! (state, action) over the region where it can be non-zero, which the search then reads.

pub mod hplsv;
pub mod layer;
pub mod lazy;
pub mod oracle;
pub mod proxemic;
pub mod tiles;

use crate::cancel::Cancel;

use crate::grid::{CellRect, Geometry, Vec2};
use crate::lattice::{ACTIONS, Action, HEADINGS, State, apply};
use crate::scenario::Zone;
use crate::scene::Person;
use crate::search::TransitionCost;

/// c_s for every (state, action) in a region; zero outside it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SocialCostMap {
    pub region: CellRect,
    /// `((local cell)·8 + h)·4 + a`
    pub costs: Vec<f32>,
}

impl SocialCostMap {
    pub fn empty() -> Self {
        Self::default()
    }

    pub fn new(region: CellRect) -> Self {
        SocialCostMap {
            region,
            costs: vec![0.0; region.cells() * HEADINGS * ACTIONS],
        }
    }

    #[inline]
    pub fn slot(&mut self, local_cell: usize, h: usize) -> &mut [f32] {
        let o = (local_cell * HEADINGS + h) * ACTIONS;
        &mut self.costs[o..o + ACTIONS]
    }

    /// A table where every transition costs what entering its destination cell costs.
    pub fn from_cell_costs(
        geo: &Geometry,
        region: CellRect,
        cell_cost: impl Fn(usize, usize) -> f32,
    ) -> Self {
        let mut map = SocialCostMap::new(region);
        for (local, (i, j)) in region.iter().enumerate() {
            for h in 0..HEADINGS {
                let s = State { i, j, h };
                for a in Action::ALL {
                    if let Some(n) = apply(s, a, geo.width, geo.height) {
                        map.slot(local, h)[a.index()] = cell_cost(n.i, n.j);
                    }
                }
            }
        }
        map
    }

    /// The maximum, per transition, of several tables (the layers of one scene), over the
    /// union of their regions.
    pub fn max_of(parts: &[&SocialCostMap]) -> SocialCostMap {
        let nonempty: Vec<&&SocialCostMap> =
            parts.iter().filter(|m| m.region.cells() > 0).collect();
        let Some(first) = nonempty.first() else {
            return SocialCostMap::empty();
        };
        let (mut i0, mut j0) = (first.region.i0, first.region.j0);
        let (mut i1, mut j1) = (i0 + first.region.w, j0 + first.region.h);
        for m in &nonempty {
            i0 = i0.min(m.region.i0);
            j0 = j0.min(m.region.j0);
            i1 = i1.max(m.region.i0 + m.region.w);
            j1 = j1.max(m.region.j0 + m.region.h);
        }
        let region = CellRect {
            i0,
            j0,
            w: i1 - i0,
            h: j1 - j0,
        };
        let mut out = SocialCostMap::new(region);
        let per_cell = HEADINGS * ACTIONS;
        for m in nonempty {
            for (local, (i, j)) in m.region.iter().enumerate() {
                let to = region.local(i, j).expect("inside the union") * per_cell;
                let from = local * per_cell;
                for (o, &c) in out.costs[to..to + per_cell]
                    .iter_mut()
                    .zip(&m.costs[from..from + per_cell])
                {
                    *o = o.max(c);
                }
            }
        }
        out
    }

    /// Bytes held, for the cache's accounting.
    pub fn bytes(&self) -> usize {
        self.costs.len() * std::mem::size_of::<f32>()
    }

    /// The per-cell cost of entering each cell: the maximum c_s over the forward/backward moves
    /// into it from free neighbouring states (turns do not enter a cell). Blocked cells are 0.
    pub fn entering_costs(&self, geo: &Geometry, blocked: &[bool]) -> Vec<f32> {
        let mut out = vec![0.0f32; geo.cells()];
        for (local, (i, j)) in self.region.iter().enumerate() {
            if blocked[geo.index(i, j)] {
                continue;
            }
            for h in 0..HEADINGS {
                let s = State { i, j, h };
                let o = (local * HEADINGS + h) * ACTIONS;
                for a in [Action::Forward, Action::Backward] {
                    if let Some(n) = apply(s, a, geo.width, geo.height) {
                        let d = geo.index(n.i, n.j);
                        if !blocked[d] {
                            out[d] = out[d].max(self.costs[o + a.index()]);
                        }
                    }
                }
            }
        }
        out
    }
}

impl SocialCostMap {
    /// A lower bound of the social cost of every move into each cell of the region: the least
    /// c_s over the forward and backward moves that enter it (moves from outside the region
    /// cost 0). Sparse: (cell index, cost) for the cells where it is above 0. A heuristic may
    /// charge it on entering the cell and stay consistent.
    pub fn min_entering_costs(&self, geo: &Geometry) -> Vec<(usize, f32)> {
        let mut out = Vec::new();
        for (i, j) in self.region.iter() {
            let mut least = f32::INFINITY;
            'moves: for h in 0..HEADINGS {
                for a in [Action::Forward, Action::Backward] {
                    // the state that reaches (i, j) with action a in heading h
                    let back = if a == Action::Forward {
                        Action::Backward
                    } else {
                        Action::Forward
                    };
                    let Some(p) = apply(State { i, j, h }, back, geo.width, geo.height) else {
                        continue;
                    };
                    least = least.min(self.at(p.i, p.j, h, a.index()));
                    if least <= 0.0 {
                        break 'moves;
                    }
                }
            }
            if least > 0.0 && least.is_finite() {
                out.push((geo.index(i, j), least));
            }
        }
        out
    }

    /// c_s of taking action `a` in state (i, j, h); zero outside the region.
    #[inline]
    pub fn at(&self, i: usize, j: usize, h: usize, a: usize) -> f32 {
        match self.region.local(i, j) {
            Some(l) => self.costs[(l * HEADINGS + h) * ACTIONS + a],
            None => 0.0,
        }
    }
}

impl TransitionCost for SocialCostMap {
    #[inline]
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize) -> f32 {
        self.at(i, j, h, a)
    }
    fn is_zero(&self) -> bool {
        self.region.cells() == 0
    }
}

/// Everything a provider may read to build its table.
pub struct BuildInput<'a> {
    pub geometry: &'a Geometry,
    pub goal: Vec2,
    /// The goal cell, which never counts as a violation.
    pub goal_cell: (usize, usize),
    pub people: &'a [Person],
    /// The scenario's reading of the scene (the queue and its zone).
    pub social: &'a dyn Zone,
    /// How much a build may do, and when to stop.
    pub limits: BuildLimits,
}

/// Bounds on one build: the most cells its table may cover, and a token that stops it.
#[derive(Debug, Clone)]
pub struct BuildLimits {
    pub max_region_cells: usize,
    pub cancel: Cancel,
}

impl Default for BuildLimits {
    fn default() -> Self {
        BuildLimits {
            max_region_cells: usize::MAX,
            cancel: Cancel::new(),
        }
    }
}

impl BuildLimits {
    /// Refuses a region over the limit before anything is allocated for it.
    pub fn check_region(&self, region: CellRect) -> Result<(), ProviderError> {
        if region.cells() > self.max_region_cells {
            return Err(ProviderError::RegionTooLarge {
                cells: region.cells(),
                limit: self.max_region_cells,
            });
        }
        Ok(())
    }
}

/// Errors a provider can meet while building.
#[derive(Debug, thiserror::Error)]
pub enum ProviderError {
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    #[error(
        "the social cost region covers {cells} cells, over the limit of {limit}: the people and the goal are spread too far apart for this resolution"
    )]
    RegionTooLarge { cells: usize, limit: usize },
    #[error("cancelled")]
    Cancelled,
}

/// A social cost provider: builds the c_s table of a scene. Expensive, so results are cached.
pub trait CostProvider: Send + Sync {
    fn name(&self) -> &'static str;
    /// Bytes that identify everything besides the scene that the table depends on.
    fn cache_key(&self, key: &mut Vec<u8>);
    /// Whether the table depends on the scenario's zone (and so on its parameters). Only the
    /// zone's own providers (the oracle, the zone-reading ablation) do; a learned model does not.
    fn reads_zone(&self) -> bool {
        true
    }
    /// The whole table.
    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError>;
    /// The table as the search reads it. Providers whose table is cheap build it whole; a learned
    /// one fills it a tile at a time where the search goes (`lazy`).
    fn prepare(&self, input: &BuildInput<'_>) -> Result<lazy::LazyCosts, ProviderError> {
        Ok(lazy::LazyCosts::complete(self.build(input)?))
    }
    /// The whole table as a costmap layer computes it: one batched pass over the region, at
    /// `social_resolution` (metres; the map's own when the map is coarser) for a learned cost,
    /// read by the map's cells. `solo`: the plan runs alone and may infer on every core. The
    /// providers whose table is cheap build it as [`CostProvider::build`] does.
    fn layer(
        &self,
        input: &BuildInput<'_>,
        social_resolution: f64,
        solo: bool,
    ) -> Result<(SocialCostMap, LayerStats), ProviderError> {
        let _ = (social_resolution, solo);
        Ok((self.build(input)?, LayerStats::default()))
    }
}

/// What building a learned layer took: model rows and cells evaluated, and the time writing
/// the rows (features) and running the network (inference).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LayerStats {
    pub rows: u64,
    pub cells: u64,
    pub features: std::time::Duration,
    pub inference: std::time::Duration,
}

impl std::ops::AddAssign for LayerStats {
    fn add_assign(&mut self, o: LayerStats) {
        self.rows += o.rows;
        self.cells += o.cells;
        self.features += o.features;
        self.inference += o.inference;
    }
}

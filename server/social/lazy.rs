//! Costs on demand: a provider's c_s table filled tile by tile the first time the search reads a
//! tile, so that a cold plan pays for the states it touches, not for the whole social region.
//!
//! A learned cost costs ~2 µs per (cell × heading) row (features and inference), while the search
//! costs ~0.1 µs per expansion: building the whole region up front made a cold plan cost what the
//! region holds, however little of it the search visited. Here the table is allocated (zeroed
//! pages, not written) for the region and each tile of [`TILE`]×[`TILE`] cells is featurised and
//! inferred in one batch when first read. The tiles filled stay with the table in the cost-map
//! cache, so a replan on the same scene reads them again and fills only what is new.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use super::{ProviderError, SocialCostMap};
use crate::cancel::Cancel;
use crate::grid::CellRect;
use crate::lattice::{ACTIONS, HEADINGS};
use crate::search::TransitionCost;

/// Cells per tile side. Inference costs about the same per row from 64 rows a batch up (measured:
/// 1.45 µs/row at 64 rows, 1.40 at 512), so small tiles waste the fewest rows at the edge of what
/// the search touches: a 4×4 tile is 128 rows.
pub const TILE: usize = 4;

/// Values per cell: headings × actions.
const PER_CELL: usize = HEADINGS * ACTIONS;

/// What fills a tile: writes c_s for every (cell, heading, action) of `rect`, cells in row-major
/// order within `rect`, into `out` (`rect.cells() · 32` values, zeroed). `solo`: the plan runs
/// alone and may infer on every core. Returns the model rows it evaluated (one per
/// (cell, heading) for a state layout, one per cell for a cell layout).
pub trait TileSource: Send + Sync {
    fn fill(&self, rect: CellRect, out: &mut [f32], solo: bool) -> Result<u64, ProviderError>;
}

/// A provider's table for one scene, some of its tiles filled. Cheap to clone: the table and the
/// tiles' flags are shared until a copy fills a tile of its own (copy on write).
#[derive(Clone)]
pub struct LazyCosts {
    map: Arc<SocialCostMap>,
    /// Per tile, row-major over the region's tiles: whether it is filled.
    done: Arc<Vec<bool>>,
    tiles_w: usize,
    /// Tiles still to fill: while 0 the search reads the table without looking at `done`.
    missing: usize,
    /// Fills the tiles; `None` for a table built whole.
    source: Option<Arc<dyn TileSource>>,
}

impl std::fmt::Debug for LazyCosts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LazyCosts")
            .field("region", &self.map.region)
            .field("tiles", &self.done.len())
            .field("filled", &self.filled_tiles())
            .finish()
    }
}

impl LazyCosts {
    /// A table that is already whole (the oracle's, proxemic's: cheap to build at once).
    pub fn complete(map: SocialCostMap) -> LazyCosts {
        let (tiles_w, tiles) = tiles_of(map.region);
        LazyCosts {
            map: Arc::new(map),
            done: Arc::new(vec![true; tiles]),
            tiles_w,
            missing: 0,
            source: None,
        }
    }

    /// A table over `region` whose tiles `source` fills when first read.
    pub fn on_demand(region: CellRect, source: Arc<dyn TileSource>) -> LazyCosts {
        let (tiles_w, tiles) = tiles_of(region);
        LazyCosts {
            map: Arc::new(SocialCostMap::new(region)),
            done: Arc::new(vec![false; tiles]),
            tiles_w,
            missing: tiles,
            source: Some(source),
        }
    }

    pub fn region(&self) -> CellRect {
        self.map.region
    }

    /// Tiles filled so far.
    pub fn filled_tiles(&self) -> usize {
        self.done.iter().filter(|&&d| d).count()
    }

    /// Whether every tile is filled.
    pub fn is_complete(&self) -> bool {
        self.missing == 0
    }

    /// Bytes held, for the cache's accounting.
    pub fn bytes(&self) -> usize {
        self.map.bytes() + self.done.len()
    }

    /// The table, once every tile is filled (see [`LazyCosts::fill_all`]).
    pub fn map(&self) -> &Arc<SocialCostMap> {
        debug_assert!(self.is_complete());
        &self.map
    }

    /// The cells of tile `t`.
    fn tile_rect(&self, t: usize) -> CellRect {
        let r = self.map.region;
        let (ti, tj) = (t % self.tiles_w, t / self.tiles_w);
        let (i0, j0) = (r.i0 + ti * TILE, r.j0 + tj * TILE);
        CellRect {
            i0,
            j0,
            w: TILE.min(r.i0 + r.w - i0),
            h: TILE.min(r.j0 + r.h - j0),
        }
    }

    /// Fills tile `t`: one batch from the source, copied into the table. Returns the model
    /// rows evaluated.
    fn fill_tile(
        &mut self,
        t: usize,
        scratch: &mut Vec<f32>,
        solo: bool,
    ) -> Result<u64, ProviderError> {
        let Some(source) = self.source.clone() else {
            return Ok(0);
        };
        let rect = self.tile_rect(t);
        scratch.clear();
        scratch.resize(rect.cells() * PER_CELL, 0.0);
        let rows = source.fill(rect, scratch, solo)?;
        let map = Arc::make_mut(&mut self.map);
        let region = map.region;
        for lj in 0..rect.h {
            let first = region
                .local(rect.i0, rect.j0 + lj)
                .expect("a tile lies in its region");
            map.costs[first * PER_CELL..(first + rect.w) * PER_CELL]
                .copy_from_slice(&scratch[lj * rect.w * PER_CELL..(lj + 1) * rect.w * PER_CELL]);
        }
        Arc::make_mut(&mut self.done)[t] = true;
        self.missing -= 1;
        Ok(rows)
    }
}

/// (tiles per row, tiles) of a region.
fn tiles_of(region: CellRect) -> (usize, usize) {
    let tw = region.w.div_ceil(TILE);
    (tw, tw * region.h.div_ceil(TILE))
}

/// The social cost one plan reads: the maximum per transition over its parts (the layers' tables),
/// filling their tiles on demand. Counts what it evaluated; the first error (the model failed, the
/// plan was cancelled) stops the filling and is kept for the caller, and the search stops soon
/// after through [`TransitionCost::stopped`].
pub struct PlanCosts {
    parts: Vec<LazyCosts>,
    /// Which parts filled a tile during this plan (and so are worth caching again).
    grown: Vec<bool>,
    cancel: Cancel,
    /// Plans running in the process: a fill may use every core while this is 1.
    running: Option<Arc<AtomicUsize>>,
    error: Option<ProviderError>,
    /// (cell × heading) rows evaluated during this plan.
    pub rows: u64,
    /// Time spent filling tiles.
    pub fill_time: Duration,
    scratch: Vec<f32>,
}

impl PlanCosts {
    pub fn new(parts: Vec<LazyCosts>, cancel: Cancel) -> PlanCosts {
        PlanCosts {
            grown: vec![false; parts.len()],
            parts,
            cancel,
            running: None,
            error: None,
            rows: 0,
            fill_time: Duration::ZERO,
            scratch: Vec::new(),
        }
    }

    /// Lets fills infer on every core while `running` (plans in the process) is 1.
    pub fn with_running(mut self, running: Arc<AtomicUsize>) -> PlanCosts {
        self.running = Some(running);
        self
    }

    pub fn parts(&self) -> &[LazyCosts] {
        &self.parts
    }

    /// The error that stopped the filling, if any.
    /// The error that stopped the filling, if any, left in place.
    pub fn error(&self) -> Option<&ProviderError> {
        self.error.as_ref()
    }

    pub fn take_error(&mut self) -> Option<ProviderError> {
        self.error.take()
    }

    /// Each part and whether it filled a tile during this plan.
    pub fn into_parts(self) -> impl Iterator<Item = (LazyCosts, bool)> {
        self.parts.into_iter().zip(self.grown)
    }

    #[cold]
    fn fill(&mut self, k: usize, t: usize) {
        if self.error.is_some() {
            return;
        }
        if self.cancel.is_cancelled() {
            self.error = Some(ProviderError::Cancelled);
            return;
        }
        let t0 = Instant::now();
        // every core only for a plan that runs alone and has filled a tile already: the solo
        // session's threads sleep between plans, and waking them cost a one-tile plan more than
        // the second thread gave back (0.3 ms against 0.18 on one thread; 0.125 once awake)
        let solo = self.rows > 0
            && self
                .running
                .as_ref()
                .is_some_and(|r| r.load(Ordering::Relaxed) <= 1);
        match self.parts[k].fill_tile(t, &mut self.scratch, solo) {
            Ok(rows) => {
                self.rows += rows;
                self.grown[k] = true;
            }
            Err(e) => self.error = Some(e),
        }
        self.fill_time += t0.elapsed();
    }

    /// Fills every tile of every part (for a plan that returns its cost map), stopping at the
    /// first error or when the plan is cancelled.
    pub fn fill_all(&mut self) -> Result<(), ProviderError> {
        for k in 0..self.parts.len() {
            for t in 0..self.parts[k].done.len() {
                if !self.parts[k].done[t] {
                    self.fill(k, t);
                }
                if let Some(e) = self.error.take() {
                    return Err(e);
                }
            }
        }
        Ok(())
    }

    #[inline]
    fn part_cost(&mut self, k: usize, i: usize, j: usize, h: usize, a: usize) -> f32 {
        let p = &self.parts[k];
        let region = p.map.region;
        let Some(l) = region.local(i, j) else {
            return 0.0;
        };
        if p.missing > 0 {
            let t = (i - region.i0) / TILE + (j - region.j0) / TILE * p.tiles_w;
            if !p.done[t] {
                self.fill(k, t);
            }
        }
        self.parts[k].map.costs[l * PER_CELL + h * ACTIONS + a]
    }
}

impl TransitionCost for PlanCosts {
    #[inline]
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize) -> f32 {
        if self.parts.len() == 1 {
            return self.part_cost(0, i, j, h, a);
        }
        let mut c = 0.0f32;
        for k in 0..self.parts.len() {
            c = c.max(self.part_cost(k, i, j, h, a));
        }
        c
    }

    fn is_zero(&self) -> bool {
        self.parts.iter().all(|p| p.map.region.cells() == 0)
    }

    fn stopped(&self) -> bool {
        self.error.is_some()
    }
}

/// Fills the whole table of `costs` and returns it (for callers that read every cell), stopping
/// when `cancel` fires.
pub fn whole(costs: LazyCosts, cancel: Cancel) -> Result<SocialCostMap, ProviderError> {
    let mut plan = PlanCosts::new(vec![costs], cancel);
    plan.fill_all()?;
    let (part, _) = plan.into_parts().next().expect("one part");
    Ok(Arc::unwrap_or_clone(part.map))
}

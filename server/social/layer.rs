//! The learned cost computed as a costmap layer: every cell within the people's reach
//! evaluated in one batched pass on a social grid of its own resolution, then read by the
//! map's cells. A plan's rows then do not grow with the map's resolution, and the search gets a
//! whole table, so it searches as it does for the oracle — the table's per-cell floor in its
//! heuristic — instead of filling tiles where an unguided search wanders (docs/results.md).

use super::tiles::{HplsvTiles, zero_into_goal};
use super::{BuildInput, LayerStats, ProviderError, SocialCostMap};
use crate::cancel::Cancel;
use crate::grid::{CellRect, Geometry, Vec2};
use crate::lattice::{ACTIONS, Action, HEADINGS, State, apply};

/// Values per cell: headings × actions.
const PER_CELL: usize = HEADINGS * ACTIONS;

/// Cells per inference batch: large enough that ONNX Runtime's per-call cost and a solo plan's
/// thread wake-up are small beside it (2,048 rows of a state model), small enough that a
/// cancelled plan stops within a few milliseconds.
const BATCH_CELLS: usize = 256;

/// Fewest cells a batch holds when a lone plan shares its bands out over the cores: a batch of
/// a state model's 8 rows a cell still amortises the per-call cost at this size.
const MIN_SHARED_BATCH_CELLS: usize = 64;

/// The resolution a layer is computed at on a map of `map_resolution`: the social one asked for,
/// or the map's own where the map is as coarse (and for 0).
pub fn resolution(social_resolution: f64, map_resolution: f64) -> f64 {
    social_resolution.max(map_resolution)
}

/// The table over `region` of the map (`input.geometry`) that `tiles` fills, computed at
/// [`resolution`].
///
/// On a social grid coarser than the map, a map transition costs what the social grid's
/// transitions of its heading and action into the social cells round the cell it ends in cost,
/// interpolated ([`project`]): a forward or backward move into social cell C is the social
/// grid's move into C from its neighbour behind it, a turn the turn in C. So every map step
/// into a costly social cell pays about that cell's cost, as every step into a zone cell pays
/// the oracle's.
pub(super) fn build(
    tiles: HplsvTiles,
    region: CellRect,
    input: &BuildInput<'_>,
    social_resolution: f64,
    solo: bool,
) -> Result<(SocialCostMap, LayerStats), ProviderError> {
    let geo = *input.geometry;
    let cancel = &input.limits.cancel;
    let mut stats = LayerStats::default();
    let mut map = SocialCostMap::new(region);
    if region.cells() == 0 {
        return Ok((map, stats));
    }
    let rs = resolution(social_resolution, geo.resolution);
    if rs <= geo.resolution * (1.0 + 1e-9) {
        // the map's own cells (the goal's moves are zeroed by the tiles themselves)
        eval_all(&tiles, region, &mut map.costs, solo, cancel, &mut stats)?;
        return Ok((map, stats));
    }
    let social = social_grid(&geo, region, rs);
    let tiles = tiles.on_grid(social);
    let whole = CellRect {
        i0: 0,
        j0: 0,
        w: social.width,
        h: social.height,
    };
    let mut coarse = vec![0.0f32; whole.cells() * PER_CELL];
    eval_all(&tiles, whole, &mut coarse, solo, cancel, &mut stats)?;
    if cancel.is_cancelled() {
        return Err(ProviderError::Cancelled);
    }
    project(&geo, region, &social, &coarse, &mut map);
    zero_into_goal(&mut map.costs, region, &geo, input.goal_cell);
    Ok((map, stats))
}

/// The social grid over a region of the map: cells of `rs` metres aligned on the map's origin
/// (so a replan with people moved keeps the same grid), covering the region.
pub fn social_grid(geo: &Geometry, region: CellRect, rs: f64) -> Geometry {
    let r = geo.resolution;
    let lo = Vec2::new(region.i0 as f64 * r, region.j0 as f64 * r);
    let hi = Vec2::new(
        (region.i0 + region.w) as f64 * r,
        (region.j0 + region.h) as f64 * r,
    );
    let (ci0, cj0) = ((lo.x / rs).floor(), (lo.y / rs).floor());
    let (ci1, cj1) = ((hi.x / rs).ceil(), (hi.y / rs).ceil());
    Geometry {
        width: ((ci1 - ci0) as usize).max(1),
        height: ((cj1 - cj0) as usize).max(1),
        resolution: rs,
        origin: geo.origin + Vec2::new(ci0 * rs, cj0 * rs),
    }
}

/// Evaluates every cell of `rect` (of the tiles' grid) into `out` (`rect`'s cells row-major),
/// a band of whole rows a batch, stopping when `cancel` fires. `solo` (the plan runs alone):
/// the bands are shared out over every core, each thread inferring on a single-threaded
/// session — a plan's rows are independent, so they split without waiting on each other, where
/// ONNX Runtime's own threads split each batch's small matrices and did not gain (docs/
/// benchmarks.md) — into the same values as one thread's.
fn eval_all(
    tiles: &HplsvTiles,
    rect: CellRect,
    out: &mut [f32],
    solo: bool,
    cancel: &Cancel,
    stats: &mut LayerStats,
) -> Result<(), ProviderError> {
    let cores = if solo {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        1
    };
    // several bands a thread, so one that ends early takes another rather than waiting
    let batch = if cores > 1 {
        (rect.cells() / (cores * 4)).clamp(MIN_SHARED_BATCH_CELLS, BATCH_CELLS)
    } else {
        BATCH_CELLS
    };
    let band = (batch / rect.w.max(1)).max(1);
    // whole rows of `rect` a band, each with its part of `out`
    let bands: Vec<(CellRect, &mut [f32])> = out
        .chunks_mut(band * rect.w * PER_CELL)
        .enumerate()
        .map(|(k, slice)| {
            let j = k * band;
            let strip = CellRect {
                i0: rect.i0,
                j0: rect.j0 + j,
                w: rect.w,
                h: band.min(rect.h - j),
            };
            (strip, slice)
        })
        .collect();
    let threads = cores.min(bands.len()).max(1);
    let queue = std::sync::Mutex::new(bands.into_iter());
    let work = || -> Result<LayerStats, ProviderError> {
        let mut mine = LayerStats::default();
        loop {
            if cancel.is_cancelled() {
                return Err(ProviderError::Cancelled);
            }
            let next = queue.lock().unwrap_or_else(|p| p.into_inner()).next();
            let Some((strip, slice)) = next else {
                return Ok(mine);
            };
            mine += tiles.eval(strip, slice, false)?;
        }
    };
    // this thread works too; with one thread, nothing is spawned
    let results: Vec<Result<LayerStats, ProviderError>> = std::thread::scope(|s| {
        let others: Vec<_> = (1..threads).map(|_| s.spawn(work)).collect();
        let mut all = vec![work()];
        all.extend(
            others
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))),
        );
        all
    });
    for r in results {
        *stats += r?;
    }
    Ok(())
}

/// Reads the social grid's table `coarse` by the map's cells of `region` into `map`: each map
/// transition's cost is interpolated (bilinearly, between the four social cell centres round
/// the point it ends at) from the social grid's transitions of the same heading and action into
/// those cells. Read from the one cell that holds the point instead, a zone's edge moved in
/// steps of a social cell, and on 0.05–0.1 m maps paths slipped through the corners of zones
/// the network had priced (seed 7: 35–50 % of the fine continuous sets' starts cut a queue).
fn project(
    geo: &Geometry,
    region: CellRect,
    social: &Geometry,
    coarse: &[f32],
    map: &mut SocialCostMap,
) {
    let (sw, sh) = (social.width, social.height);
    // the social grid's cost of each (cell, heading, action) as a cost of *entering*: a move's
    // cost is kept at the cell it ends in (from its neighbour behind it, or ahead of it for a
    // backward move; the cell itself at the grid's edge), a turn's at its own cell
    let mut into = vec![0.0f32; coarse.len()];
    for cj in 0..sh {
        for ci in 0..sw {
            for h in 0..HEADINGS {
                let here = State { i: ci, j: cj, h };
                let o = (social.index(ci, cj) * HEADINGS + h) * ACTIONS;
                for a in Action::ALL {
                    let from = match a {
                        Action::Forward => apply(here, Action::Backward, sw, sh),
                        Action::Backward => apply(here, Action::Forward, sw, sh),
                        Action::TurnLeft | Action::TurnRight => Some(here),
                    }
                    .unwrap_or(here);
                    into[o + a.index()] =
                        coarse[(social.index(from.i, from.j) * HEADINGS + h) * ACTIONS + a.index()];
                }
            }
        }
    }
    let rs = social.resolution;
    // the four social cells round a world point and their weights
    let corners = |p: Vec2| -> [(usize, f32); 4] {
        let fx = ((p.x - social.origin.x) / rs - 0.5).clamp(0.0, (sw - 1) as f64);
        let fy = ((p.y - social.origin.y) / rs - 0.5).clamp(0.0, (sh - 1) as f64);
        let (i0, j0) = (fx.floor() as usize, fy.floor() as usize);
        let (i1, j1) = ((i0 + 1).min(sw - 1), (j0 + 1).min(sh - 1));
        let (tx, ty) = ((fx - i0 as f64) as f32, (fy - j0 as f64) as f32);
        [
            (social.index(i0, j0), (1.0 - tx) * (1.0 - ty)),
            (social.index(i1, j0), tx * (1.0 - ty)),
            (social.index(i0, j1), (1.0 - tx) * ty),
            (social.index(i1, j1), tx * ty),
        ]
    };
    let read = |k: &[(usize, f32); 4], h: usize, a: usize| -> f32 {
        k.iter()
            .map(|&(c, wt)| wt * into[(c * HEADINGS + h) * ACTIONS + a])
            .sum()
    };
    // which social cells price anything: a map cell whose four social cells round it (and
    // whose neighbours') price nothing stays 0 without reading them — most of a region's box
    // lies outside its people's reach
    let priced: Vec<bool> = into
        .chunks_exact(HEADINGS * ACTIONS)
        .map(|c| c.iter().any(|&v| v > 0.0))
        .collect();
    let margin = Vec2::new(geo.resolution, geo.resolution) * 1.5;
    for (local, (i, j)) in region.iter().enumerate() {
        let c = geo.center(i, j);
        // the social cells that the cell's moves (one map cell away) can read
        let (lo, hi) = (corners(c - margin), corners(c + margin));
        let (si0, sj0) = (lo[0].0 % sw, lo[0].0 / sw);
        let (si1, sj1) = (hi[3].0 % sw, hi[3].0 / sw);
        if !(sj0..=sj1).any(|sj| (si0..=si1).any(|si| priced[sj * sw + si])) {
            continue;
        }
        let here = corners(c);
        for h in 0..HEADINGS {
            let s = State { i, j, h };
            let o = (local * HEADINGS + h) * ACTIONS;
            for a in Action::ALL {
                let k = match a {
                    Action::TurnLeft | Action::TurnRight => here,
                    Action::Forward | Action::Backward => {
                        match apply(s, a, geo.width, geo.height) {
                            Some(n) => corners(geo.center(n.i, n.j)),
                            None => continue,
                        }
                    }
                };
                map.costs[o + a.index()] = read(&k, h, a.index());
            }
        }
    }
}

//! A tile of the learned social cost: the model's rows written for its cells (from the goal and
//! the people, or the ablation's zone), inferred in one batch and turned into c_s; where the
//! cost may be non-zero (the reach); the goal's entering moves at 0. The lazy table
//! (`super::lazy`) fills tiles where the search reads them, the layer (`super::layer`) fills
//! its social grid in one pass; both with this.

use std::sync::Arc;
use std::time::Instant;

use super::lazy::TileSource;
use super::{LayerStats, ProviderError};
use crate::features::{PeopleEgo, Version, ZoneReader, world_heading};
use crate::grid::{CellRect, Geometry, Vec2, dist_to_segment};
use crate::lattice::{ACTIONS, Action, HEADINGS, State, apply, yaw_of};
use crate::model::QsModel;
use crate::scene::Person;

/// c_s from Q_s: Q̂_s = clamp(1 + Q_s/k_s, 0, 1) is 1 minus the expected discounted number
/// of zone penalties capped at 1, so c_s = 1 − Q̂_s = clamp(−Q_s/k_s, 0, 1).
#[inline]
pub fn cost_from_q(q: f32, k_s: f32) -> f32 {
    1.0 - (1.0 + q / k_s).clamp(0.0, 1.0)
}

/// c rescaled above a noise floor: max(0, c − floor)/(1 − floor), so 1 stays 1 and anything
/// at or below the floor is 0. A network leaves a faint cost (a few hundredths) round people
/// wherever it is unsure; added to every step at 0.05–0.1 m cells, with w = 3, it made the
/// search expand about 3.5× the states it expands without it (seed 7: 30.5 → 8.8× the
/// oracle's with a floor of 0.03), for paths no less social (docs/results.md).
#[inline]
pub fn above_floor(c: f32, floor: f32) -> f32 {
    if floor <= 0.0 {
        return c;
    }
    ((c - floor) / (1.0 - floor)).max(0.0)
}

/// Sets c_s = 0 on every transition from the cells of `rect` that ends in the goal cell
/// (`out` holds `rect`'s costs, cells row-major). Reaching the goal ends the
/// episode and the goal cell never violates the zone, so the value Q_s is trained towards there
/// is exactly r_s = 0; the network only approximates it, and at fine resolutions its blur over
/// the zone right beside the goal charged the last step 0.1–0.2, enough to make short plans
/// loop rather than enter.
pub(super) fn zero_into_goal(
    out: &mut [f32],
    rect: CellRect,
    geo: &Geometry,
    goal_cell: (usize, usize),
) {
    let (gi, gj) = goal_cell;
    for j in gj.saturating_sub(1)..=(gj + 1).min(geo.height - 1) {
        for i in gi.saturating_sub(1)..=(gi + 1).min(geo.width - 1) {
            let Some(local) = rect.local(i, j) else {
                continue;
            };
            for h in 0..HEADINGS {
                let s = State { i, j, h };
                let o = (local * HEADINGS + h) * ACTIONS;
                for a in Action::ALL {
                    if apply(s, a, geo.width, geo.height).is_some_and(|n| (n.i, n.j) == goal_cell) {
                        out[o + a.index()] = 0.0;
                    }
                }
            }
        }
    }
}

/// How far ahead (seconds of walking) of each person the v2 region reaches: beyond any
/// scenario's look-ahead, so that a cost the model puts on a walker's path is not cut off.
const WALK_AHEAD_S: f64 = 3.0;

/// What a model's rows are written from.
pub(super) enum Rows {
    /// What a robot sees: the goal and the people, in one `people-ego` version.
    People(PeopleEgo, Version),
    /// The same, one `people-cell` row per cell whose outputs are every heading's.
    Cell(PeopleEgo),
    /// The same as `people-set` rows, one per heading.
    Set(PeopleEgo),
    /// The ablation: the zone itself (the queue layer's).
    Zone(Arc<dyn ZoneReader>),
}

impl Rows {
    /// Rows a cell takes: 8 (one per heading), or 1 for a cell row.
    fn per_cell(&self) -> usize {
        match self {
            Rows::Cell(_) => 1,
            _ => HEADINGS,
        }
    }

    /// Writes a cell's rows: of the 8 headings of an agent at `pos` (`out` holds 8 rows), or
    /// its one cell row.
    #[inline]
    fn write_cell(&self, pos: Vec2, resolution: f64, out: &mut [f32]) {
        match self {
            Rows::People(e, version) => e.write_cell(*version, pos, resolution, out),
            Rows::Cell(e) => e.write_cell_row(pos, resolution, out),
            Rows::Set(e) => e.write_set_cell(pos, resolution, out),
            Rows::Zone(q) => {
                let dim = out.len() / HEADINGS;
                for (h, row) in out.chunks_exact_mut(dim).enumerate() {
                    q.write(pos, yaw_of(h), resolution, row);
                }
            }
        }
    }
}

/// Where a model's cost may be non-zero: within `horizon` of a support. For the people-ego
/// layouts the supports are each person — the segment from where they stand to where they will
/// be [`WALK_AHEAD_S`] ahead (the point itself for v1, which sees no motion) — and the goal when
/// somebody's support is within twice the horizon of it. Every norm is about people — a queue
/// (whose line starts at the goal), a group, a walker's path — so a state farther than the
/// horizon from all of them costs 0, whatever the network would have said of it: with nobody
/// near, its rows are out of what it was trained to tell apart, and on Nav2's depot map with
/// nobody in it the three defaults charged 17–39 of social cost in the 2 m round the goal,
/// enough for the search to expand all 1.2M states first. The distiller samples its states
/// from the same reach, so a student learns where the planner asks.
#[derive(Debug, Clone)]
pub struct Reach {
    supports: Vec<(Vec2, Vec2)>,
    horizon: f64,
    /// The ablation's: every cell of the box counts (its zone's box plus the horizon).
    whole_box: bool,
}

impl Reach {
    /// The reach of a people-ego model in a scene; `None` when nobody is in it.
    pub fn of(version: Version, goal: Vec2, people: &[Person], horizon: f64) -> Option<Reach> {
        let ahead = if version.velocities() {
            WALK_AHEAD_S
        } else {
            0.0
        };
        let mut supports: Vec<(Vec2, Vec2)> = people
            .iter()
            .map(|p| (p.position(), p.position() + p.velocity() * ahead))
            .collect();
        if supports.is_empty() {
            return None;
        }
        // the goal is part of a norm's zone only with somebody near it (a queue's line runs from
        // the goal to its first person)
        if supports
            .iter()
            .any(|&(a, b)| dist_to_segment(goal, a, b) <= 2.0 * horizon)
        {
            supports.push((goal, goal));
        }
        Some(Reach {
            supports,
            horizon,
            whole_box: false,
        })
    }

    /// The ablation's reach: the box `lo`–`hi` and `horizon` round it.
    pub(super) fn zone_box(lo: Vec2, hi: Vec2, horizon: f64) -> Reach {
        Reach {
            supports: vec![(lo, hi)],
            horizon,
            whole_box: true,
        }
    }

    /// The corners of a box that holds the reach.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let (mut lo, mut hi) = self.supports[0];
        for (a, b) in &self.supports {
            lo = lo.inf(a).inf(b);
            hi = hi.sup(a).sup(b);
        }
        let h = Vec2::new(self.horizon, self.horizon);
        (lo - h, hi + h)
    }

    /// Whether a cell centred at `p` is within the reach.
    #[inline]
    pub fn near(&self, p: Vec2) -> bool {
        self.whole_box
            || self
                .supports
                .iter()
                .any(|&(a, b)| dist_to_segment(p, a, b) <= self.horizon)
    }
}

/// Fills a tile of an hplsv table: its rows written, inferred in one batch, turned into c_s.
pub(super) struct HplsvTiles {
    pub(super) model: Arc<dyn QsModel>,
    pub(super) k_s: f32,
    pub(super) c_floor: f32,
    pub(super) dim: usize,
    /// The grid whose cells the rows are written for (the map's, or the layer's social grid).
    pub(super) geo: Geometry,
    /// The goal cell on `geo`, whose entering moves cost 0; `None` on a social grid, where the
    /// layer zeroes them on the map's own cells.
    pub(super) goal_cell: Option<(usize, usize)>,
    pub(super) rows: Rows,
    pub(super) reach: Reach,
}

impl HplsvTiles {
    /// The same rows written for the cells of another grid (the layer's social grid), without
    /// the goal's zeroing, which the layer does on the map's cells.
    pub(super) fn on_grid(self, geo: Geometry) -> HplsvTiles {
        HplsvTiles {
            geo,
            goal_cell: None,
            ..self
        }
    }

    /// Writes c_s for every (cell, heading, action) of `rect` of `self.geo` into `out`, as
    /// [`TileSource::fill`], and says what it took.
    pub(super) fn eval(
        &self,
        rect: CellRect,
        out: &mut [f32],
        solo: bool,
    ) -> Result<LayerStats, ProviderError> {
        let (geo, dim) = (&self.geo, self.dim);
        let t0 = Instant::now();
        // only the cells within the reach are inferred; the others stay 0 (`out` is zeroed by
        // the caller), so a tile the reach's edge crosses costs only its near cells' rows
        // (index in the tile, cell) of each near cell
        let near: Vec<(usize, (usize, usize))> = rect
            .iter()
            .enumerate()
            .filter(|&(_, (i, j))| self.reach.near(geo.center(i, j)))
            .collect();
        if near.is_empty() {
            return Ok(LayerStats::default());
        }
        let per_cell = self.rows.per_cell();
        let rows = near.len() * per_cell;
        let mut obs = vec![0.0f32; rows * dim];
        for (row, &(_, (i, j))) in obs.chunks_exact_mut(per_cell * dim).zip(&near) {
            self.rows.write_cell(geo.center(i, j), geo.resolution, row);
        }
        let t1 = Instant::now();
        let q = if solo {
            self.model.q_values_solo(&obs, rows)?
        } else {
            self.model.q_values(&obs, rows)?
        };
        let t2 = Instant::now();
        // either way a cell has 8 headings × 4 Q-values; a cell row's come in its frame's
        // heading order, turned `quarter` quarters from the world's
        const PER_CELL: usize = HEADINGS * ACTIONS;
        let quarter = match &self.rows {
            Rows::Cell(e) => e.quarter(),
            _ => 0,
        };
        for (qs, &(k, _)) in q.chunks_exact(PER_CELL).zip(&near) {
            let cell = &mut out[k * PER_CELL..(k + 1) * PER_CELL];
            for (j, block) in qs.chunks_exact(ACTIONS).enumerate() {
                let h = world_heading(j, quarter);
                for (c, &qv) in cell[h * ACTIONS..(h + 1) * ACTIONS].iter_mut().zip(block) {
                    *c = above_floor(cost_from_q(qv, self.k_s), self.c_floor);
                }
            }
        }
        if let Some(goal_cell) = self.goal_cell {
            zero_into_goal(out, rect, geo, goal_cell);
        }
        Ok(LayerStats {
            rows: rows as u64,
            cells: near.len() as u64,
            features: t1 - t0,
            inference: t2 - t1,
        })
    }
}

impl TileSource for HplsvTiles {
    fn fill(&self, rect: CellRect, out: &mut [f32], solo: bool) -> Result<u64, ProviderError> {
        Ok(self.eval(rect, out, solo)?.rows)
    }
}

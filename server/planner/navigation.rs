//! The navigation half of a plan: the robot's grid (a map's inflated static layer, cached per
//! map and footprint, with the people stamped on it), the goal within its tolerance, and the
//! obstacle-aware heuristic field, cached per (grid, goal) so that a retried or repeated plan on
//! the same map and goal is not cold.

use std::hash::{BuildHasher, Hasher};
use std::num::NonZeroUsize;
use std::sync::{Arc, Mutex};

use lru::LruCache;

use crate::costmap::{Footprint, StaticLayer};
use crate::grid::{Grid, GridSpec, map_obstacles};
use crate::heuristic::{DistanceField, components};
use crate::lattice::Motion;
use crate::scene::{SceneError, SceneRef};

/// Static layers kept: one per (map, footprint) in use.
const STATIC_LAYERS: usize = 8;
/// Heuristic fields kept, and the bytes they may hold together.
const FIELDS: usize = 32;
const FIELD_BYTES: usize = 256 << 20;

/// A field shared by the plans of one (grid, goal, motion); a plan holds its lock while it
/// searches, so two plans to one goal on one grid take turns and the second finds the first's
/// work.
pub(super) type SharedField = Arc<Mutex<DistanceField>>;

/// The caches of the navigation half.
pub(super) struct NavCache {
    layers: Mutex<LruCache<u64, Arc<StaticLayer>>>,
    fields: Mutex<LruCache<u64, SharedField>>,
}

/// Where the search ends, once the tolerance has had its say.
pub(super) struct GoalChoice {
    pub cell: (usize, usize),
    /// How far the chosen cell's centre is from the requested goal, when the goal cell itself
    /// could not be used.
    pub moved_m: Option<f64>,
    pub field: Option<SharedField>,
}

fn hasher() -> foldhash::quality::FoldHasher<'static> {
    foldhash::quality::FixedState::with_seed(0x6d61_7073).build_hasher()
}

impl NavCache {
    pub(super) fn new() -> Self {
        NavCache {
            layers: Mutex::new(LruCache::new(
                NonZeroUsize::new(STATIC_LAYERS).expect("non-zero"),
            )),
            fields: Mutex::new(LruCache::new(NonZeroUsize::new(FIELDS).expect("non-zero"))),
        }
    }

    /// The grid of a scene for `footprint`: the map's static layer from the cache (keyed by its
    /// cells, geometry, `allow_unknown` and the footprint), then the people. With `nav2_costs`
    /// the static layer is those costs as they are (Nav2's costmap, inflated already).
    pub(super) fn grid(
        &self,
        scene: SceneRef<'_>,
        person_radius: f64,
        footprint: Footprint,
        nav2_costs: Option<&[u8]>,
    ) -> Result<Grid, SceneError> {
        let m = scene.map;
        let mut h = hasher();
        h.write_u32(m.width);
        h.write_u32(m.height);
        for v in [
            m.resolution,
            m.origin.x,
            m.origin.y,
            footprint.robot_radius,
            footprint.inflation_radius,
            footprint.cost_scaling_factor,
        ] {
            h.write_u64(v.to_bits());
        }
        h.write_u8(scene.allow_unknown as u8);
        // the static layer is a function of the occupancy, or of the Nav2 costs alone when
        // they are given (the occupancy is then theirs, for the outputs): hash what it reads
        if let (Some(d), None) = (&m.data, nav2_costs) {
            h.write(bytemuck::cast_slice::<i8, u8>(d));
        }
        if let Some(c) = nav2_costs {
            if c.len() != m.width as usize * m.height as usize {
                return Err(SceneError::new(
                    "map",
                    format!(
                        "the Nav2 costmap holds {} cells; the map has {}",
                        c.len(),
                        m.width as usize * m.height as usize
                    ),
                ));
            }
            h.write_u8(1);
            h.write(c);
        }
        let key = h.finish();
        let cached = self
            .layers
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&key)
            .cloned();
        let layer = match cached {
            Some(l) => l,
            None => {
                let geo = crate::grid::Geometry::of(m);
                let l = Arc::new(match nav2_costs {
                    Some(c) => StaticLayer::from_nav2(c, scene.allow_unknown),
                    None => StaticLayer::build(&geo, &map_obstacles(scene), &footprint),
                });
                self.layers
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .put(key, l.clone());
                l
            }
        };
        Grid::build_with(
            scene,
            &GridSpec {
                person_radius,
                footprint,
                static_layer: Some(&layer),
            },
        )
    }

    /// The heuristic field for `goal` on `grid`, from the cache or new (and cached).
    pub(super) fn field(
        &self,
        grid: &Grid,
        digest: u64,
        motion: &Motion,
        goal: (usize, usize),
        start: (usize, usize),
        social: &[(usize, f32)],
    ) -> SharedField {
        let mut h = hasher();
        h.write_u64(digest);
        h.write_usize(goal.0);
        h.write_usize(goal.1);
        h.write_u64(motion.cost_travel_multiplier.to_bits());
        for &(k, c) in social {
            h.write_usize(k);
            h.write_u32(c.to_bits());
        }
        let key = h.finish();
        let mut fields = self.fields.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(f) = fields.get(&key) {
            return f.clone();
        }
        let f = Arc::new(Mutex::new(DistanceField::with_social(
            grid, motion, goal, start, social,
        )));
        fields.put(key, f.clone());
        // bound the bytes the fields hold (they grow as they are searched; checked on insertion)
        let mut total: usize = fields
            .iter()
            .map(|(_, f)| f.try_lock().map_or(0, |f| f.bytes()))
            .sum();
        while total > FIELD_BYTES && fields.len() > 1 {
            match fields.pop_lru() {
                Some((_, old)) => total -= old.try_lock().map_or(0, |f| f.bytes()).min(total),
                None => break,
            }
        }
        f
    }

    /// Where the search should end: the goal cell when the robot fits there and can reach it
    /// from `start`; otherwise the free cell nearest the requested goal point within
    /// `tolerance_m` that the start's component holds (as Nav2's planners' `tolerance`). `None`
    /// when the goal cell is blocked and no cell within the tolerance will do. `social` is the
    /// field's lower bound of the weighted social cost of entering cells (see
    /// `DistanceField::with_social`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn choose_goal(
        &self,
        grid: &Grid,
        motion: &Motion,
        use_field: bool,
        goal_xy: (f64, f64),
        goal_cell: (usize, usize),
        start: (usize, usize),
        tolerance_m: f64,
        social: &[(usize, f32)],
    ) -> Option<GoalChoice> {
        let geo = grid.geometry;
        let digest = use_field.then(|| grid.digest());
        let field_for =
            |cell: (usize, usize)| digest.map(|d| self.field(grid, d, motion, cell, start, social));
        let start_idx = geo.index(start.0, start.1);
        let goal_free = !grid.is_blocked(geo.index(goal_cell.0, goal_cell.1));
        if goal_free {
            let field = field_for(goal_cell);
            let reachable = match &field {
                Some(f) => f
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .get(grid, start_idx)
                    .is_finite(),
                // without a field, reachability is the search's to find out
                None => true,
            };
            if reachable || tolerance_m <= 0.0 {
                return Some(GoalChoice {
                    cell: goal_cell,
                    moved_m: None,
                    field,
                });
            }
        } else if tolerance_m <= 0.0 {
            return None;
        }
        // the tolerance: the nearest free cell within it that the start can reach
        let label = components(grid);
        let want = label[start_idx];
        let r = geo.resolution;
        let reach = (tolerance_m / r).ceil() as i64 + 1;
        let goal_pt = crate::grid::Vec2::new(goal_xy.0, goal_xy.1);
        let (ci, cj) = (goal_cell.0 as i64, goal_cell.1 as i64);
        let mut best: Option<(f64, (usize, usize))> = None;
        for j in (cj - reach).max(0)..=(cj + reach).min(geo.height as i64 - 1) {
            for i in (ci - reach).max(0)..=(ci + reach).min(geo.width as i64 - 1) {
                let (i, j) = (i as usize, j as usize);
                let k = geo.index(i, j);
                if label[k] != want || grid.is_blocked(k) {
                    continue;
                }
                let d = (geo.center(i, j) - goal_pt).norm();
                if d <= tolerance_m && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, (i, j)));
                }
            }
        }
        match best {
            Some((d, cell)) => Some(GoalChoice {
                cell,
                moved_m: Some(d),
                field: field_for(cell),
            }),
            // a free goal the start cannot reach: the search says so (unreachable)
            None if goal_free => Some(GoalChoice {
                cell: goal_cell,
                moved_m: None,
                field: field_for(goal_cell),
            }),
            None => None,
        }
    }
}

//! The navigation half of a plan: the robot's grid (a map's inflated static layer, cached per
//! map and footprint, with the people stamped on it), the goal within its tolerance, and the
//! obstacle-aware heuristic field, cached per (grid, goal) so that a retried or repeated plan on
//! the same map and goal is not cold.

use std::hash::{BuildHasher, Hasher};
use std::num::NonZeroUsize;
use std::sync::{Arc, Mutex, OnceLock};

use lru::LruCache;

use crate::costmap::{Footprint, StaticLayer};
use crate::grid::{Grid, GridSpec, map_obstacles};
use crate::heuristic::{DistanceField, TurnTable, components};
use crate::landmarks::Landmarks;
use crate::lattice::Motion;
use crate::scene::{SceneError, SceneRef};

/// Static layers kept: one per (map, footprint) in use.
const STATIC_LAYERS: usize = 8;
/// Heuristic fields kept.
const FIELDS: usize = 32;
/// Turn tables kept (1 MB each): one per (resolution, motion, goal headings) in use.
const TURN_TABLES: usize = 16;
/// Maps below this many cells get no landmarks: their fields are a few milliseconds without
/// (Nav2's depot, 0.3 million cells: 2–11 ms a new goal), and landmarks would cost their
/// Dijkstras for nothing.
const LANDMARK_MIN_CELLS: usize = 1 << 20;
/// The bytes the static layers and heuristic fields may hold together by default
/// (`--nav-cache-mib`): a 4000² floor's layer (32 MB) and a few of its fields (128 MB each,
/// of which only the pages searched are ever resident).
pub const DEFAULT_NAV_CACHE_BYTES: usize = 1 << 30;

/// A field shared by the plans of one (grid, goal, motion); a plan holds its lock while it
/// searches, so two plans to one goal on one grid take turns and the second finds the first's
/// work.
pub(super) type SharedField = Arc<Mutex<DistanceField>>;

/// The caches of the navigation half.
pub(super) struct NavCache {
    layers: Mutex<LruCache<u64, Arc<StaticLayer>>>,
    fields: Mutex<LruCache<u64, SharedField>>,
    turns: Mutex<LruCache<u64, Arc<TurnTable>>>,
    /// Each (static layer, inflation weight)'s landmarks, built once on a thread of their own
    /// after the first plan on the map asks (the plans before they are ready search without).
    landmarks: Mutex<LruCache<u64, Arc<OnceLock<Arc<Landmarks>>>>>,
    /// The threads building landmarks, for `settle`.
    builders: Mutex<Vec<std::thread::JoinHandle<Option<Arc<Landmarks>>>>>,
    /// What layers and fields may hold together; the least recently used go first (fields
    /// before layers, which cost a map's inflation to rebuild).
    budget: usize,
    /// Static layers built and reused: a second plan on a stored map finds its layer here.
    pub(super) layer_builds: std::sync::atomic::AtomicU64,
    pub(super) layer_hits: std::sync::atomic::AtomicU64,
}

/// What the navigation caches hold (`PlanService::nav_stats`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NavStats {
    pub layers: usize,
    pub layer_bytes: usize,
    pub fields: usize,
    /// The fields' bytes as allocated (8 a cell of their map); only what their searches
    /// touched is resident.
    pub field_bytes: usize,
    pub layer_builds: u64,
    pub layer_hits: u64,
    pub budget: usize,
}

/// Where the search ends, once the tolerance has had its say.
pub(super) struct GoalChoice {
    pub cell: (usize, usize),
    /// How far the chosen cell's centre is from the requested goal, when the goal cell itself
    /// could not be used.
    pub moved_m: Option<f64>,
    pub field: Option<SharedField>,
    /// The turn table the search raises the field to near the goal (`heuristic:
    /// obstacle_aware`).
    pub turns: Option<Arc<TurnTable>>,
    /// Cells the field had closed when this plan took it: what the plan's own reading of it
    /// (the goal's reachability, then the search) costs is what it closes beyond these.
    pub closed_before: u64,
}

fn hasher() -> foldhash::quality::FoldHasher<'static> {
    foldhash::quality::FixedState::with_seed(0x6d61_7073).build_hasher()
}

fn layer_bytes(l: &StaticLayer) -> usize {
    l.cost.capacity()
}

fn field_bytes(f: &SharedField) -> usize {
    // a field being searched is not counted until its search ends: it will be at the next
    // insertion
    f.try_lock().map_or(0, |f| f.bytes())
}

impl NavCache {
    pub(super) fn new(budget: usize) -> Self {
        NavCache {
            layers: Mutex::new(LruCache::new(
                NonZeroUsize::new(STATIC_LAYERS).expect("non-zero"),
            )),
            fields: Mutex::new(LruCache::new(NonZeroUsize::new(FIELDS).expect("non-zero"))),
            turns: Mutex::new(LruCache::new(
                NonZeroUsize::new(TURN_TABLES).expect("non-zero"),
            )),
            landmarks: Mutex::new(LruCache::new(
                NonZeroUsize::new(STATIC_LAYERS).expect("non-zero"),
            )),
            builders: Mutex::new(Vec::new()),
            budget,
            layer_builds: Default::default(),
            layer_hits: Default::default(),
        }
    }

    /// Every heuristic field dropped (the static layers, landmarks and turn tables kept).
    pub(super) fn forget_goals(&self) {
        self.fields
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clear();
    }

    pub(super) fn stats(&self) -> NavStats {
        let layers = self.layers.lock().unwrap_or_else(|p| p.into_inner());
        let fields = self.fields.lock().unwrap_or_else(|p| p.into_inner());
        NavStats {
            layers: layers.len(),
            layer_bytes: layers.iter().map(|(_, l)| layer_bytes(l)).sum::<usize>()
                + self.landmark_bytes(),
            fields: fields.len(),
            field_bytes: fields.iter().map(|(_, f)| field_bytes(f)).sum(),
            layer_builds: self.layer_builds.load(std::sync::atomic::Ordering::Relaxed),
            layer_hits: self.layer_hits.load(std::sync::atomic::Ordering::Relaxed),
            budget: self.budget,
        }
    }

    fn landmark_bytes(&self) -> usize {
        let lm = self.landmarks.lock().unwrap_or_else(|p| p.into_inner());
        lm.iter()
            .map(|(_, l)| l.get().map_or(0, |l| l.bytes()))
            .sum()
    }

    /// Evicts least recently used fields, then landmarks, then layers, until all fit the
    /// budget, keeping the newest of each (the plan inserting it uses it). Takes the layers'
    /// lock, then the landmarks', then the fields'; callers hold none.
    fn evict(&self) {
        let mut layers = self.layers.lock().unwrap_or_else(|p| p.into_inner());
        let mut marks = self.landmarks.lock().unwrap_or_else(|p| p.into_inner());
        let mut fields = self.fields.lock().unwrap_or_else(|p| p.into_inner());
        let mark_bytes = |l: &Arc<OnceLock<Arc<Landmarks>>>| l.get().map_or(0, |l| l.bytes());
        let mut l_total: usize = layers.iter().map(|(_, l)| layer_bytes(l)).sum::<usize>()
            + marks.iter().map(|(_, l)| mark_bytes(l)).sum::<usize>();
        let mut f_total: usize = fields.iter().map(|(_, f)| field_bytes(f)).sum();
        while l_total + f_total > self.budget && fields.len() > 1 {
            match fields.pop_lru() {
                Some((_, old)) => f_total -= field_bytes(&old).min(f_total),
                None => break,
            }
        }
        while l_total + f_total > self.budget && marks.len() > 1 {
            match marks.pop_lru() {
                Some((_, old)) => l_total -= mark_bytes(&old).min(l_total),
                None => break,
            }
        }
        while l_total + f_total > self.budget && layers.len() > 1 {
            match layers.pop_lru() {
                Some((_, old)) => l_total -= layer_bytes(&old).min(l_total),
                None => break,
            }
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
    ) -> Result<(Grid, u64), SceneError> {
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
            Some(l) => {
                self.layer_hits
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                l
            }
            None => {
                self.layer_builds
                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let geo = crate::grid::Geometry::of(m);
                let l = Arc::new(match nav2_costs {
                    Some(c) => StaticLayer::from_nav2(c, scene.allow_unknown),
                    None => StaticLayer::build(&geo, &map_obstacles(scene), &footprint),
                });
                self.layers
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .put(key, l.clone());
                self.evict();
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
        .map(|g| (g, key))
    }

    /// The landmarks of the static layer `layer_key` for `motion`'s inflation weight when they
    /// are built; the first ask starts building them on a thread of their own (the layer, its
    /// geometry `geo`). `wait`: build them here and now instead (a map being prepared).
    pub(super) fn landmarks(
        &self,
        layer_key: u64,
        geo: crate::grid::Geometry,
        motion: &Motion,
        wait: bool,
    ) -> Option<Arc<Landmarks>> {
        if geo.cells() < LANDMARK_MIN_CELLS {
            return None;
        }
        let mut h = hasher();
        h.write_u64(layer_key);
        h.write_u64(motion.cost_travel_multiplier.to_bits());
        let key = h.finish();
        if !wait {
            // one build at a time: a burst of new maps does not take every core; a map whose
            // build had to wait is asked again by its next plan
            let mut b = self.builders.lock().unwrap_or_else(|p| p.into_inner());
            b.retain(|h| !h.is_finished());
            let known = self
                .landmarks
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .peek(&key)
                .is_some();
            if !b.is_empty() && !known {
                return None;
            }
        }
        let (cell, fresh) = {
            let mut marks = self.landmarks.lock().unwrap_or_else(|p| p.into_inner());
            match marks.get(&key) {
                Some(c) => (c.clone(), false),
                None => {
                    let c = Arc::new(OnceLock::new());
                    marks.put(key, c.clone());
                    (c, true)
                }
            }
        };
        if let Some(l) = cell.get() {
            return Some(l.clone());
        }
        if !fresh && !wait {
            return None;
        }
        let layer = self
            .layers
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .peek(&layer_key)
            .cloned()?;
        let motion = *motion;
        let build = move || {
            let grid = Grid::from_costs(geo, layer.cost.clone());
            let k = crate::landmarks::count_for(geo.cells());
            if let Some(l) = Landmarks::build(&grid, &motion, k) {
                let _ = cell.set(Arc::new(l));
            }
            cell.get().cloned()
        };
        if wait {
            let l = build();
            self.evict();
            return l;
        }
        // a failed spawn (no threads left) only means the plans go without
        if let Ok(h) = std::thread::Builder::new()
            .name("hplsv-landmarks".into())
            .spawn(build)
        {
            let mut b = self.builders.lock().unwrap_or_else(|p| p.into_inner());
            b.retain(|h| !h.is_finished());
            b.push(h);
        }
        None
    }

    /// Waits for every landmark build under way to end.
    pub(super) fn settle(&self) {
        let hs: Vec<_> =
            std::mem::take(&mut *self.builders.lock().unwrap_or_else(|p| p.into_inner()));
        for h in hs {
            let _ = h.join();
        }
        self.evict();
    }

    /// The heuristic field for `goal` on `grid`, from the cache or new (and cached).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn field(
        &self,
        grid: &Grid,
        digest: u64,
        motion: &Motion,
        goal: (usize, usize),
        start: (usize, usize),
        social: &[(usize, f32)],
        landmarks: Option<Arc<Landmarks>>,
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
        let mut field = DistanceField::with_social(grid, motion, goal, start, social);
        if let Some(l) = landmarks {
            field.use_landmarks(l);
        }
        let f = Arc::new(Mutex::new(field));
        fields.put(key, f.clone());
        drop(fields);
        // bound the bytes the caches hold (fields grow as they are searched; checked on
        // insertion)
        self.evict();
        f
    }

    /// The turn table for cells of `resolution`, `motion` and a goal accepting the headings
    /// `spec` does, from the cache or new (a few milliseconds, once per combination).
    pub(super) fn turn_table(
        &self,
        resolution: f64,
        motion: &Motion,
        spec: &crate::search::GoalSpec,
    ) -> Arc<TurnTable> {
        let mask = (0..crate::lattice::HEADINGS)
            .filter(|&h| spec.accepts(h))
            .fold(0u8, |m, h| m | (1 << h));
        let mut h = hasher();
        for v in [resolution, motion.turn_cost, motion.reverse_penalty] {
            h.write_u64(v.to_bits());
        }
        h.write_u8(motion.allow_reverse as u8);
        h.write_u8(mask);
        let key = h.finish();
        if let Some(t) = self
            .turns
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&key)
        {
            return t.clone();
        }
        // built outside the lock: two plans may both build one, and one of them is kept
        let t = Arc::new(TurnTable::new(resolution, motion, |h| mask & (1 << h) != 0));
        self.turns
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .put(key, t.clone());
        t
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
        layer_key: u64,
    ) -> Option<GoalChoice> {
        let geo = grid.geometry;
        let digest = use_field.then(|| grid.digest());
        let marks = use_field
            .then(|| self.landmarks(layer_key, geo, motion, false))
            .flatten();
        let field_for = |cell: (usize, usize)| {
            digest.map(|d| self.field(grid, d, motion, cell, start, social, marks.clone()))
        };
        let closed = |f: &Option<SharedField>| {
            f.as_ref()
                .map_or(0, |f| f.lock().unwrap_or_else(|p| p.into_inner()).closed)
        };
        let start_idx = geo.index(start.0, start.1);
        let goal_free = !grid.is_blocked(geo.index(goal_cell.0, goal_cell.1));
        if goal_free {
            let field = field_for(goal_cell);
            let closed_before = closed(&field);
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
                    turns: None,
                    closed_before,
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
        let (cell, moved_m) = match best {
            Some((d, cell)) => (cell, Some(d)),
            // a free goal the start cannot reach: the search says so (unreachable)
            None if goal_free => (goal_cell, None),
            None => return None,
        };
        let field = field_for(cell);
        Some(GoalChoice {
            cell,
            moved_m,
            closed_before: closed(&field),
            field,
            turns: None,
        })
    }
}

//! The occupancy grid a search runs on: which cells are blocked, and cell ↔ world conversion.

use nalgebra::Vector2;

use crate::costmap::{self, Footprint, LETHAL, StaticLayer};
use crate::scene::{OCCUPIED_THRESHOLD, SceneError, SceneRef};

/// Whether a map cell's occupancy value blocks the search: occupied, or unknown when unknown
/// cells are not allowed.
pub fn map_blocks(v: i8, allow_unknown: bool) -> bool {
    v >= OCCUPIED_THRESHOLD || (v < 0 && !allow_unknown)
}

/// World position in metres.
pub type Vec2 = Vector2<f64>;

/// The point of segment ab nearest p (a when the segment is a point).
pub fn nearest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    a + ab * t
}

/// Distance from p to the segment ab.
pub fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - nearest_on_segment(p, a, b)).norm()
}

/// Map geometry: size, resolution and origin. Everything that maps cells to the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub width: usize,
    pub height: usize,
    pub resolution: f64,
    pub origin: Vec2,
}

impl Geometry {
    /// A map's geometry.
    pub fn of(m: &crate::scene::MapSpec) -> Geometry {
        Geometry {
            width: m.width as usize,
            height: m.height as usize,
            resolution: m.resolution,
            origin: Vec2::new(m.origin.x, m.origin.y),
        }
    }

    pub fn cells(&self) -> usize {
        self.width * self.height
    }

    /// Centre of cell (i, j) in world coordinates.
    #[inline]
    pub fn center(&self, i: usize, j: usize) -> Vec2 {
        Vec2::new(
            self.origin.x + (i as f64 + 0.5) * self.resolution,
            self.origin.y + (j as f64 + 0.5) * self.resolution,
        )
    }

    /// The cell containing a world point, if it is on the map.
    pub fn cell_at(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let fi = ((x - self.origin.x) / self.resolution).floor();
        let fj = ((y - self.origin.y) / self.resolution).floor();
        if fi < 0.0 || fj < 0.0 || fi >= self.width as f64 || fj >= self.height as f64 {
            return None;
        }
        Some((fi as usize, fj as usize))
    }

    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        i + j * self.width
    }

    #[inline]
    pub fn ij(&self, cell: usize) -> (usize, usize) {
        (cell % self.width, cell / self.width)
    }
}

/// The traversability of every cell: map obstacles and people, with the robot's footprint.
#[derive(Debug, Clone)]
pub struct Grid {
    pub geometry: Geometry,
    blocked: Vec<bool>,
    /// Nav2's cost of each cell (0 free, 1..=252 inflation, 253 inscribed, 254 lethal).
    cost: Vec<u8>,
}

/// How a scene becomes a grid: people's size, the robot's, and the map's inflated static layer
/// when a cache already has it.
#[derive(Debug, Clone, Copy)]
pub struct GridSpec<'a> {
    pub person_radius: f64,
    pub footprint: Footprint,
    /// The map's static layer for this footprint (`StaticLayer::build` of the scene's map).
    pub static_layer: Option<&'a StaticLayer>,
}

/// The map's blocking cells (`map_blocks`), all free without data.
pub fn map_obstacles(scene: SceneRef<'_>) -> Vec<bool> {
    let m = scene.map;
    match &m.data {
        Some(d) => d
            .iter()
            .map(|&v| map_blocks(v, scene.allow_unknown))
            .collect(),
        None => vec![false; m.width as usize * m.height as usize],
    }
}

impl Grid {
    /// A grid with the given geometry and blocked flags (row-major from the bottom row).
    pub fn from_blocked(geometry: Geometry, blocked: Vec<bool>) -> Self {
        assert_eq!(blocked.len(), geometry.cells());
        let cost = blocked
            .iter()
            .map(|&b| if b { LETHAL } else { 0 })
            .collect();
        Grid {
            geometry,
            blocked,
            cost,
        }
    }

    /// A grid from Nav2 costs: cells of inscribed cost or more are blocked.
    pub fn from_costs(geometry: Geometry, cost: Vec<u8>) -> Self {
        assert_eq!(cost.len(), geometry.cells());
        let blocked = cost.iter().map(|&c| costmap::blocks(c)).collect();
        Grid {
            geometry,
            blocked,
            cost,
        }
    }

    /// Which cells people block: blocked, though the map leaves them free (sorted indices).
    pub fn people_cells(&self, map: Option<&[i8]>, allow_unknown: bool) -> Vec<u32> {
        self.blocked
            .iter()
            .enumerate()
            .filter(|&(k, &b)| b && !map.is_some_and(|d| map_blocks(d[k], allow_unknown)))
            .map(|(k, _)| k as u32)
            .collect()
    }

    /// Builds the grid of a validated scene for the paper's point robot: obstacles from
    /// `map.data`, then people, each blocking their own cell and every cell whose centre is
    /// within `person_radius` of them. The goal cell is never blocked by a person; a goal in
    /// an obstacle cell is an error.
    pub fn build(scene: SceneRef<'_>, person_radius: f64) -> Result<Grid, SceneError> {
        let grid = Grid::build_with(
            scene,
            &GridSpec {
                person_radius,
                footprint: Footprint::POINT,
                static_layer: None,
            },
        )?;
        let geo = grid.geometry;
        let goal = geo
            .cell_at(scene.goal.x, scene.goal.y)
            .expect("checked by build_with");
        if grid.is_blocked(geo.index(goal.0, goal.1)) {
            return Err(SceneError::new("goal", "lies in an obstacle cell"));
        }
        Ok(grid)
    }

    /// Builds the grid of a validated scene for a robot of `spec.footprint`: the map's inflated
    /// static layer, then each person as an obstacle of `person_radius`, inflated the same way.
    /// The goal cell is never blocked by a person, but may be by the map (within the robot's
    /// radius of a wall): the planner then looks for a goal within its tolerance.
    pub fn build_with(scene: SceneRef<'_>, spec: &GridSpec<'_>) -> Result<Grid, SceneError> {
        let m = scene.map;
        let geometry = Geometry::of(m);
        let goal = geometry
            .cell_at(scene.goal.x, scene.goal.y)
            .ok_or_else(|| SceneError::new("goal", "is off the map"))?;
        let start = geometry
            .cell_at(scene.start.x, scene.start.y)
            .ok_or_else(|| SceneError::new("start", "is off the map"))?;
        let mut cost = match spec.static_layer {
            Some(l) => {
                assert_eq!(l.cost.len(), geometry.cells(), "a static layer of this map");
                l.cost.clone()
            }
            None => StaticLayer::build(&geometry, &map_obstacles(scene), &spec.footprint).cost,
        };
        let goal_idx = geometry.index(goal.0, goal.1);
        for p in scene.people {
            costmap::stamp_person(
                &geometry,
                &mut cost,
                &spec.footprint,
                spec.person_radius,
                (p.x, p.y),
                Some(goal_idx),
            );
        }
        let grid = Grid::from_costs(geometry, cost);
        if grid.is_blocked(geometry.index(start.0, start.1)) {
            return Err(SceneError::new(
                "start",
                "lies in a blocked cell (an obstacle, within robot_radius of one, or within person_radius + robot_radius of a person)",
            ));
        }
        Ok(grid)
    }

    #[inline]
    pub fn is_blocked(&self, cell: usize) -> bool {
        self.blocked[cell]
    }

    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }

    /// Nav2's cost of a cell.
    #[inline]
    pub fn cost(&self, cell: usize) -> u8 {
        self.cost[cell]
    }

    pub fn costs(&self) -> &[u8] {
        &self.cost
    }

    /// A 64-bit digest of the geometry and every cell's cost: the key of whatever is computed
    /// from this grid alone (the heuristic fields).
    pub fn digest(&self) -> u64 {
        use std::hash::{BuildHasher, Hasher};
        let mut h = foldhash::quality::FixedState::with_seed(0x6870_6c73).build_hasher();
        let g = &self.geometry;
        h.write_usize(g.width);
        h.write_usize(g.height);
        h.write_u64(g.resolution.to_bits());
        h.write_u64(g.origin.x.to_bits());
        h.write_u64(g.origin.y.to_bits());
        h.write(&self.cost);
        h.finish()
    }
}

/// A rectangle of cells [i0, i0+w) × [j0, j0+h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CellRect {
    pub i0: usize,
    pub j0: usize,
    pub w: usize,
    pub h: usize,
}

impl CellRect {
    pub fn cells(&self) -> usize {
        self.w * self.h
    }

    /// The cells whose centres may lie in the world box [lo, hi], padded by `pad` cells and
    /// clipped to the map.
    pub fn covering(geo: &Geometry, lo: Vec2, hi: Vec2, pad: usize) -> CellRect {
        let r = geo.resolution;
        let to_i = |x: f64, o: f64, n: usize| -> i64 {
            (((x - o) / r).floor() as i64).clamp(-1, n as i64)
        };
        let i0 = (to_i(lo.x, geo.origin.x, geo.width) - pad as i64).max(0);
        let j0 = (to_i(lo.y, geo.origin.y, geo.height) - pad as i64).max(0);
        let i1 = (to_i(hi.x, geo.origin.x, geo.width) + pad as i64).min(geo.width as i64 - 1);
        let j1 = (to_i(hi.y, geo.origin.y, geo.height) + pad as i64).min(geo.height as i64 - 1);
        if i1 < i0 || j1 < j0 {
            return CellRect::default();
        }
        CellRect {
            i0: i0 as usize,
            j0: j0 as usize,
            w: (i1 - i0 + 1) as usize,
            h: (j1 - j0 + 1) as usize,
        }
    }

    #[inline]
    pub fn local(&self, i: usize, j: usize) -> Option<usize> {
        let (li, lj) = (i.wrapping_sub(self.i0), j.wrapping_sub(self.j0));
        if li < self.w && lj < self.h {
            Some(li + lj * self.w)
        } else {
            None
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.h).flat_map(move |lj| (0..self.w).map(move |li| (self.i0 + li, self.j0 + lj)))
    }
}

//! The occupancy grid a search runs on: which cells are blocked, and cell ↔ world conversion.

use nalgebra::Vector2;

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

/// The traversability of every cell: map obstacles and people.
#[derive(Debug, Clone)]
pub struct Grid {
    pub geometry: Geometry,
    blocked: Vec<bool>,
}

impl Grid {
    /// A grid with the given geometry and blocked flags (row-major from the bottom row).
    pub fn from_blocked(geometry: Geometry, blocked: Vec<bool>) -> Self {
        assert_eq!(blocked.len(), geometry.cells());
        Grid { geometry, blocked }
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

    /// Builds the grid of a validated scene: obstacles from `map.data`, then people, each
    /// blocking their own cell and every cell whose centre is within `person_radius` of them.
    /// The goal cell is never blocked by a person.
    pub fn build(scene: SceneRef<'_>, person_radius: f64) -> Result<Grid, SceneError> {
        let m = scene.map;
        let geometry = Geometry {
            width: m.width as usize,
            height: m.height as usize,
            resolution: m.resolution,
            origin: Vec2::new(m.origin.x, m.origin.y),
        };
        let mut blocked = match &m.data {
            Some(d) => d
                .iter()
                .map(|&v| map_blocks(v, scene.allow_unknown))
                .collect(),
            None => vec![false; geometry.cells()],
        };
        let goal = geometry
            .cell_at(scene.goal.x, scene.goal.y)
            .ok_or_else(|| SceneError::new("goal", "is off the map"))?;
        let goal_idx = geometry.index(goal.0, goal.1);
        if blocked[goal_idx] {
            return Err(SceneError::new("goal", "lies in an obstacle cell"));
        }
        let r = geometry.resolution;
        let reach = (person_radius / r).ceil() as i64 + 1;
        for p in scene.people {
            let centre = Vec2::new(p.x, p.y);
            if let Some((pi, pj)) = geometry.cell_at(p.x, p.y) {
                blocked[geometry.index(pi, pj)] = true;
            }
            let ci = ((p.x - geometry.origin.x) / r).floor() as i64;
            let cj = ((p.y - geometry.origin.y) / r).floor() as i64;
            for j in (cj - reach).max(0)..=(cj + reach).min(geometry.height as i64 - 1) {
                for i in (ci - reach).max(0)..=(ci + reach).min(geometry.width as i64 - 1) {
                    let c = geometry.center(i as usize, j as usize);
                    if (c - centre).norm() <= person_radius {
                        blocked[geometry.index(i as usize, j as usize)] = true;
                    }
                }
            }
        }
        blocked[goal_idx] = false;
        let start = geometry
            .cell_at(scene.start.x, scene.start.y)
            .ok_or_else(|| SceneError::new("start", "is off the map"))?;
        if blocked[geometry.index(start.0, start.1)] {
            return Err(SceneError::new(
                "start",
                "lies in a blocked cell (an obstacle or within person_radius of a person)",
            ));
        }
        Ok(Grid { geometry, blocked })
    }

    #[inline]
    pub fn is_blocked(&self, cell: usize) -> bool {
        self.blocked[cell]
    }

    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }
}

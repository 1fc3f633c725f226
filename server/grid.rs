//! The occupancy grid a search runs on: which cells are blocked, and cell ↔ world conversion.

pub use crate::geometry::{CellRect, Geometry, Vec2, dist_to_segment, nearest_on_segment};

use crate::costmap::{self, Footprint, LETHAL, StaticLayer};
use crate::scene::{OCCUPIED_THRESHOLD, SceneCode, SceneError, SceneRef};

/// Whether a map cell's occupancy value blocks the search: occupied, or unknown when unknown
/// cells are not allowed.
pub fn map_blocks(v: i8, allow_unknown: bool) -> bool {
    v >= OCCUPIED_THRESHOLD || (v < 0 && !allow_unknown)
}

/// A map's geometry (here, not in `geometry`, so that `geometry` needs no scene).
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
}

/// The traversability of every cell: map obstacles and people, with the robot's footprint.
#[derive(Debug, Clone)]
pub struct Grid {
    pub geometry: Geometry,
    blocked: Vec<bool>,
    /// Nav2's cost of each cell (0 free, 1..=252 inflation, 253 inscribed, 254 lethal).
    cost: Vec<u8>,
    /// The cells people block that the map alone leaves free to the robot (sorted indices).
    people: Vec<u32>,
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
            people: Vec::new(),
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
            people: Vec::new(),
        }
    }

    /// Which cells people block: blocked for the robot, though the map and its inflation alone
    /// leave them free (sorted indices). A cell a wall's inflation already blocks is the map's.
    pub fn people_cells(&self) -> &[u32] {
        &self.people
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
            .ok_or_else(|| {
                SceneError::new("goal", "is off the map").coded(SceneCode::GoalOffMap)
            })?;
        let start = geometry
            .cell_at(scene.start.x, scene.start.y)
            .ok_or_else(|| {
                SceneError::new("start", "is off the map").coded(SceneCode::StartOffMap)
            })?;
        let built;
        let statik: &[u8] = match spec.static_layer {
            Some(l) => {
                assert_eq!(l.cost.len(), geometry.cells(), "a static layer of this map");
                &l.cost
            }
            None => {
                built = StaticLayer::build(&geometry, &map_obstacles(scene), &spec.footprint);
                &built.cost
            }
        };
        let mut cost = statik.to_vec();
        let goal_idx = geometry.index(goal.0, goal.1);
        for p in scene.people {
            costmap::stamp_person(
                &geometry,
                &mut cost,
                &spec.footprint,
                spec.person_radius,
                (p.x, p.y),
                Some(goal_idx),
                Some(start),
            );
        }
        // the cells people block: within a person's reach, blocked now and not by the map
        let mut people = Vec::new();
        for p in scene.people {
            let (is, js) =
                costmap::person_reach(&geometry, &spec.footprint, spec.person_radius, (p.x, p.y));
            for j in js {
                for i in is.clone() {
                    let k = geometry.index(i as usize, j as usize);
                    if costmap::blocks(cost[k]) && !costmap::blocks(statik[k]) {
                        people.push(k as u32);
                    }
                }
            }
        }
        people.sort_unstable();
        people.dedup();
        let mut grid = Grid::from_costs(geometry, cost);
        grid.people = people;
        if grid.is_blocked(geometry.index(start.0, start.1)) {
            return Err(SceneError::new(
                "start",
                "lies in a blocked cell (an obstacle or within robot_radius of one)",
            )
            .coded(SceneCode::StartOccupied));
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

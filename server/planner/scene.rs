//! Stage 2 of a plan: the scene on the robot's grid — the map's inflated static layer (cached)
//! with its people blocking their cells, and the scene read by the norms' layers (`ReadScene`).

use super::check::Checked;
use super::navigation::NavCache;
use super::{PlanError, PlanRequest};
use crate::grid::{Geometry, Grid, Vec2};
use crate::scenario::{Layers, SceneInput};
use crate::scene::{Person, SceneRef};

/// The robot's grid for `view` (the request's scene, or it with only its standing people) and
/// the key of its static layer: a view, not a copy, so a 2048² map's data is not copied per
/// request, and its inflated static layer comes from the cache after the first plan on the map.
pub(super) fn robot_grid(
    nav: &NavCache,
    req: &PlanRequest,
    view: SceneRef<'_>,
    checked: &Checked,
) -> Result<(Grid, u64), PlanError> {
    Ok(nav.grid(
        view,
        checked.person_radius,
        checked.footprint,
        req.nav2_costs.as_deref(),
    )?)
}

/// The scene on its grid, read by the scenarios' layers.
pub(super) struct ReadScene<'r> {
    pub geo: Geometry,
    pub goal: Vec2,
    pub goal_cell: (usize, usize),
    pub start_cell: (usize, usize),
    pub people: &'r [Person],
    /// Seconds ahead of now this reading is (a space-time plan's predicted scenes).
    pub ahead_s: f64,
    pub layers: Layers,
}

impl<'r> ReadScene<'r> {
    pub(super) fn new(
        req: &'r PlanRequest,
        checked: &Checked,
        grid: &Grid,
    ) -> Result<ReadScene<'r>, PlanError> {
        Self::with_people(req, checked, grid, &req.scene.people, 0.0)
    }

    /// The scene with its people replaced, as predicted `ahead_s` seconds from now.
    pub(super) fn with_people(
        req: &'r PlanRequest,
        checked: &Checked,
        grid: &Grid,
        people: &'r [Person],
        ahead_s: f64,
    ) -> Result<ReadScene<'r>, PlanError> {
        let geo = grid.geometry;
        let goal_cell = geo
            .cell_at(req.scene.goal.x, req.scene.goal.y)
            .expect("checked by Grid::build");
        let start_cell = geo
            .cell_at(req.scene.start.x, req.scene.start.y)
            .expect("checked by Grid::build");
        let goal = Vec2::new(req.scene.goal.x, req.scene.goal.y);
        let input = SceneInput {
            goal,
            people,
            geometry: &geo,
            ahead_s,
        };
        let layers = Layers::analyse(
            &input,
            req.params.layers.as_deref(),
            &checked.scenario_params,
        )?;
        Ok(ReadScene {
            geo,
            goal,
            goal_cell,
            start_cell,
            people,
            ahead_s,
            layers,
        })
    }

    pub(super) fn input(&self) -> SceneInput<'_> {
        SceneInput {
            goal: self.goal,
            people: self.people,
            geometry: &self.geo,
            ahead_s: self.ahead_s,
        }
    }
}

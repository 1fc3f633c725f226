//! A* against `pathfinding`'s Dijkstra, and every path against the motion model.

mod common;

use hplsv::grid::{Geometry, Grid, Vec2};
use hplsv::lattice::{Action, HEADINGS, Lattice, State};
use hplsv::search::{
    GoalSpec, NoSocial, Outcome, SearchContext, SearchParams, TransitionCost, astar,
};
use ordered_float::OrderedFloat;
use rand::{Rng, SeedableRng, rngs::StdRng};

/// Random social costs per (state, action), to check optimality with a social term.
struct RandomSocial {
    w: usize,
    costs: Vec<f32>,
}

impl RandomSocial {
    /// A cost on three of ten (state, action) pairs of a w × h map, uniform in [0, 1).
    fn new(rng: &mut StdRng, w: usize, h: usize) -> Self {
        RandomSocial {
            w,
            costs: (0..w * h * HEADINGS * 4)
                .map(|_| {
                    if rng.random_bool(0.3) {
                        rng.random_range(0.0..1.0)
                    } else {
                        0.0
                    }
                })
                .collect(),
        }
    }

    fn at(&self, i: usize, j: usize, h: usize, a: usize) -> f32 {
        self.costs[((i + j * self.w) * HEADINGS + h) * 4 + a]
    }
}

impl TransitionCost for RandomSocial {
    fn cost(&mut self, i: usize, j: usize, h: usize, a: usize) -> f32 {
        self.at(i, j, h, a)
    }
}

fn random_grid(rng: &mut StdRng, w: usize, h: usize, density: f64, res: f64) -> Grid {
    let geo = Geometry {
        width: w,
        height: h,
        resolution: res,
        origin: Vec2::new(-1.0, 2.0),
    };
    let blocked = (0..w * h).map(|_| rng.random_bool(density)).collect();
    Grid::from_blocked(geo, blocked)
}

/// The reference: `pathfinding`'s Dijkstra over the same (state, action) graph and objective,
/// g = Σ nav + w·Σ c_s (no heuristic, no code of the library's search).
fn dijkstra(
    lat: &Lattice<'_>,
    start: State,
    goal: GoalSpec,
    social: &dyn Fn(State, Action) -> f64,
    w: f64,
) -> Option<f64> {
    let (_, cost) = pathfinding::directed::dijkstra::dijkstra(
        &start,
        |&s| {
            Action::ALL
                .into_iter()
                .filter_map(move |a| {
                    let t = lat.step(s, a)?;
                    Some((t, OrderedFloat(lat.cost(s, a) + w * social(s, a))))
                })
                .collect::<Vec<_>>()
        },
        |s| s.i == goal.i && s.j == goal.j && goal.heading.is_none_or(|h| h == s.h),
    )?;
    Some(cost.0)
}

fn free_state(rng: &mut StdRng, grid: &Grid) -> Option<State> {
    let g = grid.geometry;
    for _ in 0..100 {
        let (i, j) = (rng.random_range(0..g.width), rng.random_range(0..g.height));
        if !grid.is_blocked(g.index(i, j)) {
            return Some(State {
                i,
                j,
                h: rng.random_range(0..HEADINGS),
            });
        }
    }
    None
}

/// An independent reading of §2: consecutive poses differ by one forward/backward step along
/// the heading, or a ±45° turn in place; no pose is in a blocked cell.
fn assert_motion_model(grid: &Grid, path: &[State]) {
    const D: [(i64, i64); 8] = [
        (1, 0),
        (1, 1),
        (0, 1),
        (-1, 1),
        (-1, 0),
        (-1, -1),
        (0, -1),
        (1, -1),
    ];
    let g = grid.geometry;
    for s in path {
        assert!(
            !grid.is_blocked(g.index(s.i, s.j)),
            "path enters blocked cell {s:?}"
        );
    }
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (di, dj) = (b.i as i64 - a.i as i64, b.j as i64 - a.j as i64);
        let ok = if di == 0 && dj == 0 {
            let dh = (b.h as i64 - a.h as i64).rem_euclid(8);
            dh == 1 || dh == 7
        } else {
            let (hx, hy) = D[a.h];
            a.h == b.h && ((di, dj) == (hx, hy) || (di, dj) == (-hx, -hy))
        };
        assert!(ok, "{a:?} → {b:?} is not one action");
    }
}

#[test]
fn astar_is_cost_optimal_against_dijkstra() {
    let mut rng = StdRng::seed_from_u64(7);
    let mut ctx = SearchContext::new();
    let mut checked = 0;
    // (width, height, obstacle density, resolution, turn cost, social weight)
    let cases = [
        (8, 8, 0.0, 1.0, 0.01, 0.0),
        (12, 9, 0.2, 0.5, 0.01, 0.0),
        (15, 15, 0.3, 0.2, 0.1, 0.0),
        (10, 14, 0.25, 1.0, 0.5, 0.0),
        (12, 12, 0.2, 1.0, 0.01, 3.0),
        (9, 13, 0.15, 0.3, 0.05, 10.0),
    ];
    for &(w, h, density, res, turn, sw) in &cases {
        for _ in 0..25 {
            let grid = random_grid(&mut rng, w, h, density, res);
            let (Some(start), Some(goal_s)) =
                (free_state(&mut rng, &grid), free_state(&mut rng, &grid))
            else {
                continue;
            };
            let goal = GoalSpec {
                i: goal_s.i,
                j: goal_s.j,
                heading: rng.random_bool(0.5).then_some(goal_s.h),
                heading_slack: 0,
            };
            let lat = Lattice::new(&grid, turn);
            let mut social = RandomSocial::new(&mut rng, w, h);
            let params = SearchParams {
                w: sw,
                ..Default::default()
            };
            let res_astar = if sw > 0.0 {
                astar(&mut ctx, &lat, start, goal, &mut social, &params)
            } else {
                astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params)
            };
            let sc = |s: State, a: Action| social.at(s.i, s.j, s.h, a.index()) as f64;
            let expect = dijkstra(&lat, start, goal, &sc, sw);
            match expect {
                None => assert_eq!(res_astar.outcome, Outcome::Unreachable),
                Some(c) => {
                    assert_eq!(res_astar.outcome, Outcome::Reached);
                    assert!(
                        (res_astar.cost - c).abs() < 1e-6,
                        "A* cost {} vs Dijkstra {c}",
                        res_astar.cost
                    );
                    assert_eq!(res_astar.path[0], start);
                    let last = *res_astar.path.last().unwrap();
                    assert_eq!((last.i, last.j), (goal.i, goal.j));
                    if let Some(hg) = goal.heading {
                        assert_eq!(last.h, hg);
                    }
                    assert_motion_model(&grid, &res_astar.path);
                    let nav: f64 = res_astar.nav_cost;
                    assert!((nav + sw * res_astar.social_cost - c).abs() < 1e-4);
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 60, "only {checked} reachable cases were checked");
}

#[test]
fn limits_end_the_search() {
    let grid = Grid::from_blocked(
        Geometry {
            width: 200,
            height: 200,
            resolution: 0.1,
            origin: Vec2::zeros(),
        },
        vec![false; 200 * 200],
    );
    let lat = Lattice::new(&grid, 0.01);
    let mut ctx = SearchContext::new();
    let start = State { i: 0, j: 0, h: 0 };
    let goal = GoalSpec {
        i: 199,
        j: 199,
        heading: Some(4),
        heading_slack: 0,
    };
    let r = astar(
        &mut ctx,
        &lat,
        start,
        goal,
        &mut NoSocial,
        &SearchParams {
            max_expansions: 50,
            ..Default::default()
        },
    );
    assert_eq!(r.outcome, Outcome::Limit);
    assert_eq!(r.expanded, 50);
    assert!(r.path.is_empty());
    let r = astar(
        &mut ctx,
        &lat,
        start,
        goal,
        &mut NoSocial,
        &SearchParams::default(),
    );
    assert_eq!(r.outcome, Outcome::Reached);
}

#[test]
fn walled_off_goal_is_unreachable() {
    // a ring of obstacles around the goal cell (5, 5)
    let mut blocked = vec![false; 11 * 11];
    for (i, j) in [
        (4, 4),
        (5, 4),
        (6, 4),
        (4, 5),
        (6, 5),
        (4, 6),
        (5, 6),
        (6, 6),
    ] {
        blocked[i + j * 11] = true;
    }
    let grid = Grid::from_blocked(
        Geometry {
            width: 11,
            height: 11,
            resolution: 1.0,
            origin: Vec2::zeros(),
        },
        blocked,
    );
    let lat = Lattice::new(&grid, 0.01);
    let r = astar(
        &mut SearchContext::new(),
        &lat,
        State { i: 0, j: 0, h: 0 },
        GoalSpec {
            i: 5,
            j: 5,
            heading: None,
            heading_slack: 0,
        },
        &mut NoSocial,
        &SearchParams::default(),
    );
    assert_eq!(r.outcome, Outcome::Unreachable);
    // everything reachable outside the ring: 121 cells − 9, × 8 headings
    assert_eq!(r.expanded, (121 - 9) * 8);
}

#[test]
fn reused_context_gives_identical_results() {
    let mut rng = StdRng::seed_from_u64(3);
    let grid = random_grid(&mut rng, 40, 30, 0.2, 0.5);
    let lat = Lattice::new(&grid, 0.01);
    let start = free_state(&mut rng, &grid).unwrap();
    let g = free_state(&mut rng, &grid).unwrap();
    let goal = GoalSpec {
        i: g.i,
        j: g.j,
        heading: None,
        heading_slack: 0,
    };
    let mut ctx = SearchContext::new();
    let a = astar(
        &mut ctx,
        &lat,
        start,
        goal,
        &mut NoSocial,
        &SearchParams::default(),
    );
    for _ in 0..3 {
        let other = free_state(&mut rng, &grid).unwrap();
        astar(
            &mut ctx,
            &lat,
            other,
            goal,
            &mut NoSocial,
            &SearchParams::default(),
        );
    }
    let b = astar(
        &mut ctx,
        &lat,
        start,
        goal,
        &mut NoSocial,
        &SearchParams::default(),
    );
    let c = astar(
        &mut SearchContext::new(),
        &lat,
        start,
        goal,
        &mut NoSocial,
        &SearchParams::default(),
    );
    assert_eq!(a, b);
    assert_eq!(a, c);
}

/// The bounded-suboptimal search keeps its promise (`hplsv::search::Bound`): on random maps
/// with walls, social costs and every ε, the cost is at most (1 + ε) × the optimum (Dijkstra's)
/// when the objective has no social heuristic, and the reported lower bound never exceeds the
/// optimum, with or without one (an inadmissible h_s, as hplsv's, included), with the
/// straight-line and the obstacle-aware heuristic.
#[test]
fn bounded_suboptimal_search_keeps_its_bound() {
    use hplsv::heuristic::{DistanceField, FieldHeuristic};
    use hplsv::lattice::Motion;
    let mut rng = StdRng::seed_from_u64(38);
    let mut ctx = SearchContext::new();
    let (mut checked, mut worse, mut below) = (0, 0, 0);
    for case in 0..300 {
        let (w, h) = (rng.random_range(6..18), rng.random_range(6..18));
        let density = rng.random_range(0.0..0.3);
        let grid = random_grid(&mut rng, w, h, density, 0.25);
        let (Some(start), Some(goal_s)) =
            (free_state(&mut rng, &grid), free_state(&mut rng, &grid))
        else {
            continue;
        };
        let goal = GoalSpec::at(goal_s.i, goal_s.j, rng.random_bool(0.3).then_some(goal_s.h));
        let turn = [0.0, 0.01, 0.2][case % 3];
        let lat = Lattice::new(&grid, turn);
        let mut social = RandomSocial::new(&mut rng, w, h);
        let sw = [0.0, 2.0][case % 2];
        let sc = |s: State, a: Action| social.at(s.i, s.j, s.h, a.index()) as f64;
        let Some(opt) = dijkstra(&lat, start, goal, &sc, sw) else {
            continue;
        };
        let eps = [0.01, 0.1, 0.5, 1.0][case % 4];
        // a social heuristic that overestimates (as hplsv's may): no bound, but a lower bound
        let k_thresh = (sw > 0.0 && case % 5 == 0).then_some(0.2);
        let params = SearchParams {
            w: sw,
            k_thresh,
            suboptimality: eps,
            ..Default::default()
        };
        let mut field = DistanceField::new(
            &grid,
            &Motion::plain(turn),
            (goal.i, goal.j),
            (start.i, start.j),
        );
        let results = [
            if sw > 0.0 {
                astar(&mut ctx, &lat, start, goal, &mut social, &params)
            } else {
                astar(&mut ctx, &lat, start, goal, &mut NoSocial, &params)
            },
            hplsv::search::astar_with(
                &mut ctx,
                &lat,
                start,
                goal,
                &mut social,
                &mut FieldHeuristic {
                    field: &mut field,
                    grid: &grid,
                    motion: Motion::plain(turn),
                },
                &params,
            ),
        ];
        for r in results {
            assert_eq!(r.outcome, Outcome::Reached);
            assert_motion_model(&grid, &r.path);
            assert!(
                r.lower_bound <= opt + 1e-9,
                "case {case}: lower bound {} above the optimum {opt}",
                r.lower_bound
            );
            assert!(r.lower_bound <= r.cost + 1e-9);
            if k_thresh.is_none() {
                assert!(
                    r.cost <= (1.0 + eps) * opt + 1e-9,
                    "case {case}: cost {} above (1 + {eps}) × {opt}",
                    r.cost
                );
            }
            worse += (r.cost > opt + 1e-9) as usize;
            below += (r.lower_bound < opt - 1e-9) as usize;
            checked += 1;
        }
    }
    assert!(checked > 300, "only {checked} searches were checked");
    // the cases exercise the bound: some paths are dearer than the optimum, and some lower
    // bounds are strictly below it
    assert!(worse > 0 && below > 0, "{worse} dearer, {below} below");
}

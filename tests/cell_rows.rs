//! One row per cell (`people-cell`, server/features/people_cell.rs): its values are v4's at the
//! points it names, a scene turned by a quarter gives the same rows with the headings shifted,
//! the planner reads each heading's Q-values from the block the row's frame gives it, the
//! trainer learns and bootstraps on the state's block, and a cell network's ONNX export gives
//! its Rust values.

mod common;

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use hplsv::features::{
    CELL_HEAD, LAYOUT_CELL, LAYOUT_V2, LAYOUT_V4, Layout, PER_POINT, PeopleEgo, frame_heading,
    world_heading,
};
use hplsv::grid::{Geometry, Vec2};
use hplsv::lattice::{ACTIONS, Action, HEADINGS, State, apply, yaw_of};
use hplsv::learn::dqn::{Batch, Dqn, DqnConfig, targets};
use hplsv::model::{Model, ModelError, QsModel};
use hplsv::nn::Mlp;
use hplsv::scenario::{Layers, SceneInput};
use hplsv::scene::Person;
use hplsv::social::hplsv::Hplsv;
use hplsv::social::{BuildInput, BuildLimits, CostProvider};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn walker(x: f64, y: f64, yaw: f64, vx: f64, vy: f64) -> Person {
    let mut p = Person::at(x, y, yaw);
    (p.vx, p.vy) = (vx, vy);
    p
}

fn cell_row(seen: &PeopleEgo, pos: Vec2, r: f64) -> Vec<f32> {
    let mut out = vec![f32::NAN; LAYOUT_CELL.dim];
    seen.write_cell_row(pos, r, &mut out);
    out
}

/// People standing and walking (x, y, yaw, vx, vy) round the origin.
fn arb_people() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
    prop::collection::vec(
        (
            -4.0..4.0f64,
            -4.0..4.0f64,
            -3.1..3.1f64,
            prop_oneof![Just((0.0, 0.0)), (-1.4..1.4f64, -1.4..1.4f64)],
        )
            .prop_map(|(x, y, yaw, (vx, vy))| (x, y, yaw, vx, vy)),
        1..9,
    )
}

fn people_of(p: &[(f64, f64, f64, f64, f64)]) -> Vec<Person> {
    p.iter()
        .map(|&(x, y, yaw, vx, vy)| walker(x, y, yaw, vx, vy))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// The cell row holds v4's values of the points it names: point 0 is the cell (a v4 row's
    /// agent), point 1 + j the forward landing point of the frame's heading j, which is world
    /// heading `world_heading(j, quarter)` — so a wrong heading order fails here.
    #[test]
    fn a_cell_rows_points_are_v4s_points_in_the_frames_heading_order(
        people in arb_people(),
        pos in (-3.0..3.0f64, -3.0..3.0f64),
        r in prop::sample::select(vec![0.05, 0.1, 0.2, 0.5]),
    ) {
        let (goal, pos) = (Vec2::new(0.3, -0.2), Vec2::new(pos.0, pos.1));
        let seen = PeopleEgo::new(goal, &people_of(&people));
        let q = seen.quarter();
        let cell = cell_row(&seen, pos, r);
        let mut v4 = vec![0.0f32; LAYOUT_V4.dim];
        for h in 0..HEADINGS {
            seen.write_v4(pos, yaw_of(h), r, &mut v4);
            // (goal frame u, v; nearest block; motion block) of the agent and the forward point
            let of_v4 = |k: usize| -> Vec<f32> {
                let mut v = vec![v4[7 + 2 * k], v4[8 + 2 * k]];
                v.extend_from_slice(&v4[16 + 4 * k..20 + 4 * k]);
                v.extend_from_slice(&v4[LAYOUT_V2.dim + 3 * k..LAYOUT_V2.dim + 3 * k + 3]);
                v
            };
            let of_cell = |p: usize| -> Vec<f32> {
                let o = CELL_HEAD + p * PER_POINT;
                let mut v = vec![cell[o], cell[o + 1]];
                v.extend_from_slice(&cell[o + 3..o + 10]);
                v
            };
            prop_assert_eq!(of_cell(0), of_v4(0), "the cell itself, heading {}", h);
            prop_assert_eq!(of_cell(1 + frame_heading(h, q)), of_v4(1), "heading {}'s landing point", h);
        }
    }

    /// Turning the whole scene (goal, people, their facings and velocities, the cell) by a
    /// quarter turns the frame by one quarter and leaves the row as it was: a cell network
    /// prices a turned scene as the scene, its outputs' headings shifted by two.
    #[test]
    fn a_quarter_turned_scene_gives_the_same_cell_rows(
        people in arb_people(),
        pos in (-3.0..3.0f64, -3.0..3.0f64),
    ) {
        let turn = |v: Vec2| Vec2::new(-v.y, v.x);
        let goal = Vec2::new(0.3, -0.2);
        let turned: Vec<(f64, f64, f64, f64, f64)> = people
            .iter()
            .map(|&(x, y, yaw, vx, vy)| (-y, x, yaw + FRAC_PI_2, -vy, vx))
            .collect();
        let (a, b) = (
            PeopleEgo::new(goal, &people_of(&people)),
            PeopleEgo::new(turn(goal), &people_of(&turned)),
        );
        let pos = Vec2::new(pos.0, pos.1);
        // a direction from the goal on a diagonal is a tie between two quarters: skip it
        let u = people_of(&people)
            .iter()
            .map(|p| p.position() - goal)
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap();
        prop_assume!((u.x.abs() - u.y.abs()).abs() > 1e-6);
        prop_assert_eq!(b.quarter(), (a.quarter() + 1) % 4);
        let (ra, rb) = (cell_row(&a, pos, 0.1), cell_row(&b, turn(pos), 0.1));
        for (k, (x, y)) in ra.iter().zip(&rb).enumerate() {
            prop_assert!((x - y).abs() < 1e-4, "value {}: {} vs {}", k, x, y);
        }
    }
}

#[test]
fn world_and_frame_headings_are_inverse() {
    for q in 0..4 {
        for j in 0..HEADINGS {
            assert_eq!(frame_heading(world_heading(j, q), q), j);
        }
    }
    assert_eq!(
        world_heading(0, 1),
        2,
        "a quarter turn is two lattice headings"
    );
}

/// A cell model whose Q-value of output block j, action a is −(4j + a + 1)/64: its cost names
/// the output it was read from.
struct Labelled;

impl QsModel for Labelled {
    fn q_values(&self, _obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        Ok((0..rows)
            .flat_map(|_| (0..HEADINGS * ACTIONS).map(|k| -((k + 1) as f32) / 64.0))
            .collect())
    }
}

#[test]
fn the_planner_reads_each_headings_costs_from_its_block_in_the_cells_frame() {
    // people whose nearest to the goal lies up and to the left of it: a frame turned one
    // quarter (and three, for the second scene)
    for (person, quarter) in [((0.2, 1.5), 1), ((0.1, -1.6), 3), ((1.4, 0.3), 0)] {
        let people = vec![walker(person.0, person.1, 0.0, 0.0, 0.0)];
        let goal = Vec2::new(0.1, 0.1);
        assert_eq!(PeopleEgo::new(goal, &people).quarter(), quarter);
        let geo = Geometry {
            width: 40,
            height: 40,
            resolution: 0.1,
            origin: Vec2::new(-2.0, -2.0),
        };
        let input = SceneInput {
            goal,
            people: &people,
            geometry: &geo,
            ahead_s: 0.0,
        };
        let layers = Layers::analyse(&input, None, &Default::default()).unwrap();
        let provider = Hplsv {
            model: Arc::new(Labelled),
            model_key: "labelled".into(),
            k_s: 1.0,
            c_floor: 0.0,
            horizon_m: 1.0,
            feature_dim: LAYOUT_CELL.dim,
            layout: Layout::PeopleCell,
        };
        let goal_cell = geo.cell_at(goal.x, goal.y).unwrap();
        let map = provider
            .build(&BuildInput {
                geometry: &geo,
                goal,
                goal_cell,
                people: &people,
                social: &layers,
                limits: BuildLimits::default(),
            })
            .unwrap();
        let mut checked = 0;
        for (i, j) in map.region.iter() {
            let near = (geo.center(i, j) - people[0].position()).norm() < 0.9;
            if !near {
                continue;
            }
            for h in 0..HEADINGS {
                for a in Action::ALL {
                    let s = State { i, j, h };
                    if apply(s, a, geo.width, geo.height).is_some_and(|n| (n.i, n.j) == goal_cell) {
                        continue;
                    }
                    let want = (frame_heading(h, quarter) * ACTIONS + a.index() + 1) as f32 / 64.0;
                    let got = map.at(i, j, h, a.index());
                    assert!(
                        (got - want).abs() < 1e-6,
                        "({i}, {j}, {h}, {a:?}): {got} vs {want}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked} costs checked");
    }
}

#[test]
fn the_trainer_bootstraps_on_the_next_states_block_and_learns_the_states_output() {
    // two transitions with 8-wide rows of 2 blocks: the next states' values are block 1's
    let b = Batch {
        obs: DMatrix::zeros(1, 2),
        next_obs: DMatrix::zeros(1, 2),
        action: vec![5, 2],
        next_head: vec![1, 0],
        r_n: vec![0.0, 0.0],
        r_s: vec![-1.0, -1.0],
        done: vec![0.0, 0.0],
        discount: vec![0.5, 0.5],
    };
    // block 0 prefers action 0, block 1 action 3
    let col = [5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0];
    let qt = DMatrix::from_fn(8, 2, |r, _| col[r]);
    let qs = DMatrix::from_fn(8, 2, |r, _| -(r as f32));
    let t = targets(&b, &qt, &qt, &qs, None);
    assert_eq!(t.greedy, vec![3, 0]);
    // y_s = r_s + γ Q_s⁻(s′, block·4 + a*): −1 + 0.5·(−7) and −1 + 0.5·(−0)
    assert_eq!(t.q_s, vec![-4.5, -1.0]);

    // acting reads the block of the state's heading
    let mut d = Dqn::with_outputs(
        3,
        8,
        DqnConfig {
            hidden: vec![4],
            buffer: 16,
            batch: 4,
            ..DqnConfig::default()
        },
        1,
    );
    let obs = [0.3, -0.2, 0.9];
    let q = d.q_t.online.forward(&obs, 1);
    let best = |h: usize| (0..4).fold(0, |b, k| if q[4 * h + k] > q[4 * h + b] { k } else { b });
    assert_eq!(d.act_at(&obs, 0, 0.0), best(0));
    assert_eq!(d.act_at(&obs, 1, 0.0), best(1));
    // an update moves only the outputs the batch's transitions are read from
    for _ in 0..16 {
        d.replay.push_at(&obs, 6, 0.0, -1.0, &obs, 1, false, 0.5);
    }
    let before = d.q_s.online.forward(&obs, 1);
    d.update();
    let after = d.q_s.online.forward(&obs, 1);
    assert_ne!(before[6], after[6], "the trained output moved");
}

#[test]
fn a_cell_networks_onnx_export_gives_its_rust_values_and_every_headings_outputs() {
    let rt = common::ort();
    let net = Mlp::seeded(&[LAYOUT_CELL.dim, 16, 16, HEADINGS * ACTIONS], 7);
    let other = Mlp::seeded(&[LAYOUT_CELL.dim, 16, 16, HEADINGS * ACTIONS], 8);
    let onnx = hplsv::nn::min_ensemble_onnx(&[net.clone(), other.clone()], "test");
    let mut card = common::card("cell", "cell.onnx");
    card.features = hplsv::model::FeatureSpec::of(Layout::PeopleCell);
    let model = Model::from_bytes(card, &onnx, &rt).unwrap();
    let seen = PeopleEgo::new(
        Vec2::new(0.0, 0.0),
        &[
            walker(1.0, 0.5, 1.0, 0.4, 0.0),
            walker(-0.5, 1.0, 0.0, 0.0, 0.0),
        ],
    );
    let obs: Vec<f32> = (0..20)
        .flat_map(|k| cell_row(&seen, Vec2::new(-1.0 + 0.1 * k as f64, 0.3), 0.1))
        .collect();
    let got = model.q_values(&obs, 20).unwrap();
    let want = hplsv::nn::min_forward(&[net, other], &obs, 20);
    assert_eq!(got.len(), 20 * HEADINGS * ACTIONS);
    let worst = got
        .iter()
        .zip(&want)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-4, "largest difference {worst}");
    // a state network's ONNX is refused for a cell card: its output is 4 wide, not 32
    let state = Mlp::seeded(&[LAYOUT_CELL.dim, 8, ACTIONS], 1).to_onnx("test");
    let mut card = common::card("cell", "cell.onnx");
    card.features = hplsv::model::FeatureSpec::of(Layout::PeopleCell);
    assert!(Model::from_bytes(card, &state, &rt).is_err());
}

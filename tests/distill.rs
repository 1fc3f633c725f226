//! Distillation (server/learn/distill.rs): the student learns the teacher's costs on rows drawn
//! where the planner prices, its ONNX export gives what its Rust forward pass gives, and a bad
//! config is refused before any work.

mod common;

use common::{card, ort};
use hplsv::features::{LAYOUT, LAYOUT_CELL, Layout};
use hplsv::learn::config::TrainConfig;
use hplsv::learn::distill::{DistillConfig, distill, draw_rows};
use hplsv::model::{Model, QsModel};
use hplsv::nn::Mlp;

fn config(epochs: usize, lr: f32) -> DistillConfig {
    DistillConfig {
        id: "student".into(),
        teacher: "teacher".into(),
        hidden: vec![32],
        rows: 12_000,
        cells_per_scene: 40,
        epochs,
        batch: 256,
        lr,
        ..Default::default()
    }
}

/// A seeded teacher whose Q_s spans the range c_s reads ([−k_s, 0] with k_s = 1): its last
/// layer is shifted so that about half of its values are costly.
fn teacher() -> Mlp {
    let mut t = Mlp::seeded(&[LAYOUT.dim, 32, 4], 5);
    let last = t.layers.last_mut().unwrap();
    last.w.scale_mut(0.3);
    last.b.fill(-0.5);
    t
}

/// `people-ego` v1 rows of the default (queue) training scenes, within `horizon` of the people.
fn rows_of(cfg: &DistillConfig, horizon: f64) -> (Vec<f32>, Vec<usize>) {
    draw_rows(
        cfg,
        &TrainConfig::default(),
        hplsv::features::Layout::PeopleEgo,
        horizon,
    )
    .unwrap()
}

/// The student fits: the teacher is costly somewhere (or the fit says nothing), and training
/// halves the student's held-out error.
fn fits(d: &hplsv::learn::distill::Distilled) {
    assert!(d.before.cost_mae_where_costly > 0.0);
    assert!(
        d.after.cost_mae < 0.5 * d.before.cost_mae,
        "held-out mean |Δc| {} → {}",
        d.before.cost_mae,
        d.after.cost_mae
    );
}

#[test]
fn the_student_learns_the_teachers_costs_on_held_out_scenes() {
    let teacher = teacher();
    let mut epochs_heard = 0;
    let d = distill(
        &config(12, 3e-3),
        &teacher,
        &card("teacher", "teacher.onnx"),
        &TrainConfig::default(),
        &mut |_, _| epochs_heard += 1,
    )
    .unwrap();
    assert_eq!(epochs_heard, 12);
    assert!(
        d.rows_train > 0 && d.rows_held_out > 0,
        "{} / {}",
        d.rows_train,
        d.rows_held_out
    );
    fits(&d);
    // the student takes raw features (its training scale is folded in): on raw rows it agrees
    // with the teacher as well as on the held-out ones
    let (obs, _) = rows_of(
        &DistillConfig {
            seed: 99,
            rows: 2_000,
            ..config(1, 1e-3)
        },
        3.0,
    );
    let rows = obs.len() / LAYOUT.dim;
    let (s, t) = (d.student.forward(&obs, rows), teacher.forward(&obs, rows));
    let c = |q: f32| hplsv::social::tiles::cost_from_q(q, 1.0);
    let mae = s
        .iter()
        .zip(&t)
        .map(|(a, b)| (c(*a) - c(*b)).abs())
        .sum::<f32>()
        / s.len() as f32;
    assert!(
        (mae as f64) < 0.5 * d.before.cost_mae,
        "mean |Δc| on fresh rows {mae}, before training {}",
        d.before.cost_mae
    );
}

#[test]
fn a_cell_student_learns_every_headings_costs_from_a_state_teacher() {
    // one people-cell row per cell, 32 outputs: the teacher's 8 rows of the cell are its targets
    let cfg = |epochs, lr| DistillConfig {
        features: Some(Layout::PeopleCell),
        hidden: vec![64],
        rows: 24_000,
        ..config(epochs, lr)
    };
    let run = |c: &DistillConfig| {
        distill(
            c,
            &teacher(),
            &card("teacher", "teacher.onnx"),
            &TrainConfig::default(),
            &mut |_, _| {},
        )
        .unwrap()
    };
    let d = run(&cfg(20, 3e-3));
    assert_eq!(d.layout, Layout::PeopleCell);
    assert_eq!(d.student.output_dim(), 32);
    assert_eq!(d.student.input_dim(), LAYOUT_CELL.dim);
    // one row a cell: an eighth of the state rows drawn
    assert!(d.rows_train + d.rows_held_out <= 24_000 / 8 + 1);
    fits(&d);
    // its ablation: without learning it does not fit
    let idle = run(&cfg(1, 1e-7));
    assert!(idle.after.cost_mae > 0.5 * idle.before.cost_mae);
}

#[test]
fn without_training_the_student_does_not_fit() {
    // the ablation of the test above: the same run with (almost) no learning fails its bound
    let d = distill(
        &config(1, 1e-7),
        &teacher(),
        &card("teacher", "teacher.onnx"),
        &TrainConfig::default(),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(d.after.cost_mae > 0.5 * d.before.cost_mae);
}

#[test]
fn rows_are_drawn_where_the_planner_prices_and_nowhere_else() {
    let (obs, scene_of) = rows_of(&config(1, 1e-3), 2.0);
    assert_eq!(obs.len(), scene_of.len() * 8 * LAYOUT.dim);
    assert!(scene_of.len() * 8 >= 12_000);
    // several scenes, in order
    assert!(scene_of.windows(2).all(|w| w[0] <= w[1]));
    assert!(*scene_of.last().unwrap() > 10);
    // every row is a real row (features of people near it), not padding
    assert!(
        obs.chunks_exact(LAYOUT.dim)
            .all(|r| r.iter().any(|&v| v != 0.0))
    );
}

#[test]
fn the_students_onnx_export_gives_its_rust_values() {
    let rt = ort();
    let d = distill(
        &config(2, 3e-3),
        &teacher(),
        &card("teacher", "teacher.onnx"),
        &TrainConfig::default(),
        &mut |_, _| {},
    )
    .unwrap();
    let onnx = d.student.to_onnx("test");
    let mut c = card("student", "student.onnx");
    c.features.dim = LAYOUT.dim;
    let model = Model::from_bytes(c, &onnx, &rt).unwrap();
    let (obs, _) = rows_of(&config(1, 1e-3), 2.0);
    let rows = obs.len() / LAYOUT.dim;
    let (a, b) = (
        model.q_values(&obs, rows).unwrap(),
        d.student.forward(&obs, rows),
    );
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-4, "largest difference {worst}");
}

#[test]
fn bad_configs_are_refused_before_any_work() {
    let ok = config(1, 1e-3);
    assert!(ok.validate().is_ok());
    for (bad, field) in [
        (
            DistillConfig {
                teacher: "student".into(),
                ..ok.clone()
            },
            "id",
        ),
        (
            DistillConfig {
                hidden: vec![],
                ..ok.clone()
            },
            "hidden",
        ),
        (
            DistillConfig {
                features: Some(Layout::QueueZone),
                ..ok.clone()
            },
            "features",
        ),
        (
            DistillConfig {
                hidden: vec![0],
                ..ok.clone()
            },
            "hidden",
        ),
        (
            DistillConfig {
                rows: 10,
                ..ok.clone()
            },
            "rows",
        ),
        (
            DistillConfig {
                lr: f32::NAN,
                ..ok.clone()
            },
            "lr",
        ),
        (
            DistillConfig {
                id: "a/b".into(),
                ..ok.clone()
            },
            "id",
        ),
    ] {
        let e = bad.validate().expect_err(field);
        assert_eq!(e.field, field, "{e}");
    }
    let e = DistillConfig::from_toml("id = \"s\"\nteacher = \"t\"\nbogus = 1").unwrap_err();
    assert!(e.contains("bogus"), "{e}");
    let e = DistillConfig::from_toml("id = \"s\"\nteacher = \"t\"\nhidden = \"64\"").unwrap_err();
    assert!(e.contains("hidden"), "{e}");
}

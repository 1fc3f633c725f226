//! The shipped queue model: it loads under the contract, records how it was made, plans every
//! evaluation case the oracle can, and keeps to the bounds of 2 % cuts and 1.05× the oracle's
//! length on every set.

mod common;

use std::path::Path;
use std::sync::Arc;

use hplsv::learn::eval::{evaluate, sets};
use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanService, PlannerKind};

#[test]
fn shipped_model_loads_and_beats_plain_astar_on_a_seeded_subset() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let reg = ModelRegistry::open(&dir, common::ort());
    assert!(reg.refused().is_empty(), "{:?}", reg.refused());
    let m = reg
        .get("queue-v5")
        .expect("models/queue-v5.json is shipped");
    assert!(m.is_available());
    let t = &m.card.training;
    for k in [
        "seed",
        "steps",
        "wall_time_s",
        "env_steps_per_s",
        "learning_curve",
        "config",
    ] {
        assert!(t.get(k).is_some(), "the card's training record lacks {k}");
    }
    assert!(
        m.card.evaluation["rows"]
            .as_array()
            .is_some_and(|r| !r.is_empty())
    );

    let svc = PlanService::new(Arc::new(reg), Limits::default());
    let rows = evaluate(
        &svc,
        &sets(11, 10),
        &[PlannerKind::Astar, PlannerKind::Oracle, PlannerKind::Hplsv],
        Some("queue-v5"),
        &Default::default(),
    );
    let (mut cut_astar, mut cut_hplsv) = (0.0, 0.0);
    for r in &rows {
        if r.planner == "hplsv" {
            assert_eq!(
                r.missed_vs_oracle, 0,
                "hplsv missed a path the oracle found on {}",
                r.set
            );
            cut_hplsv += r.cut_pct;
        }
        if r.planner == "astar" {
            cut_astar += r.cut_pct;
        }
        if r.planner == "oracle" {
            assert_eq!(r.cut_pct, 0.0);
        }
    }
    assert!(
        cut_hplsv * 3.0 < cut_astar,
        "hplsv cut rate summed over sets {cut_hplsv} vs astar {cut_astar}"
    );
}

/// The bounds: on the evaluation's seeded sets (seed 7, 100 cases each, the table of
/// docs/results.md), the shipped model cuts the queue in at most 2 % of the found paths of every
/// set, walks at most 1.05× the oracle's length, and finds a path wherever the oracle does.
#[test]
fn shipped_model_meets_the_cut_rate_and_length_bounds_on_the_seeded_evaluation_sets() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let reg = ModelRegistry::open(&dir, common::ort());
    let svc = PlanService::new(Arc::new(reg), Limits::default());
    let rows = evaluate(
        &svc,
        &sets(7, 100),
        &[PlannerKind::Oracle, PlannerKind::Hplsv],
        Some("queue-v5"),
        &Default::default(),
    );
    let hplsv: Vec<_> = rows.iter().filter(|r| r.planner == "hplsv").collect();
    assert_eq!(hplsv.len(), 8, "one row per set");
    for r in hplsv {
        assert!(r.cases >= 100, "{}: {} cases", r.set, r.cases);
        assert!(
            r.cut_pct <= 2.0,
            "{}: hplsv cuts the queue on {:.1} % of its paths",
            r.set,
            r.cut_pct
        );
        assert!(
            r.length_vs_oracle <= 1.05,
            "{}: hplsv walks {:.3}× the oracle's length",
            r.set,
            r.length_vs_oracle
        );
        assert_eq!(r.missed_vs_oracle, 0, "{}: hplsv missed a path", r.set);
    }
}

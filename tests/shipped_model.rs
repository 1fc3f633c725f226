//! The shipped queue model: it loads under the contract, records how it was made, and plans
//! every evaluation case the oracle can, cutting the queue far less often than plain A*.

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
        .get("queue-v1")
        .expect("models/queue-v1.json is shipped");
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
        Some("queue-v1"),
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

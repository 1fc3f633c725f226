//! The shipped default model: it loads under the contract, records how it was made, reads only
//! the goal and the people, and keeps to its bounds on evaluation seeds that tuning never saw.

mod common;

use std::path::Path;
use std::sync::Arc;

use hplsv::features::Layout;
use hplsv::learn::eval::evaluate;
use hplsv::model::ModelRegistry;
use hplsv::planner::{Limits, PlanService, PlannerKind};
use hplsv::scenes::queue::{NO_QUEUE_SET, queue_sets};

/// The default model's id.
const SHIPPED: &str = "queue-v9";
/// The evaluation seed of this test. Features, training config and w were chosen on seed 7 only;
/// this seed was never looked at while choosing them (docs/results.md names the seeds).
const UNSEEN_SEED: u64 = 104;

fn registry() -> ModelRegistry {
    ModelRegistry::open(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models"),
        common::ort(),
    )
}

#[test]
fn the_default_model_is_the_shipped_one_and_reads_only_people_and_goal() {
    let reg = registry();
    assert!(reg.refused().is_empty(), "{:?}", reg.refused());
    let m = reg.default_model().expect("a model is shipped");
    assert_eq!(m.card.id, SHIPPED);
    assert!(m.is_available());
    assert_eq!(m.card.layout(), Layout::PeopleEgo);
    assert!(!m.card.layout().reads_zone());
    // the zone-reading ablation is not among the models the server loads
    assert!(reg.list().iter().all(|m| !m.card.layout().reads_zone()));
    assert!(reg.get("queue-v5-zone").is_none());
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
    assert_eq!(t["config"]["features"], "people-ego");
    assert!(
        m.card.evaluation["rows"]
            .as_array()
            .is_some_and(|r| !r.is_empty())
    );
}

/// Per set: the largest cut rate (%) and length ratio to the oracle this test holds hplsv's
/// defaults to. The targets are 2 % and 1.05. Where the defaults miss them, the bound is
/// the worst they measured on the seeds tuning never saw (201–203 at 100 cases per set, 104 at
/// 50; docs/results.md), lengths rounded up to the next 0.005 — a record of the miss, so that a
/// model that gets worse fails, not a new target. Re-recorded (issue 24) when hplsv began to
/// price every norm with every default model, everywhere: queue-v9 with groups-v1 and
/// walkers-v4 cut more queue sets, and walk longer, than queue-v8 alone did (1.9 % → 3.7 % of
/// paths over seeds 201–203); queue-v8's record was 11 sets, up to 13 % and 1.135. Re-recorded
/// again when the learned cost got its noise floor (`c_floor` 0.03) and its reach near people:
/// "any facing" went from 8 to 14 %, "loose spacing" from 8 to 11 %. And when the group and
/// walker defaults moved to `people-ego` v4 (groups-v3, walkers-v5): "continuous 0.1 m" 2 → 3 %,
/// "continuous 0.5–1 m" 9 → 11 %, "bystanders" 17 → 18 %, "any facing" 1.065 → 1.07. And
/// when hplsv's learned cost became a layer computed at 0.2 m and searched with its floor
/// (issue 36; 201–203 and 104 measured again, docs/results.md "The learned layer"): the
/// 0.05–0.1 m sets read a coarser cost than their cells and walk longer — "continuous 0.1 m"
/// 3 → 5 %, 1.065 → 1.12; "continuous 0.05 m" 3 → 8 %, 1.11 → 1.15; "corridor 0.1 m" 1.08 →
/// 1.125; "tight spacing 0.5 m" 1.095 → 1.12 (its cuts 9 → 4 %) — while "bystanders" 18 → 16 %,
/// 1.09 → 1.08, "corridor 0.1 m" 8 → 7 %, "walled room" 1.115 → 1.11, "loose spacing" 1.06 →
/// 1.055 and "origin far from 0" 1.07 → 1.06 tightened.
fn bounds(set: &str) -> (f64, f64) {
    const TARGET: (f64, f64) = (2.0, 1.05);
    let misses: [(&str, f64, f64); 14] = [
        ("continuous 0.2 m", 8.0, 1.055),
        ("rotated queues", 2.0, 1.055),
        ("walled room", 2.0, 1.11),
        ("continuous 0.1 m", 5.0, 1.12),
        ("continuous 0.5–1 m", 11.0, 1.05),
        ("bystanders", 16.0, 1.08),
        ("long queues", 20.0, 1.05),
        ("any facing", 14.0, 1.07),
        ("tight spacing 0.5 m", 4.0, 1.12),
        ("loose spacing", 11.0, 1.055),
        ("corridor 0.1 m", 7.0, 1.125),
        ("continuous 0.05 m", 8.0, 1.15),
        ("origin far from 0", 5.0, 1.06),
        ("nobody queueing", 2.0, 1.05),
    ];

    misses
        .iter()
        .find(|m| m.0 == set)
        .map_or(TARGET, |m| (m.1.max(TARGET.0), m.2.max(TARGET.1)))
}

/// Where nobody queues, hplsv's length over astar's. The target is 1.01; seed 202
/// measured 1.018 (seeds 201, 203 and 104: 1.010, 1.004, 1.000), so this records that miss.
const NO_QUEUE_VS_ASTAR: f64 = 1.02;

#[test]
fn the_shipped_model_keeps_its_bounds_on_a_seed_tuning_never_saw() {
    let svc = PlanService::new(Arc::new(registry()), Limits::default());
    let per_set = 50;
    let rows = evaluate(
        &svc,
        &queue_sets(UNSEEN_SEED, per_set),
        &[PlannerKind::Astar, PlannerKind::Oracle, PlannerKind::Hplsv],
        None,
        &Default::default(),
    );
    let hplsv: Vec<_> = rows.iter().filter(|r| r.planner == "hplsv").collect();
    assert_eq!(hplsv.len(), 17, "one row per set");
    let (mut cut_astar, mut cut_hplsv) = (0.0, 0.0);
    for r in &rows {
        match r.planner.as_str() {
            "astar" => cut_astar += r.cut_pct,
            "oracle" => assert_eq!(r.cut_pct, 0.0, "{}", r.set),
            _ => cut_hplsv += r.cut_pct,
        }
    }
    assert!(
        cut_hplsv * 10.0 < cut_astar,
        "hplsv's cut rates summed over the sets, {cut_hplsv}, against astar's {cut_astar}"
    );
    for r in hplsv {
        assert!(r.cases >= per_set, "{}: {} cases", r.set, r.cases);
        assert_eq!(r.missed_vs_oracle, 0, "{}: hplsv missed a path", r.set);
        let (cut, length) = bounds(&r.set);
        assert!(
            r.cut_pct <= cut,
            "{}: hplsv cuts the queue on {:.1} % of its paths (bound {cut} %)",
            r.set,
            r.cut_pct
        );
        assert!(
            r.length_vs_oracle <= length,
            "{}: hplsv walks {:.3}× the oracle's length (bound {length})",
            r.set,
            r.length_vs_oracle
        );
        if r.set == NO_QUEUE_SET {
            assert!(
                r.length_vs_astar <= NO_QUEUE_VS_ASTAR,
                "nobody queues, yet hplsv walks {:.3}× astar's length",
                r.length_vs_astar
            );
        }
    }
}

/// The group and walker defaults (groups-set-v1 on `people-set` rows, walkers-cell-v1 on its
/// cell rows, `people-cell`), with the queue's
/// beside them pricing every set, on seed 104, which no choice was made on (the recipes are
/// queue-v8's; walkers-v4's other-norm share was set before any figure, and the defaults were
/// chosen on seed 7). They miss the 2 % target on several sets (docs/results.md); this
/// records what they do hold, so that a worse model fails: every path the oracle finds, at most
/// half (groups) and a quarter (walkers) of plain A*'s violations summed over each scenario's
/// sets, and lengths within 1.10 of the oracle's on every set (the worst measured on seeds
/// 201–203 and 104 is 1.095; it was 1.06 while each model priced only the scenes where its
/// scenario's zone analysis found its people).
#[test]
fn the_group_and_walker_defaults_keep_their_bounds_on_an_unseen_seed() {
    let reg = registry();
    for (scenario, id, layout) in [
        ("groups", "groups-set-v1", Layout::PeopleSet),
        ("walkers", "walkers-cell-v1", Layout::PeopleCell),
    ] {
        assert_eq!(reg.default_for(scenario).as_deref(), Some(id));
        let m = reg.get(id).unwrap();
        assert_eq!(m.card.layout(), layout);
        assert!(!layout.reads_zone());
        assert_eq!(m.card.scenarios(), [scenario]);
    }
    let svc = PlanService::new(Arc::new(reg), Limits::default());
    // (scenario, the largest share of astar's summed violations hplsv may keep)
    for (scenario, share) in [("groups", 0.5), ("walkers", 0.25)] {
        // 30 cases per set: the sets' plans at 0.1 m are the slowest of the suite
        let sets = hplsv::learn::eval::sets_of(UNSEEN_SEED, 30, Some(scenario));
        assert_eq!(sets.len(), 6, "{scenario}");
        let rows = evaluate(
            &svc,
            &sets,
            &[PlannerKind::Astar, PlannerKind::Oracle, PlannerKind::Hplsv],
            None,
            &Default::default(),
        );
        let sum = |p: &str| {
            rows.iter()
                .filter(|r| r.planner == p)
                .map(|r| r.cut_pct)
                .sum::<f64>()
        };
        let (astar, hplsv) = (sum("astar"), sum("hplsv"));
        assert!(
            astar > 300.0,
            "{scenario}: the sets are hard for plain A*: {astar}"
        );
        assert!(
            hplsv <= share * astar,
            "{scenario}: hplsv's violations summed over the sets, {hplsv}, against astar's {astar}"
        );
        for r in rows.iter().filter(|r| r.planner == "hplsv") {
            assert!(r.cases >= 20, "{}: {} cases", r.set, r.cases);
            assert_eq!(r.missed_vs_oracle, 0, "{}", r.set);
            assert!(
                r.length_vs_oracle <= 1.10,
                "{}: {:.3}",
                r.set,
                r.length_vs_oracle
            );
        }
        // where one norm's zone hems in another's (a group or a walker beside a queue's end)
        // even the oracle sometimes has no clean way; alone, each zone can always be avoided
        for r in rows.iter().filter(|r| r.planner == "oracle") {
            let single = sets.iter().any(|s| s.name == r.set && s.layers.len() == 1);
            if single {
                assert_eq!(r.cut_pct, 0.0, "{}", r.set);
            }
        }
    }
}

/// A plan running alone computes its learned layers on every core, their bands shared out over
/// threads; computed on one thread they are the same tables: the same path, the same costs, the
/// same cost maps (a band written into another's place would move them), and the same rows — on
/// presets with a queue, a group and walkers, cold and then from the cache.
#[test]
fn layers_computed_on_every_core_are_the_layers_computed_on_one() {
    use hplsv::planner::PlanRequest;
    let reg = Arc::new(registry());
    let every = PlanService::new(reg.clone(), Limits::default());
    let one = PlanService::new(reg, Limits::default()).with_parallel_layers(false);
    let strip = |mut v: serde_json::Value| {
        for k in [
            "timing_ms",
            "cost_map_ms",
            "features_ms",
            "inference_ms",
            "search_ms",
        ] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    let mut compared = 0;
    for name in ["lobby", "demo", "crossing"] {
        let scene = hplsv::scenes::presets::scene(name).unwrap();
        let mut req = PlanRequest::from_scene(scene, PlannerKind::Hplsv);
        req.include_cost_map = true;
        for round in ["cold", "cached"] {
            let a = serde_json::to_value(every.plan(&req).unwrap()).unwrap();
            let b = serde_json::to_value(one.plan(&req).unwrap()).unwrap();
            assert_eq!(a["found"], true, "{name}");
            assert!(
                a["models"].as_array().unwrap().len() > 1,
                "{name}: more than one layer to compute"
            );
            if round == "cold" {
                assert!(a["rows_evaluated"].as_u64().unwrap() > 0, "{name}");
            }
            assert_eq!(strip(a), strip(b), "{name}, {round}");
            compared += 1;
        }
    }
    assert_eq!(compared, 6);
}

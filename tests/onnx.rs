//! The ONNX path: networks written by our own exporter give, through ort, the values the Rust
//! forward pass computes; cards and tensors that break the contract are refused.

mod common;

use std::sync::Arc;

use common::{card, demo_scene, ort, temp_dir, test_widths, write_test_model};
use hplsv::features::{LAYOUT, Layout, Version};
use hplsv::grid::{Geometry, Vec2};
use hplsv::model::{Model, ModelError, ModelRegistry, QsModel};
use hplsv::nn::Mlp;
use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
use hplsv::scenario::queue::Queue;
use hplsv::scenario::queue::QueueParams as ScenarioParams;
use hplsv::social::hplsv::Hplsv;
use hplsv::social::tiles::{Reach, cost_from_q};
use hplsv::social::{BuildInput, CostProvider};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// A test card of the `people-set` layout.
fn set_card() -> hplsv::model::ModelCard {
    let spec = Layout::PeopleSet.spec();
    let mut c = card("s", "s.onnx");
    c.features.layout = spec.name.into();
    c.features.version = spec.version;
    c.features.dim = spec.dim;
    c.features.slots = spec.slots;
    c
}

/// The largest elementwise difference of two equally long lists.
fn largest_difference(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max)
}

#[test]
fn ort_matches_the_rust_forward_pass() {
    let rt = ort();
    let mlp = Mlp::seeded(&test_widths(), 42);
    let model = Model::from_bytes(card("t", "t.onnx"), &mlp.to_onnx("test"), &rt).unwrap();
    let mut rng = StdRng::seed_from_u64(1);
    // more rows than one ONNX batch, so chunking is exercised
    let rows = 20_000;
    let obs: Vec<f32> = (0..rows * LAYOUT.dim)
        .map(|_| rng.random_range(-5.0..5.0))
        .collect();
    let ort_q = model.q_values(&obs, rows).unwrap();
    let rust_q = mlp.forward(&obs, rows);
    assert_eq!(ort_q.len(), rows * 4);
    let worst = largest_difference(&ort_q, &rust_q);
    assert!(worst < 1e-5, "largest difference {worst}");
    // and the values are not trivially zero
    assert!(rust_q.iter().any(|v| v.abs() > 0.1));
}

#[test]
fn known_weights_give_known_values() {
    let rt = ort();
    // one hidden unit: h = relu(x0 − x1), q = [h, −h, 2h + 1, 0]
    let mut mlp = Mlp::seeded(&[LAYOUT.dim, 1, 4], 0);
    mlp.layers[0].w.fill(0.0);
    mlp.layers[0].w[(0, 0)] = 1.0;
    mlp.layers[0].w[(0, 1)] = -1.0;
    mlp.layers[0].b.fill(0.0);
    mlp.layers[1].w.copy_from_slice(&[1.0, -1.0, 2.0, 0.0]);
    mlp.layers[1].b.copy_from_slice(&[0.0, 0.0, 1.0, 0.0]);
    let model = Model::from_bytes(card("k", "k.onnx"), &mlp.to_onnx("test"), &rt).unwrap();
    let mut obs = vec![0.0f32; 2 * LAYOUT.dim];
    obs[0] = 3.0;
    obs[1] = 1.0; // h = 2
    obs[LAYOUT.dim] = 1.0;
    obs[LAYOUT.dim + 1] = 4.0; // h = 0
    let q = model.q_values(&obs, 2).unwrap();
    assert_eq!(q, vec![2.0, -2.0, 5.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    assert_eq!(cost_from_q(-0.25, 1.0), 0.25);
    assert_eq!(cost_from_q(-3.0, 1.0), 1.0);
    assert_eq!(cost_from_q(0.5, 1.0), 0.0);
    assert_eq!(cost_from_q(-1.0, 2.0), 0.5);
}

#[test]
fn contract_breaches_are_refused() {
    let rt = ort();
    // a card that disagrees with this build's feature layout
    let mut c = card("bad", "bad.onnx");
    c.features.dim = LAYOUT.dim - 1;
    let mlp = Mlp::seeded(&test_widths(), 1);
    match Model::from_bytes(c, &mlp.to_onnx("t"), &rt) {
        Err(ModelError::Card { message, .. }) => {
            assert!(message.contains("feature layout"), "{message}")
        }
        other => panic!("expected a card error, got {other:?}"),
    }
    let mut c2 = card("bad2", "bad2.onnx");
    c2.actions.swap(0, 1);
    assert!(c2.validate("bad2.json").is_err());

    // a network with 3 outputs instead of 4
    let three = Mlp::seeded(&[LAYOUT.dim, 8, 3], 1);
    match Model::from_bytes(card("three", "x.onnx"), &three.to_onnx("t"), &rt) {
        Err(ModelError::Contract { message, .. }) => {
            assert!(message.contains("output"), "{message}")
        }
        other => panic!("expected a contract error, got {other:?}"),
    }
    // a network that takes 10 inputs
    let narrow = Mlp::seeded(&[10, 8, 4], 1);
    match Model::from_bytes(card("narrow", "x.onnx"), &narrow.to_onnx("t"), &rt) {
        Err(ModelError::Contract { message, .. }) => {
            assert!(message.contains("input"), "{message}")
        }
        other => panic!("expected a contract error, got {other:?}"),
    }
    // not ONNX at all
    assert!(Model::from_bytes(card("junk", "x.onnx"), b"not a model", &rt).is_err());
}

#[test]
fn registry_loads_good_cards_and_lists_refused_ones() {
    let rt = ort();
    let dir = temp_dir("registry");
    write_test_model(&dir, "good", 5);
    let mut bad = card("bad", "good.onnx");
    bad.features.version = 99;
    std::fs::write(dir.join("bad.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    std::fs::write(dir.join("broken.json"), b"{ not json").unwrap();
    std::fs::write(
        dir.join("orphan.json"),
        serde_json::to_vec(&card("orphan", "missing.onnx")).unwrap(),
    )
    .unwrap();
    let reg = ModelRegistry::open(&dir, rt);
    let ids: Vec<String> = reg.list().iter().map(|m| m.card.id.clone()).collect();
    assert_eq!(ids, vec!["good"]);
    assert!(reg.get("good").unwrap().is_available());
    let refused: Vec<String> = reg.refused().iter().map(|r| r.file.clone()).collect();
    assert_eq!(refused, vec!["bad.json", "broken.json", "orphan.json"]);
    assert!(reg.refused()[0].error.contains("feature layout"));
}

/// Calls `f` with the build input of the paper's demo (30×30 at 1 m, goal in cell (15, 15)).
fn with_demo_input<R>(f: impl FnOnce(&BuildInput<'_>) -> R) -> R {
    let scene = demo_scene((2.5, 2.5));
    let geo = Geometry {
        width: 30,
        height: 30,
        resolution: 1.0,
        origin: Vec2::zeros(),
    };
    let goal = Vec2::new(15.5, 15.5);
    let q = Queue::new(goal, &scene.people, 1.0, &ScenarioParams::default());
    f(&BuildInput {
        geometry: &geo,
        goal,
        goal_cell: (15, 15),
        people: &scene.people,
        social: &q,
        limits: Default::default(),
    })
}

/// The demo scene's hplsv table priced by `net` through ONNX Runtime (its card `c`) and by the
/// Rust pass, in `layout`: the same region, not empty, no value apart by more than `tol`.
fn table_through_ort_is_the_rust_one(
    net: Mlp,
    c: hplsv::model::ModelCard,
    layout: Layout,
    tol: f32,
) {
    let rt = ort();
    let model = Arc::new(Model::from_bytes(c, &net.to_onnx("t"), &rt).unwrap());
    let provider = |m: Arc<dyn QsModel>| Hplsv {
        model: m,
        model_key: "m".into(),
        k_s: 1.0,
        c_floor: 0.0,
        horizon_m: 3.0,
        feature_dim: layout.spec().dim,
        layout,
    };
    let (via_ort, via_rust) = with_demo_input(|input| {
        (
            provider(model).build(input).unwrap(),
            provider(Arc::new(net)).build(input).unwrap(),
        )
    });
    assert_eq!(via_ort.region, via_rust.region);
    assert!(via_ort.region.cells() > 0);
    assert!(via_rust.costs.iter().any(|c| *c > 0.0));
    let worst = largest_difference(&via_ort.costs, &via_rust.costs);
    assert!(worst < tol, "largest difference {worst}");
}

#[test]
fn hplsv_cost_table_through_ort_equals_the_rust_computation() {
    let mlp = Mlp::seeded(&test_widths(), 9);
    table_through_ort_is_the_rust_one(mlp, card("m", "m.onnx"), Layout::PeopleEgo, 1e-5);
}

/// The same for a set network on `people-set` rows.
#[test]
fn a_set_networks_cost_table_through_ort_equals_the_rust_computation() {
    let layout = Layout::PeopleSet;
    let net = Mlp::seeded_set(layout.set_shape(2).unwrap(), &[16, 16], &[32], 4, 5);
    table_through_ort_is_the_rust_one(net, set_card(), layout, 1e-4);
}

#[test]
fn hplsv_plans_through_the_service_and_caches_the_cost_map() {
    let rt = ort();
    let dir = temp_dir("svc");
    write_test_model(&dir, "seeded", 11);
    let svc = PlanService::new(Arc::new(ModelRegistry::open(&dir, rt)), Limits::default());
    let mut req = PlanRequest::from_scene(demo_scene((2.5, 2.5)), PlannerKind::Hplsv);
    req.include_cost_map = true;
    let a = svc.plan(&req).unwrap();
    assert!(a.found);
    assert_eq!(a.model.as_deref(), Some("seeded"));
    assert!(!a.cost_map_cached);
    assert_eq!(a.params.w, 10.0);
    // the layer's floor guides the search, not the card's h_s threshold; the map's 1 m cells
    // are coarser than the default social resolution, so the layer is read at them
    assert_eq!(a.params.k_thresh, None);
    assert_eq!(a.params.social_resolution, Some(1.0));
    let cm = a.cost_map.as_ref().unwrap();
    assert_eq!(cm.data.len(), 900);
    assert!(cm.data.iter().all(|v| (0.0..=1.0).contains(v)));
    // a replan from a new start reuses the cost map
    req.scene.start.x = 27.5;
    let b = svc.plan(&req).unwrap();
    assert!(b.cost_map_cached);
    assert_eq!(a.cost_map, b.cost_map);
    // an unknown model is named
    req.model = Some("nope".into());
    assert!(matches!(
        svc.plan(&req),
        Err(hplsv::planner::PlanError::UnknownModel(_))
    ));
}

/// A model that says every action leads into the zone: Q_s = −k_s everywhere.
struct AlwaysCuts;

impl QsModel for AlwaysCuts {
    fn q_values(&self, _obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        Ok(vec![-1.0; rows * 4])
    }
}

#[test]
fn transitions_into_the_goal_cell_cost_nothing_whatever_the_model_says() {
    use hplsv::lattice::{Action, HEADINGS, State, apply};
    let map = with_demo_input(|input| {
        Hplsv {
            model: Arc::new(AlwaysCuts),
            model_key: "cuts".into(),
            k_s: 1.0,
            c_floor: 0.0,
            horizon_m: 3.0,
            feature_dim: LAYOUT.dim,
            layout: Layout::PeopleEgo,
        }
        .build(input)
        .unwrap()
    });
    // c_s is the model's only within its reach of the people (and the goal beside them)
    let scene = demo_scene((2.5, 2.5));
    let reach = Reach::of(
        Version::V1,
        Vec2::new(scene.goal.x, scene.goal.y),
        &scene.people,
        3.0,
    )
    .unwrap();
    let geo = Geometry {
        width: 30,
        height: 30,
        resolution: 1.0,
        origin: Vec2::new(0.0, 0.0),
    };
    let (mut into_goal, mut elsewhere, mut beyond) = (0, 0, 0);
    for (i, j) in map.region.iter() {
        let near = reach.near(geo.center(i, j));
        for h in 0..HEADINGS {
            for a in Action::ALL {
                let Some(n) = apply(State { i, j, h }, a, 30, 30) else {
                    continue;
                };
                let c = map.at(i, j, h, a.index());
                if !near {
                    assert_eq!(c, 0.0, "{a:?} from ({i},{j},{h}), beyond the reach");
                    beyond += 1;
                } else if (n.i, n.j) == (15, 15) {
                    assert_eq!(c, 0.0, "{a:?} from ({i},{j},{h})");
                    into_goal += 1;
                } else {
                    assert_eq!(c, 1.0, "{a:?} from ({i},{j},{h})");
                    elsewhere += 1;
                }
            }
        }
    }
    // 8 neighbours' forward/backward moves that land on the goal, and the goal's own turns
    assert_eq!(into_goal, 8 * 2 + HEADINGS * 2);
    assert!(elsewhere > 1000);
    assert!(beyond > 0, "the region holds cells beyond the reach");
}

#[test]
fn plans_inferring_at_once_and_solo_inference_agree_with_the_network() {
    let rt = ort();
    let mlp = Mlp::seeded(&test_widths(), 21);
    let model =
        Arc::new(Model::from_bytes(card("pool", "pool.onnx"), &mlp.to_onnx("t"), &rt).unwrap());
    assert_eq!(model.sessions_opened(), 1);
    let rows = 4096;
    let mut rng = StdRng::seed_from_u64(5);
    let obs: Vec<f32> = (0..rows * LAYOUT.dim)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let want = mlp.forward(&obs, rows);
    // two callers at once get the same values (whether they overlap or not: that a caller who
    // finds every session busy opens its own is `model::sessions`' unit test, which holds one)
    let together = std::sync::Barrier::new(2);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                together.wait();
                for _ in 0..20 {
                    let got = model.q_values(&obs, rows).unwrap();
                    assert_eq!(got.len(), want.len());
                    assert!(got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-4));
                }
            });
        }
    });
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!((1..=cores.min(2)).contains(&model.sessions_opened()));
    // the solo session (a thread per core) gives the same values
    let solo = model.q_values_solo(&obs, rows).unwrap();
    assert_eq!(solo.len(), want.len());
    assert!(solo.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-4));
}

/// A set network (a shared per-person encoder, max-pooled, then the trunk) exported by our own
/// writer gives through ONNX Runtime what the Rust pass computes, on `people-set` rows of
/// scenes with 0 to 24 people (so some rows have every block filled and some none), alone and
/// as a two-member ensemble's minimum.
#[test]
fn a_set_network_through_ort_matches_the_rust_forward_pass() {
    use hplsv::features::{LAYOUT_SET, PeopleEgo};
    use hplsv::scene::Person;
    let rt = ort();
    let layout = Layout::PeopleSet;
    let spec = layout.spec();
    assert_eq!(spec.dim, LAYOUT_SET.dim);
    let shape = layout.set_shape(2).unwrap();
    let nets = [
        Mlp::seeded_set(shape, &[32, 16], &[32], 4, 7),
        Mlp::seeded_set(shape, &[32, 16], &[32], 4, 8),
    ];
    let c = set_card();
    let mut rng = StdRng::seed_from_u64(3);
    let mut obs = Vec::new();
    let mut rows = 0;
    for n in 0..=24 {
        let people: Vec<Person> = (0..n)
            .map(|_| {
                let mut p = Person::at(
                    rng.random_range(-4.0..4.0),
                    rng.random_range(-4.0..4.0),
                    rng.random_range(-3.0..3.0),
                );
                if rng.random_bool(0.5) {
                    (p.vx, p.vy) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                }
                p
            })
            .collect();
        let seen = PeopleEgo::new(Vec2::new(0.5, -0.3), &people);
        for _ in 0..40 {
            let mut row = vec![0.0f32; spec.dim];
            let pos = Vec2::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            seen.write_set(
                pos,
                rng.random_range(0..8) as f64 * std::f64::consts::FRAC_PI_4,
                0.1,
                &mut row,
            );
            obs.extend(row);
            rows += 1;
        }
    }
    let one = Model::from_bytes(c.clone(), &nets[0].to_onnx("test"), &rt).unwrap();
    let both = Model::from_bytes(c, &hplsv::nn::min_ensemble_onnx(&nets, "test"), &rt).unwrap();
    for (model, want) in [
        (&one, nets[0].forward(&obs, rows)),
        (&both, hplsv::nn::min_forward(&nets, &obs, rows)),
    ] {
        let got = model.q_values(&obs, rows).unwrap();
        assert_eq!(got.len(), rows * 4);
        let worst = largest_difference(&got, &want);
        assert!(worst < 1e-4, "largest difference {worst}");
    }
    // the values vary with the people: the encoder is read, not a constant
    let q = nets[0].forward(&obs, rows);
    let (lo, hi) = q
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi - lo > 0.1, "outputs span {lo}..{hi}");
    // a batch in which nobody is present anywhere (the first 40 rows: no people) encodes no
    // block at all, and still gives the trunk's values on the head and a pooled 0
    let empty = &obs[..40 * spec.dim];
    for (model, want) in [
        (&one, nets[0].forward(empty, 40)),
        (&both, hplsv::nn::min_forward(&nets, empty, 40)),
    ] {
        let worst = largest_difference(&model.q_values(empty, 40).unwrap(), &want);
        assert!(worst < 1e-4, "nobody present: largest difference {worst}");
    }
}

#[test]
fn networks_read_back_from_their_onnx_are_the_networks_written() {
    let layout = Layout::PeopleSet;
    let shape = layout.set_shape(2).unwrap();
    let sets = [
        Mlp::seeded_set(shape, &[32, 16], &[32], 4, 7),
        Mlp::seeded_set(shape, &[32, 16], &[32], 4, 8),
    ];
    let plain = [Mlp::seeded(&[6, 8, 4], 1), Mlp::seeded(&[6, 8, 4], 2)];
    for (nets, set) in [(&sets[..], Some(shape)), (&plain[..], None)] {
        for members in [&nets[..1], nets] {
            let bytes = hplsv::nn::min_ensemble_onnx(members, "test");
            let (back, producer) = hplsv::nn::members_from_onnx(&bytes, set).unwrap();
            assert_eq!(producer, "test");
            assert_eq!(back.len(), members.len());
            for (a, b) in back.iter().zip(members) {
                assert_eq!(a.set, b.set);
                assert_eq!(a.layers.len(), b.layers.len());
                for (la, lb) in a.layers.iter().zip(&b.layers) {
                    assert_eq!(la.w, lb.w);
                    assert_eq!(la.b, lb.b);
                }
            }
            // and written again, the same file
            assert_eq!(hplsv::nn::min_ensemble_onnx(&back, "test"), bytes);
        }
    }
    // a set network read as a plain one (or the other way round) is refused, not misread
    let bytes = hplsv::nn::min_ensemble_onnx(&sets, "test");
    assert!(hplsv::nn::members_from_onnx(&bytes, None).is_err());
    let wrong = layout.set_shape(3).unwrap();
    assert!(hplsv::nn::members_from_onnx(&bytes, Some(wrong)).is_err());
    let bytes = hplsv::nn::min_ensemble_onnx(&plain, "test");
    assert!(hplsv::nn::members_from_onnx(&bytes, Some(shape)).is_err());
    assert!(hplsv::nn::members_from_onnx(b"not onnx", None).is_err());
}

//! Scenarios as plugins: the registry, each scenario's zone (table-driven and property tests),
//! the layers combined, per-scenario violations in a plan, and every scenario's generator,
//! evaluation sets and presets.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use hplsv::grid::{Geometry, Vec2};
use hplsv::scenario::groups::{GroupParams, Groups};
use hplsv::scenario::{self, LayerParams, Layers, SceneInput, Zone};
use hplsv::scene::Person;
use proptest::prelude::*;

fn geo() -> Geometry {
    Geometry {
        width: 200,
        height: 200,
        resolution: 0.1,
        origin: Vec2::new(-10.0, -10.0),
    }
}

/// People facing the point `c` from the given angles, at radius `r`.
fn around(c: Vec2, r: f64, angles: &[f64]) -> Vec<Person> {
    angles
        .iter()
        .map(|&a| {
            let p = c + Vec2::new(a.cos(), a.sin()) * r;
            Person::at(p.x, p.y, a + PI)
        })
        .collect()
}

#[test]
fn every_registered_scenario_is_found_by_name_and_reads_an_empty_scene_as_empty() {
    let names = scenario::names();
    assert!(names.len() >= 2, "{names:?}");
    let g = geo();
    for name in &names {
        let s = scenario::by_name(name).unwrap();
        assert_eq!(s.name(), *name);
        assert!(!s.description().is_empty());
        let input = SceneInput {
            goal: Vec2::zeros(),
            people: &[],
            geometry: &g,
            ahead_s: 0.0,
        };
        let l = s.analyse(&input, None).unwrap();
        assert_eq!(l.scenario(), *name);
        assert!(l.bounds().is_none(), "{name}: nobody there, no zone");
        assert!(l.members().is_empty());
        // unknown knobs of a scenario are a 422 naming the knob
        let e = s
            .analyse(&input, Some(&serde_json::json!({"no_such_knob": 1})))
            .err()
            .unwrap();
        assert_eq!(e.field, format!("params.{name}.no_such_knob"), "{e}");
        let data = hplsv::scenes::by_name(name).expect("every rule has its scene data");
        assert!(!data.presets().is_empty(), "{name} has example scenes");
    }
    assert!(scenario::by_name("crowds").is_none());
}

#[test]
fn formations_are_groups_and_their_o_space_is_the_zone() {
    let c = Vec2::new(1.0, 2.0);
    // (what, people, members expected)
    let side_by_side = {
        // two people facing +y side by side, 0.8 m apart: the o-space is in front of them
        vec![
            Person::at(0.6, 1.25, FRAC_PI_2),
            Person::at(1.4, 1.25, FRAC_PI_2),
        ]
    };
    let cases: Vec<(&str, Vec<Person>, usize)> = vec![
        ("vis-à-vis", around(c, 0.75, &[0.3, 0.3 + PI]), 2),
        ("L-shape", around(c, 0.75, &[0.3, 0.3 + FRAC_PI_2]), 2),
        ("circle of 3", around(c, 0.8, &[0.0, 2.1, 4.2]), 3),
        (
            "circle of 5",
            around(c, 0.95, &[0.0, 1.25, 2.5, 3.75, 5.0]),
            5,
        ),
        ("side by side", side_by_side, 2),
    ];
    assert!(!cases.is_empty());
    for (what, people, n) in cases {
        let g = Groups::new(&people, &GroupParams::default());
        assert_eq!(g.groups.len(), 1, "{what}: one group");
        assert_eq!(g.members().len(), n, "{what}");
        let centre = g.groups[0].centre;
        assert!(
            g.violates(centre),
            "{what}: the o-space centre is in the zone"
        );
        // somebody's back is not: 1 m behind each member
        for p in &people {
            let behind = p.position() - Vec2::new(p.yaw.cos(), p.yaw.sin()) * 1.0;
            assert!(!g.violates(behind), "{what}: behind {p:?}");
        }
        let (lo, hi) = g.bounds().unwrap();
        assert!(lo.x <= centre.x && centre.x <= hi.x && lo.y <= centre.y && centre.y <= hi.y);
    }
}

#[test]
fn people_who_do_not_face_a_shared_space_are_no_group() {
    let cases: Vec<(&str, Vec<Person>)> = vec![
        // back to back
        (
            "back to back",
            vec![Person::at(0.0, 0.0, PI), Person::at(0.8, 0.0, 0.0)],
        ),
        // a queue: one behind the other, facing the head
        (
            "a queue facing its head",
            vec![
                Person::at(0.0, 0.9, -FRAC_PI_2),
                Person::at(0.0, 1.8, -FRAC_PI_2),
                Person::at(0.0, 2.7, -FRAC_PI_2),
            ],
        ),
        // far apart, facing each other across a hall
        (
            "across a hall",
            vec![Person::at(0.0, 0.0, 0.0), Person::at(6.0, 0.0, PI)],
        ),
        // facing each other, but walking (a walker is not in a group)
        ("walking", {
            let mut a = Person::at(0.0, 0.0, 0.0);
            a.vx = 1.0;
            vec![a, Person::at(1.5, 0.0, PI)]
        }),
        ("alone", vec![Person::at(0.0, 0.0, 0.0)]),
    ];
    for (what, people) in cases {
        let g = Groups::new(&people, &GroupParams::default());
        assert!(g.groups.is_empty(), "{what}: {:?}", g.groups);
        assert!(g.bounds().is_none(), "{what}");
    }
}

#[test]
fn the_pair_distance_decides_whether_the_space_between_two_members_is_theirs() {
    // two people vis-à-vis 1.6 m apart: the point between them at the side of the o-space
    let people = around(Vec2::zeros(), 0.8, &[0.0, PI]);
    // outside the o-space disc (radius 0.7), 0.1 m from the line between them
    let near_line = Vec2::new(0.75, 0.1);
    let with = Groups::new(&people, &GroupParams::default());
    assert!(with.violates(near_line));
    let without = Groups::new(
        &people,
        &GroupParams {
            pair_distance: Some(1.0),
            ..Default::default()
        },
    );
    assert!(
        !without.violates(near_line),
        "1.6 m apart, over a 1 m pair distance"
    );
    // the o-space itself is still theirs
    assert!(without.violates(Vec2::zeros()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Reading a group does not depend on where it stands or which way it is turned: the zone
    /// of a rotated and shifted circle is the rotated and shifted zone.
    #[test]
    fn groups_move_with_the_scene(
        n in 2usize..=5, r in 0.6..0.95f64, th in -PI..PI, dx in -5.0..5.0f64, dy in -5.0..5.0f64,
        qx in -2.0..2.0f64, qy in -2.0..2.0f64,
    ) {
        let angles: Vec<f64> = (0..n).map(|k| k as f64 * 2.0 * PI / n as f64 + 0.1).collect();
        let people = around(Vec2::zeros(), r, &angles);
        let (s, c) = th.sin_cos();
        let rot = |v: Vec2| Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y) + Vec2::new(dx, dy);
        let moved: Vec<Person> = people
            .iter()
            .map(|p| {
                let q = rot(p.position());
                Person::at(q.x, q.y, p.yaw + th)
            })
            .collect();
        let a = Groups::new(&people, &GroupParams::default());
        let b = Groups::new(&moved, &GroupParams::default());
        prop_assert_eq!(a.groups.len(), 1);
        prop_assert_eq!(b.groups.len(), 1);
        let q = Vec2::new(qx, qy);
        // away from the zone's edge by more than rounding
        let edge = (q.norm() - a.groups[0].radius).abs();
        prop_assume!(edge > 1e-6);
        prop_assert_eq!(a.violates(q), b.violates(rot(q)));
    }
}

#[test]
fn layers_combine_the_zones_and_refuse_unknown_scenarios() {
    let g = geo();
    // a queue of two at the goal and a talking pair 5 m away
    let mut people = vec![
        Person::at(0.0, 0.9, -FRAC_PI_2),
        Person::at(0.0, 1.8, -FRAC_PI_2),
    ];
    people.extend(around(Vec2::new(5.0, 0.0), 0.75, &[0.0, PI]));
    let input = SceneInput {
        goal: Vec2::zeros(),
        people: &people,
        geometry: &g,
        ahead_s: 0.0,
    };
    let all = Layers::defaults(&input);
    let names: Vec<&str> = all.layers.iter().map(|l| l.scenario()).collect();
    assert_eq!(names, scenario::names());
    let queue = all.layer("queue").unwrap();
    let groups = all.layer("groups").unwrap();
    assert_eq!(queue.members(), vec![0, 1]);
    assert_eq!(groups.members(), vec![2, 3]);
    let in_queue = Vec2::new(0.0, 1.4);
    let in_group = Vec2::new(5.0, 0.0);
    assert!(all.violates(in_queue) && all.violates(in_group));
    assert!(queue.violates(in_queue) && !queue.violates(in_group));
    assert!(groups.violates(in_group) && !groups.violates(in_queue));
    let (lo, hi) = all.bounds().unwrap();
    assert!(lo.x < 0.0 && hi.x > 5.0);
    // only the named layers
    let only = Layers::analyse(&input, Some(&["groups".to_string()]), &LayerParams::new()).unwrap();
    assert!(!only.violates(in_queue) && only.violates(in_group));
    // a typo in a layer name or a scenario's knobs is an error naming it
    let e = Layers::analyse(&input, Some(&["qeue".to_string()]), &LayerParams::new())
        .err()
        .unwrap();
    assert_eq!(e.field, "params.layers[0]");
    let mut p = LayerParams::new();
    p.insert("qeue".into(), serde_json::json!({}));
    assert_eq!(
        Layers::analyse(&input, None, &p).err().unwrap().field,
        "params.qeue"
    );
}

#[test]
fn every_scenario_generates_scenes_with_its_norm_and_evaluation_sets_with_cases() {
    use rand::SeedableRng;
    let cfg = hplsv::scenes::SceneConfig::default();
    assert_eq!(hplsv::scenes::all().len(), scenario::all().len());
    for d in hplsv::scenes::all() {
        let s = d.rule();
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let mut with_zone = 0;
        let n = 30;
        for _ in 0..n {
            let scene = d.random_scene(&mut rng, &cfg);
            let Ok(env) = hplsv::learn::env::EnvScene::with_layers(scene, &[s.name()]) else {
                continue;
            };
            with_zone += usize::from(env.zone.iter().any(|&z| z));
        }
        assert!(
            with_zone * 10 >= n * 7,
            "{}: only {with_zone} of {n} training scenes have its zone",
            s.name()
        );
        let sets = d.eval_sets(7, 10);
        assert!(!sets.is_empty(), "{}", s.name());
        for set in &sets {
            assert!(set.scenes.len() >= 5, "{}: {}", s.name(), set.name);
            assert!(set.layers.contains(&s.name()), "{}", set.name);
        }
    }
}

/// The held-out cluttered sets: every norm with a queue or groups has them, each set has
/// cases, and every case has at least three people standing within 3 m of the norm's people who
/// are not of them by the norm's own rule. Clutter added to a training scene leaves the norm's
/// reading of its people as it was (the standers are nobody's members), and at `prob` 0 it
/// draws nothing.
#[test]
fn cluttered_scenes_have_standers_who_are_not_of_the_norm() {
    use hplsv::scenes::clutter::{Clutter, non_members_near};
    use rand::SeedableRng;
    let sets = hplsv::scenes::cluttered_sets_of(5, 5, None);
    let names: Vec<&str> = sets.iter().flat_map(|s| s.layers.iter().copied()).collect();
    assert!(
        names.contains(&"queue") && names.contains(&"groups"),
        "{names:?}"
    );
    let mut cases = 0;
    for set in &sets {
        assert!(
            set.scenes.len() >= 5,
            "{}: {} cases",
            set.name,
            set.scenes.len()
        );
        for sc in &set.scenes {
            cases += 1;
            let n = non_members_near(sc, &set.layers, 3.0);
            assert!(n >= 3, "{}: {n} people standing about", set.name);
        }
    }
    assert!(cases >= 5 * sets.len());

    // training clutter: the queue's members are the same people before and after
    let cfg = hplsv::scenes::SceneConfig::plain();
    let on = Clutter {
        prob: 1.0,
        standers: [4, 4],
        ..Clutter::default()
    };
    let members = |sc: &hplsv::scene::Scene| {
        let env = hplsv::learn::env::EnvScene::with_layers(sc.clone(), &["queue"]).unwrap();
        let mut m: Vec<(u64, u64)> = env
            .layers
            .members()
            .into_iter()
            .map(|k| (sc.people[k].x.to_bits(), sc.people[k].y.to_bits()))
            .collect();
        m.sort_unstable();
        m
    };
    let mut added = 0;
    for seed in 0..10 {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let d = hplsv::scenes::by_name("queue").unwrap();
        let scene = d.random_scene(&mut rng, &cfg);
        let before = members(&scene);
        let cluttered = on.apply(&mut rng, scene.clone(), &["queue"]);
        added += cluttered.people.len() - scene.people.len();
        assert_eq!(
            members(&cluttered),
            before,
            "seed {seed}: a stander joined the queue"
        );
        // off: nothing drawn, the stream unchanged
        let mut a = rand::rngs::StdRng::seed_from_u64(seed);
        let mut b = a.clone();
        let same = Clutter::default().apply(&mut a, scene.clone(), &["queue"]);
        assert_eq!(same.people.len(), scene.people.len());
        assert_eq!(
            rand::Rng::random::<u64>(&mut a),
            rand::Rng::random::<u64>(&mut b)
        );
    }
    assert!(added >= 20, "only {added} standers added over 10 scenes");
}

#[tokio::test]
async fn a_plan_reports_violations_per_scenario() {
    let app = common::local_app(common::state_with(
        hplsv::model::ModelRegistry::empty(common::ort()),
        hplsv::planner::Limits::default(),
        hplsv::http::HttpConfig::default(),
    ));
    let send = |method: &'static str, uri: &'static str, body: Option<serde_json::Value>| {
        let app = app.clone();
        async move {
            let (s, _, b) = common::send(&app, method, uri, body.as_ref(), None).await;
            (
                s.as_u16(),
                serde_json::from_slice::<serde_json::Value>(&b).unwrap(),
            )
        }
    };
    let (s, mut scene) = send("GET", "/v1/scenes/lobby", None).await;
    // the lobby at the paper's scale: a point robot, so that A* can walk between the pair
    scene["params"] = common::point_robot();
    assert_eq!(s, 200);
    let mut astar = scene.clone();
    astar["planner"] = serde_json::json!("astar");
    let (s, a) = send("POST", "/v1/plan", Some(astar)).await;
    assert_eq!(s, 200, "{a}");
    let layers = a["layers"].as_array().unwrap();
    assert_eq!(layers.len(), scenario::names().len());
    let per: u64 = layers
        .iter()
        .map(|l| l["violations"].as_u64().unwrap())
        .sum();
    assert!(per > 0, "plain A* walks through the lobby's pair: {a}");
    // a state in two zones counts once in the total, once in each layer
    assert!(a["violations"].as_u64().unwrap() <= per);
    let groups = layers.iter().find(|l| l["scenario"] == "groups").unwrap();
    assert!(groups["violations"].as_u64().unwrap() > 0);
    assert_eq!(groups["members"].as_array().unwrap().len(), 2);
    // the oracle walks round every zone, and with a cost map shows each layer's own
    let mut oracle = scene;
    oracle["planner"] = serde_json::json!("oracle");
    oracle["include_cost_map"] = serde_json::json!(true);
    let (s, o) = send("POST", "/v1/plan", Some(oracle)).await;
    assert_eq!(s, 200, "{o}");
    assert_eq!(o["violations"], 0);
    let mut priced = 0;
    for l in o["layers"].as_array().unwrap() {
        let cells: std::collections::BTreeSet<u64> = l["zone_cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap())
            .collect();
        let costs = l["cost_map"].as_array().unwrap();
        // a layer's own map prices its own zone (people's cells are obstacles, priced 0)
        let ones: Vec<u64> = (0..costs.len() as u64)
            .filter(|&k| costs[k as usize] == 1.0)
            .collect();
        assert!(ones.iter().all(|k| cells.contains(k)), "{}", l["scenario"]);
        assert!(
            ones.len() * 10 >= cells.len() * 7,
            "{}: {} of {}",
            l["scenario"],
            ones.len(),
            cells.len()
        );
        priced += ones.len();
    }
    assert!(priced > 0);
}

/// Rewrites a test model's card to price other scenarios.
fn retag(dir: &std::path::Path, id: &str, scenario: &str) {
    let path = dir.join(format!("{id}.json"));
    let mut card: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    card["scenario"] = serde_json::json!(scenario);
    std::fs::write(&path, serde_json::to_vec_pretty(&card).unwrap()).unwrap();
}

#[test]
fn each_scenario_has_its_default_and_setting_one_replaces_only_what_it_covers() {
    use hplsv::model::{DEFAULT_FILE, ModelRegistry};
    let dir = common::temp_dir("defaults");
    common::write_test_model(&dir, "q1", 1);
    common::write_test_model(&dir, "g1", 2);
    common::write_test_model(&dir, "g2", 3);
    common::write_test_model(&dir, "all1", 4);
    retag(&dir, "g1", "groups");
    retag(&dir, "g2", "groups");
    retag(&dir, "all1", "queue+groups+walkers");
    std::fs::write(dir.join(DEFAULT_FILE), "q1\ng1\n# walkers have none yet\n").unwrap();
    let reg = ModelRegistry::open(&dir, common::ort());
    assert_eq!(reg.default_ids(), ["q1", "g1"]);
    assert_eq!(reg.default_id().as_deref(), Some("q1"));
    assert_eq!(reg.default_for("queue").as_deref(), Some("q1"));
    assert_eq!(reg.default_for("groups").as_deref(), Some("g1"));
    assert_eq!(reg.default_for("walkers"), None);
    // a default cannot be deleted; a candidate can
    assert!(reg.remove("g1").is_err());
    // another groups model replaces g1 in its place, the queue's stays
    reg.set_default("g2").unwrap();
    assert_eq!(reg.default_ids(), ["q1", "g2"]);
    assert_eq!(
        std::fs::read_to_string(dir.join(DEFAULT_FILE)).unwrap(),
        "q1\ng2\n"
    );
    reg.remove("g1").unwrap();
    // one model of all three norms replaces both, and covers the walkers too
    reg.set_default("all1").unwrap();
    assert_eq!(reg.default_ids(), ["all1"]);
    for s in scenario::names() {
        assert_eq!(reg.default_for(s).as_deref(), Some("all1"), "{s}");
    }
    // and survives a restart
    let again = ModelRegistry::open(&dir, common::ort());
    assert_eq!(again.default_ids(), ["all1"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hplsv_prices_every_scenario_with_its_own_default_model_present_or_not() {
    use hplsv::model::{DEFAULT_FILE, ModelRegistry};
    use hplsv::planner::{Limits, PlanRequest, PlanService, PlannerKind};
    let dir = common::temp_dir("layered");
    common::write_test_model(&dir, "q1", 1);
    common::write_test_model(&dir, "g1", 2);
    retag(&dir, "g1", "groups");
    std::fs::write(dir.join(DEFAULT_FILE), "q1\ng1\n").unwrap();
    let svc = PlanService::new(
        std::sync::Arc::new(ModelRegistry::open(&dir, common::ort())),
        Limits::default(),
    );
    let scene = |name: &str| hplsv::scenes::presets::scene(name).unwrap();
    let models = |name: &str, model: Option<&str>| {
        let mut req = PlanRequest::from_scene(scene(name), PlannerKind::Hplsv);
        req.model = model.map(str::to_string);
        svc.plan(&req).unwrap().models
    };
    // the demo has a queue only, the lobby a queue and a group: both are priced by every
    // scenario's default, whatever the zone analyses find (no detector decides where a network
    // runs); a named model prices them all alone
    assert_eq!(models("demo", None), ["q1", "g1"]);
    assert_eq!(models("lobby", None), ["q1", "g1"]);
    assert_eq!(models("lobby", Some("g1")), ["g1"]);
    // `params.layers` still chooses the scenarios a request applies, and so their models
    let mut req = PlanRequest::from_scene(scene("lobby"), PlannerKind::Hplsv);
    req.params.layers = Some(vec!["groups".into()]);
    assert_eq!(svc.plan(&req).unwrap().models, ["g1"]);
    // the combined cost is the max of the two models' costs, per transition
    let cost = |model: Option<&str>| {
        let mut req = PlanRequest::from_scene(scene("lobby"), PlannerKind::Hplsv);
        req.model = model.map(str::to_string);
        req.include_cost_map = true;
        svc.plan(&req).unwrap().cost_map.unwrap().data
    };
    let (both, q, g) = (cost(None), cost(Some("q1")), cost(Some("g1")));
    assert!(both.iter().any(|&c| c > 0.0));
    for k in 0..both.len() {
        assert!((both[k] - q[k].max(g[k])).abs() < 1e-6, "cell {k}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_training_request_names_any_scenario_or_several_and_gets_their_features() {
    use hplsv::features::Layout;
    use hplsv::http::train::{TrainRequest, config_of};
    use hplsv::learn::train::TrainCaps;
    let caps = TrainCaps::default();
    let req = |scenario: &str, config: Option<serde_json::Value>| TrainRequest {
        scenario: scenario.into(),
        seed: Some(3),
        config,
    };
    // (scenario, its scenarios, the features a model of them reads by default)
    let cases = [
        ("queue", vec!["queue"], Layout::PeopleEgo),
        ("groups", vec!["groups"], Layout::PeopleEgoV4),
        ("walkers", vec!["walkers"], Layout::PeopleEgoV4),
        (
            "queue+groups+walkers",
            vec!["queue", "groups", "walkers"],
            Layout::PeopleEgoV4,
        ),
    ];
    for (scenario, names, layout) in cases {
        let (cfg, _) = config_of(&req(scenario, None), &caps).unwrap();
        assert_eq!(cfg.scenarios, names, "{scenario}");
        assert_eq!(cfg.features, layout, "{scenario}");
    }
    // a model of groups may still ask for v2; an unknown scenario, or scenarios given twice, is
    // a 422 naming the field
    let (cfg, _) = config_of(
        &req(
            "groups",
            Some(serde_json::json!({"features": "people-ego-v2"})),
        ),
        &caps,
    )
    .unwrap();
    assert_eq!(cfg.features, Layout::PeopleEgoV2);
    for (r, field) in [
        (req("crowds", None), "scenario"),
        (req("queue+crowds", None), "scenario"),
        (
            req("groups", Some(serde_json::json!({"scenarios": ["queue"]}))),
            "config.scenarios",
        ),
        (req("groups+groups", None), "config.scenarios[1]"),
    ] {
        let e = config_of(&r, &caps).err().unwrap();
        let p = e.problem();
        assert_eq!(p.field.as_deref(), Some(field), "{}", r.scenario);
    }
}

#[test]
fn each_norms_generator_draws_the_resolutions_and_cells_its_section_gives() {
    use rand::SeedableRng;
    let mut cfg = hplsv::scenes::SceneConfig::default();
    cfg.groups.resolutions = vec![0.3];
    cfg.groups.cells = [20, 24];
    cfg.walkers.resolutions = vec![0.15];
    cfg.walkers.cells = [40, 44];
    let mut checked = 0;
    for (name, res, cells) in [("groups", 0.3, [20, 24]), ("walkers", 0.15, [40, 44])] {
        let data = hplsv::scenes::by_name(name).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(9);
        for _ in 0..20 {
            let s = data.random_scene(&mut rng, &cfg);
            assert_eq!(s.map.resolution, res, "{name}");
            assert!(
                (cells[0]..=cells[1]).contains(&s.map.width),
                "{name}: {} cells",
                s.map.width
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 40);
}

/// A registered norm no default model covers is said, not skipped: `/readyz` names it, and an
/// hplsv plan that judges it lists it in `unpriced_layers` (a model named for the plan prices
/// every layer, and the other planners price no model at all).
#[tokio::test]
async fn a_norm_without_a_default_model_is_reported_by_readyz_and_the_plan() {
    let dir = common::temp_dir("unpriced-models");
    // the test model's card covers the queue alone
    common::write_test_model(&dir, "queue-only", 1);
    let reg = hplsv::model::ModelRegistry::open(&dir, common::ort());
    let app = common::local_app(common::state_with(
        reg,
        hplsv::planner::Limits::default(),
        Default::default(),
    ));
    let others: Vec<&str> = scenario::names()
        .into_iter()
        .filter(|s| *s != "queue")
        .collect();
    assert!(!others.is_empty());
    let (status, _, body) = common::send(&app, "GET", "/readyz", None, None).await;
    assert_eq!(status, 200);
    let ready: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(ready["scenarios_without_model"], serde_json::json!(others));
    let plan = |extra: serde_json::Value| {
        let mut req = common::demo_json();
        for (k, v) in extra.as_object().unwrap() {
            req[k] = v.clone();
        }
        req
    };
    let send = |req: serde_json::Value| {
        let app = app.clone();
        async move {
            let (status, _, body) = common::send(&app, "POST", "/v1/plan", Some(&req), None).await;
            assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
            serde_json::from_slice::<serde_json::Value>(&body).unwrap()
        }
    };
    let res = send(plan(serde_json::json!({"planner": "hplsv"}))).await;
    assert_eq!(res["unpriced_layers"], serde_json::json!(others));
    // only the layers judged: with `params.layers` naming the queue alone, nothing is unpriced
    let res = send(plan(
        serde_json::json!({"planner": "hplsv", "params": {"layers": ["queue"]}}),
    ))
    .await;
    assert!(res.get("unpriced_layers").is_none(), "{res}");
    let res = send(plan(
        serde_json::json!({"planner": "hplsv", "model": "queue-only"}),
    ))
    .await;
    assert!(res.get("unpriced_layers").is_none(), "{res}");
    let res = send(plan(serde_json::json!({"planner": "oracle"}))).await;
    assert!(res.get("unpriced_layers").is_none(), "{res}");
}

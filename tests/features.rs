//! The `people-ego` features: their values on a hand-checked scene, their independence of the
//! map's frame, and the leakage guards — nothing of a scenario's zone reaches a learned model.

mod common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use std::sync::{Arc, Mutex};

use hplsv::features::{HEAD, LAYOUT, Layout, PER_SLOT, PeopleEgo};
use hplsv::grid::{Grid, Vec2};
use hplsv::model::{ModelError, QsModel};
use hplsv::planner::PlanRequest;
use hplsv::scenario::{Layers, SceneInput};
use hplsv::scene::{DEFAULT_PERSON_RADIUS, Person};
use hplsv::social::hplsv::Hplsv;
use hplsv::social::{BuildInput, BuildLimits, CostProvider};
use proptest::prelude::*;
use serde_json::{Value, json};

fn person(x: f64, y: f64, yaw: f64) -> Person {
    Person::at(x, y, yaw)
}

fn row(seen: &PeopleEgo, pos: Vec2, yaw: f64, r: f64) -> Vec<f32> {
    let mut out = vec![f32::NAN; LAYOUT.dim];
    seen.write(pos, yaw, r, &mut out);
    out
}

fn close(got: &[f32], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (f64::from(*g) - w).abs() < 1e-5,
            "{what}[{k}]: {got:?} vs {want:?}"
        );
    }
}

/// A queue of two above the goal (facing away from it, as in the paper's demo) and a bystander
/// off to the side, seen by an agent left of the goal facing +x at 0.5 m cells.
#[test]
fn values_on_a_hand_checked_scene() {
    let goal = Vec2::new(2.0, 0.0);
    let people = [
        person(2.0, 2.0, FRAC_PI_2), // second from the goal, 2 m
        person(2.0, 1.0, FRAC_PI_2), // nearest the goal, 1 m
        person(5.0, 0.0, PI),        // 3 m from the goal, nearest to the goal itself
    ];
    let seen = PeopleEgo::new(goal, &people);
    let f = row(&seen, Vec2::new(0.0, 0.0), 0.0, 0.5);
    assert_eq!(f.len(), LAYOUT.dim);
    // head: r, step, the goal 2 m ahead; u = +y, so the agent is at (u, v) = (0, 2) from the goal
    // (v = −x); a forward move lands at v = 1.5, a backward one at v = 2.5
    close(
        &f[..hplsv::features::GOAL_BLOCK],
        &[
            0.5, 0.5, 2.0, 2.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 1.5, 0.0, 2.5, 1.5, 2.5, 0.3,
        ],
        "goal block",
    );
    // the nearest block: from the agent, the forward and the backward landing point, the nearest
    // segment is goal–(2, 1) (tied with goal–(5, 0), the one nearer the goal wins): 2, 1.5 and
    // 2.5 m away (clipped at 2), gap 1, rank 0; the nearest person is (2, 1)
    let d = |x: f64| (x * x + 1.0).sqrt();
    close(
        &f[hplsv::features::GOAL_BLOCK..HEAD],
        &[
            2.0,
            1.0,
            0.0,
            d(2.0),
            1.5,
            1.0,
            0.0,
            d(1.5),
            2.0,
            1.0,
            0.0,
            d(2.5),
        ],
        "nearest block",
    );
    // slot 0: the person 1 m above the goal: 2 m ahead and 1 m left, facing left (+90°
    // relative to the agent), facing away from their predecessor (the goal) → cos = −1; gap 1;
    // the predecessor (the goal) 2 m ahead; the segment goal–person is 2 m from the agent,
    // 1.5 m from the forward landing point and 2.5 m (clipped at 2) from the backward one; rank 0
    let s0 = &f[HEAD..HEAD + PER_SLOT];
    close(
        s0,
        &[
            1.0,
            2.0,
            1.0,
            5f64.sqrt(),
            0.0,
            1.0,
            -1.0,
            1.0,
            2.0,
            0.0,
            2.0,
            1.5,
            2.0,
            0.0,
        ],
        "slot 0",
    );
    // slot 1: the person 2 m above the goal; their predecessor is the person 1 m above it
    let s1 = &f[HEAD + PER_SLOT..HEAD + 2 * PER_SLOT];
    assert_eq!(s1[0], 1.0);
    close(&s1[7..10], &[1.0, 2.0, 1.0], "slot 1 gap and predecessor");
    assert!((s1[13] - 0.1).abs() < 1e-6, "rank 1");
    // slot 2: the bystander 3 m right of the goal, facing the goal (their predecessor): cos = 1
    let s2 = &f[HEAD + 2 * PER_SLOT..HEAD + 3 * PER_SLOT];
    close(&s2[..4], &[1.0, 5.0, 0.0, 5.0], "slot 2 position");
    close(&s2[6..8], &[1.0, 3.0], "slot 2 facing and gap");
    // nobody else: the other slots are all zero
    assert!(f[HEAD + 3 * PER_SLOT..].iter().all(|&x| x == 0.0));

    // a diagonal heading moves r√2 to the neighbouring cell's centre
    let d = row(&seen, Vec2::new(0.0, 0.0), FRAC_PI_4, 0.5);
    assert!((d[1] - 0.5 * 2f32.sqrt()).abs() < 1e-6);
}

#[test]
fn a_queue_longer_than_the_goal_slots_is_seen_where_the_agent_meets_it() {
    let goal = Vec2::new(0.0, 0.0);
    let people: Vec<Person> = (1..=9).map(|k| person(0.0, k as f64, FRAC_PI_2)).collect();
    let seen = PeopleEgo::new(goal, &people);
    // an agent beside the 8th person: the agent slots hold the 8th, then the 7th or 9th
    let f = row(&seen, Vec2::new(1.0, 8.0), PI, 0.2);
    let slot = |k: usize| &f[HEAD + k * PER_SLOT..HEAD + (k + 1) * PER_SLOT];
    for k in 0..hplsv::features::GOAL_SLOTS {
        assert_eq!(slot(k)[0], 1.0);
        assert!((slot(k)[13] - 0.1 * k as f32).abs() < 1e-6, "goal slot {k}");
    }
    let first_agent_slot = slot(hplsv::features::GOAL_SLOTS);
    assert_eq!(first_agent_slot[0], 1.0);
    assert!(
        (first_agent_slot[13] - 0.7).abs() < 1e-6,
        "the nearest of the rest is the 8th (rank 7)"
    );
    assert!((first_agent_slot[3] - 1.0).abs() < 1e-6);
}

/// People at `people`'s poses, every other one walking at the velocity `speeds` gives them.
fn every_other_walks(people: &[(f64, f64, f64)], speeds: &[(f64, f64)]) -> Vec<Person> {
    people
        .iter()
        .zip(speeds)
        .enumerate()
        .map(|(k, (&(x, y, yaw), &(vx, vy)))| {
            let mut p = person(x, y, yaw);
            if k % 2 == 1 {
                (p.vx, p.vy) = (vx, vy);
            }
            p
        })
        .collect()
}

fn arb_people() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((-6.0..6.0f64, -6.0..6.0f64, -PI..PI), 0..12)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The features are ego-centric: rotating and moving the whole scene — the map's frame —
    /// changes nothing (to float rounding).
    #[test]
    fn features_do_not_depend_on_the_map_frame(
        people in arb_people(),
        gx in -3.0..3.0f64, gy in -3.0..3.0f64,
        ax in -6.0..6.0f64, ay in -6.0..6.0f64, h in 0usize..8,
        r in prop::sample::select(vec![0.05, 0.1, 0.2, 0.5, 1.0]),
        turn in 0usize..4, dx in -50.0..50.0f64, dy in -50.0..50.0f64,
    ) {
        // a quarter turn keeps lattice headings lattice headings
        let th = turn as f64 * FRAC_PI_2;
        let rot = |p: Vec2| {
            let (s, c) = th.sin_cos();
            Vec2::new(c * p.x - s * p.y + dx, s * p.x + c * p.y + dy)
        };
        let ps: Vec<Person> = people.iter().map(|&(x, y, yaw)| person(x, y, yaw)).collect();
        let moved: Vec<Person> = people
            .iter()
            .map(|&(x, y, yaw)| {
                let p = rot(Vec2::new(x, y));
                person(p.x, p.y, yaw + th)
            })
            .collect();
        let yaw = h as f64 * FRAC_PI_4;
        let a = row(&PeopleEgo::new(Vec2::new(gx, gy), &ps), Vec2::new(ax, ay), yaw, r);
        let b = row(
            &PeopleEgo::new(rot(Vec2::new(gx, gy)), &moved),
            rot(Vec2::new(ax, ay)),
            yaw + th,
            r,
        );
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            prop_assert!(x.is_finite());
            prop_assert!((x - y).abs() < 2e-4, "feature {}: {} vs {}", k, x, y);
        }
    }

}

proptest! {
    #![proptest_config(ProptestConfig {
        // each case builds two whole tables
        cases: 48,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Leakage guard (a): the rows the planner's hplsv provider hands a network for a plan
    /// request are bit-identical whatever the request's `params.<scenario>`, for every
    /// registered scenario — in every layout that reads what a robot sees (all of `Layout::ALL` but the ablation's). The parameters travel the planner's own
    /// path (the request parsed, its layers read with them, the provider built on those
    /// layers), so a layout that read a zone would see them: the zone-reading ablation's does
    /// (below), and fails this same comparison.
    #[test]
    fn the_rows_a_request_hands_the_network_do_not_follow_the_zone_parameters(
        people in arb_walking_people(),
        params in arb_zone_params(),
        layout in prop::sample::select(seeing_layouts()),
    ) {
        let base = request(&people, json!({}));
        let changed = request(&people, params.clone());
        let (a, b) = (rows_for(&base, layout), rows_for(&changed, layout));
        // with nobody in the scene nothing is inferred (no state is near anybody)
        prop_assert!(a.is_empty() == people.is_empty(), "rows written: {}", a.len());
        prop_assert!(a == b, "{layout:?}: the rows moved with {params}");
    }
}

/// Every layout that reads what a robot sees (all but the zone-reading ablation's).
fn seeing_layouts() -> Vec<Layout> {
    Layout::ALL
        .into_iter()
        .filter(|l| !l.reads_zone())
        .collect()
}

/// Records every batch of rows a provider hands the network (as bits); answers Q = 0 for
/// each of its outputs a row.
struct Recorder(Mutex<Vec<Vec<u32>>>, usize);

impl QsModel for Recorder {
    fn q_values(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        self.0
            .lock()
            .unwrap()
            .push(obs.iter().map(|x| x.to_bits()).collect());
        Ok(vec![0.0; rows * self.1])
    }
}

/// A plan request for hplsv on a 0.2 m room 10 m wide centred on the origin, the goal near
/// its centre, with these people and `params`.
fn request(people: &[(f64, f64, f64, f64, f64)], params: Value) -> Value {
    let people: Vec<Value> = people
        .iter()
        .map(|&(x, y, yaw, vx, vy)| json!({"x": x, "y": y, "yaw": yaw, "vx": vx, "vy": vy}))
        .collect();
    json!({
        "map": {"width": 50, "height": 50, "resolution": 0.2, "origin": {"x": -5.0, "y": -5.0}},
        "start": {"x": -4.5, "y": -4.5, "yaw": 0.0},
        "goal": {"x": 0.3, "y": -0.2},
        "people": people,
        "planner": "hplsv",
        "params": params
    })
}

/// Every batch of rows the planner's hplsv provider writes for a request's whole table, in
/// `layout`, sorted (tiles may be filled in any order): the request parsed as the server
/// parses it, its layers read with its params as the planner reads them
/// (`Layers::analyse` with `params.layers` and `params.<scenario>`), the table built on them.
fn rows_for(req: &Value, layout: Layout) -> Vec<Vec<u32>> {
    let req: PlanRequest = serde_json::from_value(req.clone()).expect("a valid request");
    let geo = Grid::build(req.scene.view(), DEFAULT_PERSON_RADIUS)
        .expect("a valid scene")
        .geometry;
    let goal = Vec2::new(req.scene.goal.x, req.scene.goal.y);
    let input = SceneInput {
        goal,
        people: &req.scene.people,
        geometry: &geo,
        ahead_s: 0.0,
    };
    let layers = Layers::analyse(&input, req.params.layers.as_deref(), &req.params.scenarios)
        .expect("valid params");
    let recorder = Arc::new(Recorder(Mutex::default(), layout.spec().outputs));
    let provider = Hplsv {
        model: recorder.clone(),
        model_key: "recorder".into(),
        k_s: 1.0,
        c_floor: 0.0,
        horizon_m: 1.0,
        feature_dim: layout.spec().dim,
        layout,
    };
    provider
        .build(&BuildInput {
            geometry: &geo,
            goal,
            goal_cell: geo.cell_at(goal.x, goal.y).expect("the goal is on the map"),
            people: &req.scene.people,
            social: &layers,
            limits: BuildLimits::default(),
        })
        .expect("the table is built");
    let mut calls = std::mem::take(&mut *recorder.0.lock().unwrap());
    calls.sort();
    calls
}

/// People standing, shuffling or walking (x, y, yaw, vx, vy), some of them in a line below the
/// goal so that a queue can form.
fn arb_walking_people() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
    let one = (
        -4.0..4.0f64,
        -4.0..4.0f64,
        -PI..PI,
        prop_oneof![
            Just((0.0, 0.0)),
            (-0.3..0.3f64, -0.3..0.3f64),
            (-1.4..1.4f64, -1.4..1.4f64)
        ],
    )
        .prop_map(|(x, y, yaw, (vx, vy))| (x, y, yaw, vx, vy));
    (prop::collection::vec(one, 0..8), 0usize..4).prop_map(|(mut ps, line)| {
        for k in 0..line {
            ps.push((0.3, -0.9 - 0.8 * k as f64, FRAC_PI_2, 0.0, 0.0));
        }
        ps
    })
}

/// Zone parameters of every registered scenario (read from the registry, so a norm added later
/// is varied too): each number of its defaults scaled by 0.3–2, some scenarios left out.
fn arb_zone_params() -> impl Strategy<Value = Value> {
    let defaults = common::scenario_defaults();
    let numbers: usize = defaults
        .iter()
        .map(|(_, d)| d.values().filter(|v| v.is_f64()).count())
        .sum();
    assert!(numbers > 0 && !defaults.is_empty());
    let n = defaults.len();
    (prop::collection::vec(0.3..2.0f64, numbers), 1u32..(1 << n)).prop_map(
        move |(factors, which)| {
            let mut p = serde_json::Map::new();
            let mut f = factors.iter();
            for (k, (name, used)) in defaults.iter().enumerate() {
                let changed: serde_json::Map<String, Value> = used
                    .iter()
                    .filter_map(|(key, v)| {
                        let x = v.as_f64()?;
                        Some((key.clone(), json!(x * f.next().expect("a factor each"))))
                    })
                    .collect();
                if which & (1 << k) != 0 {
                    p.insert(name.to_string(), Value::Object(changed));
                }
            }
            Value::Object(p)
        },
    )
}

/// The zone-reading ablation's layout does follow the parameters: the same request, the same
/// change of `params.queue`, moves the rows it hands the network. So the guard above can fail.
#[test]
fn the_zone_reading_ablation_layout_moves_with_the_zone_parameters() {
    let people = [
        (0.3, -0.9, FRAC_PI_2, 0.0, 0.0),
        (0.3, -1.7, FRAC_PI_2, 0.0, 0.0),
        (0.3, -2.5, FRAC_PI_2, 0.0, 0.0),
    ];
    let base = request(&people, json!({}));
    let wide = request(
        &people,
        json!({"queue": {"margin": 0.9, "entry_half_width": 0.6}}),
    );
    let (a, b) = (
        rows_for(&base, Layout::QueueZone),
        rows_for(&wide, Layout::QueueZone),
    );
    assert!(!a.is_empty(), "the ablation wrote no rows");
    assert_ne!(a, b);
    // and the people-ego layouts do not, on the same two requests
    let layouts = seeing_layouts();
    assert!(layouts.contains(&Layout::PeopleSet) && layouts.len() == Layout::ALL.len() - 1);
    for layout in layouts {
        assert_eq!(
            rows_for(&base, layout),
            rows_for(&wide, layout),
            "{layout:?}"
        );
    }
}

/// Leakage guard (c): the feature function's inputs are the goal and the people (then the
/// agent's pose and the resolution); no zone, scenario or parameter type appears in them. This
/// fails to compile if either signature gains an argument.
#[test]
fn the_feature_function_takes_the_goal_the_people_and_the_agent_only() {
    let new: fn(Vec2, &[Person]) -> PeopleEgo = PeopleEgo::new;
    let write: fn(&PeopleEgo, Vec2, f64, f64, &mut [f32]) = PeopleEgo::write;
    let seen = new(Vec2::zeros(), &[person(0.0, 1.0, 0.0)]);
    let mut out = vec![0.0f32; LAYOUT.dim];
    write(&seen, Vec2::new(1.0, 1.0), 0.0, 0.1, &mut out);
    assert_eq!(out[HEAD], 1.0, "the person fills slot 0");
}

/// v3's motion block: the nearest walker's forward ray, seconds ahead and speed, from poses and
/// velocities alone; nothing when nobody walks, and v3 starts with the v2 row.
#[test]
fn the_motion_block_reads_the_nearest_walkers_ray() {
    use hplsv::features::{LAYOUT_V2, LAYOUT_V3};
    let mut walker = person(0.0, 0.0, 0.0);
    walker.vx = 1.0;
    let standing = person(3.0, 3.0, 1.0);
    let goal = Vec2::new(5.0, 0.0);
    let seen = PeopleEgo::new(goal, &[walker.clone(), standing.clone()]);
    let mut v3 = vec![0.0f32; LAYOUT_V3.dim];
    let mut v2 = vec![0.0f32; LAYOUT_V2.dim];
    // (agent position, expected ray distance, seconds ahead) for the agent's own triple
    let cases = [
        (Vec2::new(2.0, 0.3), 0.3, 2.0),
        (Vec2::new(4.0, -1.0), 1.0, 4.0),
        (Vec2::new(-1.0, 0.0), 1.0, -1.0),
        (Vec2::new(9.0, 0.0), 0.0, 5.0),
    ];
    for (pos, ray, ahead) in cases {
        seen.write_v3(pos, 0.0, 0.1, &mut v3);
        seen.write_v2(pos, 0.0, 0.1, &mut v2);
        assert_eq!(&v3[..LAYOUT_V2.dim], &v2[..], "v3 extends v2");
        let m = &v3[LAYOUT_V2.dim..];
        assert!((m[0] as f64 - ray).abs() < 1e-5, "{pos:?}: ray {}", m[0]);
        assert!(
            (m[1] as f64 - ahead).abs() < 1e-5,
            "{pos:?}: ahead {}",
            m[1]
        );
        assert!((m[2] - 1.0).abs() < 1e-6, "speed");
    }
    let still = PeopleEgo::new(goal, &[standing]);
    still.write_v3(Vec2::new(2.0, 0.3), 0.0, 0.1, &mut v3);
    assert!(v3[LAYOUT_V2.dim..].iter().all(|&x| x == 0.0));
}

/// v4's motion block: the nearest swept path (where each person will be within 5 s) over
/// everybody, when they are nearest it and their speed; a standing person's path is a point.
#[test]
fn the_v4_motion_block_reads_the_nearest_swept_path() {
    use hplsv::features::{LAYOUT_V2, LAYOUT_V4};
    let mut walker = person(0.0, 0.0, 0.0);
    walker.vx = 1.0;
    let standing = person(3.0, 3.0, 1.0);
    let goal = Vec2::new(5.0, 0.0);
    let seen = PeopleEgo::new(goal, &[walker, standing.clone()]);
    let mut row = vec![0.0f32; LAYOUT_V4.dim];
    // (agent position, expected distance, seconds, speed): ahead within 5 s, behind (nearest
    // their position now), beyond the 5 s of the path, nearer the standing person
    let cases = [
        (Vec2::new(2.0, 0.3), 0.3, 2.0, 1.0),
        (Vec2::new(4.0, -1.0), 1.0, 4.0, 1.0),
        (Vec2::new(-1.0, 0.0), 1.0, 0.0, 1.0),
        (Vec2::new(6.0, 0.5), 0.5f64.hypot(1.0), 5.0, 1.0),
        (Vec2::new(3.0, 2.5), 0.5, 0.0, 0.0),
    ];
    for (pos, gap, t, speed) in cases {
        seen.write_v4(pos, 0.0, 0.1, &mut row);
        let m = &row[LAYOUT_V2.dim..];
        assert!((m[0] as f64 - gap).abs() < 1e-5, "{pos:?}: gap {}", m[0]);
        assert!((m[1] as f64 - t).abs() < 1e-5, "{pos:?}: seconds {}", m[1]);
        assert!(
            (m[2] as f64 - speed).abs() < 1e-6,
            "{pos:?}: speed {}",
            m[2]
        );
    }
    // nobody walking: the block still measures the standing person (no threshold decides)
    let still = PeopleEgo::new(goal, &[standing]);
    still.write_v4(Vec2::new(3.0, 2.5), 0.0, 0.1, &mut row);
    assert!((row[LAYOUT_V2.dim] - 0.5).abs() < 1e-6);
}

/// v4 rows have no walking threshold: a person slowing from just above
/// `scene::WALKING_MIN_SPEED` to just below it (by 1 %) changes every value a little: positions
/// by metres × 1 %, the motion block's seconds by at most 5 s × 1 %. v3's rows jump there (its person frame turns from the velocity to the facing
/// and its motion block loses the walker), which this same comparison catches.
#[test]
fn v4_rows_are_continuous_across_the_walking_threshold() {
    use hplsv::features::{LAYOUT_V3, Version};
    use hplsv::scene::WALKING_MIN_SPEED;
    let goal = Vec2::new(4.0, 0.0);
    // facing away from where they drift, so the two frames differ
    let at = |speed: f64| {
        let mut p = person(1.0, 1.0, 2.0);
        (p.vx, p.vy) = (speed * 0.6, -speed * 0.8);
        vec![p, person(3.5, 0.4, 3.0)]
    };
    let (slow, fast) = (WALKING_MIN_SPEED - 1e-3, WALKING_MIN_SPEED + 1e-3);
    let jump = |version: Version| {
        let (a, b) = (
            PeopleEgo::new(goal, &at(slow)),
            PeopleEgo::new(goal, &at(fast)),
        );
        let mut worst = 0.0f32;
        let dim = LAYOUT_V3.dim;
        let (mut ra, mut rb) = (vec![0.0f32; 8 * dim], vec![0.0f32; 8 * dim]);
        let mut cells = 0;
        for (x, y) in [(0.0, 0.0), (1.5, 1.0), (2.0, -0.5), (1.0, 2.0), (3.0, 1.0)] {
            a.write_cell(version, Vec2::new(x, y), 0.1, &mut ra);
            b.write_cell(version, Vec2::new(x, y), 0.1, &mut rb);
            worst = ra
                .iter()
                .zip(&rb)
                .map(|(p, q)| (p - q).abs())
                .fold(worst, f32::max);
            cells += 1;
        }
        assert_eq!(cells, 5);
        worst
    };
    let (v3, v4) = (jump(Version::V3), jump(Version::V4));
    assert!(v4 < 0.06, "v4 jumps by {v4} across the threshold");
    assert!(
        v3 > 0.5,
        "v3's jump {v3}: the comparison would not see a threshold"
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The planner writes a cell's 8 rows at once (each point measured once); the trainer writes
    /// one row at a time. Both are the same features, bit for bit, in every version and in the
    /// set layout — walkers included, so v2's person frames and v3's motion block are covered.
    #[test]
    fn a_cells_rows_at_once_are_the_rows_one_at_a_time(
        people in arb_people(),
        speeds in prop::collection::vec((-1.5..1.5f64, -1.5..1.5f64), 12),
        gx in -3.0..3.0f64, gy in -3.0..3.0f64,
        ax in -6.0..6.0f64, ay in -6.0..6.0f64,
        r in prop::sample::select(vec![0.05, 0.1, 0.2, 0.5, 1.0]),
    ) {
        use hplsv::features::{LAYOUT_V2, LAYOUT_V3};
        use hplsv::lattice::yaw_of;
        let ps = every_other_walks(&people, &speeds);
        let seen = PeopleEgo::new(Vec2::new(gx, gy), &ps);
        let pos = Vec2::new(ax, ay);
        use hplsv::features::Version;
        for (version, dim) in [
            (Version::V1, LAYOUT.dim),
            (Version::V2, LAYOUT_V2.dim),
            (Version::V3, LAYOUT_V3.dim),
            (Version::V4, LAYOUT_V3.dim),
        ] {
            let mut cell = vec![f32::NAN; 8 * dim];
            seen.write_cell(version, pos, r, &mut cell);
            for h in 0..8 {
                let mut one = vec![f32::NAN; dim];
                match version {
                    Version::V1 => seen.write(pos, yaw_of(h), r, &mut one),
                    Version::V2 => seen.write_v2(pos, yaw_of(h), r, &mut one),
                    Version::V3 => seen.write_v3(pos, yaw_of(h), r, &mut one),
                    Version::V4 => seen.write_v4(pos, yaw_of(h), r, &mut one),
                }
                let got = &cell[h * dim..(h + 1) * dim];
                prop_assert!(
                    got.iter().zip(&one).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{:?} heading {}: {:?} vs {:?}", version, h, got, one
                );
            }
        }
        // and the set rows a cell writes at once are its 8 rows written one at a time
        let dim = hplsv::features::LAYOUT_SET.dim;
        let mut cell = vec![f32::NAN; 8 * dim];
        seen.write_set_cell(pos, r, &mut cell);
        for h in 0..8 {
            let mut one = vec![f32::NAN; dim];
            seen.write_set(pos, yaw_of(h), r, &mut one);
            let got = &cell[h * dim..(h + 1) * dim];
            prop_assert!(
                got.iter().zip(&one).all(|(a, b)| a.to_bits() == b.to_bits()),
                "people-set heading {}: {:?} vs {:?}", h, got, one
            );
        }
    }
}

/// Only cells within the reach are inferred, also in a tile the reach's edge crosses: every row
/// the provider hands the network is of an agent within `horizon_m` (1 m here) of a person's
/// support or of the goal. The agent's position is read back from the row (the goal in the
/// agent's frame, indices 3 and 4; a cell's 8 rows are its headings in order). Before, a tile
/// with one near cell was inferred whole and its far cells zeroed after.
#[test]
fn no_row_is_written_for_a_cell_beyond_the_reach() {
    use hplsv::lattice::yaw_of;
    use hplsv::social::tiles::Reach;
    let people = [(0.0, 0.0, 0.0, 0.0, 0.0), (-2.1, 1.3, 1.0, 0.9, -0.4)];
    let req = request(&people, json!({}));
    let persons: Vec<Person> = people
        .iter()
        .map(|&(x, y, yaw, vx, vy)| {
            let mut p = person(x, y, yaw);
            (p.vx, p.vy) = (vx, vy);
            p
        })
        .collect();
    let goal = Vec2::new(0.3, -0.2);
    for layout in [Layout::PeopleEgo, Layout::PeopleEgoV4, Layout::PeopleCell] {
        let version = layout.blocks().unwrap();
        // a hair wider than the provider's 1 m: the position read back is rounded to f32
        let reach = Reach::of(version, goal, &persons, 1.0 + 1e-3).unwrap();
        let dim = layout.spec().dim;
        // a cell row's goal vector is in its frame, turned `quarter` quarters from the world's
        let quarter = PeopleEgo::new(goal, &persons).quarter();
        let mut cells = 0;
        for call in rows_for(&req, layout) {
            for (r, row) in call.chunks_exact(dim).enumerate() {
                let pos = if layout.per_cell() {
                    let (gx, gy) = (f32::from_bits(row[1]) as f64, f32::from_bits(row[2]) as f64);
                    let (s, c) = (quarter as f64 * FRAC_PI_2).sin_cos();
                    goal - Vec2::new(c * gx - s * gy, s * gx + c * gy)
                } else {
                    let (gx, gy) = (f32::from_bits(row[3]) as f64, f32::from_bits(row[4]) as f64);
                    let (s, c) = yaw_of(r % 8).sin_cos();
                    goal - Vec2::new(c * gx - s * gy, s * gx + c * gy)
                };
                assert!(reach.near(pos), "{layout:?}: a row at {pos:?}");
                if layout.per_cell() || r % 8 == 0 {
                    cells += 1;
                }
            }
        }
        // the reach of two people and the goal at 0.2 m cells: some hundreds of cells
        assert!(cells > 100, "{layout:?}: {cells} cells");
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The `people-set` row is v4's, rearranged: its head is v4's head and motion block, each
    /// person's block is the v4 slot of that person (with five people or fewer, v4 gives each a
    /// slot), blocks past the last person are zero, and reordering the scene's people only
    /// reorders the blocks. A frame turned and moved changes nothing, as for the other rows.
    #[test]
    fn a_set_row_holds_each_person_as_v4_does_whatever_their_order(
        people in arb_people(),
        speeds in prop::collection::vec((-1.5..1.5f64, -1.5..1.5f64), 12),
        gx in -3.0..3.0f64, gy in -3.0..3.0f64,
        ax in -6.0..6.0f64, ay in -6.0..6.0f64, h in 0usize..8,
        r in prop::sample::select(vec![0.05, 0.1, 0.2, 0.5]),
        turn in 0usize..4, dx in -50.0..50.0f64, dy in -50.0..50.0f64,
    ) {
        use hplsv::features::{
            LAYOUT_SET, LAYOUT_V2, LAYOUT_V4, MOTION_BLOCK, PER_PERSON, PER_SLOT_V2, SET_HEAD,
        };
        let ps = every_other_walks(&people, &speeds);
        let (goal, pos, yaw) = (Vec2::new(gx, gy), Vec2::new(ax, ay), h as f64 * FRAC_PI_4);
        let seen = PeopleEgo::new(goal, &ps);
        let mut set = vec![f32::NAN; LAYOUT_SET.dim];
        seen.write_set(pos, yaw, r, &mut set);
        let mut v4 = vec![f32::NAN; LAYOUT_V4.dim];
        seen.write_v4(pos, yaw, r, &mut v4);
        prop_assert_eq!(&set[..HEAD], &v4[..HEAD]);
        prop_assert_eq!(&set[HEAD..SET_HEAD], &v4[LAYOUT_V2.dim..LAYOUT_V2.dim + MOTION_BLOCK]);
        let blocks: Vec<&[f32]> = set[SET_HEAD..].chunks(PER_PERSON).collect();
        let filled = blocks.iter().filter(|b| b[0] == 1.0).count();
        prop_assert_eq!(filled, ps.len().min(blocks.len()));
        prop_assert!(blocks[filled..].iter().all(|b| b.iter().all(|v| *v == 0.0)));
        if ps.len() <= 5 {
            for slot in 0..ps.len() {
                let mut want = v4[HEAD + slot * PER_SLOT..HEAD + (slot + 1) * PER_SLOT].to_vec();
                let o = LAYOUT.dim + slot * PER_SLOT_V2;
                want.extend_from_slice(&v4[o..o + PER_SLOT_V2]);
                prop_assert!(blocks.contains(&want.as_slice()), "slot {}: {:?}", slot, want);
            }
        }
        // the people reversed: the same blocks (ranks are by distance from the goal, not by
        // the scene's order, except on exact ties, which random positions do not make)
        let reversed: Vec<Person> = ps.iter().rev().cloned().collect();
        let mut again = vec![f32::NAN; LAYOUT_SET.dim];
        PeopleEgo::new(goal, &reversed).write_set(pos, yaw, r, &mut again);
        let sorted = |row: &[f32]| {
            let mut b: Vec<Vec<u32>> =
                row[SET_HEAD..].chunks(PER_PERSON).map(|b| b.iter().map(|v| v.to_bits()).collect()).collect();
            b.sort();
            b
        };
        prop_assert_eq!(&set[..SET_HEAD], &again[..SET_HEAD]);
        prop_assert_eq!(sorted(&set), sorted(&again));
        // the map's frame turned and moved
        let th = turn as f64 * FRAC_PI_2;
        let rot = |p: Vec2| {
            let (s, c) = th.sin_cos();
            Vec2::new(c * p.x - s * p.y + dx, s * p.x + c * p.y + dy)
        };
        let moved: Vec<Person> = ps
            .iter()
            .map(|p| {
                let at = rot(Vec2::new(p.x, p.y));
                let v = rot(Vec2::new(p.vx, p.vy)) - rot(Vec2::new(0.0, 0.0));
                let mut q = person(at.x, at.y, p.yaw + th);
                (q.vx, q.vy) = (v.x, v.y);
                q
            })
            .collect();
        let mut turned = vec![f32::NAN; LAYOUT_SET.dim];
        PeopleEgo::new(rot(goal), &moved).write_set(rot(pos), yaw + th, r, &mut turned);
        for (k, (x, y)) in set.iter().zip(&turned).enumerate() {
            prop_assert!(x.is_finite());
            prop_assert!((x - y).abs() < 2e-4, "feature {}: {} vs {}", k, x, y);
        }
    }
}

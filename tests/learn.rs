//! The learning half: rewards and termination, replay and targets, determinism, export.

mod common;

use std::sync::atomic::AtomicBool;

use hplsv::features::Layout;
use hplsv::lattice::{Action, State};
use hplsv::learn::dqn::{Batch, Dqn, DqnConfig, Replay, targets};
use hplsv::learn::env::{Env, EnvScene, Rewards};
use hplsv::learn::sampler::SceneSampler;
use hplsv::learn::train::{TrainConfig, train, write_model};
use hplsv::model::{Model, QsModel};
use hplsv::scenes::{SceneConfig, demo_scene};
use nalgebra::DMatrix;
use rand::{SeedableRng, rngs::StdRng};

fn demo() -> EnvScene {
    EnvScene::new(demo_scene()).unwrap()
}

#[test]
fn rewards_and_termination() {
    let scene = demo();
    let r = Rewards {
        k_g: 10.0,
        k_r: 0.05,
        k_s: 1.0,
    };
    let at = |i, j, h| State { i, j, h };
    // (start, action, expected state, r_n, r_s, terminal)
    let table = [
        // a free step towards the goal along +y: progress 1 m minus k_r
        (
            at(15, 10, 2),
            Action::Forward,
            at(15, 11, 2),
            1.0 - 0.05,
            0.0,
            false,
        ),
        // backing away from the goal: −1 m minus k_r
        (
            at(15, 10, 2),
            Action::Backward,
            at(15, 9, 2),
            -1.0 - 0.05,
            0.0,
            false,
        ),
        // a turn makes no progress and costs k_r
        (
            at(15, 10, 2),
            Action::TurnLeft,
            at(15, 10, 3),
            -0.05,
            0.0,
            false,
        ),
        (
            at(15, 10, 2),
            Action::TurnRight,
            at(15, 10, 1),
            -0.05,
            0.0,
            false,
        ),
        // into the zone beside the goal: penalised
        (
            at(13, 16, 0),
            Action::Forward,
            at(14, 16, 0),
            5f32.sqrt() - 2f32.sqrt() - 0.05,
            -1.0,
            false,
        ),
        // into a person (15, 17): blocked, the pose stays, and staying in the zone is penalised
        (
            at(14, 17, 0),
            Action::Forward,
            at(14, 17, 0),
            -0.05,
            -1.0,
            false,
        ),
        // off the map: blocked, a step all the same
        (at(0, 0, 4), Action::Forward, at(0, 0, 4), -0.05, 0.0, false),
        // through the entry slot into the goal cell: k_g, not penalised, terminal
        (
            at(15, 14, 2),
            Action::Forward,
            at(15, 15, 2),
            10.0,
            0.0,
            true,
        ),
    ];
    for (s, a, expect, rn, rs, term) in table {
        let mut env = Env::new(&scene, s, 100, r, Layout::PeopleEgo);
        let st = env.step(a);
        assert_eq!(st.state, expect, "{s:?} {a:?}");
        assert!(
            (st.r_n - rn).abs() < 1e-4,
            "{s:?} {a:?}: r_n {} vs {rn}",
            st.r_n
        );
        assert_eq!(st.r_s, rs, "{s:?} {a:?}");
        assert_eq!(st.terminal, term);
        assert!(!st.truncated);
    }
    // the step limit truncates (and is not terminal)
    let mut env = Env::new(&scene, at(2, 2, 0), 3, r, Layout::PeopleEgo);
    let steps: Vec<_> = (0..3).map(|_| env.step(Action::TurnLeft)).collect();
    assert!(!steps[1].truncated && steps[2].truncated && !steps[2].terminal);
}

#[test]
fn replay_is_a_ring_and_samples_what_was_stored() {
    let mut r = Replay::new(2, 3);
    for k in 0..5 {
        let v = k as f32;
        r.push(
            &[v, v],
            k % 4,
            v,
            -v,
            &[v + 0.5, v + 0.5],
            k == 4,
            0.5 + v / 10.0,
        );
    }
    assert_eq!(r.len(), 3);
    let b = r.sample(&mut StdRng::seed_from_u64(1), 50);
    for c in 0..50 {
        let v = b.obs[(0, c)];
        assert!(
            [2.0, 3.0, 4.0].contains(&v),
            "old entries were overwritten: {v}"
        );
        assert_eq!(b.next_obs[(1, c)], v + 0.5);
        assert_eq!(b.r_n[c], v);
        assert_eq!(b.r_s[c], -v);
        assert_eq!(b.action[c], v as usize % 4);
        assert_eq!(b.done[c], if v == 4.0 { 1.0 } else { 0.0 });
        assert_eq!(b.discount[c], 0.5 + v / 10.0);
    }
}

#[test]
fn q_s_bootstraps_on_q_t_greedy_action_not_its_own_max() {
    // one transition; in s′, Q_T prefers action 2, while Q_s would be highest at action 0
    let b = Batch {
        obs: DMatrix::zeros(1, 2),
        next_obs: DMatrix::zeros(1, 2),
        action: vec![0, 0],
        next_head: vec![0, 0],
        r_n: vec![0.5, 0.5],
        r_s: vec![-1.0, -1.0],
        done: vec![0.0, 1.0],
        discount: vec![0.9, 0.9],
    };
    let qt_online = DMatrix::from_column_slice(4, 2, &[0.0, 1.0, 3.0, 2.0, 0.0, 1.0, 3.0, 2.0]);
    let qt_target = DMatrix::from_column_slice(4, 2, &[9.0, 9.0, 4.0, 9.0, 9.0, 9.0, 4.0, 9.0]);
    let qs_target =
        DMatrix::from_column_slice(4, 2, &[0.0, -0.5, -2.0, -0.1, 0.0, -0.5, -2.0, -0.1]);
    let qn_target = DMatrix::from_column_slice(4, 2, &[7.0, 7.0, 6.0, 7.0, 7.0, 7.0, 6.0, 7.0]);
    let t = targets(&b, &qt_online, &qt_target, &qs_target, Some(&qn_target));
    assert_eq!(t.greedy, vec![2, 2]);
    // Q_s: −1 + 0.9·Q_s⁻(s′, 2) = −1 − 1.8, not −1 + 0.9·max = −1
    assert!((t.q_s[0] - (-2.8)).abs() < 1e-6);
    assert!((t.q_t[0] - (-0.5 + 0.9 * 4.0)).abs() < 1e-6);
    assert!((t.q_n[0] - (0.5 + 0.9 * 6.0)).abs() < 1e-6);
    // a terminal transition bootstraps nothing
    assert_eq!((t.q_s[1], t.q_t[1], t.q_n[1]), (-1.0, -0.5, 0.5));
}

/// A 3-feature agent with 16 made-up transitions in its replay.
fn filled_dqn(cfg: DqnConfig) -> Dqn {
    let mut d = Dqn::new(3, cfg, 1);
    for k in 0..16 {
        let v = k as f32 / 16.0;
        d.replay
            .push(&[v, 1.0 - v, 0.5], k % 4, v, -v, &[v, v, v], false, 0.9);
    }
    d
}

#[test]
fn target_networks_follow_every_target_every_updates() {
    let cfg = DqnConfig {
        hidden: vec![8],
        batch: 4,
        buffer: 16,
        target_every: 3,
        ..DqnConfig::default()
    };
    let mut d = filled_dqn(cfg);
    let before = d.q_t.target.clone();
    d.update();
    d.update();
    assert_eq!(
        d.q_t.target, before,
        "the target moved before target_every updates"
    );
    assert_ne!(d.q_t.online, before);
    d.update();
    assert_eq!(d.q_t.target, d.q_t.online);
    assert_eq!(d.q_s.target, d.q_s.online);
}

#[test]
fn all_actions_stores_every_action_from_the_visited_state_and_takes_one() {
    let scene = demo();
    let start = State { i: 15, j: 14, h: 2 }; // just below the goal, facing up
    let dim = hplsv::features::LAYOUT.dim;
    let scale = hplsv::features::feature_scale();
    let mut obs = vec![0.0f32; dim];
    let mut next = vec![0.0f32; dim];
    for (all, stored) in [(false, 1usize), (true, 4)] {
        let mut env = Env::new(&scene, start, 100, Rewards::default(), Layout::PeopleEgo);
        env.observe(&mut obs);
        let expected: Vec<_> = Action::ALL.iter().map(|&a| env.peek(a)).collect();
        assert_eq!(env.state, start, "peek leaves the episode where it was");
        let mut replay = Replay::new(dim, 16);
        let taken = 1; // backward, away from the goal
        let recorder = hplsv::learn::train::Recorder {
            discount: 0.5,
            all_actions: all,
            scale: &scale,
        };
        let st = recorder.step(&mut replay, &mut env, &obs, taken, &mut next);
        assert_eq!(replay.len(), stored);
        assert_eq!(st, expected[taken]);
        assert_eq!(
            env.state, expected[taken].state,
            "only the taken action moves"
        );
        assert_eq!(env.t, 1);
        let b = replay.sample(&mut StdRng::seed_from_u64(3), 64);
        let mut seen = [false; 4];
        for c in 0..64 {
            let a = b.action[c];
            seen[a] = true;
            assert_eq!(b.r_n[c], expected[a].r_n, "action {a}");
            assert_eq!(b.r_s[c], expected[a].r_s, "action {a}");
            assert_eq!(b.done[c], if expected[a].terminal { 1.0 } else { 0.0 });
        }
        assert_eq!(seen.iter().filter(|&&x| x).count(), stored);
    }
}

#[test]
fn the_polyak_average_trails_the_online_weights_and_is_what_training_returns() {
    let cfg = DqnConfig {
        hidden: vec![8],
        batch: 4,
        buffer: 16,
        polyak: 0.1,
        ..DqnConfig::default()
    };
    let mut d = filled_dqn(cfg);
    let start = d.q_s.online.clone();
    d.update();
    let avg = d.q_s.average.clone().expect("polyak > 0 keeps an average");
    // one step: avg = 0.9·start + 0.1·online, layer by layer
    for ((a, s), o) in avg
        .layers
        .iter()
        .zip(&start.layers)
        .zip(&d.q_s.online.layers)
    {
        let want = &s.w * 0.9 + &o.w * 0.1;
        assert!((&a.w - want).amax() < 1e-6);
    }
    assert_ne!(&avg, &d.q_s.online);
    assert_eq!(d.q_s.result(), &avg);
    let off = Dqn::new(
        3,
        DqnConfig {
            polyak: 0.0,
            hidden: vec![8],
            buffer: 16,
            ..DqnConfig::default()
        },
        1,
    );
    assert!(off.q_s.average.is_none());
    assert_eq!(off.q_s.result(), &off.q_s.online);
}

fn tiny(seed: u64) -> TrainConfig {
    TrainConfig {
        id: "tiny".into(),
        seed,
        steps: 3_000,
        scenes: SceneConfig {
            cells: [12, 24],
            ..SceneConfig::default()
        },
        dqn: DqnConfig {
            hidden: vec![16],
            warmup: 200,
            buffer: 2_000,
            learn_q_n: true,
            ..DqnConfig::default()
        },
        ..TrainConfig::default()
    }
}

#[test]
fn same_config_and_seed_give_the_same_model_bytes() {
    let cancel = AtomicBool::new(false);
    let a = train(&tiny(5), &cancel, &mut |_| {}).unwrap();
    let b = train(&tiny(5), &cancel, &mut |_| {}).unwrap();
    let c = train(&tiny(6), &cancel, &mut |_| {}).unwrap();
    assert_eq!(a.q_s().to_onnx("t"), b.q_s().to_onnx("t"));
    assert_ne!(a.q_s().to_onnx("t"), c.q_s().to_onnx("t"));
    assert_eq!(a.steps, 3_000);
    assert!(a.updates > 0 && a.episodes > 0);
}

#[test]
fn q_n_plus_q_s_tracks_q_t_on_visited_states() {
    let mut cfg = tiny(2);
    cfg.steps = 20_000;
    cfg.dqn.hidden = vec![32, 32];
    // a long horizon, so that the values are large next to the per-step fitting noise of
    // three separately trained networks (with the shipped γ = 0.5, |Q_T| ≈ 0.8)
    cfg.dqn.gamma = 0.85;
    // four transitions per step: the same 2,000 steps of history as `tiny` had before
    cfg.dqn.buffer = 8_000;
    // plain queues: the decomposition is a property of the learner, and 20k steps of the full
    // training mix (bystanders, corridors, 0.05–1 m cells) leave three small networks too far
    // from converged to show it
    cfg.scenes = SceneConfig {
        cells: [12, 24],
        ..SceneConfig::plain()
    };
    let t = train(&cfg, &AtomicBool::new(false), &mut |_| {}).unwrap();
    let qn = t.q_n.as_ref().unwrap();
    // states an episode visits
    let mut sampler = SceneSampler::new(cfg.scenes.clone());
    let mut rng = StdRng::seed_from_u64(99);
    let mut obs = Vec::new();
    for _ in 0..20 {
        let (scene, start) = sampler.sample(&mut rng);
        let mut env = Env::new(&scene, start, 30, cfg.rewards, cfg.features);
        for k in 0..30 {
            let mut o = vec![0.0; hplsv::features::LAYOUT.dim];
            env.observe(&mut o);
            obs.extend(o);
            env.step(Action::ALL[k % 4]);
        }
    }
    let rows = obs.len() / hplsv::features::LAYOUT.dim;
    let (qt, qs, qn) = (
        t.q_t.forward(&obs, rows),
        t.q_s().forward(&obs, rows),
        qn.forward(&obs, rows),
    );
    let mean_abs = |v: &[f32]| v.iter().map(|x| x.abs()).sum::<f32>() / v.len() as f32;
    let gap: Vec<f32> = (0..qt.len()).map(|k| qn[k] + qs[k] - qt[k]).collect();
    // three separately trained approximators: the decomposition holds up to their error
    assert!(
        mean_abs(&gap) < 0.25 * mean_abs(&qt).max(1.0),
        "mean |Q_n + Q_s − Q_T| = {} vs mean |Q_T| = {}",
        mean_abs(&gap),
        mean_abs(&qt)
    );
}

#[test]
fn exported_model_round_trips_through_ort_and_is_written_atomically() {
    let rt = common::ort();
    let cfg = tiny(3);
    let t = train(&cfg, &AtomicBool::new(false), &mut |_| {}).unwrap();
    let card = hplsv::learn::card::card(&cfg, &t, serde_json::json!({"note": "test"}));
    let dir = common::temp_dir("export");
    let onnx = t.q_s().to_onnx("test");
    write_model(&dir, &card, &onnx).unwrap();
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "temporary files left behind: {names:?}");
    let m = Model::load(&dir.join("tiny.json"), &rt).unwrap();
    assert_eq!(m.card.training["steps"], 3_000);
    let obs: Vec<f32> = (0..10 * hplsv::features::LAYOUT.dim)
        .map(|k| (k % 7) as f32 * 0.3 - 1.0)
        .collect();
    let a = m.q_values(&obs, 10).unwrap();
    let b = t.q_s().forward(&obs, 10);
    assert!(!a.is_empty() && a.len() == b.len(), "lengths");
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5));
}

#[test]
fn an_ensemble_trains_each_member_as_its_own_run_and_exports_their_minimum() {
    let rt = common::ort();
    let mut cfg = tiny(4);
    cfg.ensemble = 2;
    let cancel = AtomicBool::new(false);
    let t = train(&cfg, &cancel, &mut |_| {}).unwrap();
    assert_eq!(t.q_s_members.len(), 2);
    // member k is exactly the single run with seed + k, whichever thread it ran on
    let solo = |seed| {
        train(&tiny(seed), &cancel, &mut |_| {})
            .unwrap()
            .q_s()
            .clone()
    };
    assert_eq!(t.q_s_members[0], solo(4));
    assert_eq!(t.q_s_members[1], solo(5));
    assert_eq!(t.q_s(), &t.q_s_members[0]);
    assert_eq!(
        t.onnx("t"),
        train(&cfg, &cancel, &mut |_| {}).unwrap().onnx("t")
    );
    // the exported graph computes the elementwise minimum, through ort
    let card = hplsv::learn::card::card(&cfg, &t, serde_json::json!({}));
    assert_eq!(
        card.training["ensemble"]["seeds"],
        serde_json::json!([4, 5])
    );
    let dir = common::temp_dir("ensemble");
    write_model(&dir, &card, &t.onnx("test")).unwrap();
    let m = Model::load(&dir.join("tiny.json"), &rt).unwrap();
    let rows = 50;
    let obs: Vec<f32> = (0..rows * hplsv::features::LAYOUT.dim)
        .map(|k| (k % 11) as f32 * 0.37 - 1.5)
        .collect();
    let via_ort = m.q_values(&obs, rows).unwrap();
    let want = hplsv::nn::min_forward(&t.q_s_members, &obs, rows);
    assert!(
        !via_ort.is_empty() && via_ort.len() == want.len(),
        "lengths"
    );
    assert!(via_ort.iter().zip(&want).all(|(x, y)| (x - y).abs() < 1e-5));
    // and it is not just one member: each is above the minimum somewhere
    for member in &t.q_s_members {
        let q = member.forward(&obs, rows);
        assert!(q.iter().zip(&want).any(|(x, y)| x - y > 1e-4));
    }
}

#[test]
fn every_shipped_training_config_parses_and_validates() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut n = 0;
    for dir in [root.clone(), root.join("ablations")] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                let text = std::fs::read_to_string(&p).unwrap();
                let c = TrainConfig::from_toml(&text)
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                c.validate()
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                n += 1;
            }
        }
    }
    assert!(n >= 7, "{n} configs read");
}

#[test]
fn bad_configs_are_refused_before_training() {
    for toml in [
        "steps = 0",
        "[dqn]\ngamma = 1.5",
        "[scenes]\nresolutions = []",
        "id = \"a b\"",
        "ensemble = 0",
        "ensemble = 9",
        "nonsense = 1",
        // tables only: an array of a table's fields in order is not that table
        "dqn = [[64, 64]]",
        "rewards = [1.0]",
    ] {
        let r = TrainConfig::from_toml(toml).and_then(|c| c.validate().map_err(|e| e.to_string()));
        assert!(r.is_err(), "{toml} was accepted");
    }
    assert!(
        TrainConfig::from_toml("steps = 10")
            .unwrap()
            .validate()
            .is_ok()
    );
}

#[test]
fn folding_the_input_scale_gives_the_same_outputs_on_raw_features() {
    let net = hplsv::nn::Mlp::seeded(&[hplsv::features::LAYOUT.dim, 8, 4], 1);
    let scale = hplsv::features::feature_scale();
    let raw: Vec<f32> = (0..hplsv::features::LAYOUT.dim)
        .map(|k| k as f32 * 0.37 - 3.0)
        .collect();
    assert_eq!(raw.len(), scale.len());
    let scaled: Vec<f32> = raw.iter().zip(&scale).map(|(x, s)| x * s).collect();
    let a = net.forward(&scaled, 1);
    let b = net.fold_input_scale(&scale).forward(&raw, 1);
    assert!(!a.is_empty() && a.len() == b.len(), "lengths");
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5));
}

/// A provider that prices nothing.
struct Free;

impl hplsv::social::CostProvider for Free {
    fn name(&self) -> &'static str {
        "free"
    }
    fn cache_key(&self, key: &mut Vec<u8>) {
        key.extend_from_slice(b"free");
    }
    fn build(
        &self,
        _: &hplsv::social::BuildInput<'_>,
    ) -> Result<hplsv::social::SocialCostMap, hplsv::social::ProviderError> {
        Ok(hplsv::social::SocialCostMap::empty())
    }
}

#[test]
fn entry_pricing_counts_the_moves_into_the_zone_and_how_they_are_priced() {
    use hplsv::learn::eval::{entry_pricing, sets};
    let sets = sets(7, 5);
    let oracle = entry_pricing(&hplsv::social::oracle::Oracle, &sets).unwrap();
    let free = entry_pricing(&Free, &sets).unwrap();
    let res: Vec<f64> = oracle.iter().map(|r| r.resolution).collect();
    // every resolution of the sets, coarse and fine, in order
    assert_eq!(res.first(), Some(&0.05));
    assert_eq!(res.last(), Some(&1.0));
    assert!(res.windows(2).all(|w| w[0] < w[1]), "{res:?}");
    // one row per resolution for both, so the loop below runs over every resolution
    assert_eq!(free.len(), oracle.len());
    assert!(oracle.len() >= 5, "{res:?}");
    for (o, f) in oracle.iter().zip(&free) {
        // the same moves, whatever the provider
        assert_eq!((o.resolution, o.moves), (f.resolution, f.moves));
        assert!(o.moves > 0);
        // the oracle prices every one of them at 1; a provider that prices nothing, at 0
        assert_eq!(
            (o.below_half_pct, o.below_fifth_pct, o.mean_cost),
            (0.0, 0.0, 1.0)
        );
        assert_eq!(
            (f.below_half_pct, f.below_fifth_pct, f.mean_cost),
            (100.0, 100.0, 0.0)
        );
    }
}

/// `scenes.other_norms` draws scenes of the norms a run does not train on, judged by the
/// trained norms' zones alone (so a walkers model sees queues and groups with no walker's zone
/// in them, and learns that nothing there is its norm's); at 0 it draws none.
#[test]
fn other_norms_scenes_are_drawn_and_judged_by_the_trained_norms_zone_alone() {
    let draw = |share: f64| {
        let cfg = SceneConfig {
            other_norms: share,
            ..SceneConfig::default()
        };
        let mut sampler = SceneSampler::for_scenarios(cfg, &["walkers"]);
        let mut rng = StdRng::seed_from_u64(5);
        (0..40)
            .map(|_| sampler.sample(&mut rng).0)
            .collect::<Vec<EnvScene>>()
    };
    // the walkers' generator always puts somebody walking; the queue's and the groups' do not
    let nobody_walks = |eps: &[EnvScene]| {
        eps.iter()
            .filter(|e| !e.judged.scene.people.iter().any(|p| p.is_walking()))
            .count()
    };
    assert_eq!(nobody_walks(&draw(0.0)), 0);
    let others = draw(1.0);
    assert_eq!(nobody_walks(&others), others.len());
    let queues = others
        .iter()
        .filter(|e| e.judged.scene.people.len() >= 2)
        .count();
    assert!(queues > 0, "some of the other norms' scenes have people");
    for e in &others {
        assert_eq!(e.judged.layer_names(), ["walkers"]);
        // the walkers' zone is empty there: every free cell is outside it
        let g = e.judged.grid.geometry;
        let inside = (0..g.height)
            .flat_map(|j| (0..g.width).map(move |i| (i, j)))
            .filter(|&(i, j)| e.judged.in_zone(State { i, j, h: 0 }))
            .count();
        assert_eq!(inside, 0);
    }
}

#[test]
fn every_shipped_recipe_is_a_valid_config() {
    // the ranges of config::bounds hold for every models/*.toml (the recipes users rerun)
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut seen = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let cfg = TrainConfig::from_toml(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
            cfg.validate()
                .unwrap_or_else(|e| panic!("{path:?}: {}: {}", e.field, e.message));
            seen += 1;
        }
    }
    assert!(seen >= 3, "{seen} recipes");
}

/// A run on `people-set` rows trains set networks end to end: every network begins with the
/// encoder `dqn.encoder` asks for, training moves the encoder's weights (its gradient reaches
/// it through the pooling), and the exported model loads under its card's layout and gives
/// through ONNX Runtime what the trained network computes on rows the trainer writes.
#[test]
fn a_set_layout_run_trains_and_exports_set_networks() {
    use hplsv::features::PeopleEgo;
    let rt = common::ort();
    let mut cfg = tiny(6);
    cfg.features = Layout::PeopleSet;
    cfg.dqn.encoder = vec![8, 8];
    let cancel = AtomicBool::new(false);
    let t = train(&cfg, &cancel, &mut |_| {}).unwrap();
    let q_s = t.q_s();
    let shape = Layout::PeopleSet.set_shape(2).unwrap();
    assert_eq!(q_s.set, Some(shape));
    assert_eq!(q_s.layers[0].w.ncols(), shape.per);
    assert_eq!(q_s.layers[1].w.nrows(), 8);
    // the seeded network the run began from (fold the same scale to compare like with like)
    let scale = hplsv::learn::train::feature_scale(Layout::PeopleSet);
    let start = hplsv::nn::Mlp::seeded_set(shape, &[8, 8], &cfg.dqn.hidden, 4, cfg.seed ^ 0x52)
        .fold_input_scale(&scale);
    assert_ne!(
        q_s.layers[0].w, start.layers[0].w,
        "the encoder never moved"
    );
    let card = hplsv::learn::card::card(&cfg, &t, serde_json::json!({}));
    assert_eq!(card.layout(), Layout::PeopleSet);
    let dir = common::temp_dir("set-run");
    write_model(&dir, &card, &t.onnx("test")).unwrap();
    let m = Model::load(&dir.join("tiny.json"), &rt).unwrap();
    let people: Vec<_> = (0..6)
        .map(|k| hplsv::scene::Person::at(0.4 * k as f64, 1.0 - 0.3 * k as f64, 0.5 * k as f64))
        .collect();
    let seen = PeopleEgo::new(hplsv::grid::Vec2::new(0.2, 0.1), &people);
    let d = Layout::PeopleSet.spec().dim;
    let rows = 40;
    let mut obs = vec![0.0f32; rows * d];
    for (k, row) in obs.chunks_exact_mut(d).enumerate() {
        let pos = hplsv::grid::Vec2::new(-2.0 + 0.1 * k as f64, 0.05 * k as f64);
        seen.write_set(pos, (k % 8) as f64 * std::f64::consts::FRAC_PI_4, 0.1, row);
    }
    let via_ort = m.q_values(&obs, rows).unwrap();
    let want = q_s.forward(&obs, rows);
    assert_eq!(via_ort.len(), want.len());
    assert!(via_ort.iter().zip(&want).all(|(x, y)| (x - y).abs() < 1e-4));
}

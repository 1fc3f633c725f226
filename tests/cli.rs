//! The `hplsv plan` command: the same code path as the API, with one-line errors.

mod common;

use std::process::Command;

use serde_json::Value;

fn hplsv(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hplsv"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("ORT_DYLIB_PATH", common::ort_dylib())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn plans_the_shipped_demo_scene() {
    for planner in ["astar", "proxemic", "oracle"] {
        let (code, out, err) = hplsv(&["plan", "examples/demo-30x30.json", "--planner", planner]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["found"], true);
        assert_eq!(v["planner"], planner);
        let last = v["path"].as_array().unwrap().last().unwrap().clone();
        assert_eq!(
            (last["x"].as_f64(), last["y"].as_f64()),
            (Some(15.5), Some(15.5))
        );
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = common::temp_dir("cli");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"map": {"width": 10, "height": 10, "resolution": 0}, "start": {"x": 1, "y": 1, "yaw": 0}, "goal": {"x": 5, "y": 5}}"#).unwrap();
    let (code, out, err) = hplsv(&["plan", bad.to_str().unwrap(), "--planner", "astar"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("map.resolution"), "{err}");

    let (code, _, err) = hplsv(&["plan", "does-not-exist.json"]);
    assert_eq!(code, 2);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("cannot read"), "{err}");

    let (code, _, err) = hplsv(&["plan", "examples/demo-30x30.json", "--planner", "dijkstra"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown planner"), "{err}");
}

#[test]
fn openapi_command_prints_the_committed_document() {
    let (code, out, _) = hplsv(&["openapi"]);
    assert_eq!(code, 0);
    assert_eq!(out, include_str!("../openapi/openapi.json"));
}

#[test]
fn models_lists_pins_and_deletes_offline() {
    let dir = common::temp_dir("cli-models");
    common::write_test_model(&dir, "first", 1);
    common::write_test_model(&dir, "second", 2);
    let d = dir.to_str().unwrap();
    let (code, out, err) = hplsv(&["models", "list", "--models-dir", d]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<&str>> = out.lines().map(|l| l.split('\t').collect()).collect();
    assert_eq!(rows.len(), 2, "{out}");
    assert_eq!(rows[0][..2], ["first", "default"]);
    assert_eq!(rows[1][..2], ["second", "candidate"]);
    assert_eq!(rows[0][2].len(), 64, "a SHA-256 in hex: {out}");

    let (code, _, err) = hplsv(&["models", "delete", "first", "--models-dir", d]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("hplsv: ") && err.contains("default"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    let (code, _, err) = hplsv(&["models", "set-default", "second", "--models-dir", d]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = hplsv(&["models", "delete", "first", "--models-dir", d]);
    assert_eq!(code, 0, "{err}");
    let (_, out, _) = hplsv(&["models", "list", "--models-dir", d]);
    assert_eq!(out.lines().count(), 1);
    assert!(out.starts_with("second\tdefault\t"), "{out}");
    let (code, _, err) = hplsv(&["models", "set-default", "nope", "--models-dir", d]);
    assert_eq!(code, 2);
    assert!(err.contains("nope"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
    // the shipped store: the groups' and walkers' defaults are defaults, not candidates
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/models");
    let (code, out, err) = hplsv(&["models", "list", "--models-dir", shipped]);
    assert_eq!(code, 0, "{err}");
    let role = |id: &str| {
        out.lines()
            .find(|l| l.starts_with(&format!("{id}\t")))
            .and_then(|l| l.split('\t').nth(1))
            .unwrap_or_else(|| panic!("{id} not listed: {out}"))
            .to_string()
    };
    assert_eq!(role("queue-v9"), "default");
    assert_eq!(role("groups-set-v1"), "default(groups)");
    assert_eq!(role("walkers-cell-v1"), "default(walkers)");
    assert_eq!(role("walkers-v5"), "candidate");
}

#[test]
fn eval_on_people_who_move_judges_every_planner_beside_the_clairvoyant_bound() {
    // a simulated crowd that reacts to the robot, and a recorded file in the benchmark's format
    let dir = common::temp_dir("cli-people");
    let file = dir.join("two.txt");
    let mut rows = String::new();
    for f in (0..400).step_by(10) {
        let t = f as f64 * 0.04;
        // one walks +x at 1 m/s along y = 5, one walks −y along x = 8, two stand
        rows.push_str(&format!("{f}\t1.0\t{:.2}\t5.0\n", t));
        rows.push_str(&format!("{f}\t2.0\t8.0\t{:.2}\n", 14.0 - t));
        rows.push_str(&format!("{f}\t3.0\t3.0\t9.0\n{f}\t4.0\t12.0\t2.0\n"));
    }
    std::fs::write(&file, rows).unwrap();
    for src in ["crowd", file.to_str().unwrap()] {
        let (code, out, err) = hplsv(&[
            "eval",
            "--people",
            src,
            "--per-set",
            "4",
            "--speeds",
            "0.8",
            "--planners",
            "astar,oracle",
            "--seed",
            "3",
            "--split",
            "dev",
        ]);
        assert_eq!(code, 0, "{src}: {err}");
        assert!(err.contains("dev cases"), "{err}");
        // stderr is not a terminal here: plain progress lines, ending with the total
        assert!(
            err.lines()
                .any(|l| l.starts_with("eval ") && l.contains("plans (100 %)")),
            "{err}"
        );
        let planners: Vec<&str> = out
            .lines()
            .skip(2)
            .map(|l| l.split('|').nth(3).unwrap().trim())
            .collect();
        assert_eq!(
            planners,
            [
                "astar",
                "oracle",
                "astar (space-time)",
                "oracle (space-time)",
                "clairvoyant (space-time oracle, true futures)"
            ],
            "{src}: {out}"
        );
        // every row planned its cases
        for l in out.lines().skip(2) {
            let found: f64 = l.split('|').nth(5).unwrap().trim().parse().unwrap();
            assert!(found > 0.0, "{l}");
        }
    }
    // --closed-loop: the robot's loop on the same cases, plain A* frozen and each planner in
    // space-time, every episode replanning
    let (code, out, err) = hplsv(&[
        "eval",
        "--people",
        file.to_str().unwrap(),
        "--per-set",
        "3",
        "--speeds",
        "0.8",
        "--planners",
        "astar,oracle",
        "--seed",
        "3",
        "--split",
        "dev",
        "--closed-loop",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.lines()
            .any(|l| l.contains("closed loop") && l.contains("episodes (100 %)")),
        "{err}"
    );
    let rows: Vec<Vec<&str>> = out
        .lines()
        .skip(2)
        .map(|l| l.split('|').map(str::trim).collect())
        .collect();
    let names: Vec<&str> = rows.iter().map(|r| r[3]).collect();
    assert_eq!(
        names,
        ["astar", "astar (space-time)", "oracle (space-time)"],
        "{out}"
    );
    for r in &rows {
        let replans: usize = r[16].parse().unwrap();
        assert!(replans >= 3, "every episode replans: {r:?}");
    }
    // --quiet: the table, and no progress
    let (code, out, err) = hplsv(&[
        "eval",
        "--people",
        "crowd",
        "--per-set",
        "2",
        "--speeds",
        "0.8",
        "--planners",
        "astar",
        "--split",
        "dev",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().count() > 2, "{out}");
    assert!(!err.contains("plans ("), "{err}");
    for (args, says) in [
        (
            vec!["--people", "crowd", "--split", "later"],
            "unknown split",
        ),
        (vec!["--people", "nowhere.txt"], "cannot read"),
        (
            vec!["--people", "crowd", "--params", "{\"walkrs\": {}}"],
            "params.walkrs",
        ),
        (vec!["--people", "crowd", "--speeds", "0"], "--speeds"),
        (vec!["--closed-loop"], "--people"),
        (
            vec!["--people", "crowd", "--closed-loop", "--replan-s", "0.01"],
            "--replan-s",
        ),
        // numbers out of bounds, checked up front (every plan would fail, reported as not
        // found), on the norm sets and with people who move
        (vec!["--params", "{\"c_floor\": 5}"], "params.c_floor"),
        (vec!["--k-thresh", "2"], "params.k_thresh"),
        (
            vec!["--people", "crowd", "--params", "{\"w\": -1}"],
            "params.w",
        ),
    ] {
        let mut all = vec!["eval"];
        all.extend(args);
        let (code, _, err) = hplsv(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(says), "{all:?}: {err}");
    }
}

/// A set model in the graph the exporter wrote before it encoded only the people present
/// (every block encoded, then masked): two members, an [8] encoder and an [8] trunk, written by
/// the exporter of commit 336e73f.
const OLD_SET_GRAPH: &str = "tests/fixtures/set-graph-before-present-only.onnx";

/// A card for the fixture, as the shipped set model's with the fixture's encoder.
fn old_set_card(dir: &std::path::Path, onnx: &[u8], encoder: &[usize]) {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut card: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{root}/models/groups-set-v1.json")).unwrap(),
    )
    .unwrap();
    card["id"] = "tiny-set".into();
    card["onnx"] = "tiny-set.onnx".into();
    card["onnx_sha256"] = hplsv::model::sha256_hex(onnx).into();
    card["training"]["config"]["dqn"]["encoder"] = serde_json::json!(encoder);
    card["training"]["config"]["dqn"]["hidden"] = serde_json::json!([8]);
    std::fs::write(
        dir.join("tiny-set.json"),
        serde_json::to_vec_pretty(&card).unwrap(),
    )
    .unwrap();
    std::fs::write(dir.join("tiny-set.onnx"), onnx).unwrap();
    std::fs::write(dir.join("DEFAULT"), "tiny-set\n").unwrap();
}

#[test]
fn reexport_writes_an_old_set_graph_anew_computing_the_same_values() {
    use hplsv::features::{LAYOUT_SET, PeopleEgo};
    use hplsv::grid::Vec2;
    use hplsv::model::{Model, ModelCard, QsModel};
    use hplsv::scene::Person;
    let root = env!("CARGO_MANIFEST_DIR");
    let old = std::fs::read(format!("{root}/{OLD_SET_GRAPH}")).unwrap();
    let dir = common::temp_dir("cli-reexport");
    let d = dir.to_str().unwrap();
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();

    // a card whose encoder is not the file's: refused, nothing written
    old_set_card(&dir, &old, &[8, 8]);
    let (code, _, err) = hplsv(&["models", "reexport", "tiny-set", "--models-dir", d]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("encoder layers"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_eq!(read("tiny-set.onnx"), old);

    // a file that is not the card's: refused, nothing written
    let mut tampered = old.clone();
    *tampered.last_mut().unwrap() ^= 1;
    old_set_card(&dir, &old, &[8]);
    std::fs::write(dir.join("tiny-set.onnx"), &tampered).unwrap();
    let (code, _, err) = hplsv(&["models", "reexport", "tiny-set", "--models-dir", d]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("onnx_sha256"), "{err}");
    assert_eq!(read("tiny-set.onnx"), tampered);

    // the old graph, rewritten: a new file, the card's hash follows, the model loads
    old_set_card(&dir, &old, &[8]);
    let card_before: Value = serde_json::from_slice(&read("tiny-set.json")).unwrap();
    let (code, out, err) = hplsv(&["models", "reexport", "tiny-set", "--models-dir", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("rewrote "), "{out}");
    let new = read("tiny-set.onnx");
    assert_ne!(new, old);
    let card: ModelCard = serde_json::from_slice(&read("tiny-set.json")).unwrap();
    assert_eq!(
        card.onnx_sha256.as_deref(),
        Some(hplsv::model::sha256_hex(&new).as_str())
    );
    let mut card_after: Value = serde_json::from_slice(&read("tiny-set.json")).unwrap();
    card_after["onnx_sha256"] = card_before["onnx_sha256"].clone();
    assert_eq!(card_after, card_before, "only the card's hash changed");
    let (_, listed, _) = hplsv(&["models", "list", "--models-dir", d]);
    assert!(
        listed.starts_with("tiny-set\t"),
        "loads, not refused: {listed}"
    );

    // both files give the same Q-values on real rows, with 0 to 20 people about
    let rt = common::ort();
    let open = |bytes: &[u8]| {
        let mut c = card.clone();
        c.onnx_sha256 = None;
        Model::from_bytes(c, bytes, &rt).unwrap()
    };
    let (before, after) = (open(&old), open(&new));
    let mut obs = Vec::new();
    let mut rows = 0;
    for n in [0usize, 1, 3, 8, 16, 20] {
        let people: Vec<Person> = (0..n)
            .map(|k| Person::at(-2.0 + 0.45 * k as f64, 1.0 - 0.2 * k as f64, 0.3 * k as f64))
            .collect();
        let seen = PeopleEgo::new(Vec2::new(3.0, 0.5), &people);
        for c in 0..30 {
            let mut row = vec![0.0f32; HEADINGS_ROWS * LAYOUT_SET.dim];
            seen.write_set_cell(Vec2::new(-3.0 + 0.2 * c as f64, 0.4), 0.1, &mut row);
            obs.extend(row);
            rows += HEADINGS_ROWS;
        }
    }
    let (a, b) = (
        before.q_values(&obs, rows).unwrap(),
        after.q_values(&obs, rows).unwrap(),
    );
    assert_eq!(a.len(), rows * 4);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-5, "largest difference {worst}");
    assert!(
        a.iter().any(|&v| v != a[0]),
        "the values vary with the rows"
    );

    // and once more: already today's graph, nothing written
    let (code, out, err) = hplsv(&["models", "reexport", "tiny-set", "--models-dir", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("nothing written"), "{out}");
    assert_eq!(read("tiny-set.onnx"), new);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A cell's set rows: one per heading.
const HEADINGS_ROWS: usize = 8;

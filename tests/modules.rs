//! The module graph: which top-level modules of `server/` import which (`crate::<module>`
//! paths, comments aside), checked against an allow-list so that the graph stays a DAG and a
//! new edge is a decision, not an accident.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Every allowed edge, module → what it may import. Lower modules first: nothing here imports
/// a module listed above it.
const ALLOWED: &[(&str, &[&str])] = &[
    ("geometry", &[]),
    ("strict", &[]),
    ("cancel", &[]),
    ("scene", &["geometry", "strict"]),
    ("range", &["scene"]),
    ("costmap", &["geometry"]),
    ("grid", &["costmap", "geometry", "scene"]),
    ("lattice", &["grid"]),
    ("landmarks", &["grid", "lattice"]),
    ("heuristic", &["grid", "landmarks", "lattice"]),
    ("search", &["cancel", "heuristic", "lattice"]),
    ("spacetime", &["grid", "heuristic", "lattice", "search"]),
    ("predict", &["scene"]),
    ("progress", &[]),
    ("features", &["grid", "lattice", "nn", "scene"]),
    (
        "scenario",
        &["features", "grid", "lattice", "range", "scene", "strict"],
    ),
    (
        "scenes",
        &[
            "geometry", "grid", "lattice", "predict", "scenario", "scene", "strict",
        ],
    ),
    ("nn", &[]),
    ("model", &["features", "lattice", "nn", "scenario"]),
    (
        "social",
        &[
            "cancel", "features", "grid", "lattice", "model", "scenario", "scene", "search",
        ],
    ),
    ("floorplan", &["grid", "heuristic", "scene"]),
    ("mapio", &["scene", "strict"]),
    ("maps", &["mapio", "model", "scene"]),
    (
        "planner",
        &[
            "cancel",
            "costmap",
            "grid",
            "heuristic",
            "landmarks",
            "lattice",
            "model",
            "predict",
            "range",
            "scenario",
            "scene",
            "search",
            "social",
            "spacetime",
            "strict",
        ],
    ),
    (
        "learn",
        &[
            "cancel", "features", "geometry", "grid", "lattice", "model", "nn", "planner",
            "predict", "progress", "range", "scenario", "scene", "scenes", "social", "strict",
        ],
    ),
    (
        "http",
        &[
            "cancel", "features", "learn", "mapio", "maps", "model", "planner", "range",
            "scenario", "scene", "scenes", "strict",
        ],
    ),
    // the ROS 2 node: a front end beside http, on the planner (model: its tests' empty registry)
    ("ros", &["cancel", "model", "planner", "scene"]),
    (
        "cli",
        &[
            "http", "learn", "mapio", "maps", "model", "planner", "progress", "ros", "scenario",
            "scenes", "social",
        ],
    ),
];

/// The module of a source file under `server/` (its first path component), `None` for the
/// crate root and the binary.
fn module_of(rel: &Path) -> Option<String> {
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// The `crate::<module>` paths of a source, outside `//` comments.
fn imports(src: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in src.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// The module graph of the sources under `dir`.
fn graph(dir: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("server/ is readable") {
            let p = e.expect("an entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let Some(m) = module_of(p.strip_prefix(dir).expect("under dir")) else {
                    continue;
                };
                let src = std::fs::read_to_string(&p).expect("a source file");
                let deps = g.entry(m.clone()).or_default();
                deps.extend(imports(&src).into_iter().filter(|d| *d != m));
            }
        }
    }
    g
}

/// A cycle of the graph, if it has one.
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        u: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(u.to_string(), 1);
        path.push(u.to_string());
        for v in g.get(u).into_iter().flatten() {
            match state.get(v.as_str()) {
                Some(1) => {
                    let at = path.iter().position(|p| p == v).expect("on the path");
                    let mut c = path[at..].to_vec();
                    c.push(v.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(v, g, state, path) {
                        return Some(c);
                    }
                }
            }
        }
        path.pop();
        state.insert(u.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for u in g.keys() {
        if !state.contains_key(u.as_str())
            && let Some(c) = visit(u, g, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

fn allowed() -> BTreeMap<String, BTreeSet<String>> {
    ALLOWED
        .iter()
        .map(|(m, deps)| (m.to_string(), deps.iter().map(|d| d.to_string()).collect()))
        .collect()
}

#[test]
fn every_import_between_modules_is_on_the_allow_list_and_the_graph_is_a_dag() {
    let g = graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("server"));
    assert!(g.len() >= 15, "modules found: {:?}", g.keys());
    let allow = allowed();
    let mut unlisted = Vec::new();
    for (m, deps) in &g {
        let ok = allow.get(m);
        for d in deps {
            if !ok.is_some_and(|o| o.contains(d)) {
                unlisted.push(format!("{m} -> {d}"));
            }
        }
    }
    assert!(
        unlisted.is_empty(),
        "imports not on the allow-list in tests/modules.rs (add them only if the graph stays a DAG): {unlisted:?}"
    );
    assert_eq!(cycle(&allow), None, "the allow-list itself has a cycle");
    assert_eq!(cycle(&g), None);
}

#[test]
fn the_checks_catch_a_cycle_and_an_unlisted_import() {
    // the cycle finder on a graph with one, and without
    let mut g = allowed();
    assert_eq!(cycle(&g), None);
    g.get_mut("scene").unwrap().insert("planner".into());
    let c = cycle(&g).expect("scene -> planner closes a cycle");
    assert_eq!(c.first(), c.last());
    assert!(c.contains(&"scene".to_string()) && c.contains(&"planner".to_string()));
    // the import reader: paths in code count, paths in comments do not
    let src =
        "use crate::grid::Vec2;\nlet x = crate::scenario::all(); // crate::learn\n/// crate::http";
    let found: Vec<String> = imports(src).into_iter().collect();
    assert_eq!(found, ["grid", "scenario"]);
    assert_eq!(
        module_of(Path::new("planner/api.rs")).as_deref(),
        Some("planner")
    );
    assert_eq!(module_of(Path::new("grid.rs")).as_deref(), Some("grid"));
    assert_eq!(module_of(Path::new("lib.rs")), None);
}

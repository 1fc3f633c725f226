//! The module graph in layers: which top-level modules of `server/` import which (`crate::…`
//! paths, grouped `use crate::{…}` imports included, comments aside). A module may import any
//! module of a lower layer; within its own layer only the edges listed in `SIDEWAYS`, each a
//! decision and each still used; never a higher layer. Inside a module, its files (beside the
//! module's own `mod.rs`, its facade) import each other without a cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, lowest first, and their modules.
const LAYERS: &[(&str, &[&str])] = &[
    (
        "core (geometry, grids, search, prediction)",
        &[
            "geometry",
            "strict",
            "cancel",
            "progress",
            "registry",
            "nn",
            "scene",
            "range",
            "predict",
            "costmap",
            "mapio",
            "grid",
            "lattice",
            "landmarks",
            "heuristic",
            "search",
            "spacetime",
            "floorplan",
        ],
    ),
    (
        "norms (zones, features, training scenes)",
        &["features", "scenario", "scenes"],
    ),
    ("learned (models, social costs)", &["model", "social"]),
    (
        "service (planning, maps, training)",
        &["planner", "maps", "learn"],
    ),
    ("apps (HTTP, ROS 2, CLI)", &["http", "ros", "cli"]),
];

/// The imports allowed within a layer, importer → imported (they too must form a DAG).
const SIDEWAYS: &[(&str, &str)] = &[
    // core
    ("scene", "geometry"),
    ("scene", "strict"),
    ("range", "scene"),
    ("predict", "scene"),
    ("costmap", "geometry"),
    ("mapio", "scene"),
    ("mapio", "strict"),
    ("grid", "costmap"),
    ("grid", "geometry"),
    ("grid", "scene"),
    ("lattice", "grid"),
    ("landmarks", "grid"),
    ("landmarks", "lattice"),
    ("heuristic", "grid"),
    ("heuristic", "landmarks"),
    ("heuristic", "lattice"),
    ("search", "cancel"),
    ("search", "heuristic"),
    ("search", "lattice"),
    ("spacetime", "grid"),
    ("spacetime", "heuristic"),
    ("spacetime", "lattice"),
    ("spacetime", "search"),
    ("floorplan", "grid"),
    ("floorplan", "heuristic"),
    ("floorplan", "scene"),
    // norms: a norm's zone reads the features; training scenes are built from the zones
    ("scenario", "features"),
    ("scenes", "scenario"),
    // learned: the learned social cost runs a model
    ("social", "model"),
    // service: training evaluates with the planner
    ("learn", "planner"),
    // apps: the CLI starts the HTTP server and the ROS node
    ("cli", "http"),
    ("cli", "ros"),
];

/// The layer of each module, by index into `LAYERS`.
fn layer_of() -> BTreeMap<&'static str, usize> {
    let mut out = BTreeMap::new();
    for (i, (_, mods)) in LAYERS.iter().enumerate() {
        for m in *mods {
            assert!(out.insert(*m, i).is_none(), "{m} is in two layers");
        }
    }
    out
}

/// The module of a source file under `server/` (its first path component), `None` for the
/// crate root and the binary.
fn module_of(rel: &Path) -> Option<String> {
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// A source without its `//` comments (doc comments included), lines kept.
fn code_of(src: &str) -> String {
    src.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn ident(s: &str) -> String {
    s.trim_start()
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The first path segment after each `prefix` in `code` (`prefix` `crate::` gives the
/// top-level modules named): `prefix::a::…` gives `a`, `prefix::{a::x, b::{y, z}, c}` gives
/// `a`, `b` and `c`, across lines.
fn segments_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        // `super::` inside `super::super::` or `crate::` inside `$crate::`: not ours
        let head = &rest[..at];
        let before = head.chars().last();
        rest = &rest[at + prefix.len()..];
        if head.ends_with("::")
            || before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$')
        {
            continue;
        }
        let trimmed = rest.trim_start();
        if let Some(group) = trimmed.strip_prefix('{') {
            // the group's top-level items
            let mut depth = 0usize;
            let mut item_start = true;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && !c.is_whitespace() => {
                        item_start = false;
                        let name = ident(&group[i..]);
                        if !name.is_empty() {
                            out.insert(name);
                        }
                    }
                    _ => {}
                }
            }
        } else {
            let name = ident(trimmed);
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// The top-level modules a source imports.
fn imports(src: &str) -> BTreeSet<String> {
    segments_after(&code_of(src), "crate::")
        .into_iter()
        .filter(|n| n.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        .collect()
}

/// The sibling files a file of module `module` imports: `super::x` and `crate::module::x`
/// where `x` is one of `siblings`.
fn sibling_imports(src: &str, module: &str, siblings: &BTreeSet<String>) -> BTreeSet<String> {
    let code = code_of(src);
    let mut names = segments_after(&code, "super::");
    names.extend(segments_after(&code, &format!("crate::{module}::")));
    names.into_iter().filter(|n| siblings.contains(n)).collect()
}

/// The module graph of the sources under `dir`, and each module's inner graph of its files.
type Graph = BTreeMap<String, BTreeSet<String>>;

fn graphs(dir: &Path) -> (Graph, BTreeMap<String, Graph>) {
    let mut g: Graph = BTreeMap::new();
    let mut inner: BTreeMap<String, Graph> = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("server/ is readable") {
            let p = e.expect("an entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(dir).expect("under dir");
                let Some(m) = module_of(rel) else {
                    continue;
                };
                let src = std::fs::read_to_string(&p).expect("a source file");
                let deps = g.entry(m.clone()).or_default();
                deps.extend(imports(&src).into_iter().filter(|d| *d != m));
                // a file of a module directory other than its facade
                let file = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
                if rel.components().count() == 2 && file != "mod" {
                    let siblings: BTreeSet<String> = std::fs::read_dir(p.parent().unwrap())
                        .unwrap()
                        .filter_map(|e| {
                            let e = e.ok()?.path();
                            let stem = e.file_stem()?.to_str()?.to_string();
                            (stem != "mod" && stem != file).then_some(stem)
                        })
                        .collect();
                    inner
                        .entry(m.clone())
                        .or_default()
                        .entry(file.to_string())
                        .or_default()
                        .extend(sibling_imports(&src, &m, &siblings));
                }
            }
        }
    }
    (g, inner)
}

/// A cycle of the graph, if it has one.
fn cycle(g: &Graph) -> Option<Vec<String>> {
    fn visit(
        u: &str,
        g: &Graph,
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

/// What is wrong with graph `g` under `layers` and `sideways`: modules in no layer, upward
/// imports, same-layer imports not listed, listed ones no longer used, cycles.
fn problems(g: &Graph, layers: &BTreeMap<&str, usize>, sideways: &[(&str, &str)]) -> Vec<String> {
    let name = |i: usize| LAYERS[i].0;
    let below = |i: usize| {
        let names: Vec<&str> = (0..i).map(|j| LAYERS[j].0).collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        }
    };
    let mut out = Vec::new();
    let mut used = BTreeSet::new();
    for (m, deps) in g {
        let Some(&lm) = layers.get(m.as_str()) else {
            out.push(format!(
                "`{m}` is in no layer: add it to LAYERS in tests/modules.rs"
            ));
            continue;
        };
        for d in deps {
            let Some(&ld) = layers.get(d.as_str()) else {
                continue;
            };
            if ld > lm {
                out.push(format!(
                    "`{m}` ({}) imports `{d}` ({}), a higher layer: {} may import only its own layer's listed edges and the layers below ({})",
                    name(lm),
                    name(ld),
                    name(lm),
                    below(lm)
                ));
            } else if ld == lm {
                if sideways.contains(&(m.as_str(), d.as_str())) {
                    used.insert((m.clone(), d.clone()));
                } else {
                    out.push(format!(
                        "`{m}` imports `{d}` in its own layer ({}): list (\"{m}\", \"{d}\") in SIDEWAYS if that stays a DAG, or move the shared part down",
                        name(lm)
                    ));
                }
            }
        }
    }
    for (m, d) in sideways {
        if !used.contains(&(m.to_string(), d.to_string())) {
            out.push(format!(
                "SIDEWAYS lists (\"{m}\", \"{d}\"), which no import uses any more: remove it"
            ));
        }
    }
    let mut side: Graph = BTreeMap::new();
    for (m, d) in sideways {
        side.entry(m.to_string()).or_default().insert(d.to_string());
    }
    if let Some(c) = cycle(&side) {
        out.push(format!("SIDEWAYS has a cycle: {}", c.join(" -> ")));
    }
    if let Some(c) = cycle(g) {
        out.push(format!("the module graph has a cycle: {}", c.join(" -> ")));
    }
    out
}

#[test]
fn modules_import_only_below_their_layer_or_as_listed_and_files_without_cycles() {
    let (g, inner) = graphs(&Path::new(env!("CARGO_MANIFEST_DIR")).join("server"));
    assert!(g.len() >= 15, "modules found: {:?}", g.keys());
    // the inner graphs were read: http's files import each other
    assert!(
        inner
            .get("http")
            .is_some_and(|h| h.values().any(|d| !d.is_empty())),
        "{inner:?}"
    );
    let mut found = problems(&g, &layer_of(), SIDEWAYS);
    for (m, files) in &inner {
        if let Some(c) = cycle(files) {
            found.push(format!(
                "a cycle among the files of `{m}`: {} (move what both need into a file of its own)",
                c.join(" -> ")
            ));
        }
    }
    assert!(found.is_empty(), "\n{}", found.join("\n"));
}

#[test]
fn the_checks_catch_upward_unlisted_and_stale_edges_and_cycles() {
    let layers = layer_of();
    let mut g: Graph = BTreeMap::new();
    let mut add = |m: &str, d: &str| {
        g.entry(m.into()).or_default().insert(d.into());
    };
    add("grid", "geometry");
    add("social", "planner");
    add("planner", "maps");
    add("http", "planner");
    add("floorplan", "grid");
    let p = problems(&g, &layers, &[("grid", "geometry"), ("scene", "strict")]);
    let has = |s: &str| p.iter().any(|x| x.contains(s));
    // an upward edge, named with the layers it may use
    assert!(
        has("`social` (learned (models, social costs)) imports `planner` (service"),
        "{p:?}"
    );
    assert!(has("the layers below (core"), "{p:?}");
    // a same-layer edge not listed
    assert!(has("`planner` imports `maps` in its own layer"), "{p:?}");
    assert!(has("`floorplan` imports `grid`"), "{p:?}");
    // a listed edge nothing uses
    assert!(has("SIDEWAYS lists (\"scene\", \"strict\")"), "{p:?}");
    // the listed and downward edges are fine
    assert!(!has("`grid` imports") && !has("`http`"), "{p:?}");
    // a module in no layer
    let mut g2 = g.clone();
    g2.entry("newthing".into()).or_default();
    assert!(
        problems(&g2, &layers, &[])
            .iter()
            .any(|x| x.contains("`newthing` is in no layer"))
    );
    // a cycle in the listed edges
    let p = problems(
        &BTreeMap::new(),
        &layers,
        &[("grid", "lattice"), ("lattice", "grid")],
    );
    assert!(
        p.iter().any(|x| x.contains("SIDEWAYS has a cycle")),
        "{p:?}"
    );

    // the import reader: plain, grouped (nested, across lines) paths count; comments do not
    let src = "use crate::grid::Vec2;\nuse crate::{\n    lattice::Motion,\n    search::{astar, Found},\n    cancel,\n};\nlet x = crate::scenario::all(); // crate::learn\n/// crate::http\nmacro_rules! m { () => { $crate::ros::x } }";
    let found: Vec<String> = imports(src).into_iter().collect();
    assert_eq!(found, ["cancel", "grid", "lattice", "scenario", "search"]);
    // sibling imports, for the cycles inside a module
    let sib: BTreeSet<String> = ["train", "error", "auth"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let src = "use super::{auth::Admin, error::{ApiError, Problem}};\nlet s = crate::http::train::schema();\nuse super::AppState;\nuse super::super::train;";
    let found: Vec<String> = sibling_imports(src, "http", &sib).into_iter().collect();
    assert_eq!(found, ["auth", "error", "train"]);
    let mut files: Graph = BTreeMap::new();
    files
        .entry("openapi".into())
        .or_default()
        .insert("train".into());
    files
        .entry("train".into())
        .or_default()
        .insert("openapi".into());
    assert!(cycle(&files).is_some());
    assert_eq!(
        module_of(Path::new("planner/api.rs")).as_deref(),
        Some("planner")
    );
    assert_eq!(module_of(Path::new("grid.rs")).as_deref(), Some("grid"));
    assert_eq!(module_of(Path::new("lib.rs")), None);
}

/// Every source file of `server/`, with its text.
fn sources() -> Vec<(std::path::PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("server");
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("server/ is readable") {
            let p = e.expect("an entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let src = std::fs::read_to_string(&p).expect("a source file");
                out.push((p, src));
            }
        }
    }
    out
}

/// A file that grows past 600 lines holds several concerns: split it along them.
#[test]
fn no_source_file_is_over_600_lines() {
    let files = sources();
    assert!(files.len() > 100);
    let long: Vec<String> = files
        .iter()
        .filter(|(_, s)| s.lines().count() > 600)
        .map(|(p, s)| format!("{} ({} lines)", p.display(), s.lines().count()))
        .collect();
    assert!(long.is_empty(), "over 600 lines: {long:?}");
}

/// A plan's stages each have a file named after it, `PlanService` is implemented in the
/// module's facade alone (no stage is a method hidden in a sibling behind `use super::*`), and
/// the route calls the stages in their order.
#[test]
fn the_plan_pipeline_is_one_file_per_stage_called_in_order() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("server/planner");
    for stage in [
        "request", "check", "scene", "choose", "costs", "search", "keep", "respond", "response",
    ] {
        assert!(
            dir.join(format!("{stage}.rs")).is_file(),
            "planner/{stage}.rs"
        );
    }
    let mut files = 0;
    for (p, src) in sources() {
        if !p.starts_with(&dir) {
            continue;
        }
        files += 1;
        let code = code_of(&src);
        // at the top of a file: a stage reading everything of its parent (a test module's own
        // `use super::*` is its business)
        assert!(
            !code.lines().any(|l| l.starts_with("use super::*")),
            "{}: use super::*",
            p.display()
        );
        if p.file_name().is_some_and(|f| f != "mod.rs") || p.parent() != Some(dir.as_path()) {
            assert!(
                !code.contains("impl PlanService"),
                "{}: a stage written as a PlanService method",
                p.display()
            );
        }
    }
    assert!(files >= 8);
    let facade = code_of(&std::fs::read_to_string(dir.join("mod.rs")).unwrap());
    let route = &facade[facade.find("fn plan_running").expect("the route")..];
    let mut at = 0;
    for call in [
        "check::check(",
        "scene::robot_grid(",
        "ReadScene::new(",
        "choose::choose(",
        ".prepare(",
        "search::search(",
        "respond::response(",
    ] {
        let k = route[at..]
            .find(call)
            .unwrap_or_else(|| panic!("the route calls {call} after the stage before it"));
        at += k + call.len();
    }
}

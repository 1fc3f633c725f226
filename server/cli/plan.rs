//! `hplsv plan`: one scene file planned and printed as JSON (the same code path as
//! `POST /v1/plan`).

use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;

use crate::http::{self};
use crate::model::ModelRegistry;
use crate::model::cli::{ModelArgs, registry};
use crate::planner::{PlanRequest, PlanService, PlannerKind};

use super::{LimitArgs, init_tracing, parse_planner};

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scene file: a JSON plan request (map, start, goal, people and optionally planner, model,
    /// params). With --map it must not have a map of its own.
    pub scene: PathBuf,
    /// A ROS map_server map (YAML naming a PGM or PNG image) to plan on instead of the scene's.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Directory of stored maps, for a scene whose map is {"name": …} (as the server's --maps-dir).
    #[arg(long, env = "HPLSV_MAPS_DIR")]
    pub maps_dir: Option<PathBuf>,
    /// Also print the path as nav_msgs/Path (and with --cost-map the grid as an OccupancyGrid).
    #[arg(long)]
    pub nav_msgs: bool,
    /// Planner, overriding the file's: astar, proxemic, oracle or hplsv.
    #[arg(long, value_parser = parse_planner)]
    pub planner: Option<PlannerKind>,
    /// Model id for hplsv, overriding the file's.
    #[arg(long)]
    pub model: Option<String>,
    /// Social weight w, overriding the file's.
    #[arg(long)]
    pub w: Option<f64>,
    /// Include the per-cell cost map in the output.
    #[arg(long)]
    pub cost_map: bool,
    #[command(flatten)]
    pub models: ModelArgs,
    #[command(flatten)]
    pub limits: LimitArgs,
}

/// `hplsv plan`: the scene read, planned and printed.
pub(super) fn plan(a: PlanArgs) -> Result<(), String> {
    init_tracing("warn", false);
    if a.scene
        .extension()
        .is_some_and(|x| x == "yaml" || x == "yml")
    {
        return Err(format!(
            "{} looks like a map_server map: plan on it with --map {} SCENE.json (a scene with start, goal and people)",
            a.scene.display(),
            a.scene.display()
        ));
    }
    let mut bytes =
        std::fs::read(&a.scene).map_err(|e| format!("cannot read {}: {e}", a.scene.display()))?;
    let map = match &a.map {
        Some(path) => {
            // a placeholder name keeps the scene's own parsing (and its errors) as is
            let mut v: serde_json::Value = serde_json::from_slice(&bytes)
                .map_err(|e| format!("{}: malformed JSON: {e}", a.scene.display()))?;
            let obj = v
                .as_object_mut()
                .ok_or_else(|| format!("{}: must be a JSON object", a.scene.display()))?;
            if obj.contains_key("map") {
                return Err(format!(
                    "{}: has a map of its own; drop it or drop --map",
                    a.scene.display()
                ));
            }
            obj.insert("map".into(), serde_json::json!({"name": "cli-map"}));
            bytes = serde_json::to_vec(&v).expect("a JSON value serialises");
            let cells = a.limits.max_cells as u64;
            Some(crate::mapio::load(path, cells).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => None,
    };
    let mut req: PlanRequest = http::extract::parse_json(&bytes)
        .map_err(|e| format!("{}: {}", a.scene.display(), e.detail))?;
    if let Some(map) = map {
        req.scene.map = map;
        req.map_name = None;
    } else if let Some(name) = req.map_name.take() {
        let dir = a.maps_dir.as_ref().ok_or_else(|| {
            format!(
                "{}: the map is the stored map {name:?}: give --maps-dir (or --map FILE.yaml)",
                a.scene.display()
            )
        })?;
        let store = crate::maps::MapStore::open(dir, a.limits.max_cells as u64)
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        let (map, _) = store
            .get(&name)
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        req.scene.map = (*map).clone();
    }
    if a.nav_msgs {
        req.output = crate::planner::OutputFormat::NavMsgs;
    }
    if let Some(p) = a.planner {
        req.planner = p;
    }
    if a.model.is_some() {
        req.model = a.model.clone();
    }
    if a.w.is_some() {
        req.params.w = a.w;
    }
    req.include_cost_map |= a.cost_map;
    // only hplsv needs models and ONNX Runtime; the other planners start instantly
    let models = if req.planner == PlannerKind::Hplsv {
        registry(&a.models)
    } else {
        ModelRegistry::empty(crate::model::Runtime::Unavailable(
            "not loaded for this planner".into(),
        ))
    };
    let service = PlanService::new(Arc::new(models), a.limits.limits());
    let res = service.plan(&req).map_err(|e| {
        let api = http::ApiError::from(e);
        format!("{}: {}", a.scene.display(), api.detail)
    })?;
    println!(
        "{}",
        serde_json::to_string_pretty(&res).expect("a plan serialises")
    );
    Ok(())
}

//! The command line's model arguments (`--models-dir`, `--ort-dylib`, `--default-model`) and
//! `hplsv models`: list the models of a models directory, pin the default, delete a candidate —
//! the offline counterparts of `GET /v1/models`, `PUT /v1/models/default` and
//! `DELETE /v1/models/{id}` (a running server reads the DEFAULT file only when it starts).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::{ModelRegistry, runtime};

/// Where models and ONNX Runtime come from.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// Directory of model cards (*.json) and their ONNX files.
    #[arg(long, env = "HPLSV_MODELS_DIR", default_value = "models")]
    pub models_dir: PathBuf,
    /// Path of libonnxruntime.so; default: $ORT_DYLIB_PATH, else .ort/libonnxruntime.so (installed by scripts/setup-ort.sh).
    #[arg(long, env = "HPLSV_ORT_DYLIB")]
    pub ort_dylib: Option<PathBuf>,
    /// Model hplsv plans with when a request names none; default: the id in <models-dir>/DEFAULT.
    #[arg(long, env = "HPLSV_DEFAULT_MODEL")]
    pub default_model: Option<String>,
}

/// Opens the models directory with ONNX Runtime, logging (not failing) when the runtime is missing.
pub fn registry(args: &ModelArgs) -> ModelRegistry {
    let dylib = runtime::resolve_dylib(args.ort_dylib.as_deref());
    let rt = runtime::init(&dylib);
    if let Some(why) = rt.unavailable_reason() {
        tracing::warn!(
            reason = why,
            "ONNX Runtime unavailable: planner hplsv is off until `{}` is run; the other planners work",
            crate::model::SETUP_COMMAND
        );
    }
    ModelRegistry::open_with_default(&args.models_dir, rt, args.default_model.clone())
}

#[derive(Debug, Args)]
pub struct ModelsArgs {
    #[command(subcommand)]
    pub action: ModelsAction,
}

#[derive(Debug, Subcommand)]
pub enum ModelsAction {
    /// Print each model: id, default or candidate, SHA-256 of its ONNX file; then refused cards.
    List {
        #[command(flatten)]
        models: ModelArgs,
    },
    /// Make a model the default (writes <models-dir>/DEFAULT).
    SetDefault {
        /// The model id.
        id: String,
        #[command(flatten)]
        models: ModelArgs,
    },
    /// Delete a model's card and ONNX file; the default cannot be deleted.
    Delete {
        /// The model id.
        id: String,
        #[command(flatten)]
        models: ModelArgs,
    },
}

pub fn run(a: ModelsArgs) -> Result<(), String> {
    match a.action {
        ModelsAction::List { models } => {
            let reg = registry(&models);
            let default = reg.default_id();
            // a model pinned as some scenario's default is a default too (as /v1/models says
            // with `default_for`), not a candidate
            let by_scenario = reg.defaults_by_scenario();
            for m in reg.list() {
                let id = m.card.id.as_str();
                let mut of: Vec<&str> = by_scenario
                    .iter()
                    .filter(|(_, d)| d.as_str() == id)
                    .map(|(s, _)| s.as_str())
                    .collect();
                of.sort_unstable();
                let role = if default.as_deref() == Some(id) {
                    "default".to_string()
                } else if !of.is_empty() {
                    format!("default({})", of.join(","))
                } else {
                    "candidate".to_string()
                };
                println!("{id}\t{role}\t{}", m.sha256);
            }
            for r in reg.refused() {
                println!("{}\trefused\t{}", r.file, r.error);
            }
            Ok(())
        }
        ModelsAction::SetDefault { id, models } => {
            let reg = registry(&models);
            reg.set_default(&id).map_err(|e| e.to_string())?;
            println!("{id} is the default model");
            Ok(())
        }
        ModelsAction::Delete { id, models } => {
            let reg = registry(&models);
            reg.remove(&id).map_err(|e| e.to_string())?;
            println!("deleted {id}");
            Ok(())
        }
    }
}

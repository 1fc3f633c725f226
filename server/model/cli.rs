//! The command line's model arguments (`--models-dir`, `--ort-dylib`, `--default-model`) and
//! `hplsv models`: list the models of a models directory, pin the default, delete a candidate —
//! the offline counterparts of `GET /v1/models`, `PUT /v1/models/default` and
//! `DELETE /v1/models/{id}` (a running server reads the DEFAULT file only when it starts) — and
//! write a model's ONNX file anew with this build's exporter.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};

use super::card::put_file;
use super::{Model, ModelCard, ModelRegistry, QsModel, Runtime, runtime, sha256_hex, write_model};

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

/// ONNX Runtime from `--ort-dylib` (or its defaults).
fn runtime_of(args: &ModelArgs) -> Runtime {
    runtime::init(&runtime::resolve_dylib(args.ort_dylib.as_deref()))
}

/// Opens the models directory with ONNX Runtime, logging (not failing) when the runtime is missing.
pub fn registry(args: &ModelArgs) -> ModelRegistry {
    let rt = runtime_of(args);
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
    /// Write a model's ONNX file anew with this build's exporter: the same networks, read back
    /// from the file, in today's graph (e.g. a set encoder that encodes only the people present).
    /// Both files must give the same Q-values through ONNX Runtime on 4,096 rows, or nothing is
    /// written; the card's onnx_sha256 follows. A running server sees the new file when it
    /// rescans the directory.
    Reexport {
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
        ModelsAction::Reexport { id, models } => {
            // the runtime alone: opening the whole directory would load every model
            println!(
                "{}",
                reexport(&id, &models.models_dir, &runtime_of(&models))?
            );
            Ok(())
        }
    }
}

/// Rows the two files of [`reexport`] are compared on.
const REEXPORT_ROWS: usize = 4096;
/// Largest difference allowed between their Q-values (relative to the value, at least 1).
const REEXPORT_TOLERANCE: f32 = 1e-4;

/// Writes model `id`'s ONNX file anew (see `hplsv models reexport`); says what it did.
pub fn reexport(id: &str, dir: &Path, rt: &Runtime) -> Result<String, String> {
    let card_path = dir.join(format!("{id}.json"));
    let text = std::fs::read(&card_path)
        .map_err(|e| format!("cannot read {}: {e}", card_path.display()))?;
    let card: ModelCard = serde_json::from_slice(&text)
        .map_err(|e| format!("{} is not a model card: {e}", card_path.display()))?;
    let onnx_path = dir.join(&card.onnx);
    let old = std::fs::read(&onnx_path)
        .map_err(|e| format!("cannot read {}: {e}", onnx_path.display()))?;
    if let Some(want) = &card.onnx_sha256
        && !want.eq_ignore_ascii_case(&sha256_hex(&old))
    {
        return Err(format!(
            "{} does not match its card's onnx_sha256; nothing written",
            onnx_path.display()
        ));
    }
    let layout = card.layout();
    let encoder_layers = card.training["config"]["dqn"]["encoder"]
        .as_array()
        .map_or(0, |a| a.len());
    let set = layout.set_shape(encoder_layers);
    let (members, producer) =
        crate::nn::members_from_onnx(&old, set).map_err(|e| format!("{id}: {e}"))?;
    let new = crate::nn::min_ensemble_onnx(&members, &producer);
    if new == old {
        return Ok(format!(
            "{id} is already in this build's graph; nothing written"
        ));
    }
    // the same Q-values from both files, through ONNX Runtime, before anything is written
    let open = |bytes: &[u8]| {
        let mut c = card.clone();
        c.onnx_sha256 = None;
        Model::from_bytes(c, bytes, rt).map_err(|e| format!("{id}: {e}"))
    };
    let (before, after) = (open(&old)?, open(&new)?);
    let obs = comparison_rows(card.features.dim, set, REEXPORT_ROWS);
    let a = before
        .q_values(&obs, REEXPORT_ROWS)
        .map_err(|e| format!("{id}: {e}"))?;
    let b = after
        .q_values(&obs, REEXPORT_ROWS)
        .map_err(|e| format!("{id}: {e}"))?;
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
        // a NaN on either side is a difference, not a value f32::max would skip
        .map(|d| if d.is_nan() { f32::INFINITY } else { d })
        .fold(0.0f32, f32::max);
    if a.len() != b.len() || worst > REEXPORT_TOLERANCE {
        return Err(format!(
            "{id}: the new graph's Q-values differ from the file's by {worst:e} (at most {REEXPORT_TOLERANCE:e}); nothing written"
        ));
    }
    // the card as it is on disk but for its hash (re-serialised, its floats could change in
    // their last digit); a card without one is written whole
    let written = match card.onnx_sha256.as_deref() {
        Some(sha) => {
            let text = String::from_utf8_lossy(&text);
            let quoted = format!("\"{sha}\"");
            if text.matches(&quoted).count() != 1 {
                return Err(format!(
                    "{}: its onnx_sha256 is not written once; nothing written",
                    card_path.display()
                ));
            }
            let card_text = text.replace(&quoted, &format!("\"{}\"", sha256_hex(&new)));
            put_file(dir, &card.onnx, &new)
                .and_then(|()| put_file(dir, &format!("{id}.json"), card_text.as_bytes()))
        }
        None => write_model(dir, &card, &new),
    };
    written.map_err(|e| format!("cannot write {id}: {e}"))?;
    Ok(format!(
        "rewrote {} ({} → {} bytes; Q-values within {worst:.1e} of the old file's on {REEXPORT_ROWS} rows)",
        onnx_path.display(),
        old.len(),
        new.len()
    ))
}

/// `rows` seeded rows of width `dim` to compare two graphs on: values in [−1, 1]; for a set
/// layout each row has 0 to all of its people present (the blocks' flags 1, the rest's blocks
/// all 0), as the features write them.
fn comparison_rows(dim: usize, set: Option<crate::nn::SetShape>, rows: usize) -> Vec<f32> {
    use rand::{Rng, SeedableRng, rngs::StdRng};
    let mut rng = StdRng::seed_from_u64(36);
    let mut obs: Vec<f32> = (0..rows * dim)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    if let Some(s) = set {
        for row in obs.chunks_exact_mut(dim) {
            let present = rng.random_range(0..=s.people);
            for (j, block) in row[s.head..].chunks_exact_mut(s.per).enumerate() {
                if j < present {
                    block[0] = 1.0;
                } else {
                    block.fill(0.0);
                }
            }
        }
    }
    obs
}

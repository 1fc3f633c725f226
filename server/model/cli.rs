//! `hplsv models`: list the models of a models directory, pin the default, delete a candidate —
//! the offline counterparts of `GET /v1/models`, `PUT /v1/models/default` and
//! `DELETE /v1/models/{id}` (a running server reads the DEFAULT file only when it starts).

use clap::{Args, Subcommand};

use crate::cli::{ModelArgs, registry};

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
            for m in reg.list() {
                let role = if default.as_deref() == Some(m.card.id.as_str()) {
                    "default"
                } else {
                    "candidate"
                };
                println!("{}\t{role}\t{}", m.card.id, m.sha256);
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

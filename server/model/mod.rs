//! Learned social value models: the model card, the ONNX Runtime (loaded dynamically) and the
//! registry of models found in the models directory.

pub mod card;
pub mod cli;
pub mod registry;
pub mod runtime;
mod sessions;

pub use card::{FeatureSpec, ModelCard, write_model};
pub use registry::{DEFAULT_FILE, Model, ModelRegistry, Refusal, RegistryError, sha256_hex};
pub use runtime::Runtime;

/// The command that provisions ONNX Runtime, named in every error about it.
pub const SETUP_COMMAND: &str = "scripts/setup-ort.sh";

/// Errors of loading or running a model.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("ONNX Runtime is unavailable ({0}); run `{SETUP_COMMAND}` to install it")]
    RuntimeUnavailable(String),
    #[error("model card {file}: {message}")]
    Card { file: String, message: String },
    #[error("model {id}: {message}")]
    Contract { id: String, message: String },
    #[error("model {id}: cannot read {file}: {source}")]
    Io {
        id: String,
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("model {id}: ONNX Runtime error: {message}")]
    Ort { id: String, message: String },
}

/// Anything that maps a batch of feature rows to Q_s values, one per action.
pub trait QsModel: Send + Sync {
    /// `obs` is `rows × D` row-major; returns `rows × 4` row-major.
    fn q_values(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError>;
    /// The same, for a caller that runs alone and may use every core.
    fn q_values_solo(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        self.q_values(obs, rows)
    }
}

impl QsModel for crate::nn::Mlp {
    fn q_values(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        Ok(self.forward(obs, rows))
    }
}

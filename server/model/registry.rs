//! The models directory: cards and ONNX files checked against the model contract, with one
//! ONNX session per model behind a lock (`Session::run` takes `&mut self`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, RwLock};

use ort::session::Session;
use ort::session::builder::GraphOptimizationLevel;
use ort::value::{TensorElementType, TensorRef, ValueType};
use serde::Serialize;
use sha2::{Digest, Sha256};
use utoipa::ToSchema;

use super::{ModelCard, ModelError, QsModel, Runtime};
use crate::lattice::ACTIONS;
use crate::nn::{INPUT_NAME, OUTPUT_NAME};

/// Rows per ONNX call: large enough to amortise the call, small enough to bound memory.
const BATCH_ROWS: usize = 16_384;

/// The file in the models directory that names the default model: one line, a model id.
pub const DEFAULT_FILE: &str = "DEFAULT";

/// The SHA-256 of ONNX bytes, as lowercase hex (what cards record in `onnx_sha256`).
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}

/// A model whose card was accepted.
pub struct Model {
    pub card: ModelCard,
    /// SHA-256 of the ONNX bytes, hex.
    pub sha256: String,
    /// The hash's first 8 bytes, so caches never mix two versions of one id.
    pub revision: u64,
    session: Option<Mutex<Session>>,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("id", &self.card.id)
            .field("revision", &self.revision)
            .field("has_session", &self.session.is_some())
            .finish()
    }
}

fn ort_err(id: &str, e: impl std::fmt::Display) -> ModelError {
    ModelError::Ort {
        id: id.to_string(),
        message: e.to_string(),
    }
}

fn tensor_dims(vt: &ValueType) -> Option<(TensorElementType, Vec<i64>)> {
    match vt {
        ValueType::Tensor { ty, shape, .. } => Some((*ty, shape.to_vec())),
        _ => None,
    }
}

impl Model {
    /// Loads the card at `card_path` and its ONNX file; with a ready runtime, also opens a
    /// session and checks the tensor names, types and shapes against the contract.
    pub fn load(card_path: &Path, runtime: &Runtime) -> Result<Model, ModelError> {
        let file = card_path.display().to_string();
        let text = std::fs::read_to_string(card_path).map_err(|e| ModelError::Card {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let card: ModelCard = serde_json::from_str(&text).map_err(|e| ModelError::Card {
            file: file.clone(),
            message: e.to_string(),
        })?;
        card.validate(&file)?;
        let onnx_path = card_path.with_file_name(&card.onnx);
        let bytes = std::fs::read(&onnx_path).map_err(|e| ModelError::Io {
            id: card.id.clone(),
            file: onnx_path.display().to_string(),
            source: e,
        })?;
        Self::from_bytes(card, &bytes, runtime)
    }

    /// A model from a card and ONNX bytes already in memory.
    pub fn from_bytes(
        card: ModelCard,
        bytes: &[u8],
        runtime: &Runtime,
    ) -> Result<Model, ModelError> {
        let file = format!("{}.json", card.id);
        card.validate(&file)?;
        let sha256 = sha256_hex(bytes);
        if let Some(want) = &card.onnx_sha256
            && !want.eq_ignore_ascii_case(&sha256)
        {
            return Err(ModelError::Card {
                file,
                message: format!(
                    "{} has SHA-256 {sha256}, but the card records {want}: the file was changed or belongs to another card",
                    card.onnx
                ),
            });
        }
        let revision = u64::from_str_radix(&sha256[..16], 16).expect("hex digits");
        let session = match runtime {
            Runtime::Ready(env) => Some(Mutex::new(open_session(&card, bytes, env)?)),
            Runtime::Unavailable(_) => None,
        };
        Ok(Model {
            card,
            sha256,
            revision,
            session,
        })
    }

    pub fn is_available(&self) -> bool {
        self.session.is_some()
    }
}

fn open_session(
    card: &ModelCard,
    bytes: &[u8],
    env: &ort::environment::Environment,
) -> Result<Session, ModelError> {
    let id = card.id.as_str();
    let mut builder = Session::builder(env)
        .map_err(|e| ort_err(id, e))?
        .with_optimization_level(GraphOptimizationLevel::Level3)
        .map_err(|e| ort_err(id, e))?
        // planning already runs one search per core; inference threads would only contend
        .with_intra_threads(1)
        .map_err(|e| ort_err(id, e))?;
    let mut session = builder
        .commit_from_memory(bytes)
        .map_err(|e| ort_err(id, e))?;
    let contract = |message: String| ModelError::Contract {
        id: id.to_string(),
        message,
    };
    let d = card.features.dim as i64;
    let [input] = session.inputs() else {
        return Err(contract(format!(
            "expected exactly one input `{INPUT_NAME}`, found {}",
            session.inputs().len()
        )));
    };
    let [output] = session.outputs() else {
        return Err(contract(format!(
            "expected exactly one output `{OUTPUT_NAME}`, found {}",
            session.outputs().len()
        )));
    };
    if input.name() != INPUT_NAME || output.name() != OUTPUT_NAME {
        return Err(contract(format!(
            "tensors are `{}` → `{}`, expected `{INPUT_NAME}` → `{OUTPUT_NAME}`",
            input.name(),
            output.name()
        )));
    }
    for (what, vt, width) in [
        ("input", input.dtype(), d),
        ("output", output.dtype(), ACTIONS as i64),
    ] {
        match tensor_dims(vt) {
            Some((TensorElementType::Float32, dims))
                if dims.len() == 2 && (dims[1] == width || dims[1] < 0) => {}
            other => {
                return Err(contract(format!(
                    "{what} must be f32 [N, {width}], found {other:?}"
                )));
            }
        }
    }
    // the declared shapes may be symbolic: check what a real run gives
    let probe = vec![0.0f32; 2 * card.features.dim];
    let out = run_batch(&mut session, id, &probe, 2, card.features.dim);
    match out {
        Ok(v) if v.len() == 2 * ACTIONS => Ok(session),
        Ok(v) => Err(contract(format!(
            "a 2-row batch gave {} values, expected {}",
            v.len(),
            2 * ACTIONS
        ))),
        Err(ModelError::Ort { message, .. }) => {
            Err(contract(format!("a 2-row probe batch failed: {message}")))
        }
        Err(e) => Err(e),
    }
}

fn run_batch(
    session: &mut Session,
    id: &str,
    obs: &[f32],
    rows: usize,
    dim: usize,
) -> Result<Vec<f32>, ModelError> {
    let input = TensorRef::from_array_view(([rows, dim], obs)).map_err(|e| ort_err(id, e))?;
    let outputs = session
        .run(ort::inputs![INPUT_NAME => input])
        .map_err(|e| ort_err(id, e))?;
    let (shape, data) = outputs[OUTPUT_NAME]
        .try_extract_tensor::<f32>()
        .map_err(|e| ort_err(id, e))?;
    if shape.len() != 2 || shape[0] != rows as i64 || shape[1] != ACTIONS as i64 {
        return Err(ModelError::Contract {
            id: id.to_string(),
            message: format!(
                "output shape {:?}, expected [{rows}, {ACTIONS}]",
                &shape[..]
            ),
        });
    }
    Ok(data.to_vec())
}

impl QsModel for Model {
    fn q_values(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        let id = self.card.id.as_str();
        let Some(session) = &self.session else {
            return Err(ModelError::RuntimeUnavailable("not loaded".into()));
        };
        let dim = self.card.features.dim;
        let mut out = Vec::with_capacity(rows * ACTIONS);
        for start in (0..rows).step_by(BATCH_ROWS) {
            let n = BATCH_ROWS.min(rows - start);
            let chunk = &obs[start * dim..(start + n) * dim];
            // a poisoned lock only means another inference panicked; the session itself is intact
            let mut s = session.lock().unwrap_or_else(|p| p.into_inner());
            out.extend(run_batch(&mut s, id, chunk, n, dim)?);
        }
        Ok(out)
    }
}

/// A card that was found but not accepted.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Refusal {
    /// The card file.
    #[schema(example = "bad.json")]
    pub file: String,
    /// Why it was refused.
    #[schema(example = "feature layout people-ego v0 does not match")]
    pub error: String,
}

/// Why the registry refused a change.
#[derive(Debug, thiserror::Error)]
pub enum RegistryError {
    #[error("no model with id {0:?}")]
    Unknown(String),
    #[error("model {0:?} is the default; make another model the default first")]
    IsDefault(String),
    #[error("the models directory {0} is missing or not a directory")]
    NoDirectory(String),
    #[error("cannot change the models directory: {0}")]
    Io(#[from] std::io::Error),
}

/// The models of the models directory, by id, and which one is the default.
pub struct ModelRegistry {
    dir: PathBuf,
    runtime: Runtime,
    models: RwLock<BTreeMap<String, Arc<Model>>>,
    /// Card files already loaded, so a rescan only reads new ones.
    loaded_files: RwLock<BTreeSet<String>>,
    refused: RwLock<BTreeMap<String, Refusal>>,
    /// The models hplsv plans with when a request names none, one line of the DEFAULT file
    /// each: every scenario's default is the first of them whose card covers it, and the first
    /// is the default of scenes where no scenario is present. Set explicitly (the
    /// `--default-model` flag, the DEFAULT file, `PUT /v1/models/default`), never implied.
    default_ids: RwLock<Vec<String>>,
}

fn read<T>(l: &RwLock<T>) -> std::sync::RwLockReadGuard<'_, T> {
    // a poisoned lock only means a reader panicked; the data is whole
    l.read().unwrap_or_else(|p| p.into_inner())
}

fn write<T>(l: &RwLock<T>) -> std::sync::RwLockWriteGuard<'_, T> {
    l.write().unwrap_or_else(|p| p.into_inner())
}

impl ModelRegistry {
    /// Opens `dir`, loads every `*.json` card in it, and takes the default from the DEFAULT
    /// file. Cards that fail are logged and listed as refused; they never stop the others.
    pub fn open(dir: impl Into<PathBuf>, runtime: Runtime) -> Self {
        Self::open_with_default(dir, runtime, None)
    }

    /// Like `open`, with `default` (when given) overriding the DEFAULT file.
    pub fn open_with_default(
        dir: impl Into<PathBuf>,
        runtime: Runtime,
        default: Option<String>,
    ) -> Self {
        let reg = ModelRegistry {
            dir: dir.into(),
            ..Self::empty(runtime)
        };
        reg.rescan();
        let chosen = default.or_else(|| std::fs::read_to_string(reg.dir.join(DEFAULT_FILE)).ok());
        // one id per line (or comma-separated on the command line); blank lines and # comments
        let ids: Vec<String> = chosen
            .iter()
            .flat_map(|t| t.lines())
            .map(|l| l.split('#').next().unwrap_or("").trim())
            .flat_map(|l| l.split(','))
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .map(str::to_string)
            .collect();
        let mut kept = Vec::new();
        for id in ids {
            if reg.get(&id).is_some() {
                tracing::info!(model = %id, "default model");
                kept.push(id);
            } else {
                tracing::error!(
                    model = %id,
                    "a default model is not installed (or was refused); its scenarios have no default until one is set"
                );
            }
        }
        if kept.is_empty() {
            tracing::warn!(
                dir = %reg.dir.display(),
                "no default model: write its id into {DEFAULT_FILE} or pass --default-model"
            );
        }
        *write(&reg.default_ids) = kept;
        reg
    }

    /// A registry with no directory, for tests and tools that insert models directly.
    pub fn empty(runtime: Runtime) -> Self {
        ModelRegistry {
            dir: PathBuf::new(),
            runtime,
            models: RwLock::default(),
            loaded_files: RwLock::default(),
            refused: RwLock::default(),
            default_ids: RwLock::default(),
        }
    }

    pub fn runtime(&self) -> &Runtime {
        &self.runtime
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Whether the models directory is there to read and write.
    pub fn check_dir(&self) -> Result<(), RegistryError> {
        if self.dir.as_os_str().is_empty() || self.dir.is_dir() {
            Ok(())
        } else {
            Err(RegistryError::NoDirectory(self.dir.display().to_string()))
        }
    }

    /// Loads cards that are not loaded yet (a model id, once loaded, is immutable). Earlier
    /// refusals stay listed until their file is gone or loads.
    pub fn rescan(&self) {
        let mut entries: Vec<PathBuf> = match std::fs::read_dir(&self.dir) {
            Ok(rd) => rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .collect(),
            Err(e) => {
                if !self.dir.as_os_str().is_empty() {
                    tracing::warn!(dir = %self.dir.display(), error = %e, "cannot read the models directory");
                }
                return;
            }
        };
        entries.sort();
        let names: BTreeSet<String> = entries
            .iter()
            .filter_map(|p| p.file_name().map(|f| f.to_string_lossy().into_owned()))
            .collect();
        write(&self.refused).retain(|f, _| names.contains(f));
        for path in entries {
            let file = path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            if read(&self.loaded_files).contains(&file) {
                continue;
            }
            match Model::load(&path, &self.runtime) {
                Ok(m) => {
                    let id = m.card.id.clone();
                    let mut models = write(&self.models);
                    if let std::collections::btree_map::Entry::Vacant(slot) = models.entry(id) {
                        tracing::info!(model = %slot.key(), available = m.is_available(), "model loaded");
                        slot.insert(Arc::new(m));
                    }
                    write(&self.loaded_files).insert(file.clone());
                    write(&self.refused).remove(&file);
                }
                Err(e) => {
                    tracing::error!(file = %file, error = %e, "model refused");
                    write(&self.refused).insert(
                        file.clone(),
                        Refusal {
                            file,
                            error: e.to_string(),
                        },
                    );
                }
            }
        }
    }

    pub fn insert(&self, model: Model) -> Arc<Model> {
        let m = Arc::new(model);
        write(&self.models).insert(m.card.id.clone(), m.clone());
        m
    }

    pub fn get(&self, id: &str) -> Option<Arc<Model>> {
        read(&self.models).get(id).cloned()
    }

    /// All accepted models, by id.
    pub fn list(&self) -> Vec<Arc<Model>> {
        read(&self.models).values().cloned().collect()
    }

    pub fn refused(&self) -> Vec<Refusal> {
        read(&self.refused).values().cloned().collect()
    }

    /// The id of the default model (the first default), if one is set.
    pub fn default_id(&self) -> Option<String> {
        read(&self.default_ids).first().cloned()
    }

    /// Every default model's id, in the DEFAULT file's order.
    pub fn default_ids(&self) -> Vec<String> {
        read(&self.default_ids).clone()
    }

    /// The default model of a scenario: the first default whose card covers it.
    pub fn default_for(&self, scenario: &str) -> Option<String> {
        read(&self.default_ids)
            .iter()
            .find(|id| {
                self.get(id)
                    .is_some_and(|m| m.card.scenarios().contains(&scenario))
            })
            .cloned()
    }

    /// Each scenario with a default model, and that model's id.
    pub fn defaults_by_scenario(&self) -> BTreeMap<String, String> {
        crate::scenario::names()
            .into_iter()
            .filter_map(|s| self.default_for(s).map(|id| (s.to_string(), id)))
            .collect()
    }

    /// The model used when a request names none: the pinned default, if set.
    pub fn default_model(&self) -> Option<Arc<Model>> {
        self.default_id().and_then(|id| self.get(&id))
    }

    /// Makes `id` the default of its card's scenarios, for every request from now on and
    /// (with a directory) after a restart: the DEFAULT file is replaced atomically. A default
    /// that covers any of the same scenarios is replaced in its place; otherwise `id` is added.
    pub fn set_default(&self, id: &str) -> Result<Arc<Model>, RegistryError> {
        let m = self
            .get(id)
            .ok_or_else(|| RegistryError::Unknown(id.to_string()))?;
        let mut current = write(&self.default_ids);
        let covers = m.card.scenarios();
        let mut next: Vec<String> = Vec::with_capacity(current.len() + 1);
        let mut placed = false;
        for old in current.iter() {
            let overlaps = old == id
                || self
                    .get(old)
                    .is_none_or(|o| o.card.scenarios().iter().any(|s| covers.contains(s)));
            if !overlaps {
                next.push(old.clone());
            } else if !placed {
                next.push(id.to_string());
                placed = true;
            }
        }
        if !placed {
            next.push(id.to_string());
        }
        if !self.dir.as_os_str().is_empty() {
            self.check_dir()?;
            let tmp = self
                .dir
                .join(format!(".{DEFAULT_FILE}.tmp-{}", std::process::id()));
            std::fs::write(
                &tmp,
                next.iter().map(|l| format!("{l}\n")).collect::<String>(),
            )?;
            std::fs::rename(&tmp, self.dir.join(DEFAULT_FILE))?;
        }
        tracing::info!(model = %id, previous = ?*current, now = ?next, "default model set");
        *current = next;
        Ok(m)
    }

    /// Removes a model that is not the default: from the registry, and its card and ONNX file
    /// from the directory (the card first, so a crash in between leaves no loadable half).
    pub fn remove(&self, id: &str) -> Result<(), RegistryError> {
        let default = read(&self.default_ids);
        if default.iter().any(|d| d == id) {
            return Err(RegistryError::IsDefault(id.to_string()));
        }
        let m = self
            .get(id)
            .ok_or_else(|| RegistryError::Unknown(id.to_string()))?;
        if !self.dir.as_os_str().is_empty() {
            self.check_dir()?;
            let card_file = format!("{id}.json");
            let card_path = self.dir.join(&card_file);
            if card_path.exists() {
                std::fs::remove_file(&card_path)?;
            }
            let onnx = self.dir.join(&m.card.onnx);
            if onnx.exists() {
                std::fs::remove_file(&onnx)?;
            }
            write(&self.loaded_files).remove(&card_file);
        }
        write(&self.models).remove(id);
        tracing::info!(model = %id, "model deleted");
        Ok(())
    }
}

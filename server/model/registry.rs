//! The models directory: cards and ONNX files checked against the model contract, each model
//! with its pool of ONNX sessions (`super::sessions`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::{Arc, RwLock};

use serde::Serialize;
use sha2::{Digest, Sha256};
use utoipa::ToSchema;

use super::sessions::Sessions;
use super::{ModelCard, ModelError, QsModel, Runtime};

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
    sessions: Option<Sessions>,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("id", &self.card.id)
            .field("revision", &self.revision)
            .field("has_session", &self.sessions.is_some())
            .finish()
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
        mut card: ModelCard,
        bytes: &[u8],
        runtime: &Runtime,
    ) -> Result<Model, ModelError> {
        card.upgrade();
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
        let sessions = match runtime {
            Runtime::Ready(env) => Some(Sessions::open(&card, bytes, env)?),
            Runtime::Unavailable(_) => None,
        };
        Ok(Model {
            card,
            sha256,
            revision,
            sessions,
        })
    }

    pub fn is_available(&self) -> bool {
        self.sessions.is_some()
    }

    /// Single-threaded ONNX sessions opened so far: one per plan that inferred at once.
    pub fn sessions_opened(&self) -> usize {
        self.sessions.as_ref().map_or(0, |s| s.opened())
    }
}

impl QsModel for Model {
    fn q_values(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        self.sessions(obs, rows, false)
    }

    fn q_values_solo(&self, obs: &[f32], rows: usize) -> Result<Vec<f32>, ModelError> {
        self.sessions(obs, rows, true)
    }
}

impl Model {
    fn sessions(&self, obs: &[f32], rows: usize, solo: bool) -> Result<Vec<f32>, ModelError> {
        match &self.sessions {
            Some(s) => s.q_values(&self.card, obs, rows, solo),
            None => Err(ModelError::RuntimeUnavailable("not loaded".into())),
        }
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
    /// Card files already loaded, with their model ids, so a rescan only reads new ones and
    /// a card removed from the directory (by another server) removes its model.
    loaded_files: RwLock<BTreeMap<String, String>>,
    refused: RwLock<BTreeMap<String, Refusal>>,
    /// When each refused card was last tried: it is tried again only once it has changed.
    refused_stamps: RwLock<BTreeMap<String, FileStamp>>,
    /// The DEFAULT file as last read, unless `--default-model` overrides it: another server's
    /// change of the default is taken up when it differs.
    default_text: RwLock<Option<String>>,
    /// The models hplsv plans with when a request names none, one line of the DEFAULT file
    /// each: every scenario's default is the first of them whose card covers it, and the first
    /// is the default of requests whose applied scenarios have none of their own. Set explicitly (the
    /// `--default-model` flag, the DEFAULT file, `PUT /v1/models/default`), never implied.
    default_ids: RwLock<Vec<String>>,
}

/// A file's modification time, size and inode: a change (or a replacement by rename) shows.
type FileStamp = (Option<std::time::SystemTime>, u64, u64);

fn file_stamp(p: &Path) -> Option<FileStamp> {
    let m = std::fs::metadata(p).ok()?;
    #[cfg(unix)]
    let ino = std::os::unix::fs::MetadataExt::ino(&m);
    #[cfg(not(unix))]
    let ino = 0;
    Some((m.modified().ok(), m.len(), ino))
}

/// The ids of a DEFAULT file (or `--default-model`): one a line or comma-separated, blank lines
/// and `#` comments ignored.
fn default_ids_of(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .flat_map(|l| l.split(','))
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(str::to_string)
        .collect()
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
        super::card::collect_stale_temporaries(&reg.dir);
        reg.rescan();
        let from_file = default.is_none();
        let chosen = default.or_else(|| std::fs::read_to_string(reg.dir.join(DEFAULT_FILE)).ok());
        if from_file {
            *write(&reg.default_text) = Some(chosen.clone().unwrap_or_default());
        }
        let ids = default_ids_of(chosen.as_deref().unwrap_or(""));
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
            refused_stamps: RwLock::default(),
            default_text: RwLock::default(),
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
        write(&self.refused_stamps).retain(|f, _| names.contains(f));
        for path in entries {
            let file = path
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            if read(&self.loaded_files).contains_key(&file) {
                continue;
            }
            let stamp = file_stamp(&path);
            if stamp.is_some() && read(&self.refused_stamps).get(&file) == stamp.as_ref() {
                continue;
            }
            match Model::load(&path, &self.runtime) {
                Ok(m) => {
                    let id = m.card.id.clone();
                    let mut models = write(&self.models);
                    if let std::collections::btree_map::Entry::Vacant(slot) =
                        models.entry(id.clone())
                    {
                        tracing::info!(model = %slot.key(), available = m.is_available(), "model loaded");
                        slot.insert(Arc::new(m));
                    }
                    write(&self.loaded_files).insert(file.clone(), id);
                    write(&self.refused).remove(&file);
                    write(&self.refused_stamps).remove(&file);
                }
                Err(e) => {
                    if let Some(st) = stamp {
                        write(&self.refused_stamps).insert(file.clone(), st);
                    }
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

    /// Brings the registry in line with its directory as another server sharing it may have
    /// changed it: new cards are loaded, models whose cards are gone are dropped, and a changed
    /// DEFAULT file (unless `--default-model` overrides it) sets the defaults. Cheap when nothing
    /// changed: a directory listing and one small read.
    pub fn sync(&self) {
        if self.dir.as_os_str().is_empty() {
            return;
        }
        self.rescan();
        let Ok(rd) = std::fs::read_dir(&self.dir) else {
            return;
        };
        let present: BTreeSet<String> = rd
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .collect();
        let gone: Vec<(String, String)> = read(&self.loaded_files)
            .iter()
            .filter(|(f, _)| !present.contains(*f))
            .map(|(f, id)| (f.clone(), id.clone()))
            .collect();
        for (file, id) in gone {
            write(&self.loaded_files).remove(&file);
            write(&self.models).remove(&id);
            tracing::info!(model = %id, "model removed from the directory; dropped");
        }
        let Some(last) = read(&self.default_text).clone() else {
            return;
        };
        let now = std::fs::read_to_string(self.dir.join(DEFAULT_FILE)).unwrap_or_default();
        if now != last {
            let named = default_ids_of(&now);
            let ids: Vec<String> = named
                .iter()
                .filter(|id| self.get(id).is_some())
                .cloned()
                .collect();
            if *read(&self.default_ids) != ids {
                tracing::info!(now = ?ids, "the DEFAULT file changed; defaults updated");
                *write(&self.default_ids) = ids.clone();
            }
            // a default whose card is not readable yet is looked for again on the next sync
            if ids.len() == named.len() {
                *write(&self.default_text) = Some(now);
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
            let mut text = write(&self.default_text);
            if text.is_some() {
                *text = Some(next.iter().map(|l| format!("{l}\n")).collect());
            }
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

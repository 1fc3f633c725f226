//! The map store: named map_server maps (a YAML and its image) in one directory, read back as
//! occupancy maps so a scene can say `"map": {"name": "lobby"}` instead of sending the grid.
//!
//! The directory is the truth: every read checks the YAML's modification time and size, so
//! replicas sharing the directory see each other's writes without a restart. A write puts the
//! image under a content-addressed name first and renames the YAML over the old one last, so a
//! reader sees the old map or the new one, never half of each. Writers — in this process or in
//! any replica on the directory — hold the directory's lock file (`.lock`, an advisory `flock`)
//! from reading the old YAML to the swap, so two writes of one name are applied one after the
//! other. Images are never deleted by the write that replaces them: a collection under the lock
//! removes images and summaries no YAML names once they are older than a grace period, so a
//! reader that has just read the old YAML still finds its image.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::SystemTime;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::mapio::{MapIoError, MapMeta};
use crate::scene::MapSpec;

/// Longest map name, bytes.
pub const MAX_NAME_BYTES: usize = 64;
/// Maps kept decoded in memory per process.
const CACHED_MAPS: usize = 16;
/// How long an image no YAML names (and a temporary file of an interrupted write) is kept
/// before a write collects it: far longer than any reader takes from its YAML to its image.
pub const DEFAULT_GC_GRACE: std::time::Duration = std::time::Duration::from_secs(600);
/// The lock file writers hold, in the store's directory.
const LOCK_FILE: &str = ".lock";
/// Names Windows (and so SMB and some sync tools) treat as devices whatever their extension.
const RESERVED_STEMS: [&str; 4] = ["con", "prn", "aux", "nul"];

/// Why a map store operation failed.
#[derive(Debug, thiserror::Error)]
pub enum MapStoreError {
    #[error(
        "map name {0:?} is not valid: 1 to 64 of A-Z a-z 0-9 . _ -, starting with a letter or digit, not ending with a dot, no \"..\", not a device name (con, nul, com1, …)"
    )]
    BadName(String),
    #[error("no map named {0:?}")]
    NotFound(String),
    #[error(transparent)]
    Map(#[from] MapIoError),
    #[error("image: must be PGM or PNG")]
    Format,
    #[error("map store I/O: {0}")]
    Io(#[from] std::io::Error),
}

/// What the store says about a map.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct MapInfo {
    /// The map's name.
    #[schema(example = "lobby")]
    pub name: String,
    /// Width in cells.
    #[schema(example = 200)]
    pub width: u32,
    /// Height in cells.
    #[schema(example = 120)]
    pub height: u32,
    /// Its map_server metadata (`image` is the stored file's name).
    pub meta: MapMeta,
    /// Cells by kind: free (0), occupied (≥ 65), unknown (−1), in between.
    pub cells: CellCounts,
    /// SHA-256 of the image bytes, hex.
    #[schema(example = "9f2c…")]
    pub image_sha256: String,
}

/// A map's cells by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct CellCounts {
    /// Cells of occupancy 0.
    #[schema(example = 20000)]
    pub free: u64,
    /// Cells of occupancy 65 or more (obstacles to every planner).
    #[schema(example = 3500)]
    pub occupied: u64,
    /// Cells of occupancy −1.
    #[schema(example = 500)]
    pub unknown: u64,
    /// Cells of occupancy 1 to 64 (traversable; scale mode only).
    #[schema(example = 0)]
    pub other: u64,
}

impl CellCounts {
    fn of(map: &MapSpec) -> CellCounts {
        let mut c = CellCounts {
            free: 0,
            occupied: 0,
            unknown: 0,
            other: 0,
        };
        match &map.data {
            None => c.free = map.width as u64 * map.height as u64,
            Some(d) => {
                for &v in d {
                    match v {
                        0 => c.free += 1,
                        -1 => c.unknown += 1,
                        v if v >= crate::scene::OCCUPIED_THRESHOLD => c.occupied += 1,
                        _ => c.other += 1,
                    }
                }
            }
        }
        c
    }
}

/// What `put` writes beside a stored image, so that listing maps reads a few bytes instead of
/// decoding every image. The image's name holds its hash, so the summary never goes stale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Summary {
    width: u32,
    height: u32,
    cells: CellCounts,
    image_sha256: String,
}

impl Summary {
    fn of(map: &MapSpec, sha: &str) -> Summary {
        Summary {
            width: map.width,
            height: map.height,
            cells: CellCounts::of(map),
            image_sha256: sha.to_string(),
        }
    }

    fn info(self, name: &str, meta: MapMeta) -> MapInfo {
        MapInfo {
            name: name.to_string(),
            width: self.width,
            height: self.height,
            meta,
            cells: self.cells,
            image_sha256: self.image_sha256,
        }
    }
}

/// The summary file of a stored image.
fn summary_name(image: &str) -> String {
    format!("{image}.json")
}

/// A decoded map and the YAML stamp it was read at.
struct Cached {
    stamp: Stamp,
    map: Arc<MapSpec>,
    info: Arc<MapInfo>,
    used: u64,
}

/// When a YAML was last written: its inode too, because a write renames a new file over the old
/// one, and two writes within the file system's clock tick can share an mtime and a size.
type Stamp = (SystemTime, u64, u64);

fn stamp(m: &std::fs::Metadata) -> std::io::Result<Stamp> {
    #[cfg(unix)]
    let ino = std::os::unix::fs::MetadataExt::ino(m);
    #[cfg(not(unix))]
    let ino = 0;
    Ok((m.modified()?, m.len(), ino))
}

/// Named maps in a directory.
pub struct MapStore {
    dir: PathBuf,
    max_cells: u64,
    cache: Mutex<(HashMap<String, Cached>, u64)>,
    /// Serialises writers in this process; the lock file serialises them across processes.
    write: Mutex<()>,
    /// Age after which an unnamed image or a stale temporary file is collected.
    gc_grace: std::time::Duration,
}

/// The pattern of a map name, for the OpenAPI description (the check below also refuses `..`
/// and device names, which a pattern cannot say readably).
pub const NAME_PATTERN: &str = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$";

/// Checks a map name: a plain file stem that every file system keeps as written, so it can
/// never leave the directory and every replica reads back the file its writer wrote (a trailing
/// dot, which Windows and SMB strip, and device names like `nul` are refused).
pub fn check_name(name: &str) -> Result<(), MapStoreError> {
    if plain(name, MAX_NAME_BYTES) {
        Ok(())
    } else {
        Err(MapStoreError::BadName(name.to_string()))
    }
}

/// Whether `name` is a plain file stem of at most `max` bytes (the rules of `check_name`).
fn plain(name: &str, max: usize) -> bool {
    let bytes = name.as_bytes();
    let device = {
        let stem = name.split('.').next().unwrap_or("").to_ascii_lowercase();
        RESERVED_STEMS.contains(&stem.as_str())
            || ((stem.starts_with("com") || stem.starts_with("lpt"))
                && stem.len() == 4
                && stem.as_bytes()[3].is_ascii_digit())
    };
    !name.is_empty()
        && name.len() <= max
        && bytes[0].is_ascii_alphanumeric()
        && bytes[bytes.len() - 1] != b'.'
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'.' || b == b'_' || b == b'-')
        && !name.contains("..")
        && !device
}

/// The image's format from its first bytes.
fn image_ext(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        Some("png")
    } else if bytes.len() >= 2 && bytes[0] == b'P' && matches!(bytes[1], b'2' | b'5') {
        Some("pgm")
    } else {
        None
    }
}

impl MapStore {
    /// A store over `dir` (created if missing), refusing maps of more than `max_cells`.
    pub fn open(dir: impl Into<PathBuf>, max_cells: u64) -> std::io::Result<MapStore> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir)?;
        Ok(MapStore {
            dir,
            max_cells,
            cache: Mutex::new((HashMap::new(), 0)),
            write: Mutex::new(()),
            gc_grace: DEFAULT_GC_GRACE,
        })
    }

    /// The same store collecting unnamed images after `grace` instead of the default.
    pub fn with_gc_grace(mut self, grace: std::time::Duration) -> MapStore {
        self.gc_grace = grace;
        self
    }

    /// Takes the directory's write lock (this process's first, then the lock file's, which
    /// excludes writers in other processes); both are released when the guard drops.
    fn lock(&self) -> Result<WriteLock<'_>, MapStoreError> {
        let local = self.write.lock().unwrap_or_else(|e| e.into_inner());
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(self.dir.join(LOCK_FILE))?;
        file.lock()?;
        Ok(WriteLock {
            _file: file,
            _local: local,
        })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn yaml_path(&self, name: &str) -> PathBuf {
        self.dir.join(format!("{name}.yaml"))
    }

    /// The map named `name`, decoded (from memory when its YAML has not changed on disk).
    pub fn get(&self, name: &str) -> Result<(Arc<MapSpec>, Arc<MapInfo>), MapStoreError> {
        check_name(name)?;
        let path = self.yaml_path(name);
        let mut attempt = 0;
        loop {
            let stamp = match std::fs::metadata(&path) {
                Ok(m) => stamp(&m)?,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Err(MapStoreError::NotFound(name.to_string()));
                }
                Err(e) => return Err(e.into()),
            };
            {
                let mut guard = self.cache.lock().unwrap_or_else(|e| e.into_inner());
                let (cache, clock) = &mut *guard;
                *clock += 1;
                if let Some(c) = cache.get_mut(name)
                    && c.stamp == stamp
                {
                    c.used = *clock;
                    return Ok((c.map.clone(), c.info.clone()));
                }
            }
            // decoded outside the lock: a large image must not hold up other maps' reads
            match self.read(name, &path) {
                Ok((map, info)) => return Ok(self.remember(name, stamp, map, info)),
                // its image was collected between our reading the YAML and the image: a newer
                // YAML names another one, so read again (a YAML naming a missing image for good
                // is a broken store, reported as such after a few tries)
                Err(MapStoreError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
                    attempt += 1;
                    if attempt >= 5 {
                        return Err(MapStoreError::Io(e));
                    }
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Keeps a decoded map in memory under its YAML's stamp (dropping the least recently used
    /// when full).
    fn remember(
        &self,
        name: &str,
        stamp: Stamp,
        map: MapSpec,
        info: MapInfo,
    ) -> (Arc<MapSpec>, Arc<MapInfo>) {
        let (map, info) = (Arc::new(map), Arc::new(info));
        let mut guard = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let (cache, clock) = &mut *guard;
        *clock += 1;
        if cache.len() >= CACHED_MAPS
            && !cache.contains_key(name)
            && let Some(old) = cache
                .iter()
                .min_by_key(|(_, c)| c.used)
                .map(|(k, _)| k.clone())
        {
            cache.remove(&old);
        }
        cache.insert(
            name.to_string(),
            Cached {
                stamp,
                map: map.clone(),
                info: info.clone(),
                used: *clock,
            },
        );
        (map, info)
    }

    fn read(&self, name: &str, path: &Path) -> Result<(MapSpec, MapInfo), MapStoreError> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(MapStoreError::NotFound(name.to_string()));
            }
            Err(e) => return Err(e.into()),
        };
        let meta = MapMeta::parse(&text)?;
        // only images this store wrote (plain names in its directory) are read
        if image_ext_of(&meta.image).is_none() {
            return Err(MapStoreError::NotFound(name.to_string()));
        }
        let bytes = std::fs::read(self.dir.join(&meta.image))?;
        let map = meta.decode(&bytes, self.max_cells)?;
        let sha = crate::model::registry::sha256_hex(&bytes);
        let info = Summary::of(&map, &sha).info(name, meta);
        Ok((map, info))
    }

    /// How many maps the directory holds (YAML files with valid names; nothing is decoded).
    pub fn count(&self) -> usize {
        std::fs::read_dir(&self.dir).map_or(0, |entries| {
            entries
                .filter_map(|e| e.ok()?.file_name().into_string().ok())
                .filter(|n| {
                    n.strip_suffix(".yaml")
                        .is_some_and(|s| check_name(s).is_ok())
                })
                .count()
        })
    }

    /// Every readable map, by name. Maps whose files are broken are left out (and logged).
    pub fn list(&self) -> Vec<Arc<MapInfo>> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut names: Vec<String> = entries
            .filter_map(|e| {
                let name = e.ok()?.file_name().into_string().ok()?;
                let stem = name.strip_suffix(".yaml")?;
                check_name(stem).ok()?;
                Some(stem.to_string())
            })
            .collect();
        names.sort();
        names
            .into_iter()
            .filter_map(|n| match self.info(&n) {
                Ok(info) => Some(info),
                Err(e) => {
                    tracing::warn!(map = %n, error = %e, "map left out of the list");
                    None
                }
            })
            .collect()
    }

    /// A map's info without decoding it: its YAML and the summary written beside its image
    /// (decoded after all when there is no summary, as in a store written before summaries).
    pub fn info(&self, name: &str) -> Result<Arc<MapInfo>, MapStoreError> {
        check_name(name)?;
        let text = match std::fs::read_to_string(self.yaml_path(name)) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(MapStoreError::NotFound(name.to_string()));
            }
            Err(e) => return Err(e.into()),
        };
        let meta = MapMeta::parse(&text)?;
        let summary = std::fs::read(self.dir.join(summary_name(&meta.image)))
            .ok()
            .and_then(|b| serde_json::from_slice::<Summary>(&b).ok());
        match summary {
            Some(sum) => Ok(Arc::new(sum.info(name, meta))),
            None => self.get(name).map(|(_, info)| info),
        }
    }

    /// Stores (or replaces) a map from its YAML and image bytes, after checking that they decode.
    /// Returns the map's info and whether it replaced one.
    pub fn put(
        &self,
        name: &str,
        yaml: &str,
        image: &[u8],
    ) -> Result<(Arc<MapInfo>, bool), MapStoreError> {
        check_name(name)?;
        let meta = MapMeta::parse(yaml)?;
        let ext = image_ext(image).ok_or(MapStoreError::Format)?;
        // decoding before anything is written: a bad image changes nothing
        let map = meta.decode(image, self.max_cells)?;
        let sha = crate::model::registry::sha256_hex(image);
        let image_name = format!("{name}.{}.{ext}", &sha[..16]);
        let _w = self.lock()?;
        let previous = std::fs::read_to_string(self.yaml_path(name))
            .ok()
            .and_then(|t| MapMeta::parse(&t).ok())
            .map(|m| m.image);
        let image_path = self.dir.join(&image_name);
        if !image_path.exists() {
            write_atomic(&image_path, image)?;
        }
        // the summary before the YAML that names the image, so a listing never misses it
        let summary = Summary::of(&map, &sha);
        let bytes = serde_json::to_vec(&summary).map_err(std::io::Error::other)?;
        write_atomic(&self.dir.join(summary_name(&image_name)), &bytes)?;
        let yaml_text = meta.to_yaml(&image_name);
        let written = write_atomic(&self.yaml_path(name), yaml_text.as_bytes())?;
        // the previous image stays for readers that have just read the old YAML; it is collected
        // once older than the grace period
        self.collect();
        // what was decoded above is what is stored: remembered under the new YAML's stamp
        // rather than decoded again
        let stamp = stamp(&written)?;
        let stored = MapMeta::parse(&yaml_text)?;
        let (_, info) = self.remember(name, stamp, map, summary.info(name, stored));
        Ok((info, previous.is_some()))
    }

    /// Removes a map: its YAML, so readers stop seeing it at once; its image is collected later.
    pub fn delete(&self, name: &str) -> Result<(), MapStoreError> {
        check_name(name)?;
        let _w = self.lock()?;
        match std::fs::remove_file(self.yaml_path(name)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(MapStoreError::NotFound(name.to_string()));
            }
            Err(e) => return Err(e.into()),
        }
        // its image is collected with the other unnamed ones, after the grace period
        self.collect();
        self.cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .0
            .remove(name);
        Ok(())
    }
}

/// Both write locks: this process's mutex and the directory's lock file.
struct WriteLock<'a> {
    _file: std::fs::File,
    _local: std::sync::MutexGuard<'a, ()>,
}

impl MapStore {
    /// Removes, under the write lock, images and summaries that no YAML names and temporary
    /// files of interrupted writes, once older than the grace period. A YAML that cannot be
    /// read stops the collection (it might name anything).
    fn collect(&self) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return;
        };
        let files: Vec<(String, std::fs::Metadata)> = entries
            .filter_map(|e| {
                let e = e.ok()?;
                Some((e.file_name().into_string().ok()?, e.metadata().ok()?))
            })
            .collect();
        let mut named = std::collections::HashSet::new();
        for (f, _) in &files {
            if f.strip_suffix(".yaml")
                .is_some_and(|s| check_name(s).is_ok())
            {
                match std::fs::read_to_string(self.dir.join(f))
                    .ok()
                    .and_then(|t| MapMeta::parse(&t).ok())
                {
                    Some(meta) => {
                        named.insert(meta.image);
                    }
                    None => {
                        tracing::warn!(file = %f, "unreadable map YAML: nothing collected");
                        return;
                    }
                }
            }
        }
        let now = SystemTime::now();
        for (f, meta) in &files {
            let image = f.strip_suffix(".json").unwrap_or(f);
            let collectable = if is_temporary(f) {
                true
            } else if image_ext_of(image).is_some() {
                !named.contains(image)
            } else {
                false
            };
            let old = meta
                .modified()
                .ok()
                .and_then(|m| now.duration_since(m).ok())
                .is_some_and(|age| age >= self.gc_grace);
            if collectable && old {
                match std::fs::remove_file(self.dir.join(f)) {
                    Ok(()) => tracing::debug!(file = %f, "map store file collected"),
                    Err(e) => tracing::warn!(file = %f, error = %e, "cannot collect"),
                }
            }
        }
    }
}

/// Whether `file` is a temporary file of `write_atomic`.
fn is_temporary(file: &str) -> bool {
    file.starts_with('.') && file.contains(".tmp-")
}

/// The extension of a stored image's file name (`NAME.HASH.pgm|png`: a name, a dot and 16 hex
/// digits of its hash), if it is one.
fn image_ext_of(file: &str) -> Option<&'static str> {
    let (stem, ext) = file.rsplit_once('.')?;
    let ext = match ext {
        "pgm" => "pgm",
        "png" => "png",
        _ => return None,
    };
    plain(stem, MAX_NAME_BYTES + 17).then_some(ext)
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`;
/// returns the written file's metadata.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<std::fs::Metadata> {
    use std::io::Write;
    let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(
        ".{file}.tmp-{}-{:x}",
        std::process::id(),
        rand::random::<u64>()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        // taken before the rename, which keeps inode and mtime: the metadata of the file this
        // call wrote, even if another writer renames a newer one over it at once
        let meta = f.metadata()?;
        std::fs::rename(&tmp, path)?;
        Ok(meta)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

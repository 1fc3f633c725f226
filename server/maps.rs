//! The map store: named map_server maps (a YAML and its image) in one directory, read back as
//! occupancy maps so a scene can say `"map": {"name": "lobby"}` instead of sending the grid.
//!
//! The directory is the truth: every read checks the YAML's modification time and size, so
//! replicas sharing the directory see each other's writes without a restart. A write puts the
//! image under a content-addressed name first and renames the YAML over the old one last, so a
//! reader sees the old map or the new one, never half of each.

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

/// Why a map store operation failed.
#[derive(Debug, thiserror::Error)]
pub enum MapStoreError {
    #[error(
        "map name {0:?} is not valid: 1 to 64 of A-Z a-z 0-9 . _ -, starting with a letter or digit"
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
    /// Serialises writers in this process (across processes the renames keep readers safe).
    write: Mutex<()>,
}

/// Checks a map name: a plain file stem, so it can never leave the directory.
pub fn check_name(name: &str) -> Result<(), MapStoreError> {
    let ok = !name.is_empty()
        && name.len() <= MAX_NAME_BYTES
        && name.as_bytes()[0].is_ascii_alphanumeric()
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'.' || b == b'_' || b == b'-')
        && !name.contains("..");
    if ok {
        Ok(())
    } else {
        Err(MapStoreError::BadName(name.to_string()))
    }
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
        let (map, info) = self.read(name, &path)?;
        Ok(self.remember(name, stamp, map, info))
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
        check_name(meta.image.rsplit_once('.').map_or("", |(stem, _)| stem))
            .map_err(|_| MapStoreError::NotFound(name.to_string()))?;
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
        let _w = self.write.lock().unwrap_or_else(|e| e.into_inner());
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
        if let Some(old) = &previous
            && *old != image_name
            && check_name(old.rsplit_once('.').map_or("", |(s, _)| s)).is_ok()
        {
            let _ = std::fs::remove_file(self.dir.join(old));
            let _ = std::fs::remove_file(self.dir.join(summary_name(old)));
        }
        // what was decoded above is what is stored: remembered under the new YAML's stamp
        // rather than decoded again
        let stamp = stamp(&written)?;
        let stored = MapMeta::parse(&yaml_text)?;
        let (_, info) = self.remember(name, stamp, map, summary.info(name, stored));
        Ok((info, previous.is_some()))
    }

    /// Removes a map (its YAML first, so readers stop seeing it at once, then its image).
    pub fn delete(&self, name: &str) -> Result<(), MapStoreError> {
        check_name(name)?;
        let _w = self.write.lock().unwrap_or_else(|e| e.into_inner());
        let path = self.yaml_path(name);
        let image = std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| MapMeta::parse(&t).ok())
            .map(|m| m.image);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(MapStoreError::NotFound(name.to_string()));
            }
            Err(e) => return Err(e.into()),
        }
        if let Some(img) = image
            && check_name(img.rsplit_once('.').map_or("", |(s, _)| s)).is_ok()
        {
            let _ = std::fs::remove_file(self.dir.join(summary_name(&img)));
            let _ = std::fs::remove_file(self.dir.join(img));
        }
        self.cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .0
            .remove(name);
        Ok(())
    }
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`;
/// returns the written file's metadata.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<std::fs::Metadata> {
    use std::io::Write;
    let tmp = path.with_extension(format!(
        "tmp-{}-{:x}",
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

//! ROS map_server maps: the YAML metadata and its PGM/PNG image read into a [`MapSpec`] the way
//! Nav2's `map_io` reads them (thresholds, `negate`, the trinary/scale/raw modes, alpha, and the
//! image's top row being the map's last), so a map saved by `map_saver` plans as it navigates.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::scene::{MapSpec, Origin};

/// How pixels become occupancy (map_server's `mode`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum MapMode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown between (default).
    #[default]
    Trinary,
    /// As trinary, but values between the thresholds scale to 0..100 and transparent pixels are unknown.
    Scale,
    /// The pixel value is the occupancy (0..100), anything else unknown.
    Raw,
}

/// `negate` is written as 0/1 by map_saver and as a boolean by hand; map_server takes both.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
enum Flag {
    Bool(bool),
    Int(i64),
}

/// The map_server YAML, as written by `map_saver` (every key map_server reads; any other key is
/// refused rather than silently ignored).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct YamlWire {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    negate: Flag,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<MapMode>,
}

crate::strict::objects_only!(YamlWire, "a map_server YAML mapping");

/// A map's metadata, checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MapMeta {
    /// The image file the YAML names (relative to the YAML's directory unless absolute).
    #[schema(example = "lobby.pgm")]
    pub image: String,
    /// Metres per pixel.
    #[schema(example = 0.05)]
    pub resolution: f64,
    /// World pose of the lower-left pixel: x, y in metres and yaw in radians (only 0 is supported).
    #[schema(example = json!([-10.0, -10.0, 0.0]))]
    pub origin: [f64; 3],
    /// Whether white means occupied.
    #[schema(example = false)]
    pub negate: bool,
    /// Occupancy probability above which a pixel is occupied.
    #[schema(example = 0.65)]
    pub occupied_thresh: f64,
    /// Occupancy probability below which a pixel is free.
    #[schema(example = 0.25)]
    pub free_thresh: f64,
    /// How pixels become occupancy.
    pub mode: MapMode,
}

/// Why a map could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MapIoError {
    /// The YAML is not valid map_server metadata; `field` names the key.
    #[error("{field}: {message}")]
    Meta { field: String, message: String },
    /// The image could not be decoded, or is larger than allowed.
    #[error("image: {0}")]
    Image(String),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
}

fn meta_err(field: &str, message: impl Into<String>) -> MapIoError {
    MapIoError::Meta {
        field: field.to_string(),
        message: message.into(),
    }
}

/// Longest map YAML, bytes: the seven keys take a few hundred.
pub const MAX_YAML_BYTES: usize = 64 << 10;

impl MapMeta {
    /// Parses and checks map_server YAML.
    pub fn parse(yaml: &str) -> Result<MapMeta, MapIoError> {
        if yaml.len() > MAX_YAML_BYTES {
            return Err(meta_err(
                "yaml",
                format!("is {} bytes; at most {MAX_YAML_BYTES}", yaml.len()),
            ));
        }
        let w: YamlWire = serde_saphyr::from_str(yaml).map_err(|e| {
            // the first line says what; the rest is a source excerpt
            let text = e.to_string();
            meta_err(
                "yaml",
                text.lines().next().unwrap_or("not valid YAML").to_string(),
            )
        })?;
        if w.image.trim().is_empty() {
            return Err(meta_err("image", "must name the image file"));
        }
        if !(w.resolution.is_finite()
            && (crate::scene::MIN_RESOLUTION_M..=crate::scene::MAX_RESOLUTION_M)
                .contains(&w.resolution))
        {
            return Err(meta_err(
                "resolution",
                format!(
                    "must be between {} and {} m per pixel",
                    crate::scene::MIN_RESOLUTION_M,
                    crate::scene::MAX_RESOLUTION_M
                ),
            ));
        }
        let origin: [f64; 3] = w.origin.as_slice().try_into().map_err(|_| {
            meta_err(
                "origin",
                format!("must have 3 values [x, y, yaw], not {}", w.origin.len()),
            )
        })?;
        if let Some(k) = origin
            .iter()
            .position(|v| !v.is_finite() || v.abs() > crate::scene::MAX_COORD_M)
        {
            return Err(meta_err(
                &format!("origin[{k}]"),
                "must be a finite number within ±1e6",
            ));
        }
        if origin[2] != 0.0 {
            return Err(meta_err(
                "origin[2]",
                "rotated maps are not supported: the origin's yaw must be 0 (plan in a frame whose axes are the image's)",
            ));
        }
        let negate = match w.negate {
            Flag::Bool(b) => b,
            Flag::Int(0) => false,
            Flag::Int(1) => true,
            Flag::Int(_) => return Err(meta_err("negate", "must be 0, 1, true or false")),
        };
        for (field, v) in [
            ("occupied_thresh", w.occupied_thresh),
            ("free_thresh", w.free_thresh),
        ] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(meta_err(field, "must be between 0 and 1"));
            }
        }
        if w.free_thresh >= w.occupied_thresh {
            return Err(meta_err(
                "free_thresh",
                "must be smaller than occupied_thresh",
            ));
        }
        Ok(MapMeta {
            image: w.image,
            resolution: w.resolution,
            origin,
            negate,
            occupied_thresh: w.occupied_thresh,
            free_thresh: w.free_thresh,
            mode: w.mode.unwrap_or_default(),
        })
    }

    /// The metadata as map_server YAML, naming `image`.
    pub fn to_yaml(&self, image: &str) -> String {
        let mode = match self.mode {
            MapMode::Trinary => "trinary",
            MapMode::Scale => "scale",
            MapMode::Raw => "raw",
        };
        // image names are checked to be plain file names before they get here, so no quoting
        // beyond YAML's own is needed; the JSON string form is valid YAML
        format!(
            "image: {}\nmode: {mode}\nresolution: {}\norigin: [{}, {}, {}]\nnegate: {}\noccupied_thresh: {}\nfree_thresh: {}\n",
            serde_json::Value::String(image.to_string()),
            self.resolution,
            self.origin[0],
            self.origin[1],
            self.origin[2],
            u8::from(self.negate),
            self.occupied_thresh,
            self.free_thresh,
        )
    }

    /// Decodes `image` (PGM or PNG, 8 or 16 bits, grey or colour, with or without alpha) into an
    /// occupancy map of at most `max_cells` cells, exactly as Nav2's `loadMapFromFile` does.
    pub fn decode(&self, image: &[u8], max_cells: u64) -> Result<MapSpec, MapIoError> {
        let mut reader = image::ImageReader::new(Cursor::new(image))
            .with_guessed_format()
            .map_err(|e| MapIoError::Image(e.to_string()))?;
        let side = crate::scene::MAX_SIDE_CELLS;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(side);
        limits.max_image_height = Some(side);
        // the decoded image (up to 8 bytes a pixel) and the RGBA16 copy below
        limits.max_alloc = Some(max_cells.saturating_mul(16).max(1 << 20));
        reader.limits(limits.clone());
        let (w, h) = reader
            .into_dimensions()
            .map_err(|e| MapIoError::Image(e.to_string()))?;
        if w as u64 * h as u64 > max_cells {
            return Err(MapIoError::Image(format!(
                "{w}×{h} is {} cells; at most {max_cells}",
                w as u64 * h as u64
            )));
        }
        let mut reader = image::ImageReader::new(Cursor::new(image))
            .with_guessed_format()
            .map_err(|e| MapIoError::Image(e.to_string()))?;
        reader.limits(limits);
        let img = reader
            .decode()
            .map_err(|e| MapIoError::Image(e.to_string()))?;
        if w == 0 || h == 0 {
            return Err(MapIoError::Image("has no pixels".into()));
        }
        let has_alpha = img.color().has_alpha();
        let rgba = img.into_rgba16();
        let (w, h) = (w as usize, h as usize);
        let mut data = vec![0i8; w * h];
        for (y, row) in rgba.as_raw().chunks_exact(4 * w).enumerate() {
            // the image's top row is the map's highest y
            let out = &mut data[w * (h - 1 - y)..w * (h - y)];
            for (cell, px) in out.iter_mut().zip(row.chunks_exact(4)) {
                *cell = self.cell(px, has_alpha);
            }
        }
        Ok(MapSpec {
            width: w as u32,
            height: h as u32,
            resolution: self.resolution,
            origin: Origin::at(self.origin[0], self.origin[1]),
            data: Some(data),
        })
    }

    /// One pixel's occupancy (map_io's per-pixel rule; `px` is RGBA at 16 bits).
    fn cell(&self, px: &[u16], has_alpha: bool) -> i8 {
        const MAX: f64 = 65535.0;
        let (r, g, b, a) = (px[0] as f64, px[1] as f64, px[2] as f64, px[3] as f64);
        // trinary averages alpha in with the colours (map_io keeps this for old maps)
        let shade = if self.mode == MapMode::Trinary && has_alpha {
            (r + g + b + a) / 4.0 / MAX
        } else {
            (r + g + b) / 3.0 / MAX
        };
        let occ = if self.negate { shade } else { 1.0 - shade };
        match self.mode {
            MapMode::Trinary => {
                if self.occupied_thresh < occ {
                    100
                } else if occ < self.free_thresh {
                    0
                } else {
                    -1
                }
            }
            MapMode::Scale => {
                if has_alpha && px[3] != u16::MAX {
                    -1
                } else if self.occupied_thresh < occ {
                    100
                } else if occ < self.free_thresh {
                    0
                } else {
                    ((occ - self.free_thresh) / (self.occupied_thresh - self.free_thresh) * 100.0)
                        .round_ties_even() as i8
                }
            }
            MapMode::Raw => {
                let v = (shade * 255.0).round();
                if (0.0..=100.0).contains(&v) {
                    v as i8
                } else {
                    -1
                }
            }
        }
    }
}

/// Reads a map_server YAML file and the image it names (relative to the YAML's directory).
pub fn load(yaml_path: &Path, max_cells: u64) -> Result<MapSpec, MapIoError> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|source| MapIoError::Read {
            path: p.to_path_buf(),
            source,
        })
    };
    let text = read(yaml_path)?;
    let text = std::str::from_utf8(&text).map_err(|_| meta_err("yaml", "is not UTF-8"))?;
    let meta = MapMeta::parse(text)?;
    let image = Path::new(&meta.image);
    let image = if image.is_absolute() {
        image.to_path_buf()
    } else {
        yaml_path.parent().unwrap_or(Path::new(".")).join(image)
    };
    meta.decode(&read(&image)?, max_cells)
}

/// The sides a map's thumbnail may have, pixels: the bound `thumbnail` is called with and the
/// API's `size` parameter states.
pub const THUMBNAIL_SIDES: std::ops::RangeInclusive<u32> = 16..=256;

/// A small picture of `map` as a greyscale PNG whose longer side is `side` pixels (or the map's,
/// when smaller), in map_saver's shades (free 254, occupied 0, unknown 205, in between scaled)
/// and its orientation (the map's last row at the top). Each pixel shows the most occupied cell
/// of the cells it covers, so a wall one cell thick still shows at any size.
pub fn thumbnail(map: &MapSpec, side: u32) -> Vec<u8> {
    let (w, h) = (map.width.max(1) as usize, map.height.max(1) as usize);
    let side = side.clamp(*THUMBNAIL_SIDES.start(), *THUMBNAIL_SIDES.end()) as usize;
    let longer = w.max(h);
    let s = side.min(longer);
    let (tw, th) = (
        (w * s).div_ceil(longer).max(1),
        (h * s).div_ceil(longer).max(1),
    );
    // the most occupied value per pixel: unknown (−1) below free (0), so a block with free
    // and unknown cells reads as unknown only when nothing in it is known
    let mut worst = vec![i16::MIN; tw * th];
    let data = map.data.as_deref();
    for y in 0..h {
        let row = (th - 1 - y * th / h) * tw;
        for x in 0..w {
            let v = data.map_or(0, |d| d[y * w + x]) as i16;
            let occ = if v < 0 { -1 } else { v.min(100) };
            let px = &mut worst[row + x * tw / w];
            *px = (*px).max(occ);
        }
    }
    let shades: Vec<u8> = worst
        .iter()
        .map(|&v| match v {
            v if v < 0 => 205,
            0 => 254,
            v => (254 - (v as i32 * 254) / 100) as u8,
        })
        .collect();
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, tw as u32, th as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .and_then(|mut w| w.write_image_data(&shades))
        .expect("a PNG of a grey buffer of its own size writes to memory");
    out
}

//! A scene's `map` as a request gives it: an inline grid, or the name of a stored map.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{MapSpec, Origin};

/// A map given by name: one stored with `PUT /v1/maps/{name}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"name": "lobby"}))]
pub struct MapRef {
    /// The stored map's name.
    #[schema(
        example = "lobby",
        min_length = 1,
        max_length = 64,
        pattern = "^[A-Za-z0-9][A-Za-z0-9._-]*$"
    )]
    pub name: String,
}

crate::strict::objects_only!(MapRef, "a stored map {name}", serialize);

/// A scene's `map` as sent: the grid itself, or the name of a stored map.
#[derive(Debug, Clone, PartialEq)]
pub enum MapInput {
    Inline(MapSpec),
    Named(String),
}

/// Both forms' fields, read as they come (no buffering of `data`), then sorted into one form.
#[derive(Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct MapWire {
    width: Option<u32>,
    height: Option<u32>,
    resolution: Option<f64>,
    // absent is the default; null is not an origin
    #[serde(default, deserialize_with = "present")]
    origin: Option<Origin>,
    #[serde(default)]
    data: Option<Vec<i8>>,
    name: Option<String>,
}

crate::strict::objects_only!(MapWire, "a map: {width, height, resolution, …} or {name}");

/// A field that may be absent but, when given, is not null.
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}

impl<'de> Deserialize<'de> for MapInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let w = <MapWire as Deserialize>::deserialize(d)?;
        if let Some(name) = w.name {
            if w.width.is_some()
                || w.height.is_some()
                || w.resolution.is_some()
                || w.origin.is_some()
                || w.data.is_some()
            {
                return Err(D::Error::custom(
                    "a map is either {\"name\": …} (a stored map) or a grid (width, height, resolution, …), not both",
                ));
            }
            return Ok(MapInput::Named(name));
        }
        Ok(MapInput::Inline(MapSpec {
            width: w.width.ok_or_else(|| D::Error::missing_field("width"))?,
            height: w.height.ok_or_else(|| D::Error::missing_field("height"))?,
            resolution: w
                .resolution
                .ok_or_else(|| D::Error::missing_field("resolution"))?,
            origin: w.origin.unwrap_or_else(Origin::zero),
            data: w.data,
        }))
    }
}

/// The schema of a scene's `map`: a grid or a stored map's name.
#[derive(Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
#[allow(dead_code)]
#[schema(as = MapInput)]
pub enum MapInputSchema {
    Inline(MapSpec),
    Named(MapRef),
}

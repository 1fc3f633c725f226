//! `/v1/maps`: the map store over HTTP. `PUT /v1/maps/{name}` takes a map_server YAML and its
//! PGM/PNG image (multipart, authorised); scenes then say `"map": {"name": …}`.

use std::sync::Arc;

use axum::Json;
use axum::extract::{Multipart, Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use sha2::Digest;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::{router::OpenApiRouter, routes};

use super::AppState;
use super::auth::{Admin, AuthProblems};
use super::error::{ApiError, Problem};
use crate::mapio::{MAX_YAML_BYTES, MapIoError, THUMBNAIL_SIDES};
use crate::maps::{MapInfo, MapStore, MapStoreError};
use crate::planner::PlanRequest;
use crate::scene::MapSpec;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_maps))
        .routes(routes!(get_map, put_map, delete_map))
        .routes(routes!(get_grid))
        .routes(routes!(get_thumbnail))
}

/// The stored maps.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapList {
    /// Every readable map, by name.
    #[schema(example = json!([]))]
    pub maps: Vec<MapInfo>,
}

/// A map upload: map_server's two files as multipart/form-data parts.
#[derive(serde::Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // only its OpenAPI description is used
pub struct MapUpload {
    /// The map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
    /// mode). Its `image` key is replaced by the stored image's name.
    #[schema(
        min_length = 1,
        example = "image: lobby.pgm\nresolution: 0.05\norigin: [-10.0, -10.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n"
    )]
    yaml: String,
    /// The PGM or PNG image.
    #[schema(value_type = String, format = Binary, example = "P2\n2 1\n255\n254 0\n")]
    image: Vec<u8>,
}

/// Errors of the store as API problems; `context` names the part a field belongs to.
fn problem(e: MapStoreError, context: &str) -> ApiError {
    match e {
        MapStoreError::BadName(_) => ApiError::invalid(format!("{context}name"), e.to_string()),
        MapStoreError::NotFound(_) => ApiError::not_found(e.to_string()),
        // the part itself for a document that is not map_server YAML at all (not `yaml.yaml`)
        MapStoreError::Map(MapIoError::Meta { field, message }) if field == "yaml" => {
            ApiError::invalid("yaml", message)
        }
        MapStoreError::Map(MapIoError::Meta { field, message }) => {
            ApiError::invalid(format!("yaml.{field}"), message)
        }
        MapStoreError::Map(MapIoError::Image(m)) => ApiError::invalid("image", m),
        MapStoreError::Format => ApiError::invalid("image", e.to_string()),
        MapStoreError::Map(e @ MapIoError::Read { .. }) => {
            ApiError::internal("cannot read a stored map", e)
        }
        MapStoreError::Io(err) => ApiError::internal("map store I/O", err),
    }
}

/// Runs store work (file reads, image decoding) off the async runtime.
async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| ApiError::internal("map store task failed", e))?
}

/// Puts the stored map a plan request names into it (404 when there is none).
pub async fn resolve(store: &Arc<MapStore>, mut req: PlanRequest) -> Result<PlanRequest, ApiError> {
    let Some(name) = req.map_name.take() else {
        return Ok(req);
    };
    let store = store.clone();
    let map: Arc<MapSpec> = blocking(move || {
        store
            .get(&name)
            .map(|(m, _)| m)
            .map_err(|e| problem(e, "map."))
    })
    .await?;
    // one copy per plan (a memcpy of the cells); the planner reads the request's own map
    req.scene.map = (*map).clone();
    Ok(req)
}

/// List maps.
///
/// Every stored map with its map_server metadata and cell counts (maps whose files are broken
/// are left out and logged).
#[utoipa::path(
    get,
    path = "/v1/maps",
    tag = "maps",
    responses((status = 200, description = "The stored maps", body = MapList))
)]
async fn list_maps(State(st): State<AppState>) -> Result<Json<MapList>, ApiError> {
    let store = st.maps.clone();
    let maps = blocking(move || Ok(store.list())).await?;
    Ok(Json(MapList {
        maps: maps.iter().map(|m| (**m).clone()).collect(),
    }))
}

/// Get a map's metadata.
///
/// Its map_server metadata as stored, its size and its cells by kind.
#[utoipa::path(
    get,
    path = "/v1/maps/{name}",
    tag = "maps",
    params(("name" = String, Path, description = "Map name", example = "lobby", pattern = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$")),
    responses(
        (status = 200, description = "The map's metadata and cell counts", body = MapInfo),
        (status = 404, description = "No such map", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Not a valid map name", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_map(
    State(st): State<AppState>,
    Path(name): Path<String>,
) -> Result<Json<MapInfo>, ApiError> {
    let store = st.maps.clone();
    // its summary: the image is decoded only to plan on it or to send its grid
    let info = blocking(move || store.info(&name).map_err(|e| problem(e, ""))).await?;
    Ok(Json((*info).clone()))
}

/// Get a map's occupancy grid.
///
/// The map as a scene's `map` object (width, height, resolution, origin, data from the bottom
/// row), as decoded from its image.
#[utoipa::path(
    get,
    path = "/v1/maps/{name}/grid",
    tag = "maps",
    params(("name" = String, Path, description = "Map name", example = "lobby", pattern = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$")),
    responses(
        (status = 200, description = "The occupancy grid", body = MapSpec),
        (status = 404, description = "No such map", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Not a valid map name", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_grid(
    State(st): State<AppState>,
    Path(name): Path<String>,
) -> Result<axum::response::Response, ApiError> {
    let store = st.maps.clone();
    let cache = st.grid_json.clone();
    // a 2048² grid is megabytes of JSON: read and written off the runtime, once for every
    // client reading it while the map is unchanged
    let json = blocking(move || {
        let (map, _) = store.get(&name).map_err(|e| problem(e, ""))?;
        cache.get_or_write(&map, |m| {
            serde_json::to_vec(m).map_err(|e| ApiError::internal("serialising a grid", e))
        })
    })
    .await?;
    Ok(super::respond::shared_json(json))
}

/// A PNG image: the body's bytes (OpenAPI 3.1's `contentMediaType`, not a JSON value).
pub struct PngImage;

impl utoipa::PartialSchema for PngImage {
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        use utoipa::openapi::schema::{KnownFormat, ObjectBuilder, SchemaFormat, Type};
        ObjectBuilder::new()
            .schema_type(Type::String)
            // `binary` too, for generators that read bodies of bytes by it
            .format(Some(SchemaFormat::KnownFormat(KnownFormat::Binary)))
            .content_media_type("image/png")
            .description(Some("A PNG image."))
            .into()
    }
}

impl ToSchema for PngImage {}

/// The thumbnail's query.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ThumbnailQuery {
    /// The picture's longer side, pixels (16 to 256; a smaller map keeps its own size).
    /// Default 128.
    #[param(schema_with = thumbnail_size_schema)]
    size: Option<u32>,
}

/// `size`: the sides `mapio::thumbnail` takes.
fn thumbnail_size_schema() -> utoipa::openapi::schema::Object {
    use utoipa::openapi::schema::{ObjectBuilder, Type};
    ObjectBuilder::new()
        .schema_type(Type::Integer)
        .description(Some(format!(
            "The picture's longer side, pixels ({} to {}; a smaller map keeps its own size). Default 128.",
            THUMBNAIL_SIDES.start(),
            THUMBNAIL_SIDES.end()
        )))
        .minimum(Some(*THUMBNAIL_SIDES.start()))
        .maximum(Some(*THUMBNAIL_SIDES.end()))
        .examples([serde_json::json!(96)])
        .build()
}

/// Get a map's thumbnail.
///
/// A small greyscale PNG of the map in map_saver's shades (free white, occupied black, unknown
/// grey) with its last row at the top, each pixel the most occupied of the cells it covers so
/// thin walls stay visible. Its `ETag` changes with the picture; `If-None-Match` with it is a
/// 304.
#[utoipa::path(
    get,
    path = "/v1/maps/{name}/thumbnail",
    tag = "maps",
    params(
        ("name" = String, Path, description = "Map name", example = "lobby", pattern = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$"),
        ThumbnailQuery,
    ),
    responses(
        (status = 200, description = "The thumbnail", content_type = "image/png", body = inline(PngImage)),
        (status = 304, description = "The picture is the one `If-None-Match` names"),
        (status = 404, description = "No such map", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Not a valid map name, or `size` out of range", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn get_thumbnail(
    State(st): State<AppState>,
    Path(name): Path<String>,
    query: Result<Query<ThumbnailQuery>, axum::extract::rejection::QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let Query(q) = query.map_err(|e| ApiError::invalid("", e.body_text()))?;
    let size = q.size.unwrap_or(128);
    if !THUMBNAIL_SIDES.contains(&size) {
        return Err(ApiError::invalid(
            "size",
            format!(
                "size: {size} pixels; a thumbnail's side is {} to {}",
                THUMBNAIL_SIDES.start(),
                THUMBNAIL_SIDES.end()
            ),
        ));
    }
    let wanted = headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .map(str::to_owned);
    let store = st.maps.clone();
    let (etag, png) = blocking(move || {
        let (map, info) = store.get(&name).map_err(|e| problem(e, ""))?;
        // the picture is a function of the image, its metadata (thresholds, negate, mode), the
        // size and this server's drawing of it: its tag is known before it is drawn, so a
        // revalidation that matches draws nothing
        let mut h = sha2::Sha256::new();
        for part in [
            env!("CARGO_PKG_VERSION"),
            &info.image_sha256,
            &serde_json::to_string(&info.meta).unwrap_or_default(),
            &size.to_string(),
        ] {
            h.update(part.as_bytes());
            h.update([0]);
        }
        let digest = h.finalize();
        let etag = format!(
            "\"{}\"",
            digest[..12]
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect::<String>()
        );
        let matches = wanted.is_some_and(|v| v.split(',').any(|t| t.trim() == etag));
        let png = (!matches).then(|| crate::mapio::thumbnail(&map, size));
        Ok((etag, png))
    })
    .await?;
    let etag = HeaderValue::from_str(&etag).map_err(|e| ApiError::internal("thumbnail etag", e))?;
    let mut res = match png {
        None => StatusCode::NOT_MODIFIED.into_response(),
        Some(png) => {
            let mut r = png.into_response();
            r.headers_mut()
                .insert(header::CONTENT_TYPE, HeaderValue::from_static("image/png"));
            r
        }
    };
    res.headers_mut().insert(header::ETAG, etag);
    // a replaced map is a new picture under the same URL: revalidate every time
    res.headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    Ok(res)
}

/// A multipart error as a problem: over the body limit is a 413, anything else malformed.
fn multipart_problem(e: axum::extract::multipart::MultipartError) -> ApiError {
    if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
        ApiError::too_large(
            "the request body exceeds the configured size limit (see --max-body-bytes)",
        )
    } else {
        ApiError::bad_json(format!("malformed multipart body: {}", e.body_text()))
    }
}

/// Reads the two parts of an upload, whole within the body timeout (a 408 after it).
async fn upload(
    form: Multipart,
    limit: std::time::Duration,
) -> Result<(String, Vec<u8>), ApiError> {
    tokio::time::timeout(limit, read_parts(form))
        .await
        .map_err(|_| ApiError::body_timeout(limit))?
}

async fn read_parts(mut form: Multipart) -> Result<(String, Vec<u8>), ApiError> {
    let (mut yaml, mut image) = (None, None);
    while let Some(field) = form.next_field().await.map_err(multipart_problem)? {
        let name = field.name().unwrap_or_default().to_string();
        let bytes = field.bytes().await.map_err(multipart_problem)?;
        let slot = match name.as_str() {
            "yaml" => &mut yaml,
            "image" => &mut image,
            other => {
                return Err(ApiError::invalid(
                    other,
                    "unknown part: an upload has the parts `yaml` and `image`",
                ));
            }
        };
        if slot.replace(bytes).is_some() {
            return Err(ApiError::invalid(name, "given twice"));
        }
    }
    let yaml = yaml.ok_or_else(|| ApiError::invalid("yaml", "missing part"))?;
    let image = image.ok_or_else(|| ApiError::invalid("image", "missing part"))?;
    if yaml.len() > MAX_YAML_BYTES {
        return Err(ApiError::invalid(
            "yaml",
            format!("is {} bytes; at most {MAX_YAML_BYTES}", yaml.len()),
        ));
    }
    let yaml =
        String::from_utf8(yaml.to_vec()).map_err(|_| ApiError::invalid("yaml", "is not UTF-8"))?;
    Ok((yaml, image.to_vec()))
}

/// Store a map.
///
/// Creates or replaces the map `name` from a map_server YAML and its PGM or PNG image, read the
/// way Nav2's map_server reads them. Both are checked (the image decoded) before anything is
/// written, so a bad upload changes nothing. Every server sharing the maps directory plans on
/// the new map from its next request. Authorised.
#[utoipa::path(
    put,
    path = "/v1/maps/{name}",
    tag = "maps",
    params(("name" = String, Path, description = "Map name: 1 to 64 of A-Z a-z 0-9 . _ -, starting with a letter or digit, not ending with a dot, without `..`, not a device name (con, prn, aux, nul, com0–9, lpt0–9)", example = "lobby", pattern = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$")),
    request_body(content = MapUpload, content_type = "multipart/form-data"),
    security((), ("bearer" = [])),
    responses(
        (status = 200, description = "The map was replaced", body = MapInfo),
        (status = 201, description = "The map was created", body = MapInfo),
        (status = 400, description = "Malformed multipart body", body = Problem, content_type = "application/problem+json"),
        AuthProblems,
        (status = 408, description = "The body did not arrive within the body timeout", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body over the limit", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Body is not multipart/form-data", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Invalid name, YAML or image; `field` names the offender", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn put_map(
    State(st): State<AppState>,
    _: Admin,
    Path(name): Path<String>,
    form: Result<Multipart, axum::extract::multipart::MultipartRejection>,
) -> Result<(StatusCode, Json<MapInfo>), ApiError> {
    crate::maps::check_name(&name).map_err(|e| problem(e, ""))?;
    let form = form.map_err(|e| {
        ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported-media-type",
            "Unsupported media type",
            format!("{e}: send multipart/form-data with the parts `yaml` and `image`"),
        )
    })?;
    let (yaml, image) = upload(form, st.config.body_timeout).await?;
    let store = st.maps.clone();
    let (info, replaced) =
        blocking(move || store.put(&name, &yaml, &image).map_err(|e| problem(e, ""))).await?;
    tracing::info!(map = %info.name, width = info.width, height = info.height, replaced, "map stored");
    let status = if replaced {
        StatusCode::OK
    } else {
        StatusCode::CREATED
    };
    Ok((status, Json((*info).clone())))
}

/// Delete a map.
///
/// Plans that name it are a 404 from then on. Authorised.
#[utoipa::path(
    delete,
    path = "/v1/maps/{name}",
    tag = "maps",
    params(("name" = String, Path, description = "Map name", example = "lobby", pattern = "^[A-Za-z0-9]([A-Za-z0-9._-]{0,62}[A-Za-z0-9_-])?$")),
    security((), ("bearer" = [])),
    responses(
        (status = 204, description = "Deleted"),
        AuthProblems,
        (status = 404, description = "No such map", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "Not a valid map name", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn delete_map(
    State(st): State<AppState>,
    _: Admin,
    Path(name): Path<String>,
) -> Result<StatusCode, ApiError> {
    let store = st.maps.clone();
    blocking(move || store.delete(&name).map_err(|e| problem(e, ""))).await?;
    Ok(StatusCode::NO_CONTENT)
}

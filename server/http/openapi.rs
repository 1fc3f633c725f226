//! The OpenAPI 3.1 document, generated from the handlers and types (committed as `openapi/openapi.json`).

use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "hplsv",
        description = "Heuristic Planning with Learned Social Value: socially aware A* path planning. \
Scenes are in metres and radians with ROS conventions (REP 103, nav_msgs/OccupancyGrid). \
Errors are RFC 9457 application/problem+json.",
        license(name = "MIT OR Apache-2.0")
    ),
    tags(
        (name = "plan", description = "Path planning"),
        (name = "models", description = "Learned social value models"),
        (name = "train", description = "Training jobs"),
        (name = "scenes", description = "Example scenes"),
        (name = "health", description = "Probes"),
    ),
    components(schemas(super::error::Problem))
)]
struct ApiDoc;

/// The document's fixed parts; paths and schemas are added by the routers.
pub fn base() -> utoipa::openapi::OpenApi {
    ApiDoc::openapi()
}

/// The full generated document, as committed under `openapi/`.
pub fn document() -> utoipa::openapi::OpenApi {
    super::api_router().split_for_parts().1
}

/// The document as pretty JSON with a trailing newline, exactly as committed.
pub fn document_json() -> String {
    let mut s = document()
        .to_pretty_json()
        .expect("the OpenAPI document serialises");
    s.push('\n');
    s
}

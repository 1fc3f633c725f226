//! The OpenAPI 3.1 document, generated from the handlers and types (committed as `openapi/openapi.json`).

use utoipa::openapi::security::{Http, HttpAuthScheme, SecurityScheme};
use utoipa::{Modify, OpenApi};

/// The admin bearer token of the mutating routes (optional for loopback clients of a server
/// started without `--admin-token`, hence `security: [{}, {bearer: []}]` on each).
struct BearerScheme;

impl Modify for BearerScheme {
    fn modify(&self, doc: &mut utoipa::openapi::OpenApi) {
        let components = doc.components.get_or_insert_with(Default::default);
        let mut http = Http::new(HttpAuthScheme::Bearer);
        http.description = Some(
            "The server's --admin-token. Required by mutating routes when the server has one; without one, only loopback clients may call them.".into(),
        );
        components.add_security_scheme("bearer", SecurityScheme::Http(http));
    }
}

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
    components(schemas(super::error::Problem)),
    modifiers(&BearerScheme)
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

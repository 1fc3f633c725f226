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

/// The training config (the card's record) and the training request's overrides of it.
struct TrainConfigSchema;

impl Modify for TrainConfigSchema {
    fn modify(&self, doc: &mut utoipa::openapi::OpenApi) {
        let components = doc.components.get_or_insert_with(Default::default);
        components.schemas.insert(
            "TrainConfig".into(),
            super::train_schema::config_schema(false).into(),
        );
        components.schemas.insert(
            "TrainOverrides".into(),
            super::train_schema::config_schema(true).into(),
        );
    }
}

#[derive(OpenApi)]
#[openapi(
    info(
        title = "hplsv",
        description = "Heuristic Planning with Learned Social Value: socially aware A* path planning. \
Scenes are in metres and radians with ROS conventions (REP 103, nav_msgs/OccupancyGrid). \
Errors are RFC 9457 application/problem+json.",
        license(name = "MIT OR Apache-2.0", identifier = "MIT OR Apache-2.0"),
        contact(name = "hplsv developers")
    ),
    servers(
        (url = "http://localhost:8080", description = "`hplsv serve` on its default address")
    ),
    tags(
        (name = "plan", description = "Path planning"),
        (name = "models", description = "Learned social value models"),
        (name = "train", description = "Training jobs"),
        (name = "scenes", description = "Example scenes"),
        (name = "maps", description = "Stored ROS map_server maps"),
        (name = "health", description = "Probes"),
    ),
    components(schemas(
        super::error::Problem,
        crate::planner::PlanOptions,
        crate::scene::Origin,
        crate::learn::eval::Row,
        crate::learn::train::CurvePoint
    )),
    modifiers(&BearerScheme, &TrainConfigSchema)
)]
struct ApiDoc;

/// The document's fixed parts; paths and schemas are added by the routers.
pub fn base() -> utoipa::openapi::OpenApi {
    ApiDoc::openapi()
}

/// The full generated document, as committed under `openapi/`.
pub fn document() -> utoipa::openapi::OpenApi {
    let mut doc = super::api_router().split_for_parts().1;
    complete(&mut doc, &crate::learn::train::TrainCaps::default());
    doc
}

/// What the routers' document lacks, added the same way for the served `/openapi.json` and the
/// committed one: each scenario's `params.<name>`, the ranges of the plan's knobs, and the
/// training request's caps — this server's (`--max-train-steps` and friends) when served, the
/// defaults when committed.
pub fn complete(doc: &mut utoipa::openapi::OpenApi, caps: &crate::learn::train::TrainCaps) {
    add_scenario_params(doc);
    use utoipa::openapi::RefOr;
    use utoipa::openapi::schema::Schema;
    if let Some(c) = doc.components.as_mut()
        && let Some(RefOr::T(o)) = c.schemas.get_mut("TrainOverrides")
        && super::train_schema::cap_schema(o, caps)
        && let Some(RefOr::T(Schema::Object(r))) = c.schemas.get_mut("TrainRequest")
        && !r.required.iter().any(|f| f == "config")
    {
        // a default over this server's caps must be overridden: the request needs its config
        r.required.push("config".into());
    }
    if let Some(c) = doc.components.as_mut()
        && let Some(p) = c.schemas.get_mut("PlanParams")
    {
        crate::range::document(p, &crate::planner::param_bounds());
    }
}

/// `PlanParams` collects each scenario's (and a planner's own) `params.<name>` in a map, so that
/// unknown fields are refused by name; the document gives each registered scenario's and
/// planner's own typed schema there and no other field.
fn add_scenario_params(doc: &mut utoipa::openapi::OpenApi) {
    use utoipa::openapi::schema::{AdditionalProperties, Schema};
    use utoipa::openapi::{Ref, RefOr};
    let Some(components) = doc.components.as_mut() else {
        return;
    };
    for s in crate::scenario::all() {
        let name = format!("{}Params", scenario_type_name(s.name()));
        components.schemas.insert(name.clone(), s.params_schema());
        if let Some(RefOr::T(Schema::Object(o))) = components.schemas.get_mut("PlanParams") {
            o.properties.insert(
                s.name().to_string(),
                RefOr::Ref(Ref::from_schema_name(name.clone())),
            );
            o.additional_properties = Some(Box::new(AdditionalProperties::FreeForm(false)));
        }
    }
    // a planner's own knobs, `params.<planner>`, where it has any (none of the built-in ones)
    for p in crate::planner::planners::all() {
        let Some(schema) = p.params_schema() else {
            continue;
        };
        let name = format!("{}PlannerParams", scenario_type_name(p.name()));
        components.schemas.insert(name.clone(), schema);
        if let Some(RefOr::T(Schema::Object(o))) = components.schemas.get_mut("PlanParams") {
            o.properties.insert(
                p.name().to_string(),
                RefOr::Ref(Ref::from_schema_name(name)),
            );
        }
    }
}

/// `queue` → `Queue`: the component name of a scenario's parameters.
fn scenario_type_name(name: &str) -> String {
    let mut c = name.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// The document as pretty JSON with a trailing newline, exactly as committed.
pub fn document_json() -> String {
    let mut s = document()
        .to_pretty_json()
        .expect("the OpenAPI document serialises");
    s.push('\n');
    s
}

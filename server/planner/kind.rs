//! A planner's name as requests, responses and the CLI carry it: one of the registered planners
//! (`planners::all`), checked when it is read.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::planners::{self, Planner};

/// Which planner a request asks for: the name of a registered planner (`GET /v1/planners`).
/// Copied freely; reading one from JSON or the command line accepts registered names only.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PlannerKind(&'static str);

/// The name, as the enum it was printed its variant (benches and logs label rows with it).
impl std::fmt::Debug for PlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

#[allow(non_upper_case_globals)]
impl PlannerKind {
    /// Plain A*, c_s = 0 (the paper's "traditional A*").
    pub const Astar: PlannerKind = PlannerKind(planners::astar::NAME);
    /// ROS ProxemicLayer Gaussians around people.
    pub const Proxemic: PlannerKind = PlannerKind(planners::proxemic::NAME);
    /// The known norms' cost: 1 per transition into a zone.
    pub const Oracle: PlannerKind = PlannerKind(planners::oracle::NAME);
    /// The learned social value Q_s of an ONNX model (the paper's method).
    pub const Hplsv: PlannerKind = PlannerKind(planners::hplsv::NAME);
}

impl Default for PlannerKind {
    /// The registry's default planner.
    fn default() -> Self {
        PlannerKind(planners::DEFAULT)
    }
}

impl PlannerKind {
    /// Every registered planner, in registry order.
    pub fn all() -> Vec<PlannerKind> {
        planners::all()
            .iter()
            .map(|p| PlannerKind(p.name()))
            .collect()
    }

    /// The registered planner called `name`.
    pub fn by_name(name: &str) -> Option<PlannerKind> {
        planners::by_name(name).map(|p| PlannerKind(p.name()))
    }

    pub fn name(self) -> &'static str {
        self.0
    }

    /// The planner itself. Every `PlannerKind` names a registered one: it is built only from
    /// the registry's names (and a planner, once registered, stays).
    pub fn planner(self) -> &'static dyn Planner {
        planners::by_name(self.0).expect("a PlannerKind names a registered planner")
    }
}

impl std::fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0)
    }
}

impl std::str::FromStr for PlannerKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        PlannerKind::by_name(s).ok_or_else(|| {
            format!(
                "unknown planner {s:?}; one of {}",
                planners::names().join(", ")
            )
        })
    }
}

impl Serialize for PlannerKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0)
    }
}

impl<'de> Deserialize<'de> for PlannerKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = std::borrow::Cow::<'de, str>::deserialize(d)?;
        PlannerKind::by_name(&s).ok_or_else(|| {
            // serde's own wording for an enum, which the planner was
            let names = planners::names();
            let expected = names
                .iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ");
            serde::de::Error::custom(format!("unknown variant `{s}`, expected one of {expected}"))
        })
    }
}

impl utoipa::PartialSchema for PlannerKind {
    // `example` (not `examples`): the document said it so before the planners were registered
    #[allow(deprecated)]
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        use utoipa::openapi::schema::{ObjectBuilder, SchemaType, Type};
        ObjectBuilder::new()
            .schema_type(SchemaType::Type(Type::String))
            .description(Some("Which social cost the planner adds."))
            .enum_values(Some(planners::names()))
            .example(Some(serde_json::json!(planners::DEFAULT)))
            .into()
    }
}

impl ToSchema for PlannerKind {}

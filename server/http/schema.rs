//! Schemas typed from values: for the configs whose defaults are their documentation (the
//! training config), so the OpenAPI document cannot drift from the code that fills them.

/// A schema typed from a value: objects with each key's type (closed, like the
/// `deny_unknown_fields` structs they come from), arrays of their first item's type, integers
/// apart from other numbers, and the value itself as the example. For configs whose defaults
/// are the documentation: the schema cannot drift from the code that fills it.
pub fn schema_of_value(v: &serde_json::Value) -> utoipa::openapi::schema::Schema {
    use serde_json::Value;
    use utoipa::openapi::schema::{
        AdditionalProperties, ArrayBuilder, ObjectBuilder, Schema, SchemaType, Type,
    };
    let leaf = |t: Type| {
        Schema::Object(
            ObjectBuilder::new()
                .schema_type(SchemaType::Type(t))
                .description(Some(format!("Default: {v}.")))
                .examples([v.clone()])
                .build(),
        )
    };
    match v {
        Value::Null => Schema::Object(ObjectBuilder::new().schema_type(Type::Null).build()),
        Value::Bool(_) => leaf(Type::Boolean),
        Value::Number(n) if n.is_f64() => leaf(Type::Number),
        Value::Number(_) => leaf(Type::Integer),
        Value::String(_) => leaf(Type::String),
        Value::Array(items) => {
            let mut b = ArrayBuilder::new()
                .description(Some(format!("Default: {v}.")))
                .examples([v.clone()]);
            if let Some(first) = items.first() {
                b = b.items(utoipa::openapi::RefOr::T(schema_of_value(first)));
            }
            Schema::Array(b.build())
        }
        Value::Object(map) => {
            let mut b = ObjectBuilder::new()
                .schema_type(Type::Object)
                .examples([v.clone()])
                .additional_properties(Some(AdditionalProperties::FreeForm(false)));
            for (k, x) in map {
                b = b.property(k, schema_of_value(x));
            }
            Schema::Object(b.build())
        }
    }
}

//! JSON (and TOML, YAML) objects only for request and config types.
//!
//! serde's derived `Deserialize` for a struct also reads an *array* of its fields in order, so
//! `"start": [1.5, 2.5, 0]` would pass for `{"x": 1.5, "y": 2.5, "yaw": 0}` and a client's typo
//! of shape would plan instead of being refused. A type marked `#[serde(remote = "Self")]`
//! keeps its derived code as inherent functions; [`objects_only!`] then implements the traits
//! so that only an object (a map) reaches that code, and anything else is "invalid type:
//! sequence, expected …", a 422 naming the field.

/// Implements `Deserialize` (objects only) for a type whose derive carries
/// `#[serde(remote = "Self")]`, and, with `serialize`, `Serialize` as derived.
macro_rules! objects_only {
    ($t:ty, $what:literal) => {
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl<'de> serde::de::Visitor<'de> for V {
                    type Value = $t;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str($what)
                    }
                    fn visit_map<A: serde::de::MapAccess<'de>>(self, m: A) -> Result<$t, A::Error> {
                        // the derived code, reached with a map only
                        <$t>::deserialize(serde::de::value::MapAccessDeserializer::new(m))
                    }
                }
                d.deserialize_map(V)
            }
        }
    };
    ($t:ty, $what:literal, serialize) => {
        $crate::strict::objects_only!($t, $what);
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                <$t>::serialize(self, s)
            }
        }
    };
}
pub(crate) use objects_only;

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    #[serde(remote = "Self", deny_unknown_fields)]
    struct P {
        x: f64,
        #[serde(default)]
        y: f64,
    }
    super::objects_only!(P, "a point", serialize);

    #[derive(Debug, PartialEq, Deserialize)]
    #[serde(remote = "Self", deny_unknown_fields, default)]
    struct C {
        n: u32,
    }
    impl Default for C {
        fn default() -> Self {
            C { n: 7 }
        }
    }
    super::objects_only!(C, "a config");

    #[test]
    fn objects_are_read_as_derived_and_arrays_are_refused() {
        for (text, want) in [
            (r#"{"x": 1.0, "y": 2.0}"#, Ok(P { x: 1.0, y: 2.0 })),
            (r#"{"x": 1.0}"#, Ok(P { x: 1.0, y: 0.0 })),
            (
                "[1.0, 2.0]",
                Err("invalid type: sequence, expected a point"),
            ),
            ("[1.0]", Err("invalid type: sequence, expected a point")),
            (
                "1.0",
                Err("invalid type: floating point `1.0`, expected a point"),
            ),
            ("null", Err("invalid type: null, expected a point")),
            (r#"{"x": 1.0, "z": 0}"#, Err("unknown field `z`")),
            (r#"{"y": 1.0}"#, Err("missing field `x`")),
        ] {
            let got = serde_json::from_str::<P>(text).map_err(|e| e.to_string());
            match (got, want) {
                (Ok(p), Ok(w)) => assert_eq!(p, w, "{text}"),
                (Err(e), Err(w)) => assert!(e.starts_with(w), "{text}: {e}"),
                (got, want) => panic!("{text}: got {got:?}, want {want:?}"),
            }
        }
        assert_eq!(
            serde_json::to_string(&P { x: 1.0, y: 2.0 }).unwrap(),
            r#"{"x":1.0,"y":2.0}"#
        );
    }

    #[test]
    fn container_defaults_and_other_formats_still_work() {
        assert_eq!(serde_json::from_str::<C>("{}").unwrap(), C { n: 7 });
        assert_eq!(toml::from_str::<C>("n = 3").unwrap(), C { n: 3 });
        assert!(serde_json::from_str::<C>("[3]").is_err());
        // as a field, inside a list, and behind Option
        let v: Vec<Option<P>> = serde_json::from_str(r#"[{"x": 1.0}, null]"#).unwrap();
        assert_eq!(v, [Some(P { x: 1.0, y: 0.0 }), None]);
        assert!(serde_json::from_str::<Vec<P>>("[[1.0, 2.0]]").is_err());
    }
}

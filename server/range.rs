//! A numeric knob's documented range, stated once: the request's check and the OpenAPI schema
//! both read it, so the two cannot disagree.

use utoipa::openapi::RefOr;
use utoipa::openapi::schema::Schema;

use crate::scene::SceneError;

/// The values a knob may take: from `min` (or above it, when `min_exclusive`) to `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
    pub min_exclusive: bool,
}

impl Range {
    /// [min, max].
    pub const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_exclusive: false,
        }
    }

    /// (min, max].
    pub const fn above(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_exclusive: true,
        }
    }

    /// Whether a (finite) value is in range.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && x <= self.max
            && if self.min_exclusive {
                x > self.min
            } else {
                x >= self.min
            }
    }

    /// The range in words, for an error message.
    pub fn describe(&self) -> String {
        if self.min_exclusive {
            format!("a number > {} and ≤ {}", self.min, self.max)
        } else {
            format!("a number from {} to {}", self.min, self.max)
        }
    }

    /// Writes the range into a number's schema (`minimum` or `exclusiveMinimum`, and
    /// `maximum`); whole numbers as integers, as the document writes them.
    fn write(&self, p: &mut utoipa::openapi::schema::Object) {
        use utoipa::Number;
        let number = |x: f64| {
            if x.fract() == 0.0 && x.abs() < 1e15 {
                Number::Int(x as isize)
            } else {
                Number::Float(x)
            }
        };
        if self.min_exclusive {
            p.exclusive_minimum = Some(number(self.min));
            p.minimum = None;
        } else {
            p.minimum = Some(number(self.min));
            p.exclusive_minimum = None;
        }
        p.maximum = Some(number(self.max));
    }

    /// The value when it is in range (or absent); else a 422 naming `field`.
    pub fn check(&self, field: &str, v: Option<f64>) -> Result<Option<f64>, SceneError> {
        match v {
            Some(x) if !self.contains(x) => Err(SceneError::new(
                field.to_string(),
                format!("must be {}", self.describe()),
            )),
            other => Ok(other),
        }
    }
}

/// The range of `field` in a table of them.
pub fn of(bounds: &[(&str, Range)], field: &str) -> Range {
    bounds
        .iter()
        .find(|(n, _)| *n == field)
        .map(|(_, r)| *r)
        .unwrap_or_else(|| panic!("no range is stated for {field}"))
}

/// Writes each named property's range into an object schema (`minimum` or
/// `exclusiveMinimum`, and `maximum`); a property the schema does not have is a programming
/// error, caught by the OpenAPI tests.
pub fn document(schema: &mut RefOr<Schema>, bounds: &[(&str, Range)]) {
    let RefOr::T(Schema::Object(o)) = schema else {
        panic!("ranges are written into object schemas");
    };
    for (name, r) in bounds {
        let Some(RefOr::T(Schema::Object(p))) = o.properties.get_mut(*name) else {
            panic!("the schema has no property {name}");
        };
        r.write(p);
    }
}

/// The schema at a dotted path (`dqn.lr`; `scenes.cells[]` for an array's items), or None.
pub fn schema_at<'a>(schema: &'a mut Schema, path: &str) -> Option<&'a mut Schema> {
    use utoipa::openapi::schema::ArrayItems;
    let mut at = schema;
    for part in path.split('.') {
        let (name, items) = match part.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (part, false),
        };
        at = match at {
            Schema::Object(o) => match o.properties.get_mut(name) {
                Some(RefOr::T(p)) => p,
                _ => return None,
            },
            _ => return None,
        };
        if items {
            at = match at {
                Schema::Array(a) => match &mut a.items {
                    ArrayItems::RefOrSchema(i) => match i.as_mut() {
                        RefOr::T(i) => i,
                        RefOr::Ref(_) => return None,
                    },
                    ArrayItems::False => return None,
                },
                _ => return None,
            };
        }
    }
    Some(at)
}

/// Writes ranges stated by dotted path into a nested schema; a path the schema lacks is a
/// programming error, caught by the OpenAPI tests.
pub fn document_paths<S: AsRef<str>>(schema: &mut Schema, bounds: &[(S, Range)]) {
    for (path, r) in bounds {
        let path = path.as_ref();
        match schema_at(schema, path) {
            Some(Schema::Object(p)) => r.write(p),
            _ => panic!("the schema has no number at {path}"),
        }
    }
}

/// The first value of `value` (a serialised config) out of its range, named as its field
/// (`dqn.lr`, `scenes.cells[1]`), with the range's words.
pub fn first_out_of<S: AsRef<str>>(
    value: &serde_json::Value,
    bounds: &[(S, Range)],
) -> Option<(String, String)> {
    for (path, r) in bounds {
        let path = path.as_ref();
        let mut found: Vec<(String, &serde_json::Value)> = vec![(String::new(), value)];
        for part in path.split('.') {
            let (name, items) = match part.strip_suffix("[]") {
                Some(n) => (n, true),
                None => (part, false),
            };
            let mut next = Vec::new();
            for (at, v) in found {
                let field = if at.is_empty() {
                    name.to_string()
                } else {
                    format!("{at}.{name}")
                };
                let Some(x) = v.get(name) else { continue };
                match (items, x) {
                    (true, serde_json::Value::Array(list)) => next.extend(
                        list.iter()
                            .enumerate()
                            .map(|(k, i)| (format!("{field}[{k}]"), i)),
                    ),
                    (true, _) => {}
                    (false, x) => next.push((field, x)),
                }
            }
            found = next;
        }
        for (field, v) in found {
            // a number the range refuses, or something else where a number belongs (NaN
            // serialises as null)
            if !v.as_f64().is_some_and(|x| r.contains(x)) {
                return Some((field, format!("must be {}", r.describe())));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hold_their_ends_and_refuse_the_rest() {
        let r = Range::closed(0.0, 1.0);
        for (x, ok) in [
            (0.0, true),
            (1.0, true),
            (-0.1, false),
            (1.1, false),
            (f64::NAN, false),
        ] {
            assert_eq!(r.contains(x), ok, "{x}");
        }
        let open = Range::above(0.0, 1.0);
        assert!(!open.contains(0.0) && open.contains(1e-9) && open.contains(1.0));
        let e = r.check("params.w", Some(2.0)).unwrap_err();
        assert_eq!(e.field, "params.w");
        assert!(e.to_string().contains("from 0 to 1"), "{e}");
        assert_eq!(open.check("params.k_s", None).unwrap(), None);
        assert!(open.describe().contains("> 0"));
    }
}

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
    use utoipa::Number;
    let RefOr::T(Schema::Object(o)) = schema else {
        panic!("ranges are written into object schemas");
    };
    for (name, r) in bounds {
        let Some(RefOr::T(Schema::Object(p))) = o.properties.get_mut(*name) else {
            panic!("the schema has no property {name}");
        };
        // whole numbers as integers, as the document writes them
        let number = |x: f64| {
            if x.fract() == 0.0 && x.abs() < 1e15 {
                Number::Int(x as isize)
            } else {
                Number::Float(x)
            }
        };
        if r.min_exclusive {
            p.exclusive_minimum = Some(number(r.min));
            p.minimum = None;
        } else {
            p.minimum = Some(number(r.min));
            p.exclusive_minimum = None;
        }
        p.maximum = Some(number(r.max));
    }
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

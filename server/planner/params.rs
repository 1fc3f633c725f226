//! Range checks of a plan's numeric knobs: each is a 422 naming `params.<field>` when out of
//! its documented range.

use crate::scene::SceneError;

pub(super) fn param(
    field: &str,
    v: Option<f64>,
    ok: impl Fn(f64) -> bool,
    what: &str,
) -> Result<Option<f64>, SceneError> {
    match v {
        Some(x) if !x.is_finite() || !ok(x) => Err(SceneError::new(
            format!("params.{field}"),
            format!("must be {what}"),
        )),
        other => Ok(other),
    }
}

/// A parameter in [0, max].
pub(super) fn nonneg(field: &str, v: Option<f64>, max: f64) -> Result<Option<f64>, SceneError> {
    param(
        field,
        v,
        |x| (0.0..=max).contains(&x),
        &format!("a number from 0 to {max}"),
    )
}

/// A parameter in (0, max].
pub(super) fn positive(field: &str, v: Option<f64>, max: f64) -> Result<Option<f64>, SceneError> {
    param(
        field,
        v,
        |x| x > 0.0 && x <= max,
        &format!("a number > 0 and ≤ {max}"),
    )
}

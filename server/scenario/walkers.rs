//! People walking by: a person with a velocity (`vx`, `vy`) over walking pace owns the strip
//! they will cover in the next `horizon_s` seconds plus their personal space. Crossing in front
//! of a walker is the violation; passing behind them is fine (behind is only their personal
//! space). One implementation for the oracle, the trainer's reward and the evaluator.
//!
//! The proxemic baseline reads the same velocity as ROS social_navigation_layers does (its
//! front Gaussian stretched by 1 + |v|·factor, `crate::social::proxemic`).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{Scenario, SceneInput, Zone, param, parse_params};
use crate::grid::{Vec2, dist_to_segment};
use crate::range::Range;
use crate::scene::{Person, SceneError};

pub const NAME: &str = "walkers";
/// Default look-ahead: the strip a walker covers in this many seconds, s.
pub const DEFAULT_HORIZON_S: f64 = 2.0;
/// Default half width of that strip, metres (a walker's shoulders and some room).
pub const DEFAULT_HALF_WIDTH: f64 = 0.45;
/// Default radius of a walker's personal space, metres (all round, behind included).
pub const DEFAULT_PERSONAL: f64 = 0.5;
/// Default widening of a predicted walker's zone per second ahead, m/s: constant velocity
/// drifts from where people really go by about this much.
pub const DEFAULT_SPREAD: f64 = 0.0;

/// The ranges of `params.{name}`: its check and its schema read them.
pub const BOUNDS: &[(&str, Range)] = &[
    ("horizon_s", Range::closed(0.0, 30.0)),
    ("half_width", Range::closed(0.0, 10.0)),
    ("personal", Range::closed(0.0, 10.0)),
    ("spread", Range::closed(0.0, 5.0)),
];

/// The walkers' knobs, `params.walkers` in a plan request; `None` means the documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"horizon_s": 2.0}))]
pub struct WalkerParams {
    /// Seconds of walking ahead of a walker that are theirs. Default 2.
    #[schema(example = 2.0)]
    pub horizon_s: Option<f64>,
    /// Half width of the strip ahead, metres. Default 0.45.
    #[schema(example = 0.45)]
    pub half_width: Option<f64>,
    /// Radius of a walker's personal space, metres. Default 0.5.
    #[schema(example = 0.5)]
    pub personal: Option<f64>,
    /// In a space-time plan, how much a predicted walker's personal space and strip widen
    /// per second ahead of now, m/s (the prediction's uncertainty). Default 0.
    #[schema(example = 0.2)]
    pub spread: Option<f64>,
}

crate::strict::objects_only!(WalkerParams, "the walkers layer's parameters", serialize);

/// One walker's zone: where they are, where they will be after the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walker {
    /// Index into the scene's people.
    pub person: usize,
    pub at: Vec2,
    pub ahead: Vec2,
}

/// A scene read for people walking by.
#[derive(Debug, Clone, PartialEq)]
pub struct Walkers {
    pub walkers: Vec<Walker>,
    pub horizon_s: f64,
    pub half_width: f64,
    pub personal: f64,
    /// The widening per second ahead, and the seconds ahead this reading is.
    pub spread: f64,
    pub ahead_s: f64,
}

impl Walkers {
    /// The walkers of a scene as it is now.
    pub fn new(people: &[Person], p: &WalkerParams) -> Walkers {
        Walkers::ahead(people, p, 0.0)
    }

    /// The walkers of a scene predicted `ahead_s` seconds from now: personal space and strip
    /// widened by `spread` × `ahead_s`.
    pub fn ahead(people: &[Person], p: &WalkerParams, ahead_s: f64) -> Walkers {
        let horizon_s = p.horizon_s.unwrap_or(DEFAULT_HORIZON_S);
        let walkers = people
            .iter()
            .enumerate()
            .filter(|(_, q)| q.is_walking())
            .map(|(k, q)| Walker {
                person: k,
                at: q.position(),
                ahead: q.position() + q.velocity() * horizon_s,
            })
            .collect();
        let spread = p.spread.unwrap_or(DEFAULT_SPREAD);
        let widen = spread * ahead_s.max(0.0);
        Walkers {
            walkers,
            horizon_s,
            half_width: p.half_width.unwrap_or(DEFAULT_HALF_WIDTH) + widen,
            personal: p.personal.unwrap_or(DEFAULT_PERSONAL) + widen,
            spread,
            ahead_s,
        }
    }
}

impl Zone for Walkers {
    fn scenario(&self) -> &'static str {
        NAME
    }

    fn violates(&self, p: Vec2) -> bool {
        self.walkers.iter().any(|w| {
            (p - w.at).norm() <= self.personal
                || dist_to_segment(p, w.at, w.ahead) <= self.half_width
        })
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let r = self.personal.max(self.half_width);
        let pad = Vec2::new(r, r);
        self.walkers
            .iter()
            .map(|w| (w.at.inf(&w.ahead) - pad, w.at.sup(&w.ahead) + pad))
            .reduce(|(lo, hi), (l, h)| (lo.inf(&l), hi.sup(&h)))
    }

    fn members(&self) -> Vec<usize> {
        self.walkers.iter().map(|w| w.person).collect()
    }

    fn params_used(&self) -> serde_json::Value {
        serde_json::json!({
            "horizon_s": self.horizon_s,
            "half_width": self.half_width,
            "personal": self.personal,
            "spread": self.spread,
        })
    }
}

/// The walker scenario.
#[derive(Debug, Clone, Copy, Default)]
pub struct WalkerScenario;

impl Scenario for WalkerScenario {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "Do not cross in front of someone walking by: the strip they cover in the next seconds, and their personal space; passing behind is fine"
    }

    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        super::schema_with::<WalkerParams>(BOUNDS)
    }

    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, SceneError> {
        let p: WalkerParams = parse_params(NAME, params)?;
        let p = WalkerParams {
            horizon_s: param(NAME, BOUNDS, "horizon_s", p.horizon_s)?,
            half_width: param(NAME, BOUNDS, "half_width", p.half_width)?,
            personal: param(NAME, BOUNDS, "personal", p.personal)?,
            spread: param(NAME, BOUNDS, "spread", p.spread)?,
        };
        Ok(Box::new(Walkers::ahead(input.people, &p, input.ahead_s)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walker(x: f64, y: f64, vx: f64, vy: f64) -> Person {
        let mut p = Person::at(x, y, vy.atan2(vx));
        p.vx = vx;
        p.vy = vy;
        p
    }

    #[test]
    fn the_strip_ahead_is_theirs_and_behind_them_is_not() {
        let w = Walkers::new(&[walker(0.0, 0.0, 1.0, 0.0)], &WalkerParams::default());
        assert_eq!(w.members(), vec![0]);
        // (point, in the zone): ahead within the 2 s strip, beside it, behind, beyond the horizon
        let cases = [
            (Vec2::new(1.0, 0.0), true),
            (Vec2::new(1.9, 0.3), true),
            (Vec2::new(1.0, 0.6), false),
            (Vec2::new(-0.4, 0.0), true),
            (Vec2::new(-0.8, 0.0), false),
            (Vec2::new(2.6, 0.0), false),
        ];
        for (p, expect) in cases {
            assert_eq!(w.violates(p), expect, "{p:?}");
        }
        let (lo, hi) = w.bounds().unwrap();
        assert!(lo.x <= -0.5 && hi.x >= 2.45 && lo.y <= -0.45 && hi.y >= 0.45);
    }

    #[test]
    fn people_standing_or_shuffling_are_no_walkers_and_the_horizon_is_a_knob() {
        let slow = walker(0.0, 0.0, 0.1, 0.1);
        let standing = Person::at(1.0, 1.0, 0.0);
        let w = Walkers::new(&[slow, standing], &WalkerParams::default());
        assert!(w.walkers.is_empty() && w.bounds().is_none());
        let fast = [walker(0.0, 0.0, 0.0, 1.5)];
        let short = Walkers::new(
            &fast,
            &WalkerParams {
                horizon_s: Some(0.5),
                ..Default::default()
            },
        );
        assert!(!short.violates(Vec2::new(0.0, 2.0)));
        assert!(Walkers::new(&fast, &WalkerParams::default()).violates(Vec2::new(0.0, 2.0)));
    }
}

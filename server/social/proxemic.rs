//! The proxemic baseline: ROS social_navigation_layers' ProxemicLayer Gaussian around each person.

use std::f64::consts::{FRAC_PI_2, PI};

use super::{BuildInput, CostProvider, ProviderError, SocialCostMap};
use crate::grid::CellRect;
use crate::grid::Vec2;
use crate::scene::Person;

/// ProxemicLayer parameters, with costs normalised so that 1.0 is lethal (254).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProxemicParams {
    /// Peak cost at the person (ProxemicLayer `amplitude` 77 of 254).
    pub amplitude: f64,
    /// Gaussian variance in m² (`covariance`).
    pub covariance: f64,
    /// Costs below this are dropped (`cutoff` 10 of 254).
    pub cutoff: f64,
    /// Velocity scaling (ProxemicLayer `factor`, default 5): in front of a moving person — the
    /// half-plane their velocity points into — the variance along the velocity is
    /// covariance·(1 + |v|·factor). A person standing still gets a round Gaussian.
    pub factor: f64,
}

impl ProxemicParams {
    /// ProxemicLayer's defaults (the plan knobs `params.proxemic_*` default to them).
    pub const DEFAULT: ProxemicParams = ProxemicParams {
        amplitude: 77.0 / 254.0,
        covariance: 0.25,
        cutoff: 10.0 / 254.0,
        factor: 5.0,
    };
}

impl Default for ProxemicParams {
    fn default() -> Self {
        ProxemicParams::DEFAULT
    }
}

fn gaussian(d: Vec2, a: f64, varx: f64, vary: f64, skew: f64) -> f64 {
    let h = d.norm();
    let angle = d.y.atan2(d.x);
    let mx = (angle - skew).cos() * h;
    let my = (angle - skew).sin() * h;
    a * (-(mx * mx / (2.0 * varx) + my * my / (2.0 * vary))).exp()
}

fn shortest_angular_distance(from: f64, to: f64) -> f64 {
    let d = (to - from + PI).rem_euclid(2.0 * PI) - PI;
    if d < -PI { d + 2.0 * PI } else { d }
}

impl ProxemicParams {
    /// The front stretch of a person: 1 + |v|·factor, as ProxemicLayer::updateBounds computes it.
    fn stretch(&self, person: &Person) -> f64 {
        1.0 + person.speed() * self.factor
    }

    /// The cost one person puts at world point p, as ProxemicLayer::updateCosts computes it:
    /// the front is the direction of the person's velocity (ROS reads the angle of the
    /// velocity, not of the pose).
    pub fn cost(&self, person: &Person, p: Vec2) -> f64 {
        let d = p - Vec2::new(person.x, person.y);
        let ma = d.y.atan2(d.x);
        let angle = person.vy.atan2(person.vx);
        let diff = shortest_angular_distance(angle, ma);
        let a = if diff.abs() < FRAC_PI_2 {
            gaussian(
                d,
                self.amplitude,
                self.covariance * self.stretch(person),
                self.covariance,
                angle,
            )
        } else {
            gaussian(d, self.amplitude, self.covariance, self.covariance, 0.0)
        };
        if a < self.cutoff { 0.0 } else { a }
    }

    /// Distance from `person` beyond which their cost is below the cutoff
    /// (ProxemicLayer::get_radius with the stretched variance).
    pub fn radius(&self, person: &Person) -> f64 {
        let var = self.covariance * self.stretch(person);
        (-2.0 * var * (self.cutoff / self.amplitude).ln())
            .max(0.0)
            .sqrt()
    }
}

/// The proxemic provider: c_s of a transition is the cost of its destination cell, the
/// maximum over people of their Gaussians.
#[derive(Debug, Clone, Copy, Default)]
pub struct Proxemic {
    pub params: ProxemicParams,
}

impl CostProvider for Proxemic {
    fn name(&self) -> &'static str {
        "proxemic"
    }

    fn cache_key(&self, key: &mut Vec<u8>) {
        key.extend_from_slice(b"proxemic");
        for v in [
            self.params.amplitude,
            self.params.covariance,
            self.params.cutoff,
            self.params.factor,
        ] {
            key.extend_from_slice(&v.to_bits().to_le_bytes());
        }
    }
    fn reads_zone(&self) -> bool {
        false
    }

    fn build(&self, input: &BuildInput<'_>) -> Result<SocialCostMap, ProviderError> {
        if input.people.is_empty() {
            return Ok(SocialCostMap::empty());
        }
        let geo = input.geometry;
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        for p in input.people {
            let rad = self.params.radius(p);
            lo = lo.inf(&Vec2::new(p.x - rad, p.y - rad));
            hi = hi.sup(&Vec2::new(p.x + rad, p.y + rad));
        }
        let inner = CellRect::covering(geo, lo, hi, 0);
        let region = CellRect::covering(geo, lo, hi, 1);
        input.limits.check_region(region)?;
        let mut cell = vec![0.0f32; inner.cells()];
        for (k, (i, j)) in inner.iter().enumerate() {
            // every person is read for every cell: check for cancellation once per row
            if i == inner.i0 && input.limits.cancel.is_cancelled() {
                return Err(ProviderError::Cancelled);
            }
            let c = geo.center(i, j);
            cell[k] = input
                .people
                .iter()
                .map(|p| self.params.cost(p, c))
                .fold(0.0, f64::max) as f32;
        }
        Ok(SocialCostMap::from_cell_costs(geo, region, |i, j| {
            inner.local(i, j).map_or(0.0, |k| cell[k])
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn person(yaw: f64) -> Person {
        Person::at(1.0, 2.0, yaw)
    }

    #[test]
    fn matches_the_proxemic_layer_formula() {
        let p = ProxemicParams::default();
        let a = 77.0 / 254.0;
        // at the person: the amplitude
        assert!((p.cost(&person(0.0), Vec2::new(1.0, 2.0)) - a).abs() < 1e-12);
        // 0.5 m away, standing still: round Gaussian with variance 0.25
        let expect = a * (-(0.25f64) / (2.0 * 0.25)).exp();
        for d in [
            Vec2::new(0.5, 0.0),
            Vec2::new(0.0, -0.5),
            Vec2::new(-0.5, 0.0),
        ] {
            assert!((p.cost(&person(0.3), Vec2::new(1.0, 2.0) + d) - expect).abs() < 1e-12);
        }
        // below the cutoff: zero
        assert_eq!(p.cost(&person(0.0), Vec2::new(3.0, 2.0)), 0.0);
        // a person walking along +x at 0.4 m/s, facing anywhere: the front (along the
        // velocity) is stretched by 1 + 0.4·5 = 3, the back is not
        let walker = Person {
            vx: 0.4,
            ..person(2.0)
        };
        let front = p.cost(&walker, Vec2::new(1.8, 2.0));
        let back = p.cost(&walker, Vec2::new(0.2, 2.0));
        assert!(front > back);
        assert!((front - a * (-(0.64f64) / (2.0 * 0.75)).exp()).abs() < 1e-12);
        assert!((back - a * (-(0.64f64) / (2.0 * 0.25)).exp()).abs() < 1e-12);
        assert!(p.radius(&walker) > p.radius(&person(0.0)));
        // radius is where the cost falls to the cutoff
        let r = p.radius(&person(0.0));
        assert!((p.amplitude * (-(r * r) / (2.0 * 0.25)).exp() - p.cutoff).abs() < 1e-12);
    }
}

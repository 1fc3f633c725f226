//! Where people will be: the predictor a time-aware plan asks for each person's position and
//! velocity at a later time. Constant velocity is the default; the trait is the seam where a
//! learned predictor (or, for evaluation only, the recorded truth) plugs in.

use crate::scene::Person;

/// Predicts the scene's people forward in time.
pub trait Predictor: Send + Sync {
    /// The people as they will be `t` seconds from now, in the same order (a person the
    /// predictor cannot place is `None`: gone from the scene).
    fn predict(&self, people: &[Person], t: f64) -> Vec<Option<Person>>;
    /// A short name, reported with the plan.
    fn name(&self) -> &'static str;
}

/// Everyone keeps their velocity: the baseline of trajectory prediction, and what a tracker's
/// estimate gives without a model.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConstantVelocity;

impl Predictor for ConstantVelocity {
    fn predict(&self, people: &[Person], t: f64) -> Vec<Option<Person>> {
        people
            .iter()
            .map(|p| {
                Some(Person {
                    x: p.x + p.vx * t,
                    y: p.y + p.vy * t,
                    ..p.clone()
                })
            })
            .collect()
    }

    fn name(&self) -> &'static str {
        "constant_velocity"
    }
}

/// Whether anyone in the scene is walking: only then does time change what a plan sees.
pub fn anyone_walking(people: &[Person]) -> bool {
    people.iter().any(Person::is_walking)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_velocity_moves_walkers_and_leaves_standing_people() {
        let mut w = Person::at(1.0, 2.0, 0.0);
        w.vx = 1.0;
        w.vy = -0.5;
        let s = Person::at(5.0, 5.0, 1.0);
        let out = ConstantVelocity.predict(&[w.clone(), s.clone()], 2.0);
        let w2 = out[0].clone().unwrap();
        assert_eq!((w2.x, w2.y, w2.vx, w2.vy), (3.0, 1.0, 1.0, -0.5));
        assert_eq!(out[1].as_ref(), Some(&s));
        assert!(anyone_walking(&[w]) && !anyone_walking(&[s]));
    }
}

//! Named example scenes in the API's own format (the page's presets, `GET /v1/scenes`): every
//! norm's own (`NormData::presets`), in layer order. Built by the same scene builders as
//! training and evaluation.

use std::f64::consts::PI;

#[cfg(test)]
use std::f64::consts::FRAC_PI_2;

use serde::Serialize;
use utoipa::ToSchema;

use super::Preset;
use crate::scene::Scene;

/// A preset's name and what it shows.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct PresetInfo {
    /// Name, for `GET /v1/scenes/{name}`.
    #[schema(example = "demo")]
    pub name: &'static str,
    /// One-line title.
    #[schema(example = "The paper's 30×30 demo")]
    pub title: &'static str,
    /// What the scene shows.
    #[schema(example = "Two people queue above the goal at 1 m cells.")]
    pub description: &'static str,
    /// The scenario whose norm the scene shows.
    #[schema(example = "queue")]
    pub scenario: &'static str,
}

/// Every preset with its scenario, scenario by scenario in layer order.
fn all() -> Vec<(&'static str, Preset)> {
    super::all()
        .iter()
        .flat_map(|d| d.presets().into_iter().map(move |p| (d.rule().name(), p)))
        .collect()
}

/// Every preset, in the page's order.
pub fn list() -> Vec<PresetInfo> {
    all()
        .into_iter()
        .map(|(scenario, p)| PresetInfo {
            name: p.name,
            title: p.title,
            description: p.description,
            scenario,
        })
        .collect()
}

/// The preset scene of that name. Headings are given in (−π, π], so the page and clients show
/// −90° rather than 270° or 473°.
pub fn scene(name: &str) -> Option<Scene> {
    all()
        .into_iter()
        .find(|(_, p)| p.name == name)
        .map(|(_, p)| {
            let mut s = (p.build)();
            s.start.yaw = wrap(s.start.yaw);
            for q in &mut s.people {
                q.yaw = wrap(q.yaw);
            }
            s
        })
}

/// An angle in (−π, π].
fn wrap(a: f64) -> f64 {
    let a = (a + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI { a + 2.0 * PI } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The people queueing in a preset: everyone of a queue preset, and the queue of the lobby
    /// presets (their first three; the rest talk or walk by).
    fn queueing(name: &str, s: &Scene) -> usize {
        match name {
            "lobby" | "lobby-rush" => 3,
            _ if list()
                .iter()
                .any(|p| p.name == name && p.scenario == "queue") =>
            {
                s.people.len()
            }
            _ => 0,
        }
    }

    #[test]
    fn every_queue_faces_its_head_away_from_the_goal_as_in_the_demo() {
        let mut checked = 0;
        for p in list() {
            let s = scene(p.name).unwrap();
            for q in &s.people[..queueing(p.name, &s)] {
                let away = (q.y - s.goal.y).atan2(q.x - s.goal.x);
                assert!(
                    (q.yaw - away).cos() > 0.7,
                    "{}: the person at ({:.2}, {:.2}) faces {:.0}°, the goal is behind them at {:.0}°",
                    p.name,
                    q.x,
                    q.y,
                    q.yaw.to_degrees(),
                    (away + PI).to_degrees()
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 19, "people checked");
    }

    #[test]
    fn headings_are_given_in_minus_pi_to_pi() {
        for p in list() {
            let s = scene(p.name).unwrap();
            for yaw in s.people.iter().map(|q| q.yaw).chain([s.start.yaw]) {
                assert!(yaw > -PI && yaw <= PI, "{}: {yaw}", p.name);
            }
        }
        for (a, want) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (-FRAC_PI_2 - 2.0 * PI, -FRAC_PI_2),
        ] {
            assert!((wrap(a) - want).abs() < 1e-12, "wrap({a}) = {}", wrap(a));
        }
    }
}

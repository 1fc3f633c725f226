//! Named example scenes in the API's own format (the page's presets, `GET /v1/scenes`): every
//! scenario's own, and the queue's — the paper's demo, the demo rotated, the 100×100 map, a
//! 0.2 m continuous scene and a walled room. Built by the same scene builders as training and
//! evaluation.

use std::f64::consts::{FRAC_PI_2, PI};

use serde::Serialize;
use utoipa::ToSchema;

use crate::grid::Vec2;
use crate::learn::scenes::{demo_scene, queue_scene, walled_room};
use crate::scenario::Preset;
use crate::scene::{Pose, Scene};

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

/// The queue's example scenes.
pub fn queue_presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "demo",
            title: "The paper's 30×30 demo",
            description: "Two people queue above the goal at 1 m cells, as in the paper's Figure 1; the start is at the top left, where the shortest path cuts the queue.",
            build: demo,
        },
        Preset {
            name: "demo-rotated",
            title: "The demo, rotated",
            description: "The demo queue turned by 135°: the queue stands down and to the left of the goal, its entry slot opens to the top right.",
            build: rotated_demo,
        },
        Preset {
            name: "map-100",
            title: "100×100 map",
            description: "The demo queue in the middle of a 100×100 map at 1 m, as in the paper's Figure 2a, with the start far beyond its end.",
            build: map_100,
        },
        Preset {
            name: "continuous",
            title: "0.2 m continuous scene",
            description: "Four people queueing diagonally with uneven spacing in a 6.4 m window at 0.2 m cells.",
            build: continuous,
        },
        Preset {
            name: "walled-room",
            title: "Walled room",
            description: "An 8×6 m room at 0.2 m cells with a door on the left; the queue stands along the bottom wall.",
            build: room,
        },
    ]
}

/// Every preset with its scenario, scenario by scenario in layer order.
fn all() -> Vec<(&'static str, Preset)> {
    crate::scenario::all()
        .iter()
        .flat_map(|s| s.presets().into_iter().map(move |p| (s.name(), p)))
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

fn demo() -> Scene {
    let mut s = demo_scene();
    s.start = Pose {
        x: 1.5,
        y: 28.5,
        yaw: 0.0,
    };
    s
}

fn rotated_demo() -> Scene {
    let mut s = demo_scene();
    let c = Vec2::new(s.goal.x, s.goal.y);
    let th = 0.75 * PI;
    let (sn, cs) = th.sin_cos();
    for p in &mut s.people {
        let d = Vec2::new(p.x, p.y) - c;
        p.x = c.x + cs * d.x - sn * d.y;
        p.y = c.y + sn * d.x + cs * d.y;
        p.yaw += th;
    }
    // the queue now stands down and to the left of the goal, its entry slot opens towards the
    // top right; start beyond the queue's far end, where the shortest path runs along it
    s.start = Pose {
        x: 2.5,
        y: 2.5,
        yaw: FRAC_PI_2,
    };
    s
}

fn map_100() -> Scene {
    let up = FRAC_PI_2;
    let mut s = queue_scene(
        100,
        100,
        1.0,
        Vec2::new(50.5, 50.5),
        &[(Vec2::new(0.0, 2.0), up), (Vec2::new(0.0, 4.0), up)],
        None,
    );
    // above the queue's far end, 45 m away: plain A* walks straight down along the queue
    s.start = Pose {
        x: 45.5,
        y: 95.5,
        yaw: -FRAC_PI_2,
    };
    s
}

fn continuous() -> Scene {
    let dir = 0.8f64;
    let (u, v) = (
        Vec2::new(dir.cos(), dir.sin()),
        Vec2::new(-dir.sin(), dir.cos()),
    );
    let people: Vec<(Vec2, f64)> = [(0.8, 0.05), (1.75, -0.08), (2.6, 0.1), (3.5, 0.0)]
        .iter()
        // facing the queue's head, away from the goal (the slot at its end), as in the demo
        .map(|&(along, side)| (u * along + v * side, dir))
        .collect();
    let mut s = queue_scene(32, 32, 0.2, Vec2::new(1.9, 1.7), &people, None);
    s.start = Pose {
        x: 5.9,
        y: 2.1,
        yaw: PI,
    };
    s
}

fn room() -> Scene {
    let mut s = walled_room();
    s.start = Pose {
        x: 6.5,
        y: 4.5,
        yaw: PI,
    };
    s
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

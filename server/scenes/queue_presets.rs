//! The queue's example scenes: the paper's demo and its variants (rotated, 100², continuous,
//! a walled room), as the page's presets and the tests' fixed scenes.

use std::f64::consts::{FRAC_PI_2, PI};

use super::{Preset, demo_scene, queue_scene, walled_room};
use crate::grid::Vec2;
use crate::scene::{Pose, Scene};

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

//! Clutter: people standing about near a queue or a talking group who belong to neither, added
//! to a norm's scene and checked against the norm's own reading of the scene. The held-out
//! cluttered evaluation sets (`hplsv eval --cluttered`) and the training scenes' clutter
//! (`SceneConfig::clutter`) both draw them here.

use std::f64::consts::PI;

use rand::{Rng, rngs::StdRng};
use serde::{Deserialize, Serialize};

use crate::grid::Vec2;
use crate::scenario::{Layers, SceneInput, Zone};
use crate::scene::{Person, Scene};

/// How many standers a cluttered scene gets and where they stand.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct Clutter {
    /// Share of training episodes that get clutter (the evaluation sets give it to all).
    pub prob: f64,
    /// How many standers, [min, max].
    pub standers: [usize; 2],
    /// Each stands within this many metres of one of the norm's people (or the goal)…
    pub within_m: f64,
    /// …and at least this far from every person and the goal.
    pub apart_m: f64,
}

crate::strict::objects_only!(Clutter, "the clutter knobs", serialize);

impl Clutter {
    /// A training scene of the norms `layers` with standers added on `prob` of the calls; draws
    /// nothing at `prob` 0, so the streams of the models trained before clutter are unchanged.
    pub fn apply(&self, rng: &mut StdRng, scene: Scene, layers: &[&str]) -> Scene {
        if self.prob <= 0.0 || !rng.random_bool(self.prob.min(1.0)) {
            return scene;
        }
        let n = rng.random_range(self.standers[0]..=self.standers[1].max(self.standers[0]));
        add_standers(rng, scene, layers, n, self.within_m, self.apart_m)
    }
}

impl Default for Clutter {
    /// No clutter: the models shipped before it train to the same bytes.
    fn default() -> Self {
        Clutter {
            prob: 0.0,
            standers: [3, 6],
            within_m: 3.0,
            apart_m: 1.2,
        }
    }
}

/// Who the norms of `layers` read as theirs in `scene`: indices into its people. Only the
/// layers' analysis, no grid, since clutter is drawn for every training episode.
fn member_ids(scene: &Scene, layers: &[&str]) -> Vec<usize> {
    let m = &scene.map;
    let geometry = crate::geometry::Geometry {
        width: m.width as usize,
        height: m.height as usize,
        resolution: m.resolution,
        origin: Vec2::new(m.origin.x, m.origin.y),
    };
    let input = SceneInput {
        goal: Vec2::new(scene.goal.x, scene.goal.y),
        people: &scene.people,
        geometry: &geometry,
        ahead_s: 0.0,
    };
    Layers::only(&input, layers).members()
}

/// The positions of [`member_ids`], sorted, to compare two readings of a scene.
fn members(scene: &Scene, layers: &[&str]) -> Vec<Vec2> {
    let mut m: Vec<Vec2> = member_ids(scene, layers)
        .into_iter()
        .map(|k| scene.people[k].position())
        .collect();
    m.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    m
}

/// The scene with up to `n` standers added, each within `within_m` of one of the norm's people
/// (or the goal), at least `apart_m` from everyone and the goal, on a free cell of the map and
/// facing anywhere; a stander the norms of `layers` would read as one of theirs (a queue's next
/// member, a group's) is drawn again. Unchanged when the scene has nobody of its norm.
pub fn add_standers(
    rng: &mut StdRng,
    mut scene: Scene,
    layers: &[&str],
    n: usize,
    within_m: f64,
    apart_m: f64,
) -> Scene {
    let base = members(&scene, layers);
    if base.is_empty() {
        return scene;
    }
    let goal = Vec2::new(scene.goal.x, scene.goal.y);
    let around: Vec<Vec2> = base.iter().copied().chain([goal]).collect();
    let map = &scene.map;
    let (lo, hi) = (
        Vec2::new(map.origin.x + 0.4, map.origin.y + 0.4),
        Vec2::new(
            map.origin.x + map.width as f64 * map.resolution - 0.4,
            map.origin.y + map.height as f64 * map.resolution - 0.4,
        ),
    );
    let free = |s: &Scene, p: Vec2| {
        let r = s.map.resolution;
        let i = ((p.x - s.map.origin.x) / r).floor() as usize;
        let j = ((p.y - s.map.origin.y) / r).floor() as usize;
        s.map
            .data
            .as_ref()
            .is_none_or(|d| d.get(i + j * s.map.width as usize).is_some_and(|&v| v == 0))
    };
    for _ in 0..n {
        for _ in 0..60 {
            let at = around[rng.random_range(0..around.len())];
            let th = rng.random_range(0.0..2.0 * PI);
            let p = at + Vec2::new(th.cos(), th.sin()) * rng.random_range(apart_m..within_m);
            let clear = p.x > lo.x
                && p.y > lo.y
                && p.x < hi.x
                && p.y < hi.y
                && (p - goal).norm() >= apart_m
                && scene
                    .people
                    .iter()
                    .all(|q| (q.position() - p).norm() >= apart_m)
                && free(&scene, p);
            if !clear {
                continue;
            }
            let mut next = scene.clone();
            next.people
                .push(Person::at(p.x, p.y, rng.random_range(-PI..PI)));
            if members(&next, layers) == base {
                scene = next;
                break;
            }
        }
    }
    scene
}

/// How many of the scene's people stand within `within_m` of one of the norms' people (or the
/// goal) without being one of them.
pub fn non_members_near(scene: &Scene, layers: &[&str], within_m: f64) -> usize {
    let ids = member_ids(scene, layers);
    let goal = Vec2::new(scene.goal.x, scene.goal.y);
    let near: Vec<Vec2> = ids
        .iter()
        .map(|&k| scene.people[k].position())
        .chain([goal])
        .collect();
    scene
        .people
        .iter()
        .enumerate()
        .filter(|(k, p)| {
            !ids.contains(k) && near.iter().any(|q| (p.position() - q).norm() <= within_m)
        })
        .count()
}

/// At least three people of the cluttered sets stand about within this many metres of the
/// norm's people without being theirs (the held-out sets' definition of clutter).
pub const CLUTTER_NEAR_M: f64 = 3.0;
/// The fewest such people a cluttered evaluation scene has.
pub const CLUTTER_MIN: usize = 3;

/// `scene` with `n` (drawn in `standers`) standers added as [`add_standers`] places them, or
/// `None` when fewer than [`CLUTTER_MIN`] of them end up within [`CLUTTER_NEAR_M`] of the norm's
/// people.
pub fn cluttered(
    rng: &mut StdRng,
    scene: Scene,
    layers: &[&str],
    standers: [usize; 2],
    within_m: f64,
    apart_m: f64,
) -> Option<Scene> {
    let n = rng.random_range(standers[0]..=standers[1]);
    let s = add_standers(rng, scene, layers, n, within_m, apart_m);
    (non_members_near(&s, layers, CLUTTER_NEAR_M) >= CLUTTER_MIN).then_some(s)
}

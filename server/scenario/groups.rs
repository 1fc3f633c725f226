//! Talking groups (F-formations, Kendon): two to five people standing vis-à-vis, L-shaped,
//! side by side or in a circle, facing a shared space between them, the o-space. Walking
//! through the o-space, or between two members standing close, breaks the conversation.
//!
//! Who forms a group is read from positions and facings alone, the way F-formation detectors
//! vote: each standing person casts a vote a stride ahead of them, votes that fall together
//! make a group, and the group's o-space centre is the mean of its votes. The zone is the
//! o-space disc plus the space between any two members closer than `pair_distance`. One
//! implementation for the oracle, the trainer's reward and the evaluator.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{Scenario, SceneInput, Zone, param, parse_params};
use crate::grid::{Vec2, dist_to_segment};
use crate::range::Range;
use crate::scene::{Person, SceneError};

pub const NAME: &str = "groups";
/// Default distance ahead of a person where their vote for an o-space centre falls, metres.
pub const DEFAULT_STRIDE: f64 = 0.75;
/// Default distance within which votes fall together, metres.
pub const DEFAULT_JOIN: f64 = 0.9;
/// Default: members closer than this (metres) also own the space between them.
pub const DEFAULT_PAIR_DISTANCE: f64 = 1.8;
/// Default half width of the space between two close members, metres.
pub const DEFAULT_PAIR_HALF_WIDTH: f64 = 0.3;
/// A member stands this close to (or far from) the o-space centre, metres.
const MEMBER_RADIUS: [f64; 2] = [0.3, 1.6];
/// A member faces the centre within this angle.
const MAX_FACING_OFF: f64 = 75.0 * PI / 180.0;

/// The ranges of `params.{name}`: its check and its schema read them.
pub const BOUNDS: &[(&str, Range)] = &[
    ("stride", Range::closed(0.0, 10.0)),
    ("join", Range::closed(0.0, 10.0)),
    ("pair_distance", Range::closed(0.0, 10.0)),
    ("pair_half_width", Range::closed(0.0, 10.0)),
];

/// The groups' knobs, `params.groups` in a plan request; `None` means the documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"pair_distance": 1.8}))]
pub struct GroupParams {
    /// How far ahead of a person their o-space vote falls, metres. Default 0.75.
    #[schema(example = 0.75)]
    pub stride: Option<f64>,
    /// Votes closer than this fall together, metres. Default 0.9.
    #[schema(example = 0.9)]
    pub join: Option<f64>,
    /// Members closer than this also own the space between them, metres. Default 1.8.
    #[schema(example = 1.8)]
    pub pair_distance: Option<f64>,
    /// Half width of the space between two close members, metres. Default 0.3.
    #[schema(example = 0.3)]
    pub pair_half_width: Option<f64>,
}

crate::strict::objects_only!(GroupParams, "the groups layer's parameters", serialize);

/// One group: its members and its o-space.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Indices into the scene's people.
    pub members: Vec<usize>,
    pub centre: Vec2,
    /// The o-space disc's radius.
    pub radius: f64,
    /// Pairs of member positions closer than the pair distance.
    pub pairs: Vec<(Vec2, Vec2)>,
}

/// A scene read for talking groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Groups {
    pub groups: Vec<Group>,
    pub params: [f64; 4],
    pair_half_width: f64,
}

impl Groups {
    pub fn new(people: &[Person], p: &GroupParams) -> Groups {
        let stride = p.stride.unwrap_or(DEFAULT_STRIDE);
        let join = p.join.unwrap_or(DEFAULT_JOIN);
        let pair_distance = p.pair_distance.unwrap_or(DEFAULT_PAIR_DISTANCE);
        let pair_half_width = p.pair_half_width.unwrap_or(DEFAULT_PAIR_HALF_WIDTH);
        let standing: Vec<usize> = (0..people.len())
            .filter(|&k| !people[k].is_walking())
            .collect();
        let vote = |k: usize| {
            let q = &people[k];
            q.position() + Vec2::new(q.yaw.cos(), q.yaw.sin()) * stride
        };
        // single-link clusters of the votes (union–find over the standing people)
        let mut root: Vec<usize> = (0..standing.len()).collect();
        fn find(root: &mut [usize], mut a: usize) -> usize {
            while root[a] != a {
                root[a] = root[root[a]];
                a = root[a];
            }
            a
        }
        for a in 0..standing.len() {
            for b in a + 1..standing.len() {
                if (vote(standing[a]) - vote(standing[b])).norm() <= join {
                    let (ra, rb) = (find(&mut root, a), find(&mut root, b));
                    root[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut clusters: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for (a, &person) in standing.iter().enumerate() {
            let r = find(&mut root, a);
            clusters.entry(r).or_default().push(person);
        }
        let mut groups = Vec::new();
        for (_, mut members) in clusters {
            // a member stands around the centre, facing it; drop those who do not, twice (the
            // centre moves when someone is dropped)
            for _ in 0..2 {
                if members.len() < 2 {
                    break;
                }
                let c = mean(members.iter().map(|&k| vote(k)));
                // members stand around the centre at about the same distance: two people one
                // behind the other, facing the same way (a queue), vote together too, but the
                // front one stands almost on the centre
                let r = |k: usize| (people[k].position() - c).norm();
                let mean_r = members.iter().map(|&k| r(k)).sum::<f64>() / members.len() as f64;
                members.retain(|&k| faces(&people[k], c) && r(k) >= 0.5 * mean_r);
            }
            if members.len() < 2 {
                continue;
            }
            let centre = mean(members.iter().map(|&k| vote(k)));
            let radius = members
                .iter()
                .map(|&k| (people[k].position() - centre).norm())
                .sum::<f64>()
                / members.len() as f64;
            let mut pairs = Vec::new();
            for (x, &a) in members.iter().enumerate() {
                for &b in &members[x + 1..] {
                    let (pa, pb) = (people[a].position(), people[b].position());
                    if (pa - pb).norm() <= pair_distance {
                        pairs.push((pa, pb));
                    }
                }
            }
            groups.push(Group {
                members,
                centre,
                // inside the ring of members, short of the people themselves
                radius: (radius - 0.1).max(0.3),
                pairs,
            });
        }
        Groups {
            groups,
            params: [stride, join, pair_distance, pair_half_width],
            pair_half_width,
        }
    }
}

fn mean(it: impl Iterator<Item = Vec2>) -> Vec2 {
    let (mut s, mut n) = (Vec2::zeros(), 0.0f64);
    for v in it {
        s += v;
        n += 1.0;
    }
    s / n.max(1.0)
}

/// Whether a person stands at a member's distance from `c` and faces it.
fn faces(p: &Person, c: Vec2) -> bool {
    let d = c - p.position();
    let r = d.norm();
    if !(MEMBER_RADIUS[0]..=MEMBER_RADIUS[1]).contains(&r) {
        return false;
    }
    let f = Vec2::new(p.yaw.cos(), p.yaw.sin());
    f.dot(&d) / r >= MAX_FACING_OFF.cos()
}

impl Zone for Groups {
    fn scenario(&self) -> &'static str {
        NAME
    }

    fn violates(&self, p: Vec2) -> bool {
        self.groups.iter().any(|g| {
            (p - g.centre).norm() <= g.radius
                || g.pairs
                    .iter()
                    .any(|&(a, b)| dist_to_segment(p, a, b) <= self.pair_half_width)
        })
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let pad = Vec2::new(self.pair_half_width, self.pair_half_width);
        self.groups
            .iter()
            .map(|g| {
                let r = Vec2::new(g.radius, g.radius);
                let (mut lo, mut hi) = (g.centre - r, g.centre + r);
                for &(a, b) in &g.pairs {
                    lo = lo.inf(&(a.inf(&b) - pad));
                    hi = hi.sup(&(a.sup(&b) + pad));
                }
                (lo, hi)
            })
            .reduce(|(lo, hi), (l, h)| (lo.inf(&l), hi.sup(&h)))
    }

    fn members(&self) -> Vec<usize> {
        let mut m: Vec<usize> = self
            .groups
            .iter()
            .flat_map(|g| g.members.iter().copied())
            .collect();
        m.sort_unstable();
        m
    }

    fn params_used(&self) -> serde_json::Value {
        let [stride, join, pair_distance, pair_half_width] = self.params;
        serde_json::json!({
            "stride": stride,
            "join": join,
            "pair_distance": pair_distance,
            "pair_half_width": pair_half_width,
            "groups": self.groups.iter().map(|g| serde_json::json!({
                "members": g.members,
                "centre": [g.centre.x, g.centre.y],
                "radius": g.radius,
            })).collect::<Vec<_>>(),
        })
    }
}

/// The group scenario.
#[derive(Debug, Clone, Copy, Default)]
pub struct GroupScenario;

impl Scenario for GroupScenario {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "Do not walk through a talking group: the o-space its members face, and the space between two members standing close"
    }

    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        super::schema_with::<GroupParams>(BOUNDS)
    }

    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, SceneError> {
        let p: GroupParams = parse_params(NAME, params)?;
        let p = GroupParams {
            stride: param(NAME, BOUNDS, "stride", p.stride)?,
            join: param(NAME, BOUNDS, "join", p.join)?,
            pair_distance: param(NAME, BOUNDS, "pair_distance", p.pair_distance)?,
            pair_half_width: param(NAME, BOUNDS, "pair_half_width", p.pair_half_width)?,
        };
        Ok(Box::new(Groups::new(input.people, &p)))
    }
}

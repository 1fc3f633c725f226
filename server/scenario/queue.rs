//! The queue scenario: who is in the queue and the queue zone (virtual obstacle), one
//! implementation for the oracle, the trainer's reward and the evaluator. The zone-reading
//! ablation's features of it are `crate::features::queue_zone`'s.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{Scenario, SceneInput, Zone, param, parse_params};
use crate::features::{ZoneReader, queue_zone};
use crate::grid::{Vec2, dist_to_segment};
use crate::range::Range;
use crate::scene::Person;

pub const NAME: &str = "queue";
/// Default maximum gap between consecutive queue members, metres.
pub const DEFAULT_LINK_DISTANCE: f64 = 2.5;
/// The ranges of `params.{name}`: its check and its schema read them.
pub const BOUNDS: &[(&str, Range)] = &[
    ("link_distance", Range::closed(0.0, 100.0)),
    ("margin", Range::closed(0.0, 100.0)),
    ("entry_half_width", Range::closed(0.0, 100.0)),
];

/// The queue's knobs, `params.queue` in a plan request; `None` means the documented default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(remote = "Self", deny_unknown_fields)]
#[schema(example = json!({"margin": 0.5}))]
pub struct QueueParams {
    /// Largest gap between consecutive members, metres. Default 2.5.
    #[schema(example = 2.5)]
    pub link_distance: Option<f64>,
    /// Zone margin around the queue polyline, metres. Default max(0.5, resolution).
    #[schema(example = 0.5)]
    pub margin: Option<f64>,
    /// Half width of the entry slot behind the goal, metres. Default max(0.25, resolution/2).
    #[schema(example = 0.25)]
    pub entry_half_width: Option<f64>,
}

crate::strict::objects_only!(QueueParams, "the queue layer's parameters", serialize);

impl QueueParams {
    fn checked(self) -> Result<QueueParams, crate::scene::SceneError> {
        Ok(QueueParams {
            link_distance: param(NAME, BOUNDS, "link_distance", self.link_distance)?,
            margin: param(NAME, BOUNDS, "margin", self.margin)?,
            entry_half_width: param(NAME, BOUNDS, "entry_half_width", self.entry_half_width)?,
        })
    }
}

/// The queue zone's default margin for a resolution: max(0.5 m, r), the paper's 0.5 m box.
pub fn default_margin(resolution: f64) -> f64 {
    resolution.max(0.5)
}

/// The default half width of the entry slot behind the goal: max(0.25 m, r/2).
pub fn default_entry_half_width(resolution: f64) -> f64 {
    (resolution / 2.0).max(0.25)
}

/// Orders people into the queue that ends at `goal`: p1 is the person nearest the goal, then
/// each next one the remaining person nearest the previous, while the gap is ≤ `link_distance`.
/// Returns indices into `people`, in queue order; the rest are bystanders.
pub fn queue_chain(goal: Vec2, people: &[Vec2], link_distance: f64) -> Vec<usize> {
    let mut left: Vec<usize> = (0..people.len()).collect();
    let mut chain = Vec::new();
    let mut at = goal;
    while !left.is_empty() {
        // nearest remaining person, ties to the lower index, so the order is deterministic
        let (k, d) = left
            .iter()
            .enumerate()
            .map(|(k, &p)| (k, (people[p] - at).norm()))
            .fold((usize::MAX, f64::INFINITY), |best, cur| {
                if cur.1 < best.1 { cur } else { best }
            });
        if d > link_distance {
            break;
        }
        let p = left.remove(k);
        chain.push(p);
        at = people[p];
    }
    chain
}

/// The queue zone: every point within `margin` of the polyline goal–p1–…–pn, minus the entry
/// slot behind the goal. Empty when nobody is queueing.
#[derive(Debug, Clone, PartialEq)]
pub struct QueueZone {
    /// goal, then the queue members in order.
    pub polyline: Vec<Vec2>,
    pub margin: f64,
    pub entry_half_width: f64,
    /// unit(p1 − goal), or zero when the queue is empty.
    pub u: Vec2,
    /// u rotated by +90°.
    pub v: Vec2,
}

impl QueueZone {
    pub fn new(goal: Vec2, members: &[Vec2], margin: f64, entry_half_width: f64) -> Self {
        let mut polyline = vec![goal];
        polyline.extend_from_slice(members);
        let (u, v) = match members.first() {
            Some(&p1) if (p1 - goal).norm() > 0.0 => {
                let u = (p1 - goal).normalize();
                (u, Vec2::new(-u.y, u.x))
            }
            _ => (Vec2::zeros(), Vec2::zeros()),
        };
        QueueZone {
            polyline,
            margin,
            entry_half_width,
            u,
            v,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.polyline.len() < 2
    }

    /// Whether a world point is inside the zone.
    pub fn contains(&self, p: Vec2) -> bool {
        if self.is_empty() {
            return false;
        }
        let near = self
            .polyline
            .windows(2)
            .any(|w| dist_to_segment(p, w[0], w[1]) <= self.margin);
        if !near {
            return false;
        }
        let d = p - self.polyline[0];
        let in_slot = d.dot(&self.u) < 0.0 && d.dot(&self.v).abs() <= self.entry_half_width;
        !in_slot
    }

    pub fn bounds(&self) -> Option<(Vec2, Vec2)> {
        if self.is_empty() {
            return None;
        }
        let mut lo = self.polyline[0];
        let mut hi = lo;
        for p in &self.polyline {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let m = Vec2::new(self.margin, self.margin);
        Some((lo - m, hi + m))
    }
}

/// A scene read as a queue: the members in order and their zone.
#[derive(Debug, Clone)]
pub struct Queue {
    pub goal: Vec2,
    /// Queue members in order, nearest the goal first.
    pub members: Vec<Vec2>,
    /// Indices of the members in the scene's `people`.
    pub member_ids: Vec<usize>,
    pub zone: QueueZone,
    /// The link distance used.
    pub link_distance: f64,
}

impl Queue {
    pub fn new(goal: Vec2, people: &[Person], resolution: f64, params: &QueueParams) -> Self {
        // people walking by do not queue: the chain is built over those standing
        let standing: Vec<usize> = (0..people.len())
            .filter(|&k| !people[k].is_walking())
            .collect();
        let pts: Vec<Vec2> = people.iter().map(|p| Vec2::new(p.x, p.y)).collect();
        let link = params.link_distance.unwrap_or(DEFAULT_LINK_DISTANCE);
        let candidates: Vec<Vec2> = standing.iter().map(|&k| pts[k]).collect();
        let member_ids: Vec<usize> = queue_chain(goal, &candidates, link)
            .into_iter()
            .map(|k| standing[k])
            .collect();
        let members: Vec<Vec2> = member_ids.iter().map(|&k| pts[k]).collect();
        let zone = QueueZone::new(
            goal,
            &members,
            params.margin.unwrap_or_else(|| default_margin(resolution)),
            params
                .entry_half_width
                .unwrap_or_else(|| default_entry_half_width(resolution)),
        );
        Queue {
            goal,
            members,
            member_ids,
            zone,
            link_distance: link,
        }
    }
}

impl Queue {
    /// Writes the zone-reading ablation's features (`queue-ego` v5) of an agent at `pos` facing
    /// `yaw` into `out`. They contain the zone's own edges, so a model on them reads the answer:
    /// kept to measure that upper bound, never the input of a learned model (`crate::features`).
    pub fn zone_features(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        queue_zone::write_features(
            pos,
            yaw,
            resolution,
            self.goal,
            &self.members,
            (self.zone.margin, self.zone.entry_half_width),
            out,
        );
    }
}

impl ZoneReader for Queue {
    fn write(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]) {
        self.zone_features(pos, yaw, resolution, out);
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        self.zone.bounds()
    }
}

impl Zone for Queue {
    fn scenario(&self) -> &'static str {
        NAME
    }

    fn violates(&self, p: Vec2) -> bool {
        self.zone.contains(p)
    }

    fn bounds(&self) -> Option<(Vec2, Vec2)> {
        self.zone.bounds()
    }

    fn members(&self) -> Vec<usize> {
        self.member_ids.clone()
    }

    fn params_used(&self) -> serde_json::Value {
        serde_json::json!({
            "link_distance": self.link_distance,
            "margin": self.zone.margin,
            "entry_half_width": self.zone.entry_half_width,
        })
    }

    fn zone_reader(&self) -> Option<std::sync::Arc<dyn ZoneReader>> {
        Some(std::sync::Arc::new(self.clone()))
    }
}

/// The queue-joining scenario of the paper.
#[derive(Debug, Clone, Copy, Default)]
pub struct QueueScenario;

impl Scenario for QueueScenario {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "Join a queue at its end: the band around the line from the goal through the people queueing for it, except the entry slot behind the goal"
    }

    fn params_schema(&self) -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        super::schema_with::<QueueParams>(BOUNDS)
    }

    fn analyse(
        &self,
        input: &SceneInput<'_>,
        params: Option<&serde_json::Value>,
    ) -> Result<Box<dyn Zone>, crate::scene::SceneError> {
        let p = parse_params::<QueueParams>(NAME, params)?.checked()?;
        Ok(Box::new(Queue::new(
            input.goal,
            input.people,
            input.geometry.resolution,
            &p,
        )))
    }
}

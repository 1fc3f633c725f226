//! The `people-ego` feature layout: what a robot can see of a scene — its own pose, the map
//! resolution, the goal and the people's poses — written as one ego-centric row per state.
//!
//! Nothing here knows of any social norm: no zone, no margin, no slot width, no link distance,
//! no queue membership. Those exist only in the scenarios' rewards and oracles
//! (`server/scenario/`); a learned model has to infer from the people's geometry where the social
//! cost lies. The only orderings are by distance from the goal and from the agent, and the only
//! structure is each person's nearest neighbour among the people nearer the goal (or the goal
//! itself): generic geometry that any norm about people and a goal can use.

mod ego_layout;
mod ego_scale;
pub mod people_cell;
pub mod people_ego;
pub mod people_set;
pub mod queue_zone;

pub use ego_scale::*;
pub use people_cell::*;
pub use people_ego::*;
pub use people_set::*;

use crate::grid::Vec2;

/// Features written from a zone itself rather than from what a robot sees: only the
/// zone-reading ablation's ([`queue_zone`]), an upper bound of what reading the answer gives.
pub trait ZoneReader: Send + Sync {
    /// Writes the row of an agent at `pos` facing `yaw`.
    fn write(&self, pos: Vec2, yaw: f64, resolution: f64, out: &mut [f32]);
    /// The world box outside of which the zone is empty; `None` when it is empty everywhere.
    fn bounds(&self) -> Option<(Vec2, Vec2)>;
}

/// A description of a model's input vector: name, version and width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FeatureLayout {
    pub name: &'static str,
    pub version: u32,
    /// Number of f32 values per state (the ONNX input's second dimension).
    pub dim: usize,
    /// Number of person slots.
    pub slots: usize,
    /// Q-values per row (the ONNX output's second dimension): a state row's 4 actions, or a
    /// cell row's 8 headings × 4 actions.
    pub outputs: usize,
}

/// The feature layouts this build computes, as a model card names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Layout {
    /// `people-ego` v1: the agent, the resolution, the goal and the people's poses. The queue
    /// model reads it.
    #[default]
    #[serde(rename = "people-ego")]
    PeopleEgo,
    /// `people-ego` v2: v1 plus the people's velocities and the agent in each person's frame.
    /// The group, walker and mixed models read it.
    #[serde(rename = "people-ego-v2")]
    PeopleEgoV2,
    /// `people-ego` v3: v2 plus a motion block (the nearest walker's ray).
    #[serde(rename = "people-ego-v3")]
    PeopleEgoV3,
    /// `people-ego` v4: v3's blocks with no walking threshold (person frames along the facing,
    /// the motion block over everybody's swept path). The group and walker defaults read it.
    #[serde(rename = "people-ego-v4")]
    PeopleEgoV4,
    /// `people-cell` v1: one row per cell, v4's blocks at the cell and its 8 neighbours in a
    /// frame that does not turn with the agent; its networks give all 8 headings' Q-values.
    #[serde(rename = "people-cell")]
    PeopleCell,
    /// `people-set` v1: v4's head, then a block per person (up to 16 nearest the agent), read
    /// by a set encoder that pools them ([`people_set`]): no slots for bystanders to fill.
    #[serde(rename = "people-set")]
    PeopleSet,
    /// `queue-ego` v5: reads the queue zone's own edges ([`queue_zone`]). Kept only
    /// for the ablation that shows what reading the answer gives: an upper bound, not learning.
    #[serde(rename = "queue-ego")]
    QueueZone,
}

impl Layout {
    pub fn spec(self) -> FeatureLayout {
        match self {
            Layout::QueueZone => queue_zone::LAYOUT,
            Layout::PeopleCell => people_cell::LAYOUT_CELL,
            Layout::PeopleSet => people_set::LAYOUT_SET,
            people => people.people_ego().expect("a people-ego layout").layout(),
        }
    }

    /// Every layout of this build (the leak tests run over those that do not read a zone, so a
    /// layout added here is guarded without a line of its own).
    pub const ALL: [Layout; 7] = [
        Layout::PeopleEgo,
        Layout::PeopleEgoV2,
        Layout::PeopleEgoV3,
        Layout::PeopleEgoV4,
        Layout::PeopleCell,
        Layout::PeopleSet,
        Layout::QueueZone,
    ];

    /// The layout of a card's name and version.
    pub fn find(name: &str, version: u32) -> Option<Layout> {
        Layout::ALL
            .into_iter()
            .find(|l| l.spec().name == name && l.spec().version == version)
    }

    /// Whether any layout of this build has that name (of whatever version).
    pub fn known_name(name: &str) -> bool {
        [
            Layout::PeopleEgo,
            Layout::PeopleCell,
            Layout::PeopleSet,
            Layout::QueueZone,
        ]
        .into_iter()
        .any(|l| l.spec().name == name)
    }

    /// The `people-ego` version of a state-row layout; `None` for the cell layout and the
    /// zone-reading ablation's.
    pub fn people_ego(self) -> Option<Version> {
        match self {
            Layout::PeopleEgo => Some(Version::V1),
            Layout::PeopleEgoV2 => Some(Version::V2),
            Layout::PeopleEgoV3 => Some(Version::V3),
            Layout::PeopleEgoV4 => Some(Version::V4),
            Layout::PeopleCell | Layout::PeopleSet | Layout::QueueZone => None,
        }
    }

    /// The `people-ego` version whose blocks the layout's rows hold (the cell and set
    /// layouts' are v4's); `None` for the ablation's.
    pub fn blocks(self) -> Option<Version> {
        match self {
            Layout::PeopleCell | Layout::PeopleSet => Some(Version::V4),
            other => other.people_ego(),
        }
    }

    /// Whether a row is a cell's, its outputs all 8 headings' ([`FeatureLayout::outputs`]).
    pub fn per_cell(self) -> bool {
        self == Layout::PeopleCell
    }

    /// How a set network reads the layout's rows (its head, then its people's blocks), for the
    /// set layout; `encoder_layers` is the network's.
    pub fn set_shape(self, encoder_layers: usize) -> Option<crate::nn::SetShape> {
        (self == Layout::PeopleSet).then_some(crate::nn::SetShape {
            head: people_set::SET_HEAD,
            per: people_set::PER_PERSON,
            people: people_set::SET_PEOPLE,
            encoder_layers,
        })
    }

    /// Whether the layout reads a scenario's zone (the ablation), not only what a robot sees.
    pub fn reads_zone(self) -> bool {
        self == Layout::QueueZone
    }
}

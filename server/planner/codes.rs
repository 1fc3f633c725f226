//! Why a plan failed, as one code a machine can act on, and its Nav2 error code
//! (nav2_msgs/action/ComputePathToPose's result): the one table the ROS node (and the
//! HTTP problems' `code`) read, so the two never disagree.

use super::{PlanError, Reason};
use crate::scene::SceneCode;

/// Nav2's ComputePathToPose error codes (Jazzy).
pub mod nav2 {
    pub const NONE: u16 = 0;
    pub const UNKNOWN: u16 = 200;
    pub const INVALID_PLANNER: u16 = 201;
    pub const TF_ERROR: u16 = 202;
    pub const START_OUTSIDE_MAP: u16 = 203;
    pub const GOAL_OUTSIDE_MAP: u16 = 204;
    pub const START_OCCUPIED: u16 = 205;
    pub const GOAL_OCCUPIED: u16 = 206;
    pub const TIMEOUT: u16 = 207;
    pub const NO_VALID_PATH: u16 = 208;
}

/// A failed plan's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureCode {
    StartOffMap,
    GoalOffMap,
    StartOccupied,
    GoalOccupied,
    /// `timeout_ms` or `max_expansions` ran out first.
    Timeout,
    /// No path exists.
    NoPath,
    /// The caller cancelled it.
    Cancelled,
    /// No model for the planner, or an unknown one.
    InvalidPlanner,
    /// The request itself is malformed or beyond a limit.
    InvalidRequest,
    /// Something inside failed (a model's inference).
    Internal,
}

/// Every code, for tests and documentation.
pub const ALL: [FailureCode; 10] = [
    FailureCode::StartOffMap,
    FailureCode::GoalOffMap,
    FailureCode::StartOccupied,
    FailureCode::GoalOccupied,
    FailureCode::Timeout,
    FailureCode::NoPath,
    FailureCode::Cancelled,
    FailureCode::InvalidPlanner,
    FailureCode::InvalidRequest,
    FailureCode::Internal,
];

impl FailureCode {
    /// The code's name (snake case), as in the HTTP problem's `code`.
    pub fn name(self) -> &'static str {
        self.row().0
    }

    /// The Nav2 error code a ComputePathToPose result carries for it.
    pub fn nav2(self) -> u16 {
        self.row().1
    }

    /// The one table: name and Nav2 code. A cancelled goal ends with status CANCELED, not an
    /// error code; a malformed goal is Nav2's catch-all UNKNOWN.
    fn row(self) -> (&'static str, u16) {
        use FailureCode::*;
        match self {
            StartOffMap => ("start_off_map", nav2::START_OUTSIDE_MAP),
            GoalOffMap => ("goal_off_map", nav2::GOAL_OUTSIDE_MAP),
            StartOccupied => ("start_occupied", nav2::START_OCCUPIED),
            GoalOccupied => ("goal_occupied", nav2::GOAL_OCCUPIED),
            Timeout => ("timeout", nav2::TIMEOUT),
            NoPath => ("no_path", nav2::NO_VALID_PATH),
            Cancelled => ("cancelled", nav2::UNKNOWN),
            InvalidPlanner => ("invalid_planner", nav2::INVALID_PLANNER),
            InvalidRequest => ("invalid_request", nav2::UNKNOWN),
            Internal => ("internal", nav2::UNKNOWN),
        }
    }

    /// The code of a plan that could not be made.
    pub fn of_error(e: &PlanError) -> FailureCode {
        match e {
            PlanError::Scene(s) => match s.code {
                Some(SceneCode::StartOffMap) => FailureCode::StartOffMap,
                Some(SceneCode::GoalOffMap) => FailureCode::GoalOffMap,
                Some(SceneCode::StartOccupied) => FailureCode::StartOccupied,
                Some(SceneCode::GoalOccupied) => FailureCode::GoalOccupied,
                None => FailureCode::InvalidRequest,
            },
            PlanError::TooLarge { .. } => FailureCode::InvalidRequest,
            PlanError::UnknownModel(_) | PlanError::NoModel => FailureCode::InvalidPlanner,
            PlanError::Model(_) => FailureCode::Internal,
            PlanError::Cancelled => FailureCode::Cancelled,
        }
    }

    /// The code of a plan that ended without a path (`None` when it reached the goal).
    pub fn of_reason(r: Reason) -> Option<FailureCode> {
        match r {
            Reason::Reached => None,
            Reason::Limit => Some(FailureCode::Timeout),
            Reason::Unreachable => Some(FailureCode::NoPath),
            Reason::GoalOccupied => Some(FailureCode::GoalOccupied),
        }
    }
}

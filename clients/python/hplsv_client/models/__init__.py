"""Contains all the data models used in inputs/outputs"""

from .batch_item import BatchItem
from .batch_response import BatchResponse
from .cell_counts import CellCounts
from .cost_map_out import CostMapOut
from .costmap import Costmap
from .costmap_meta_data import CostmapMetaData
from .curve_point import CurvePoint
from .default_model import DefaultModel
from .eval_row import EvalRow
from .feature_spec import FeatureSpec
from .goal import Goal
from .groups_params import GroupsParams
from .header import Header
from .health import Health
from .heuristic_kind import HeuristicKind
from .job_list import JobList
from .job_state import JobState
from .job_status import JobStatus
from .knob_info import KnobInfo
from .layer_out import LayerOut
from .layer_out_params import LayerOutParams
from .map_info import MapInfo
from .map_list import MapList
from .map_meta import MapMeta
from .map_meta_data import MapMetaData
from .map_mode import MapMode
from .map_ref import MapRef
from .map_spec import MapSpec
from .map_upload import MapUpload
from .model_card import ModelCard
from .model_card_evaluation import ModelCardEvaluation
from .model_card_training import ModelCardTraining
from .model_card_training_ensemble import ModelCardTrainingEnsemble
from .model_info import ModelInfo
from .model_list import ModelList
from .model_list_defaults import ModelListDefaults
from .nav_msgs_out import NavMsgsOut
from .nav_path import NavPath
from .occupancy_grid import OccupancyGrid
from .origin import Origin
from .output_format import OutputFormat
from .params_info import ParamsInfo
from .params_used import ParamsUsed
from .person import Person
from .plan_batch import PlanBatch
from .plan_options import PlanOptions
from .plan_params import PlanParams
from .plan_params_layers_type_0_item import PlanParamsLayersType0Item
from .plan_request import PlanRequest
from .plan_response import PlanResponse
from .planner_info import PlannerInfo
from .planner_kind import PlannerKind
from .planners_info import PlannersInfo
from .point import Point
from .point_out import PointOut
from .pose import Pose
from .pose_stamped import PoseStamped
from .prediction_out import PredictionOut
from .preset_info import PresetInfo
from .problem import Problem
from .profiles import Profiles
from .progress import Progress
from .progress_event import ProgressEvent
from .quaternion import Quaternion
from .queue_params import QueueParams
from .ready import Ready
from .reason import Reason
from .refusal import Refusal
from .ros_options import RosOptions
from .ros_pose import RosPose
from .scenario_info import ScenarioInfo
from .scenario_list import ScenarioList
from .scene import Scene
from .scene_list import SceneList
from .streamed_item import StreamedItem
from .time import Time
from .time_used import TimeUsed
from .train_config import TrainConfig
from .train_config_card import TrainConfigCard
from .train_config_dqn import TrainConfigDqn
from .train_config_rewards import TrainConfigRewards
from .train_config_scenes import TrainConfigScenes
from .train_config_scenes_clutter import TrainConfigScenesClutter
from .train_config_scenes_crowd import TrainConfigScenesCrowd
from .train_config_scenes_groups import TrainConfigScenesGroups
from .train_config_scenes_moving import TrainConfigScenesMoving
from .train_config_scenes_walkers import TrainConfigScenesWalkers
from .train_overrides import TrainOverrides
from .train_overrides_card import TrainOverridesCard
from .train_overrides_dqn import TrainOverridesDqn
from .train_overrides_rewards import TrainOverridesRewards
from .train_overrides_scenes import TrainOverridesScenes
from .train_overrides_scenes_clutter import TrainOverridesScenesClutter
from .train_overrides_scenes_crowd import TrainOverridesScenesCrowd
from .train_overrides_scenes_groups import TrainOverridesScenesGroups
from .train_overrides_scenes_moving import TrainOverridesScenesMoving
from .train_overrides_scenes_walkers import TrainOverridesScenesWalkers
from .train_request import TrainRequest
from .walkers_params import WalkersParams
from .zone_out import ZoneOut

__all__ = (
    "BatchItem",
    "BatchResponse",
    "CellCounts",
    "Costmap",
    "CostmapMetaData",
    "CostMapOut",
    "CurvePoint",
    "DefaultModel",
    "EvalRow",
    "FeatureSpec",
    "Goal",
    "GroupsParams",
    "Header",
    "Health",
    "HeuristicKind",
    "JobList",
    "JobState",
    "JobStatus",
    "KnobInfo",
    "LayerOut",
    "LayerOutParams",
    "MapInfo",
    "MapList",
    "MapMeta",
    "MapMetaData",
    "MapMode",
    "MapRef",
    "MapSpec",
    "MapUpload",
    "ModelCard",
    "ModelCardEvaluation",
    "ModelCardTraining",
    "ModelCardTrainingEnsemble",
    "ModelInfo",
    "ModelList",
    "ModelListDefaults",
    "NavMsgsOut",
    "NavPath",
    "OccupancyGrid",
    "Origin",
    "OutputFormat",
    "ParamsInfo",
    "ParamsUsed",
    "Person",
    "PlanBatch",
    "PlannerInfo",
    "PlannerKind",
    "PlannersInfo",
    "PlanOptions",
    "PlanParams",
    "PlanParamsLayersType0Item",
    "PlanRequest",
    "PlanResponse",
    "Point",
    "PointOut",
    "Pose",
    "PoseStamped",
    "PredictionOut",
    "PresetInfo",
    "Problem",
    "Profiles",
    "Progress",
    "ProgressEvent",
    "Quaternion",
    "QueueParams",
    "Ready",
    "Reason",
    "Refusal",
    "RosOptions",
    "RosPose",
    "ScenarioInfo",
    "ScenarioList",
    "Scene",
    "SceneList",
    "StreamedItem",
    "Time",
    "TimeUsed",
    "TrainConfig",
    "TrainConfigCard",
    "TrainConfigDqn",
    "TrainConfigRewards",
    "TrainConfigScenes",
    "TrainConfigScenesClutter",
    "TrainConfigScenesCrowd",
    "TrainConfigScenesGroups",
    "TrainConfigScenesMoving",
    "TrainConfigScenesWalkers",
    "TrainOverrides",
    "TrainOverridesCard",
    "TrainOverridesDqn",
    "TrainOverridesRewards",
    "TrainOverridesScenes",
    "TrainOverridesScenesClutter",
    "TrainOverridesScenesCrowd",
    "TrainOverridesScenesGroups",
    "TrainOverridesScenesMoving",
    "TrainOverridesScenesWalkers",
    "TrainRequest",
    "WalkersParams",
    "ZoneOut",
)

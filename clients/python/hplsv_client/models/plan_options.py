from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.output_format import OutputFormat
from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.plan_params import PlanParams
    from ..models.pose import Pose
    from ..models.ros_options import RosOptions


T = TypeVar("T", bound="PlanOptions")


@_attrs_define
class PlanOptions:
    """One plan's options in a batch: a plan request's fields other than the scene's. Unknown
    fields are a 422.

        Example:
            {'include_cost_map': True, 'params': {'w': 10.0}, 'planner': 'hplsv'}

        Attributes:
            planner (PlannerKind | Unset): Which social cost the planner adds. Example: hplsv.
            model (None | str | Unset): Model id for hplsv; default: each scenario's default model. Other planners refuse it
                (422). Example: queue-v8.
            params (PlanParams | Unset): Optional knobs of one plan; every one has a documented default. Each scenario's own
                knobs
                are the object `params.<scenario>` (e.g. `params.queue.margin`); any other field is a 422. Example: {'k_thresh':
                0.5, 'queue': {'margin': 0.5}, 'w': 10.0}.
            include_cost_map (bool | Unset): Also return the per-cell social cost map. Example: False.
            output (OutputFormat | Unset): The shapes the response carries.
            ros (RosOptions | Unset): Options of the ROS-shaped output (`output: "nav_msgs"`). Example: {'frame_id': 'map',
                'turns_in_place': False}.
            previous_path (list[Pose] | Unset): The path the robot is following, as an earlier response gave it (its `path`,
                at
                most 200,000 poses, each on the map): the plan keeps what is left of it, from the pose
                at the start, while it is still free and a new path is not cheaper by
                `params.switch_margin` (`kept_previous` says which), so that a robot replanning
                in a loop does not swap between near-equal paths. Empty (default): always new. Example: [].
    """

    planner: PlannerKind | Unset = UNSET
    model: None | str | Unset = UNSET
    params: PlanParams | Unset = UNSET
    include_cost_map: bool | Unset = UNSET
    output: OutputFormat | Unset = UNSET
    ros: RosOptions | Unset = UNSET
    previous_path: list[Pose] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        planner: str | Unset = UNSET
        if not isinstance(self.planner, Unset):
            planner = self.planner.value

        model: None | str | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        else:
            model = self.model

        params: dict[str, Any] | Unset = UNSET
        if not isinstance(self.params, Unset):
            params = self.params.to_dict()

        include_cost_map = self.include_cost_map

        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value

        ros: dict[str, Any] | Unset = UNSET
        if not isinstance(self.ros, Unset):
            ros = self.ros.to_dict()

        previous_path: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.previous_path, Unset):
            previous_path = []
            for previous_path_item_data in self.previous_path:
                previous_path_item = previous_path_item_data.to_dict()
                previous_path.append(previous_path_item)

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if planner is not UNSET:
            field_dict["planner"] = planner
        if model is not UNSET:
            field_dict["model"] = model
        if params is not UNSET:
            field_dict["params"] = params
        if include_cost_map is not UNSET:
            field_dict["include_cost_map"] = include_cost_map
        if output is not UNSET:
            field_dict["output"] = output
        if ros is not UNSET:
            field_dict["ros"] = ros
        if previous_path is not UNSET:
            field_dict["previous_path"] = previous_path

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.plan_params import PlanParams  # noqa: PLC0415
        from ..models.pose import Pose  # noqa: PLC0415
        from ..models.ros_options import RosOptions  # noqa: PLC0415

        d = dict(src_dict)
        _planner = d.pop("planner", UNSET)
        planner: PlannerKind | Unset
        if isinstance(_planner, Unset):
            planner = UNSET
        else:
            planner = PlannerKind(_planner)

        def _parse_model(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        model = _parse_model(d.pop("model", UNSET))

        _params = d.pop("params", UNSET)
        params: PlanParams | Unset
        if isinstance(_params, Unset):
            params = UNSET
        else:
            params = PlanParams.from_dict(_params)

        include_cost_map = d.pop("include_cost_map", UNSET)

        _output = d.pop("output", UNSET)
        output: OutputFormat | Unset
        if isinstance(_output, Unset):
            output = UNSET
        else:
            output = OutputFormat(_output)

        _ros = d.pop("ros", UNSET)
        ros: RosOptions | Unset
        if isinstance(_ros, Unset):
            ros = UNSET
        else:
            ros = RosOptions.from_dict(_ros)

        _previous_path = d.pop("previous_path", UNSET)
        previous_path: list[Pose] | Unset = UNSET
        if _previous_path is not UNSET:
            previous_path = []
            for previous_path_item_data in _previous_path:
                previous_path_item = Pose.from_dict(previous_path_item_data)

                previous_path.append(previous_path_item)

        plan_options = cls(
            planner=planner,
            model=model,
            params=params,
            include_cost_map=include_cost_map,
            output=output,
            ros=ros,
            previous_path=previous_path,
        )

        return plan_options

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.output_format import OutputFormat
from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.goal import Goal
    from ..models.map_ref import MapRef
    from ..models.map_spec import MapSpec
    from ..models.person import Person
    from ..models.plan_params import PlanParams
    from ..models.pose import Pose
    from ..models.ros_options import RosOptions


T = TypeVar("T", bound="PlanRequest")


@_attrs_define
class PlanRequest:
    """A plan request: a scene (map, start, goal, people, allow_unknown) plus the options of one
    plan, side by side in one object. Unknown fields are a 422.

        Attributes:
            map_ (MapRef | MapSpec): The schema of a scene's `map`: a grid or a stored map's name.
            start (Pose): A world pose: position in metres, yaw in radians counter-clockwise from +x. Example: {'x': 3.5,
                'y': 3.5, 'yaw': 0.0}.
            goal (Goal): The goal: a position and, optionally, the heading the robot must end in. Example: {'x': 15.5, 'y':
                15.5}.
            people (list[Person] | Unset): People in the scene; each is an obstacle for every planner. Example: [{'x': 15.5,
                'y': 17.5, 'yaw': 1.57}, {'x': 15.5, 'y': 19.5, 'yaw': 1.57}].
            allow_unknown (bool | Unset): Whether unknown cells (−1) are traversable. Default true. Example: True.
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

    map_: MapRef | MapSpec
    start: Pose
    goal: Goal
    people: list[Person] | Unset = UNSET
    allow_unknown: bool | Unset = UNSET
    planner: PlannerKind | Unset = UNSET
    model: None | str | Unset = UNSET
    params: PlanParams | Unset = UNSET
    include_cost_map: bool | Unset = UNSET
    output: OutputFormat | Unset = UNSET
    ros: RosOptions | Unset = UNSET
    previous_path: list[Pose] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.map_spec import MapSpec  # noqa: PLC0415

        map_: dict[str, Any]
        if isinstance(self.map_, MapSpec):
            map_ = self.map_.to_dict()
        else:
            map_ = self.map_.to_dict()

        start = self.start.to_dict()

        goal = self.goal.to_dict()

        people: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.people, Unset):
            people = []
            for people_item_data in self.people:
                people_item = people_item_data.to_dict()
                people.append(people_item)

        allow_unknown = self.allow_unknown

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

        field_dict.update(
            {
                "map": map_,
                "start": start,
                "goal": goal,
            }
        )
        if people is not UNSET:
            field_dict["people"] = people
        if allow_unknown is not UNSET:
            field_dict["allow_unknown"] = allow_unknown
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
        from ..models.goal import Goal  # noqa: PLC0415
        from ..models.map_ref import MapRef  # noqa: PLC0415
        from ..models.map_spec import MapSpec  # noqa: PLC0415
        from ..models.person import Person  # noqa: PLC0415
        from ..models.plan_params import PlanParams  # noqa: PLC0415
        from ..models.pose import Pose  # noqa: PLC0415
        from ..models.ros_options import RosOptions  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_map_(data: object) -> MapRef | MapSpec:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_map_input_type_0 = MapSpec.from_dict(data)

                return componentsschemas_map_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_map_input_type_1 = MapRef.from_dict(data)

            return componentsschemas_map_input_type_1

        map_ = _parse_map_(d.pop("map"))

        start = Pose.from_dict(d.pop("start"))

        goal = Goal.from_dict(d.pop("goal"))

        _people = d.pop("people", UNSET)
        people: list[Person] | Unset = UNSET
        if _people is not UNSET:
            people = []
            for people_item_data in _people:
                people_item = Person.from_dict(people_item_data)

                people.append(people_item)

        allow_unknown = d.pop("allow_unknown", UNSET)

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

        plan_request = cls(
            map_=map_,
            start=start,
            goal=goal,
            people=people,
            allow_unknown=allow_unknown,
            planner=planner,
            model=model,
            params=params,
            include_cost_map=include_cost_map,
            output=output,
            ros=ros,
            previous_path=previous_path,
        )

        return plan_request

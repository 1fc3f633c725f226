from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.goal import Goal
    from ..models.map_ref import MapRef
    from ..models.map_spec import MapSpec
    from ..models.person import Person
    from ..models.plan_options import PlanOptions
    from ..models.pose import Pose


T = TypeVar("T", bound="PlanBatch")


@_attrs_define
class PlanBatch:
    """A batch of plans on one scene: the scene's fields, as in a plan request, and `plans`,
    the options of each plan. The scene (and its map) is sent and read once for all of them.
    Unknown fields are a 422.

        Attributes:
            map_ (MapRef | MapSpec): The schema of a scene's `map`: a grid or a stored map's name.
            start (Pose): A world pose: position in metres, yaw in radians counter-clockwise from +x. Example: {'x': 3.5,
                'y': 3.5, 'yaw': 0.0}.
            goal (Goal): The goal: a position and, optionally, the heading the robot must end in. Example: {'x': 15.5, 'y':
                15.5}.
            plans (list[PlanOptions]): The plans, in the order the response lists them (1 to 8).
            people (list[Person] | Unset): People in the scene; each is an obstacle for every planner. Example: [{'x': 15.5,
                'y': 17.5, 'yaw': 1.57}, {'x': 15.5, 'y': 19.5, 'yaw': 1.57}].
            allow_unknown (bool | Unset): Whether unknown cells (−1) are traversable. Default true. Example: True.
    """

    map_: MapRef | MapSpec
    start: Pose
    goal: Goal
    plans: list[PlanOptions]
    people: list[Person] | Unset = UNSET
    allow_unknown: bool | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.map_spec import MapSpec  # noqa: PLC0415

        map_: dict[str, Any]
        if isinstance(self.map_, MapSpec):
            map_ = self.map_.to_dict()
        else:
            map_ = self.map_.to_dict()

        start = self.start.to_dict()

        goal = self.goal.to_dict()

        plans = []
        for plans_item_data in self.plans:
            plans_item = plans_item_data.to_dict()
            plans.append(plans_item)

        people: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.people, Unset):
            people = []
            for people_item_data in self.people:
                people_item = people_item_data.to_dict()
                people.append(people_item)

        allow_unknown = self.allow_unknown

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "map": map_,
                "start": start,
                "goal": goal,
                "plans": plans,
            }
        )
        if people is not UNSET:
            field_dict["people"] = people
        if allow_unknown is not UNSET:
            field_dict["allow_unknown"] = allow_unknown

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.goal import Goal  # noqa: PLC0415
        from ..models.map_ref import MapRef  # noqa: PLC0415
        from ..models.map_spec import MapSpec  # noqa: PLC0415
        from ..models.person import Person  # noqa: PLC0415
        from ..models.plan_options import PlanOptions  # noqa: PLC0415
        from ..models.pose import Pose  # noqa: PLC0415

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

        plans = []
        _plans = d.pop("plans")
        for plans_item_data in _plans:
            plans_item = PlanOptions.from_dict(plans_item_data)

            plans.append(plans_item)

        _people = d.pop("people", UNSET)
        people: list[Person] | Unset = UNSET
        if _people is not UNSET:
            people = []
            for people_item_data in _people:
                people_item = Person.from_dict(people_item_data)

                people.append(people_item)

        allow_unknown = d.pop("allow_unknown", UNSET)

        plan_batch = cls(
            map_=map_,
            start=start,
            goal=goal,
            plans=plans,
            people=people,
            allow_unknown=allow_unknown,
        )

        return plan_batch

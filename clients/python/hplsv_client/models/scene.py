from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.goal import Goal
    from ..models.map_spec import MapSpec
    from ..models.person import Person
    from ..models.pose import Pose


T = TypeVar("T", bound="Scene")


@_attrs_define
class Scene:
    """A scene: the map, the robot's start, its goal and the people around it.

    Attributes:
        map_ (MapSpec): Occupancy map, laid out as ROS nav_msgs/OccupancyGrid. Example: {'height': 30, 'origin': {'x':
            0.0, 'y': 0.0}, 'resolution': 1.0, 'width': 30}.
        start (Pose): A world pose: position in metres, yaw in radians counter-clockwise from +x. Example: {'x': 3.5,
            'y': 3.5, 'yaw': 0.0}.
        goal (Goal): The goal: a position and, optionally, the heading the robot must end in. Example: {'x': 15.5, 'y':
            15.5}.
        people (list[Person] | Unset): People in the scene; every person is a physical obstacle for every planner.
            Example: [{'x': 15.5, 'y': 17.5, 'yaw': 1.57}, {'x': 15.5, 'y': 19.5, 'yaw': 1.57}].
        allow_unknown (bool | Unset): Whether unknown cells (−1) are traversable. Default true. Example: True.
    """

    map_: MapSpec
    start: Pose
    goal: Goal
    people: list[Person] | Unset = UNSET
    allow_unknown: bool | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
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

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.goal import Goal  # noqa: PLC0415
        from ..models.map_spec import MapSpec  # noqa: PLC0415
        from ..models.person import Person  # noqa: PLC0415
        from ..models.pose import Pose  # noqa: PLC0415

        d = dict(src_dict)
        map_ = MapSpec.from_dict(d.pop("map"))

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

        scene = cls(
            map_=map_,
            start=start,
            goal=goal,
            people=people,
            allow_unknown=allow_unknown,
        )

        return scene

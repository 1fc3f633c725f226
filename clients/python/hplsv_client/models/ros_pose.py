from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.point import Point
    from ..models.quaternion import Quaternion


T = TypeVar("T", bound="RosPose")


@_attrs_define
class RosPose:
    """geometry_msgs/Pose.

    Example:
        {'orientation': {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0}, 'position': {'x': 1.0, 'y': 2.0, 'z': 0.0}}

    Attributes:
        position (Point): geometry_msgs/Point. Example: {'x': 1.0, 'y': 2.0, 'z': 0.0}.
        orientation (Quaternion): geometry_msgs/Quaternion. Example: {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0}.
    """

    position: Point
    orientation: Quaternion
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        position = self.position.to_dict()

        orientation = self.orientation.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "position": position,
                "orientation": orientation,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.point import Point  # noqa: PLC0415
        from ..models.quaternion import Quaternion  # noqa: PLC0415

        d = dict(src_dict)
        position = Point.from_dict(d.pop("position"))

        orientation = Quaternion.from_dict(d.pop("orientation"))

        ros_pose = cls(
            position=position,
            orientation=orientation,
        )

        ros_pose.additional_properties = d
        return ros_pose

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties

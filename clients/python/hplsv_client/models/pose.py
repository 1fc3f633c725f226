from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Pose")


@_attrs_define
class Pose:
    """A world pose: position in metres, yaw in radians counter-clockwise from +x.

    Example:
        {'x': 3.5, 'y': 3.5, 'yaw': 0.0}

    Attributes:
        x (float): x in metres, map frame. Example: 3.5.
        y (float): y in metres, map frame. Example: 3.5.
        yaw (float): Heading in radians, counter-clockwise from +x (ROS REP 103). Example: 0.0.
    """

    x: float
    y: float
    yaw: float

    def to_dict(self) -> dict[str, Any]:
        x = self.x

        y = self.y

        yaw = self.yaw

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "x": x,
                "y": y,
                "yaw": yaw,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        x = d.pop("x")

        y = d.pop("y")

        yaw = d.pop("yaw")

        pose = cls(
            x=x,
            y=y,
            yaw=yaw,
        )

        return pose

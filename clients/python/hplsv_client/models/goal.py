from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Goal")


@_attrs_define
class Goal:
    """The goal: a position and, optionally, the heading the robot must end in.

    Example:
        {'x': 15.5, 'y': 15.5}

    Attributes:
        x (float): x in metres, map frame. Example: 15.5.
        y (float): y in metres, map frame. Example: 15.5.
        yaw (float | None | Unset): Optional final heading in radians; when given, the goal is reached only in the
            lattice
            heading nearest to it, otherwise in any heading. Example: 1.57.
    """

    x: float
    y: float
    yaw: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        x = self.x

        y = self.y

        yaw: float | None | Unset
        if isinstance(self.yaw, Unset):
            yaw = UNSET
        else:
            yaw = self.yaw

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "x": x,
                "y": y,
            }
        )
        if yaw is not UNSET:
            field_dict["yaw"] = yaw

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        x = d.pop("x")

        y = d.pop("y")

        def _parse_yaw(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        yaw = _parse_yaw(d.pop("yaw", UNSET))

        goal = cls(
            x=x,
            y=y,
            yaw=yaw,
        )

        return goal

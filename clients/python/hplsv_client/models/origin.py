from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Origin")


@_attrs_define
class Origin:
    """The map's origin: the world pose of the lower-left corner of cell (0, 0). Also accepted as
    map_server's `[x, y, yaw]` (or `[x, y]`).

        Example:
            {'x': 0.0, 'y': 0.0}

        Attributes:
            x (float): x in metres, map frame. Example: 0.0.
            y (float): y in metres, map frame. Example: 0.0.
            yaw (float | None | Unset): Rotation of the map about its origin, radians (ROS map_server's third origin value).
                Rotated maps are not supported yet: only 0 is accepted, anything else is a 422 rather
                than silently planning in the wrong frame. Example: 0.0.
    """

    x: float
    y: float
    yaw: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        x = self.x

        y = self.y

        yaw: float | None | Unset
        if isinstance(self.yaw, Unset):
            yaw = UNSET
        else:
            yaw = self.yaw

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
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

        origin = cls(
            x=x,
            y=y,
            yaw=yaw,
        )

        origin.additional_properties = d
        return origin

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

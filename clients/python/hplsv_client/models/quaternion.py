from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Quaternion")


@_attrs_define
class Quaternion:
    """geometry_msgs/Quaternion.

    Example:
        {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0}

    Attributes:
        x (float): Always 0 (a rotation about +z). Example: 0.0.
        y (float): Always 0 (a rotation about +z). Example: 0.0.
        z (float): sin(yaw / 2). Example: 0.0.
        w (float): cos(yaw / 2). Example: 1.0.
    """

    x: float
    y: float
    z: float
    w: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        x = self.x

        y = self.y

        z = self.z

        w = self.w

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "x": x,
                "y": y,
                "z": z,
                "w": w,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        x = d.pop("x")

        y = d.pop("y")

        z = d.pop("z")

        w = d.pop("w")

        quaternion = cls(
            x=x,
            y=y,
            z=z,
            w=w,
        )

        quaternion.additional_properties = d
        return quaternion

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

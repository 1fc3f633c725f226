from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Person")


@_attrs_define
class Person:
    """A person: position, the direction they face and, optionally, their velocity.

    Example:
        {'id': 'p1', 'x': 15.5, 'y': 17.5, 'yaw': 1.57}

    Attributes:
        x (float): x in metres, map frame. Example: 15.5.
        y (float): y in metres, map frame. Example: 17.5.
        yaw (float): The direction the person faces, radians counter-clockwise from +x. Example: 1.57.
        vx (float | Unset): Velocity along x, m/s, map frame (a tracker's estimate). Default 0: standing. Example: 0.0.
        vy (float | Unset): Velocity along y, m/s, map frame. Default 0: standing. Example: 0.0.
        id (None | str | Unset): Optional caller-chosen identifier, echoed back in nothing but kept for the caller's
            bookkeeping. Example: p1.
    """

    x: float
    y: float
    yaw: float
    vx: float | Unset = UNSET
    vy: float | Unset = UNSET
    id: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        x = self.x

        y = self.y

        yaw = self.yaw

        vx = self.vx

        vy = self.vy

        id: None | str | Unset
        if isinstance(self.id, Unset):
            id = UNSET
        else:
            id = self.id

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "x": x,
                "y": y,
                "yaw": yaw,
            }
        )
        if vx is not UNSET:
            field_dict["vx"] = vx
        if vy is not UNSET:
            field_dict["vy"] = vy
        if id is not UNSET:
            field_dict["id"] = id

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        x = d.pop("x")

        y = d.pop("y")

        yaw = d.pop("yaw")

        vx = d.pop("vx", UNSET)

        vy = d.pop("vy", UNSET)

        def _parse_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        id = _parse_id(d.pop("id", UNSET))

        person = cls(
            x=x,
            y=y,
            yaw=yaw,
            vx=vx,
            vy=vy,
            id=id,
        )

        return person

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Time")


@_attrs_define
class Time:
    """A ROS time (builtin_interfaces/Time: int32 sec, uint32 nanosec).

    Example:
        {'nanosec': 0, 'sec': 1765670400}

    Attributes:
        sec (int): Seconds since the epoch (negative before it, as ROS allows). Example: 1765670400.
        nanosec (int): Nanoseconds within the second. Example: 0.
    """

    sec: int
    nanosec: int

    def to_dict(self) -> dict[str, Any]:
        sec = self.sec

        nanosec = self.nanosec

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "sec": sec,
                "nanosec": nanosec,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        sec = d.pop("sec")

        nanosec = d.pop("nanosec")

        time = cls(
            sec=sec,
            nanosec=nanosec,
        )

        return time

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="QueueParams")


@_attrs_define
class QueueParams:
    """The queue's knobs, `params.queue` in a plan request; `None` means the documented default.

    Example:
        {'margin': 0.5}

    Attributes:
        link_distance (float | None | Unset): Largest gap between consecutive members, metres. Default 2.5. Example:
            2.5.
        margin (float | None | Unset): Zone margin around the queue polyline, metres. Default max(0.5, resolution).
            Example: 0.5.
        entry_half_width (float | None | Unset): Half width of the entry slot behind the goal, metres. Default max(0.25,
            resolution/2). Example: 0.25.
    """

    link_distance: float | None | Unset = UNSET
    margin: float | None | Unset = UNSET
    entry_half_width: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        link_distance: float | None | Unset
        if isinstance(self.link_distance, Unset):
            link_distance = UNSET
        else:
            link_distance = self.link_distance

        margin: float | None | Unset
        if isinstance(self.margin, Unset):
            margin = UNSET
        else:
            margin = self.margin

        entry_half_width: float | None | Unset
        if isinstance(self.entry_half_width, Unset):
            entry_half_width = UNSET
        else:
            entry_half_width = self.entry_half_width

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if link_distance is not UNSET:
            field_dict["link_distance"] = link_distance
        if margin is not UNSET:
            field_dict["margin"] = margin
        if entry_half_width is not UNSET:
            field_dict["entry_half_width"] = entry_half_width

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_link_distance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        link_distance = _parse_link_distance(d.pop("link_distance", UNSET))

        def _parse_margin(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        margin = _parse_margin(d.pop("margin", UNSET))

        def _parse_entry_half_width(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        entry_half_width = _parse_entry_half_width(d.pop("entry_half_width", UNSET))

        queue_params = cls(
            link_distance=link_distance,
            margin=margin,
            entry_half_width=entry_half_width,
        )

        return queue_params

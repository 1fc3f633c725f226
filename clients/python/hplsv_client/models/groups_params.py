from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="GroupsParams")


@_attrs_define
class GroupsParams:
    """The groups' knobs, `params.groups` in a plan request; `None` means the documented default.

    Example:
        {'pair_distance': 1.8}

    Attributes:
        stride (float | None | Unset): How far ahead of a person their o-space vote falls, metres. Default 0.75.
            Example: 0.75.
        join (float | None | Unset): Votes closer than this fall together, metres. Default 0.9. Example: 0.9.
        pair_distance (float | None | Unset): Members closer than this also own the space between them, metres. Default
            1.8. Example: 1.8.
        pair_half_width (float | None | Unset): Half width of the space between two close members, metres. Default 0.3.
            Example: 0.3.
    """

    stride: float | None | Unset = UNSET
    join: float | None | Unset = UNSET
    pair_distance: float | None | Unset = UNSET
    pair_half_width: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        stride: float | None | Unset
        if isinstance(self.stride, Unset):
            stride = UNSET
        else:
            stride = self.stride

        join: float | None | Unset
        if isinstance(self.join, Unset):
            join = UNSET
        else:
            join = self.join

        pair_distance: float | None | Unset
        if isinstance(self.pair_distance, Unset):
            pair_distance = UNSET
        else:
            pair_distance = self.pair_distance

        pair_half_width: float | None | Unset
        if isinstance(self.pair_half_width, Unset):
            pair_half_width = UNSET
        else:
            pair_half_width = self.pair_half_width

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if stride is not UNSET:
            field_dict["stride"] = stride
        if join is not UNSET:
            field_dict["join"] = join
        if pair_distance is not UNSET:
            field_dict["pair_distance"] = pair_distance
        if pair_half_width is not UNSET:
            field_dict["pair_half_width"] = pair_half_width

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_stride(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        stride = _parse_stride(d.pop("stride", UNSET))

        def _parse_join(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        join = _parse_join(d.pop("join", UNSET))

        def _parse_pair_distance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        pair_distance = _parse_pair_distance(d.pop("pair_distance", UNSET))

        def _parse_pair_half_width(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        pair_half_width = _parse_pair_half_width(d.pop("pair_half_width", UNSET))

        groups_params = cls(
            stride=stride,
            join=join,
            pair_distance=pair_distance,
            pair_half_width=pair_half_width,
        )

        return groups_params

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="WalkersParams")


@_attrs_define
class WalkersParams:
    """The walkers' knobs, `params.walkers` in a plan request; `None` means the documented default.

    Example:
        {'horizon_s': 2.0}

    Attributes:
        horizon_s (float | None | Unset): Seconds of walking ahead of a walker that are theirs. Default 2. Example: 2.0.
        half_width (float | None | Unset): Half width of the strip ahead, metres. Default 0.45. Example: 0.45.
        personal (float | None | Unset): Radius of a walker's personal space, metres. Default 0.5. Example: 0.5.
        spread (float | None | Unset): In a space-time plan, how much a predicted walker's personal space and strip
            widen
            per second ahead of now, m/s (the prediction's uncertainty). Default 0. Example: 0.2.
    """

    horizon_s: float | None | Unset = UNSET
    half_width: float | None | Unset = UNSET
    personal: float | None | Unset = UNSET
    spread: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        horizon_s: float | None | Unset
        if isinstance(self.horizon_s, Unset):
            horizon_s = UNSET
        else:
            horizon_s = self.horizon_s

        half_width: float | None | Unset
        if isinstance(self.half_width, Unset):
            half_width = UNSET
        else:
            half_width = self.half_width

        personal: float | None | Unset
        if isinstance(self.personal, Unset):
            personal = UNSET
        else:
            personal = self.personal

        spread: float | None | Unset
        if isinstance(self.spread, Unset):
            spread = UNSET
        else:
            spread = self.spread

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if horizon_s is not UNSET:
            field_dict["horizon_s"] = horizon_s
        if half_width is not UNSET:
            field_dict["half_width"] = half_width
        if personal is not UNSET:
            field_dict["personal"] = personal
        if spread is not UNSET:
            field_dict["spread"] = spread

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_horizon_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        horizon_s = _parse_horizon_s(d.pop("horizon_s", UNSET))

        def _parse_half_width(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        half_width = _parse_half_width(d.pop("half_width", UNSET))

        def _parse_personal(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        personal = _parse_personal(d.pop("personal", UNSET))

        def _parse_spread(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        spread = _parse_spread(d.pop("spread", UNSET))

        walkers_params = cls(
            horizon_s=horizon_s,
            half_width=half_width,
            personal=personal,
            spread=spread,
        )

        return walkers_params

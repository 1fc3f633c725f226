from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainConfigScenesClutter")


@_attrs_define
class TrainConfigScenesClutter:
    """
    Attributes:
        apart_m (float | Unset): Default: 1.2.
        prob (float | Unset): Default: 0.0.
        standers (list[int] | Unset): Default: [3,6].
        within_m (float | Unset): Default: 3.0.
    """

    apart_m: float | Unset = UNSET
    prob: float | Unset = UNSET
    standers: list[int] | Unset = UNSET
    within_m: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        apart_m = self.apart_m

        prob = self.prob

        standers: list[int] | Unset = UNSET
        if not isinstance(self.standers, Unset):
            standers = self.standers

        within_m = self.within_m

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if apart_m is not UNSET:
            field_dict["apart_m"] = apart_m
        if prob is not UNSET:
            field_dict["prob"] = prob
        if standers is not UNSET:
            field_dict["standers"] = standers
        if within_m is not UNSET:
            field_dict["within_m"] = within_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        apart_m = d.pop("apart_m", UNSET)

        prob = d.pop("prob", UNSET)

        standers = cast(list[int], d.pop("standers", UNSET))

        within_m = d.pop("within_m", UNSET)

        train_config_scenes_clutter = cls(
            apart_m=apart_m,
            prob=prob,
            standers=standers,
            within_m=within_m,
        )

        return train_config_scenes_clutter

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainOverridesCard")


@_attrs_define
class TrainOverridesCard:
    """Defaults written into the model card: w, k_thresh, horizon_m.

    Attributes:
        c_floor (float | Unset): Default: 0.0.
        horizon_m (float | Unset): Default: 2.0.
        k_thresh (float | Unset): Default: 0.5.
        w (float | Unset): Default: 5.0.
    """

    c_floor: float | Unset = UNSET
    horizon_m: float | Unset = UNSET
    k_thresh: float | Unset = UNSET
    w: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        c_floor = self.c_floor

        horizon_m = self.horizon_m

        k_thresh = self.k_thresh

        w = self.w

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if c_floor is not UNSET:
            field_dict["c_floor"] = c_floor
        if horizon_m is not UNSET:
            field_dict["horizon_m"] = horizon_m
        if k_thresh is not UNSET:
            field_dict["k_thresh"] = k_thresh
        if w is not UNSET:
            field_dict["w"] = w

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        c_floor = d.pop("c_floor", UNSET)

        horizon_m = d.pop("horizon_m", UNSET)

        k_thresh = d.pop("k_thresh", UNSET)

        w = d.pop("w", UNSET)

        train_overrides_card = cls(
            c_floor=c_floor,
            horizon_m=horizon_m,
            k_thresh=k_thresh,
            w=w,
        )

        return train_overrides_card

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainOverridesRewards")


@_attrs_define
class TrainOverridesRewards:
    """The reward: k_g for reaching the goal, k_r per step, k_s per step into a zone.

    Attributes:
        k_g (float | Unset): Default: 2.0.
        k_r (float | Unset): Default: 0.05000000074505806.
        k_s (float | Unset): Default: 2.0.
    """

    k_g: float | Unset = UNSET
    k_r: float | Unset = UNSET
    k_s: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        k_g = self.k_g

        k_r = self.k_r

        k_s = self.k_s

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if k_g is not UNSET:
            field_dict["k_g"] = k_g
        if k_r is not UNSET:
            field_dict["k_r"] = k_r
        if k_s is not UNSET:
            field_dict["k_s"] = k_s

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        k_g = d.pop("k_g", UNSET)

        k_r = d.pop("k_r", UNSET)

        k_s = d.pop("k_s", UNSET)

        train_overrides_rewards = cls(
            k_g=k_g,
            k_r=k_r,
            k_s=k_s,
        )

        return train_overrides_rewards

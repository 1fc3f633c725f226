from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainOverridesScenesMoving")


@_attrs_define
class TrainOverridesScenesMoving:
    """
    Attributes:
        crowd_resolutions (list[float] | Unset): Default: [0.1,0.2].
        crowd_share (float | Unset): Default: 0.5.
        crowds (int | Unset): Default: 6.
        horizon_s (float | Unset): Default: 12.0.
        robot_speed (float | Unset): Default: 0.8.
        share (float | Unset): Default: 0.0.
        slice_s (float | Unset): Default: 0.5.
        turn_rate (float | Unset): Default: 1.5.
    """

    crowd_resolutions: list[float] | Unset = UNSET
    crowd_share: float | Unset = UNSET
    crowds: int | Unset = UNSET
    horizon_s: float | Unset = UNSET
    robot_speed: float | Unset = UNSET
    share: float | Unset = UNSET
    slice_s: float | Unset = UNSET
    turn_rate: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        crowd_resolutions: list[float] | Unset = UNSET
        if not isinstance(self.crowd_resolutions, Unset):
            crowd_resolutions = self.crowd_resolutions

        crowd_share = self.crowd_share

        crowds = self.crowds

        horizon_s = self.horizon_s

        robot_speed = self.robot_speed

        share = self.share

        slice_s = self.slice_s

        turn_rate = self.turn_rate

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if crowd_resolutions is not UNSET:
            field_dict["crowd_resolutions"] = crowd_resolutions
        if crowd_share is not UNSET:
            field_dict["crowd_share"] = crowd_share
        if crowds is not UNSET:
            field_dict["crowds"] = crowds
        if horizon_s is not UNSET:
            field_dict["horizon_s"] = horizon_s
        if robot_speed is not UNSET:
            field_dict["robot_speed"] = robot_speed
        if share is not UNSET:
            field_dict["share"] = share
        if slice_s is not UNSET:
            field_dict["slice_s"] = slice_s
        if turn_rate is not UNSET:
            field_dict["turn_rate"] = turn_rate

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        crowd_resolutions = cast(list[float], d.pop("crowd_resolutions", UNSET))

        crowd_share = d.pop("crowd_share", UNSET)

        crowds = d.pop("crowds", UNSET)

        horizon_s = d.pop("horizon_s", UNSET)

        robot_speed = d.pop("robot_speed", UNSET)

        share = d.pop("share", UNSET)

        slice_s = d.pop("slice_s", UNSET)

        turn_rate = d.pop("turn_rate", UNSET)

        train_overrides_scenes_moving = cls(
            crowd_resolutions=crowd_resolutions,
            crowd_share=crowd_share,
            crowds=crowds,
            horizon_s=horizon_s,
            robot_speed=robot_speed,
            share=share,
            slice_s=slice_s,
            turn_rate=turn_rate,
        )

        return train_overrides_scenes_moving

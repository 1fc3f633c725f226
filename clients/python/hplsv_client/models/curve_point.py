from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="CurvePoint")


@_attrs_define
class CurvePoint:
    """One point of the learning curve.

    Example:
        {'episodes': 80, 'mean_return': 3.2, 'social_penalty': 0.4, 'step': 5000}

    Attributes:
        step (int): Environment step. Example: 5000.
        episodes (int): Episodes finished. Example: 80.
        mean_return (float): Mean return of the last 50 episodes. Example: 3.2.
        social_penalty (float): Mean zone steps per episode of the last 50 episodes. Example: 0.4.
    """

    step: int
    episodes: int
    mean_return: float
    social_penalty: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        step = self.step

        episodes = self.episodes

        mean_return = self.mean_return

        social_penalty = self.social_penalty

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "step": step,
                "episodes": episodes,
                "mean_return": mean_return,
                "social_penalty": social_penalty,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        step = d.pop("step")

        episodes = d.pop("episodes")

        mean_return = d.pop("mean_return")

        social_penalty = d.pop("social_penalty")

        curve_point = cls(
            step=step,
            episodes=episodes,
            mean_return=mean_return,
            social_penalty=social_penalty,
        )

        curve_point.additional_properties = d
        return curve_point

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

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TimeUsed")


@_attrs_define
class TimeUsed:
    """A space-time plan's time knobs after defaults.

    Example:
        {'allow_wait': True, 'prediction_horizon_s': 6.0, 'predictor': 'constant_velocity', 'time_step_s': 0.5}

    Attributes:
        allow_wait (bool): Whether the robot could wait. Example: True.
        prediction_horizon_s (float): Prediction horizon, seconds. Example: 6.0.
        time_step_s (float): Time step, seconds. Example: 0.5.
        predictor (str): How people were predicted. Example: constant_velocity.
    """

    allow_wait: bool
    prediction_horizon_s: float
    time_step_s: float
    predictor: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        allow_wait = self.allow_wait

        prediction_horizon_s = self.prediction_horizon_s

        time_step_s = self.time_step_s

        predictor = self.predictor

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "allow_wait": allow_wait,
                "prediction_horizon_s": prediction_horizon_s,
                "time_step_s": time_step_s,
                "predictor": predictor,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        allow_wait = d.pop("allow_wait")

        prediction_horizon_s = d.pop("prediction_horizon_s")

        time_step_s = d.pop("time_step_s")

        predictor = d.pop("predictor")

        time_used = cls(
            allow_wait=allow_wait,
            prediction_horizon_s=prediction_horizon_s,
            time_step_s=time_step_s,
            predictor=predictor,
        )

        time_used.additional_properties = d
        return time_used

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

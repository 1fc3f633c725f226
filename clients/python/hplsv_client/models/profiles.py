from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.plan_params import PlanParams


T = TypeVar("T", bound="Profiles")


@_attrs_define
class Profiles:
    """Named sets of knob values (each a `params` object with only its knobs set).

    Attributes:
        point_robot (PlanParams): Optional knobs of one plan; every one has a documented default. Each scenario's own
            knobs
            are the object `params.<scenario>` (e.g. `params.queue.margin`); any other field is a 422. Example: {'k_thresh':
            0.5, 'queue': {'margin': 0.5}, 'w': 10.0}.
    """

    point_robot: PlanParams
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        point_robot = self.point_robot.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "point_robot": point_robot,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.plan_params import PlanParams  # noqa: PLC0415

        d = dict(src_dict)
        point_robot = PlanParams.from_dict(d.pop("point_robot"))

        profiles = cls(
            point_robot=point_robot,
        )

        profiles.additional_properties = d
        return profiles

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.point_out import PointOut


T = TypeVar("T", bound="PredictionOut")


@_attrs_define
class PredictionOut:
    """Where the scene's people are predicted to be at one time of a space-time plan.

    Example:
        {'people': [{'x': 3.4, 'y': 2.0}, None], 't': 0.5}

    Attributes:
        t (float): Seconds from the plan's start. Example: 0.5.
        people (list[None | PointOut]): Each person of the scene, in order, at that time; null where the predictor lost
            them. Example: [{'x': 3.4, 'y': 2.0}, None].
    """

    t: float
    people: list[None | PointOut]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.point_out import PointOut  # noqa: PLC0415

        t = self.t

        people = []
        for people_item_data in self.people:
            people_item: dict[str, Any] | None
            if isinstance(people_item_data, PointOut):
                people_item = people_item_data.to_dict()
            else:
                people_item = people_item_data
            people.append(people_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "t": t,
                "people": people,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.point_out import PointOut  # noqa: PLC0415

        d = dict(src_dict)
        t = d.pop("t")

        people = []
        _people = d.pop("people")
        for people_item_data in _people:

            def _parse_people_item(data: object) -> None | PointOut:
                if data is None:
                    return data
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    people_item_type_1 = PointOut.from_dict(data)

                    return people_item_type_1
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                return cast(None | PointOut, data)

            people_item = _parse_people_item(people_item_data)

            people.append(people_item)

        prediction_out = cls(
            t=t,
            people=people,
        )

        prediction_out.additional_properties = d
        return prediction_out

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

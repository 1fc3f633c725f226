from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.planner_kind import PlannerKind
from ..types import UNSET, Unset

T = TypeVar("T", bound="KnobInfo")


@_attrs_define
class KnobInfo:
    """One plan knob, `params.<name>`.

    Attributes:
        name (str): Its name in `params`. Example: turn_cost.
        type_ (str): Its JSON type: `number`, `integer`, `boolean` or `string`. Example: number.
        unit (str): Its unit ("" for none). Example: m.
        read_by (list[PlannerKind]): The planners that read it (the others accept and check it, and ignore it). Example:
            ['astar', 'proxemic', 'oracle', 'hplsv'].
        description (str): What it is, as the request schema documents it. Example: Cost of one 45° in-place turn,
            metres of travel. Default 0.01..
        default (bool | float | None | str | Unset):
        default_said (None | str | Unset): The default in words when the plan decides it (a model card's, a planner's).
            Example: the model card's.
        minimum (float | None | Unset): The least value allowed (inclusive). Example: 0.0.
        exclusive_minimum (float | None | Unset): The bound every value must be above. Example: 0.0.
        maximum (float | None | Unset): The greatest value allowed (for integers, the document's bound; a server may cap
            lower:
            see `/readyz`'s limits and a 422's message). Example: 100.0.
    """

    name: str
    type_: str
    unit: str
    read_by: list[PlannerKind]
    description: str
    default: bool | float | None | str | Unset = UNSET
    default_said: None | str | Unset = UNSET
    minimum: float | None | Unset = UNSET
    exclusive_minimum: float | None | Unset = UNSET
    maximum: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        type_ = self.type_

        unit = self.unit

        read_by = []
        for read_by_item_data in self.read_by:
            read_by_item = read_by_item_data.value
            read_by.append(read_by_item)

        description = self.description

        default: bool | float | None | str | Unset
        if isinstance(self.default, Unset):
            default = UNSET
        else:
            default = self.default

        default_said: None | str | Unset
        if isinstance(self.default_said, Unset):
            default_said = UNSET
        else:
            default_said = self.default_said

        minimum: float | None | Unset
        if isinstance(self.minimum, Unset):
            minimum = UNSET
        else:
            minimum = self.minimum

        exclusive_minimum: float | None | Unset
        if isinstance(self.exclusive_minimum, Unset):
            exclusive_minimum = UNSET
        else:
            exclusive_minimum = self.exclusive_minimum

        maximum: float | None | Unset
        if isinstance(self.maximum, Unset):
            maximum = UNSET
        else:
            maximum = self.maximum

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "type": type_,
                "unit": unit,
                "read_by": read_by,
                "description": description,
            }
        )
        if default is not UNSET:
            field_dict["default"] = default
        if default_said is not UNSET:
            field_dict["default_said"] = default_said
        if minimum is not UNSET:
            field_dict["minimum"] = minimum
        if exclusive_minimum is not UNSET:
            field_dict["exclusive_minimum"] = exclusive_minimum
        if maximum is not UNSET:
            field_dict["maximum"] = maximum

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        type_ = d.pop("type")

        unit = d.pop("unit")

        read_by = []
        _read_by = d.pop("read_by")
        for read_by_item_data in _read_by:
            read_by_item = PlannerKind(read_by_item_data)

            read_by.append(read_by_item)

        description = d.pop("description")

        def _parse_default(data: object) -> bool | float | None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | float | None | str | Unset, data)

        default = _parse_default(d.pop("default", UNSET))

        def _parse_default_said(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        default_said = _parse_default_said(d.pop("default_said", UNSET))

        def _parse_minimum(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        minimum = _parse_minimum(d.pop("minimum", UNSET))

        def _parse_exclusive_minimum(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        exclusive_minimum = _parse_exclusive_minimum(d.pop("exclusive_minimum", UNSET))

        def _parse_maximum(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        maximum = _parse_maximum(d.pop("maximum", UNSET))

        knob_info = cls(
            name=name,
            type_=type_,
            unit=unit,
            read_by=read_by,
            description=description,
            default=default,
            default_said=default_said,
            minimum=minimum,
            exclusive_minimum=exclusive_minimum,
            maximum=maximum,
        )

        knob_info.additional_properties = d
        return knob_info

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

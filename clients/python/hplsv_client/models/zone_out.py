from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ZoneOut")


@_attrs_define
class ZoneOut:
    """One scenario's zone at one time step.

    Example:
        {'scenario': 'walkers', 'zone_cells': [464, 465]}

    Attributes:
        scenario (str): The scenario. Example: walkers.
        zone_cells (list[int]): The zone's cells, indices `i + j·width`, the goal cell excepted (as
            `layers[].zone_cells`). Example: [464, 465].
    """

    scenario: str
    zone_cells: list[int]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        scenario = self.scenario

        zone_cells = self.zone_cells

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "scenario": scenario,
                "zone_cells": zone_cells,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        scenario = d.pop("scenario")

        zone_cells = cast(list[int], d.pop("zone_cells"))

        zone_out = cls(
            scenario=scenario,
            zone_cells=zone_cells,
        )

        zone_out.additional_properties = d
        return zone_out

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

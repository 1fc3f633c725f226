from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="PresetInfo")


@_attrs_define
class PresetInfo:
    """A preset's name and what it shows.

    Attributes:
        name (str): Name, for `GET /v1/scenes/{name}`. Example: demo.
        title (str): One-line title. Example: The paper's 30×30 demo.
        description (str): What the scene shows. Example: Two people queue above the goal at 1 m cells..
        scenario (str): The scenario whose norm the scene shows. Example: queue.
    """

    name: str
    title: str
    description: str
    scenario: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        title = self.title

        description = self.description

        scenario = self.scenario

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "title": title,
                "description": description,
                "scenario": scenario,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        title = d.pop("title")

        description = d.pop("description")

        scenario = d.pop("scenario")

        preset_info = cls(
            name=name,
            title=title,
            description=description,
            scenario=scenario,
        )

        preset_info.additional_properties = d
        return preset_info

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

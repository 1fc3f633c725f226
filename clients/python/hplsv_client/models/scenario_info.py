from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="ScenarioInfo")


@_attrs_define
class ScenarioInfo:
    """One registered scenario.

    Attributes:
        name (str): Its name: the key of `params.<name>`, of `params.layers` entries and of a plan's `layers`. Example:
            queue.
        description (str): The norm, in one line. Example: Join a queue at its end.
        presets (list[str]): Its example scenes (`GET /v1/scenes/{name}`). Example: ['demo', 'walled-room'].
        default_model (None | str | Unset): The model hplsv prices this scenario with when a plan names none, if one is
            set. Example: queue-v8.
    """

    name: str
    description: str
    presets: list[str]
    default_model: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        description = self.description

        presets = self.presets

        default_model: None | str | Unset
        if isinstance(self.default_model, Unset):
            default_model = UNSET
        else:
            default_model = self.default_model

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "description": description,
                "presets": presets,
            }
        )
        if default_model is not UNSET:
            field_dict["default_model"] = default_model

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        description = d.pop("description")

        presets = cast(list[str], d.pop("presets"))

        def _parse_default_model(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        default_model = _parse_default_model(d.pop("default_model", UNSET))

        scenario_info = cls(
            name=name,
            description=description,
            presets=presets,
            default_model=default_model,
        )

        scenario_info.additional_properties = d
        return scenario_info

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

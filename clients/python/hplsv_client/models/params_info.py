from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.knob_info import KnobInfo
    from ..models.profiles import Profiles


T = TypeVar("T", bound="ParamsInfo")


@_attrs_define
class ParamsInfo:
    """The plan knobs and the named sets of them.

    Attributes:
        knobs (list[KnobInfo]): Every knob of `params`, in the request schema's order (the scenarios' own knobs,
            `params.<scenario>`, are in the request schema's `params.<scenario>` objects). Example: [{'default': 0.01,
            'description': 'Cost of one 45° in-place turn, metres of travel. Default 0.01.', 'maximum': 100.0, 'minimum':
            0.0, 'name': 'turn_cost', 'read_by': ['astar', 'proxemic', 'oracle', 'hplsv'], 'type': 'number', 'unit': 'm'}].
        profiles (Profiles): Named sets of knob values (each a `params` object with only its knobs set).
    """

    knobs: list[KnobInfo]
    profiles: Profiles
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        knobs = []
        for knobs_item_data in self.knobs:
            knobs_item = knobs_item_data.to_dict()
            knobs.append(knobs_item)

        profiles = self.profiles.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "knobs": knobs,
                "profiles": profiles,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.knob_info import KnobInfo  # noqa: PLC0415
        from ..models.profiles import Profiles  # noqa: PLC0415

        d = dict(src_dict)
        knobs = []
        _knobs = d.pop("knobs")
        for knobs_item_data in _knobs:
            knobs_item = KnobInfo.from_dict(knobs_item_data)

            knobs.append(knobs_item)

        profiles = Profiles.from_dict(d.pop("profiles"))

        params_info = cls(
            knobs=knobs,
            profiles=profiles,
        )

        params_info.additional_properties = d
        return params_info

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

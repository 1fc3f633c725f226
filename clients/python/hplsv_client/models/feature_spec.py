from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="FeatureSpec")


@_attrs_define
class FeatureSpec:
    """The feature layout a model was trained on.

    Example:
        {'dim': 128, 'layout': 'people-ego', 'slots': 8, 'version': 1}

    Attributes:
        layout (str): Layout name: `people-ego` (what a robot sees, one row per state), `people-cell` (the same,
            one row per cell with every heading's Q-values), `people-set` (one row per state, a block
            per person for a set encoder), or `queue-ego` (the zone-reading ablation). Example: people-ego.
        version (int): Layout version; must match this build's. Example: 1.
        dim (int): Values per row, D (the ONNX input's second dimension). Example: 128.
        slots (int): Person slots, K. Example: 8.
    """

    layout: str
    version: int
    dim: int
    slots: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        layout = self.layout

        version = self.version

        dim = self.dim

        slots = self.slots

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "layout": layout,
                "version": version,
                "dim": dim,
                "slots": slots,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        layout = d.pop("layout")

        version = d.pop("version")

        dim = d.pop("dim")

        slots = d.pop("slots")

        feature_spec = cls(
            layout=layout,
            version=version,
            dim=dim,
            slots=slots,
        )

        feature_spec.additional_properties = d
        return feature_spec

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

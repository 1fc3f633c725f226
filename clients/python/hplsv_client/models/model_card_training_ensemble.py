from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="ModelCardTrainingEnsemble")


@_attrs_define
class ModelCardTrainingEnsemble:
    """The ensemble exported: its members, their seeds, and how they are combined.

    Attributes:
        members (int | Unset): Networks trained.
        seeds (list[int] | Unset): Each member's seed.
        export (str | Unset): How the members' Q_s are combined.
    """

    members: int | Unset = UNSET
    seeds: list[int] | Unset = UNSET
    export: str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        members = self.members

        seeds: list[int] | Unset = UNSET
        if not isinstance(self.seeds, Unset):
            seeds = self.seeds

        export = self.export

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if members is not UNSET:
            field_dict["members"] = members
        if seeds is not UNSET:
            field_dict["seeds"] = seeds
        if export is not UNSET:
            field_dict["export"] = export

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        members = d.pop("members", UNSET)

        seeds = cast(list[int], d.pop("seeds", UNSET))

        export = d.pop("export", UNSET)

        model_card_training_ensemble = cls(
            members=members,
            seeds=seeds,
            export=export,
        )

        model_card_training_ensemble.additional_properties = d
        return model_card_training_ensemble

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

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.planner_kind import PlannerKind

T = TypeVar("T", bound="PlannerInfo")


@_attrs_define
class PlannerInfo:
    """One registered planner.

    Attributes:
        name (PlannerKind): Which social cost the planner adds. Example: hplsv.
        summary (str): What it adds to the search's objective. Example: The known norms' cost: 1 per transition into a
            norm's zone..
        social (bool): Whether it adds a social cost (reads `w`, `k_thresh`). Example: True.
        learned (bool): Whether it evaluates a learned model (reads `model`; needs ONNX Runtime and a model). Example:
            False.
    """

    name: PlannerKind
    summary: str
    social: bool
    learned: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name.value

        summary = self.summary

        social = self.social

        learned = self.learned

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "summary": summary,
                "social": social,
                "learned": learned,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = PlannerKind(d.pop("name"))

        summary = d.pop("summary")

        social = d.pop("social")

        learned = d.pop("learned")

        planner_info = cls(
            name=name,
            summary=summary,
            social=social,
            learned=learned,
        )

        planner_info.additional_properties = d
        return planner_info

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.planner_kind import PlannerKind

if TYPE_CHECKING:
    from ..models.planner_info import PlannerInfo


T = TypeVar("T", bound="PlannersInfo")


@_attrs_define
class PlannersInfo:
    """The registered planners, in the order a client lists them.

    Attributes:
        planners (list[PlannerInfo]): Every registered planner: the built-in ones, then any an embedding application
            added. Example: [{'learned': False, 'name': 'astar', 'social': False, 'summary': "Plain A*, c_s = 0 (the paper's
            traditional A*)."}].
        default (PlannerKind): Which social cost the planner adds. Example: hplsv.
    """

    planners: list[PlannerInfo]
    default: PlannerKind
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        planners = []
        for planners_item_data in self.planners:
            planners_item = planners_item_data.to_dict()
            planners.append(planners_item)

        default = self.default.value

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "planners": planners,
                "default": default,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.planner_info import PlannerInfo  # noqa: PLC0415

        d = dict(src_dict)
        planners = []
        _planners = d.pop("planners")
        for planners_item_data in _planners:
            planners_item = PlannerInfo.from_dict(planners_item_data)

            planners.append(planners_item)

        default = PlannerKind(d.pop("default"))

        planners_info = cls(
            planners=planners,
            default=default,
        )

        planners_info.additional_properties = d
        return planners_info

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

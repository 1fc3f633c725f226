from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.cost_grid import CostGrid
    from ..models.nav_path import NavPath


T = TypeVar("T", bound="NavMsgsOut")


@_attrs_define
class NavMsgsOut:
    """The ROS-shaped part of a response.

    Attributes:
        path (NavPath): nav_msgs/Path.
        costmap (CostGrid | None | Unset):
    """

    path: NavPath
    costmap: CostGrid | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.cost_grid import CostGrid  # noqa: PLC0415

        path = self.path.to_dict()

        costmap: dict[str, Any] | None | Unset
        if isinstance(self.costmap, Unset):
            costmap = UNSET
        elif isinstance(self.costmap, CostGrid):
            costmap = self.costmap.to_dict()
        else:
            costmap = self.costmap

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "path": path,
            }
        )
        if costmap is not UNSET:
            field_dict["costmap"] = costmap

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cost_grid import CostGrid  # noqa: PLC0415
        from ..models.nav_path import NavPath  # noqa: PLC0415

        d = dict(src_dict)
        path = NavPath.from_dict(d.pop("path"))

        def _parse_costmap(data: object) -> CostGrid | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                costmap_type_1 = CostGrid.from_dict(data)

                return costmap_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CostGrid | None | Unset, data)

        costmap = _parse_costmap(d.pop("costmap", UNSET))

        nav_msgs_out = cls(
            path=path,
            costmap=costmap,
        )

        nav_msgs_out.additional_properties = d
        return nav_msgs_out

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.costmap import Costmap
    from ..models.nav_path import NavPath
    from ..models.occupancy_grid import OccupancyGrid


T = TypeVar("T", bound="NavMsgsOut")


@_attrs_define
class NavMsgsOut:
    """The ROS-shaped part of a response.

    Attributes:
        path (NavPath): nav_msgs/Path.
        occupancy_grid (None | OccupancyGrid | Unset):
        costmap (Costmap | None | Unset):
    """

    path: NavPath
    occupancy_grid: None | OccupancyGrid | Unset = UNSET
    costmap: Costmap | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.costmap import Costmap  # noqa: PLC0415
        from ..models.occupancy_grid import OccupancyGrid  # noqa: PLC0415

        path = self.path.to_dict()

        occupancy_grid: dict[str, Any] | None | Unset
        if isinstance(self.occupancy_grid, Unset):
            occupancy_grid = UNSET
        elif isinstance(self.occupancy_grid, OccupancyGrid):
            occupancy_grid = self.occupancy_grid.to_dict()
        else:
            occupancy_grid = self.occupancy_grid

        costmap: dict[str, Any] | None | Unset
        if isinstance(self.costmap, Unset):
            costmap = UNSET
        elif isinstance(self.costmap, Costmap):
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
        if occupancy_grid is not UNSET:
            field_dict["occupancy_grid"] = occupancy_grid
        if costmap is not UNSET:
            field_dict["costmap"] = costmap

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.costmap import Costmap  # noqa: PLC0415
        from ..models.nav_path import NavPath  # noqa: PLC0415
        from ..models.occupancy_grid import OccupancyGrid  # noqa: PLC0415

        d = dict(src_dict)
        path = NavPath.from_dict(d.pop("path"))

        def _parse_occupancy_grid(data: object) -> None | OccupancyGrid | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                occupancy_grid_type_1 = OccupancyGrid.from_dict(data)

                return occupancy_grid_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | OccupancyGrid | Unset, data)

        occupancy_grid = _parse_occupancy_grid(d.pop("occupancy_grid", UNSET))

        def _parse_costmap(data: object) -> Costmap | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                costmap_type_1 = Costmap.from_dict(data)

                return costmap_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Costmap | None | Unset, data)

        costmap = _parse_costmap(d.pop("costmap", UNSET))

        nav_msgs_out = cls(
            path=path,
            occupancy_grid=occupancy_grid,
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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.header import Header
    from ..models.map_meta_data import MapMetaData


T = TypeVar("T", bound="OccupancyGrid")


@_attrs_define
class OccupancyGrid:
    """nav_msgs/OccupancyGrid: the plan's cost map in occupancy values.

    Attributes:
        header (Header): std_msgs/Header.
        info (MapMetaData): nav_msgs/MapMetaData.
        data (list[int]): int8 −1..=100, row-major from the bottom row like `map.data`: each cell's Nav2 cost
            through Nav2's Costmap2DPublisher table (0 → 0, 1..=252 → 1 + 97·(c − 1)/251, 253
            inscribed → 99, 254 lethal → 100, 255 unknown → −1). Example: [0, 49, 99, 100, -1].
    """

    header: Header
    info: MapMetaData
    data: list[int]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        header = self.header.to_dict()

        info = self.info.to_dict()

        data = self.data

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "header": header,
                "info": info,
                "data": data,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.header import Header  # noqa: PLC0415
        from ..models.map_meta_data import MapMetaData  # noqa: PLC0415

        d = dict(src_dict)
        header = Header.from_dict(d.pop("header"))

        info = MapMetaData.from_dict(d.pop("info"))

        data = cast(list[int], d.pop("data"))

        occupancy_grid = cls(
            header=header,
            info=info,
            data=data,
        )

        occupancy_grid.additional_properties = d
        return occupancy_grid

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.header import Header
    from ..models.map_meta_data import MapMetaData


T = TypeVar("T", bound="CostGrid")


@_attrs_define
class CostGrid:
    """The social cost as a nav_msgs/OccupancyGrid-shaped object with Nav2 cost values: 0–252 the
    social cost (0 none, 252 the most), 254 lethal (obstacles and people), 255 unknown.

        Attributes:
            header (Header): std_msgs/Header.
            info (MapMetaData): nav_msgs/MapMetaData.
            data (list[int]): Row-major from the bottom row, like `map.data`. Example: [0, 126, 254, 255].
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

        cost_grid = cls(
            header=header,
            info=info,
            data=data,
        )

        cost_grid.additional_properties = d
        return cost_grid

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

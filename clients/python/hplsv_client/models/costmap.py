from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.costmap_meta_data import CostmapMetaData
    from ..models.header import Header


T = TypeVar("T", bound="Costmap")


@_attrs_define
class Costmap:
    """nav2_msgs/Costmap: the plan's cost map in Nav2 cost values.

    Attributes:
        header (Header): std_msgs/Header.
        metadata (CostmapMetaData): nav2_msgs/CostmapMetaData.
        data (list[int]): uint8, row-major from the bottom row: each cell's Nav2 cost, the higher of its
            inflation cost and its social cost (scaled to 0..=252), 253 within the robot's radius
            of an obstacle, 254 obstacles and people, 255 unknown. Example: [0, 126, 253, 254, 255].
    """

    header: Header
    metadata: CostmapMetaData
    data: list[int]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        header = self.header.to_dict()

        metadata = self.metadata.to_dict()

        data = self.data

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "header": header,
                "metadata": metadata,
                "data": data,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.costmap_meta_data import CostmapMetaData  # noqa: PLC0415
        from ..models.header import Header  # noqa: PLC0415

        d = dict(src_dict)
        header = Header.from_dict(d.pop("header"))

        metadata = CostmapMetaData.from_dict(d.pop("metadata"))

        data = cast(list[int], d.pop("data"))

        costmap = cls(
            header=header,
            metadata=metadata,
            data=data,
        )

        costmap.additional_properties = d
        return costmap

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

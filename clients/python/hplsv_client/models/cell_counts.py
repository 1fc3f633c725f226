from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="CellCounts")


@_attrs_define
class CellCounts:
    """A map's cells by kind.

    Attributes:
        free (int): Cells of occupancy 0. Example: 20000.
        occupied (int): Cells of occupancy 65 or more (obstacles to every planner). Example: 3500.
        unknown (int): Cells of occupancy −1. Example: 500.
        other (int): Cells of occupancy 1 to 64 (traversable; scale mode only). Example: 0.
    """

    free: int
    occupied: int
    unknown: int
    other: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        free = self.free

        occupied = self.occupied

        unknown = self.unknown

        other = self.other

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "free": free,
                "occupied": occupied,
                "unknown": unknown,
                "other": other,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        free = d.pop("free")

        occupied = d.pop("occupied")

        unknown = d.pop("unknown")

        other = d.pop("other")

        cell_counts = cls(
            free=free,
            occupied=occupied,
            unknown=unknown,
            other=other,
        )

        cell_counts.additional_properties = d
        return cell_counts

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.cell_counts import CellCounts
    from ..models.map_meta import MapMeta


T = TypeVar("T", bound="MapInfo")


@_attrs_define
class MapInfo:
    """What the store says about a map.

    Attributes:
        name (str): The map's name. Example: lobby.
        width (int): Width in cells. Example: 200.
        height (int): Height in cells. Example: 120.
        meta (MapMeta): A map's metadata, checked.
        cells (CellCounts): A map's cells by kind.
        image_sha256 (str): SHA-256 of the image bytes, hex. Example: 9f2c….
    """

    name: str
    width: int
    height: int
    meta: MapMeta
    cells: CellCounts
    image_sha256: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        width = self.width

        height = self.height

        meta = self.meta.to_dict()

        cells = self.cells.to_dict()

        image_sha256 = self.image_sha256

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "width": width,
                "height": height,
                "meta": meta,
                "cells": cells,
                "image_sha256": image_sha256,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cell_counts import CellCounts  # noqa: PLC0415
        from ..models.map_meta import MapMeta  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        width = d.pop("width")

        height = d.pop("height")

        meta = MapMeta.from_dict(d.pop("meta"))

        cells = CellCounts.from_dict(d.pop("cells"))

        image_sha256 = d.pop("image_sha256")

        map_info = cls(
            name=name,
            width=width,
            height=height,
            meta=meta,
            cells=cells,
            image_sha256=image_sha256,
        )

        map_info.additional_properties = d
        return map_info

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

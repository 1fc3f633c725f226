from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.origin import Origin


T = TypeVar("T", bound="CostMapOut")


@_attrs_define
class CostMapOut:
    """The per-cell social cost of entering each cell: for every free cell, the maximum c_s over
    the forward/backward moves into it from free neighbouring states (turns enter no cell).

        Example:
            {'data': [0.0, 1.0], 'height': 1, 'origin': {'x': 0.0, 'y': 0.0}, 'people_cells': [], 'resolution': 1.0,
                'width': 2}

        Attributes:
            width (int): Width in cells. Example: 30.
            height (int): Height in cells. Example: 30.
            resolution (float): Metres per cell, as the map's. Example: 1.0.
            origin (Origin): The map's origin: the world pose of the lower-left corner of cell (0, 0). Also accepted as
                map_server's `[x, y, yaw]` (or `[x, y]`). Example: {'x': 0.0, 'y': 0.0}.
            data (list[float]): Costs in [0, 1], row-major from the bottom row like `map.data`. Example: [0.0, 1.0].
            people_cells (list[int]): The cells people block for the robot (a person's own cell, their disk of
                `person_radius` and the robot's radius round it) that the map and its inflation alone
                leave free, as indices into `data`, ascending: empty with nobody on the map, and a cell a
                wall already blocks is not listed. The search cannot enter them, so their cost is 0 here;
                the nav_msgs `costmap` marks them 254, like obstacles. Example: [496, 497].
    """

    width: int
    height: int
    resolution: float
    origin: Origin
    data: list[float]
    people_cells: list[int]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        width = self.width

        height = self.height

        resolution = self.resolution

        origin = self.origin.to_dict()

        data = self.data

        people_cells = self.people_cells

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "width": width,
                "height": height,
                "resolution": resolution,
                "origin": origin,
                "data": data,
                "people_cells": people_cells,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.origin import Origin  # noqa: PLC0415

        d = dict(src_dict)
        width = d.pop("width")

        height = d.pop("height")

        resolution = d.pop("resolution")

        origin = Origin.from_dict(d.pop("origin"))

        data = cast(list[float], d.pop("data"))

        people_cells = cast(list[int], d.pop("people_cells"))

        cost_map_out = cls(
            width=width,
            height=height,
            resolution=resolution,
            origin=origin,
            data=data,
            people_cells=people_cells,
        )

        cost_map_out.additional_properties = d
        return cost_map_out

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

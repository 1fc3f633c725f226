from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.origin import Origin


T = TypeVar("T", bound="MapSpec")


@_attrs_define
class MapSpec:
    """Occupancy map, laid out as ROS nav_msgs/OccupancyGrid.

    Example:
        {'height': 30, 'origin': {'x': 0.0, 'y': 0.0}, 'resolution': 1.0, 'width': 30}

    Attributes:
        width (int): Width in cells (along x). Example: 30.
        height (int): Height in cells (along y). Example: 30.
        resolution (float): Cell size in metres per cell, 0.001 to 100. Example: 1.0.
        origin (list[float] | Origin | Unset): World position of the lower-left corner of cell (0,0): an object or
            map_server's [x, y, yaw]
        data (list[int] | None | Unset): Optional occupancy, row-major from the bottom row (index i + j·width): −1
            unknown, 0..100 occupancy, ≥ 65 is an obstacle. Absent means an all-free map.
    """

    width: int
    height: int
    resolution: float
    origin: list[float] | Origin | Unset = UNSET
    data: list[int] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.origin import Origin  # noqa: PLC0415

        width = self.width

        height = self.height

        resolution = self.resolution

        origin: dict[str, Any] | list[float] | Unset
        if isinstance(self.origin, Unset):
            origin = UNSET
        elif isinstance(self.origin, Origin):
            origin = self.origin.to_dict()
        else:
            origin = self.origin

        data: list[int] | None | Unset
        if isinstance(self.data, Unset):
            data = UNSET
        elif isinstance(self.data, list):
            data = self.data

        else:
            data = self.data

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "width": width,
                "height": height,
                "resolution": resolution,
            }
        )
        if origin is not UNSET:
            field_dict["origin"] = origin
        if data is not UNSET:
            field_dict["data"] = data

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.origin import Origin  # noqa: PLC0415

        d = dict(src_dict)
        width = d.pop("width")

        height = d.pop("height")

        resolution = d.pop("resolution")

        def _parse_origin(data: object) -> list[float] | Origin | Unset:
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                origin_type_0 = Origin.from_dict(data)

                return origin_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            origin_type_1 = cast(list[float], data)

            return origin_type_1

        origin = _parse_origin(d.pop("origin", UNSET))

        def _parse_data(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                data_type_0 = cast(list[int], data)

                return data_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        data = _parse_data(d.pop("data", UNSET))

        map_spec = cls(
            width=width,
            height=height,
            resolution=resolution,
            origin=origin,
            data=data,
        )

        return map_spec

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.map_mode import MapMode

T = TypeVar("T", bound="MapMeta")


@_attrs_define
class MapMeta:
    """A map's metadata, checked.

    Attributes:
        image (str): The image file the YAML names (relative to the YAML's directory unless absolute). Example:
            lobby.pgm.
        resolution (float): Metres per pixel. Example: 0.05.
        origin (list[float]): World pose of the lower-left pixel: x, y in metres and yaw in radians (only 0 is
            supported). Example: [-10.0, -10.0, 0.0].
        negate (bool): Whether white means occupied. Example: False.
        occupied_thresh (float): Occupancy probability above which a pixel is occupied. Example: 0.65.
        free_thresh (float): Occupancy probability below which a pixel is free. Example: 0.25.
        mode (MapMode): How pixels become occupancy (map_server's `mode`).
    """

    image: str
    resolution: float
    origin: list[float]
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: MapMode

    def to_dict(self) -> dict[str, Any]:
        image = self.image

        resolution = self.resolution

        origin = self.origin

        negate = self.negate

        occupied_thresh = self.occupied_thresh

        free_thresh = self.free_thresh

        mode = self.mode.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "image": image,
                "resolution": resolution,
                "origin": origin,
                "negate": negate,
                "occupied_thresh": occupied_thresh,
                "free_thresh": free_thresh,
                "mode": mode,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        image = d.pop("image")

        resolution = d.pop("resolution")

        origin = cast(list[float], d.pop("origin"))

        negate = d.pop("negate")

        occupied_thresh = d.pop("occupied_thresh")

        free_thresh = d.pop("free_thresh")

        mode = MapMode(d.pop("mode"))

        map_meta = cls(
            image=image,
            resolution=resolution,
            origin=origin,
            negate=negate,
            occupied_thresh=occupied_thresh,
            free_thresh=free_thresh,
            mode=mode,
        )

        return map_meta

from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar

from attrs import define as _attrs_define

from .. import types
from ..types import File

T = TypeVar("T", bound="MapUpload")


@_attrs_define
class MapUpload:
    """A map upload: map_server's two files as multipart/form-data parts.

    Attributes:
        yaml (str): The map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
            mode). Its `image` key is replaced by the stored image's name. Example: image: lobby.pgm
            resolution: 0.05
            origin: [-10.0, -10.0, 0.0]
            negate: 0
            occupied_thresh: 0.65
            free_thresh: 0.25
            .
        image (File): The PGM or PNG image. Example: P2
            2 1
            255
            254 0
            .
    """

    yaml: str
    image: File

    def to_dict(self) -> dict[str, Any]:
        yaml = self.yaml

        image = self.image.to_tuple()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "yaml": yaml,
                "image": image,
            }
        )

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        files.append(("yaml", (None, str(self.yaml).encode(), "text/plain")))

        files.append(("image", self.image.to_tuple()))

        return files

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        yaml = d.pop("yaml")

        image = File(payload=BytesIO(d.pop("image")))

        map_upload = cls(
            yaml=yaml,
            image=image,
        )

        return map_upload

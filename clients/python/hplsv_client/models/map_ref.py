from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="MapRef")


@_attrs_define
class MapRef:
    """A map given by name: one stored with `PUT /v1/maps/{name}`.

    Example:
        {'name': 'lobby'}

    Attributes:
        name (str): The stored map's name. Example: lobby.
    """

    name: str

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        map_ref = cls(
            name=name,
        )

        return map_ref

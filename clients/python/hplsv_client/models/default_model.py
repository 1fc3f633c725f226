from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="DefaultModel")


@_attrs_define
class DefaultModel:
    """Which model to make the default.

    Example:
        {'id': 'queue-v8'}

    Attributes:
        id (str): An installed model's id. Example: queue-v8.
    """

    id: str

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "id": id,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        id = d.pop("id")

        default_model = cls(
            id=id,
        )

        return default_model

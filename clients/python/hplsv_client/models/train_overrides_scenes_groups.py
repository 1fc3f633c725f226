from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainOverridesScenesGroups")


@_attrs_define
class TrainOverridesScenesGroups:
    """
    Attributes:
        cells (list[int] | Unset): Default: [16,256].
        resolutions (list[float] | Unset): Default: [0.05,0.1,0.1,0.2,0.25,0.5].
    """

    cells: list[int] | Unset = UNSET
    resolutions: list[float] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        cells: list[int] | Unset = UNSET
        if not isinstance(self.cells, Unset):
            cells = self.cells

        resolutions: list[float] | Unset = UNSET
        if not isinstance(self.resolutions, Unset):
            resolutions = self.resolutions

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if cells is not UNSET:
            field_dict["cells"] = cells
        if resolutions is not UNSET:
            field_dict["resolutions"] = resolutions

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cells = cast(list[int], d.pop("cells", UNSET))

        resolutions = cast(list[float], d.pop("resolutions", UNSET))

        train_overrides_scenes_groups = cls(
            cells=cells,
            resolutions=resolutions,
        )

        return train_overrides_scenes_groups

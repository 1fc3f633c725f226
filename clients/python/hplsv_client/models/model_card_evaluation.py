from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.eval_row import EvalRow


T = TypeVar("T", bound="ModelCardEvaluation")


@_attrs_define
class ModelCardEvaluation:
    """The evaluation recorded when the model was made: the command that gives it and its table, a row per planner and set.
    Empty for models that were not evaluated.

        Attributes:
            command (str | Unset): What was run (seed and cases per set).
            rows (list[EvalRow] | Unset): A row per planner and set.
    """

    command: str | Unset = UNSET
    rows: list[EvalRow] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        command = self.command

        rows: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.rows, Unset):
            rows = []
            for rows_item_data in self.rows:
                rows_item = rows_item_data.to_dict()
                rows.append(rows_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if command is not UNSET:
            field_dict["command"] = command
        if rows is not UNSET:
            field_dict["rows"] = rows

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.eval_row import EvalRow  # noqa: PLC0415

        d = dict(src_dict)
        command = d.pop("command", UNSET)

        _rows = d.pop("rows", UNSET)
        rows: list[EvalRow] | Unset = UNSET
        if _rows is not UNSET:
            rows = []
            for rows_item_data in _rows:
                rows_item = EvalRow.from_dict(rows_item_data)

                rows.append(rows_item)

        model_card_evaluation = cls(
            command=command,
            rows=rows,
        )

        model_card_evaluation.additional_properties = d
        return model_card_evaluation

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

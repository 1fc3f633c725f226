from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.model_card import ModelCard


T = TypeVar("T", bound="ModelInfo")


@_attrs_define
class ModelInfo:
    """A model card, its role and whether the model can run now.

    Attributes:
        available (bool): Whether planner hplsv can use the model now (false while ONNX Runtime is unavailable).
            Example: True.
        default (bool): Whether this is a default model, used when a plan names none (for the scenarios in
            `default_for`); the others are candidates, used only by requests that name them. Example: True.
        default_for (list[str]): The scenarios this model is the default of. Example: ['queue'].
        scenarios (list[str]): The scenarios the model prices (its card's `scenario`, split at `+`). Example: ['queue'].
        sha256 (str): SHA-256 of the ONNX file as loaded, hex. Example:
            e4b2f66673f069f2ac0c774d51d2e838452a4e147034414f8570cb4a7f06394e.
        card (ModelCard): A model card (`models/<id>.json`), stored next to its ONNX file.
    """

    available: bool
    default: bool
    default_for: list[str]
    scenarios: list[str]
    sha256: str
    card: ModelCard
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        available = self.available

        default = self.default

        default_for = self.default_for

        scenarios = self.scenarios

        sha256 = self.sha256

        card = self.card.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "available": available,
                "default": default,
                "default_for": default_for,
                "scenarios": scenarios,
                "sha256": sha256,
                "card": card,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_card import ModelCard  # noqa: PLC0415

        d = dict(src_dict)
        available = d.pop("available")

        default = d.pop("default")

        default_for = cast(list[str], d.pop("default_for"))

        scenarios = cast(list[str], d.pop("scenarios"))

        sha256 = d.pop("sha256")

        card = ModelCard.from_dict(d.pop("card"))

        model_info = cls(
            available=available,
            default=default,
            default_for=default_for,
            scenarios=scenarios,
            sha256=sha256,
            card=card,
        )

        model_info.additional_properties = d
        return model_info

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

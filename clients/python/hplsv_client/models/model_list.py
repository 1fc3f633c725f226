from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.model_info import ModelInfo
    from ..models.model_list_defaults import ModelListDefaults
    from ..models.refusal import Refusal


T = TypeVar("T", bound="ModelList")


@_attrs_define
class ModelList:
    """The installed models.

    Attributes:
        defaults (ModelListDefaults): Each scenario's default model: hplsv prices that scenario with it in every scene.
            Example: {'groups': 'groups-v1', 'queue': 'queue-v8'}.
        models (list[ModelInfo]): Accepted models, by id. Example: [].
        refused (list[Refusal]): Cards found in the models directory but refused, with the reason. Example: [{'error':
            'feature layout people-ego v0 does not match', 'file': 'old.json'}].
        default (None | str | Unset): The first default model's id (what hplsv plans with when no scenario a request
            applies
            has a default of its own), if one is set. Example: queue-v8.
    """

    defaults: ModelListDefaults
    models: list[ModelInfo]
    refused: list[Refusal]
    default: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        defaults = self.defaults.to_dict()

        models = []
        for models_item_data in self.models:
            models_item = models_item_data.to_dict()
            models.append(models_item)

        refused = []
        for refused_item_data in self.refused:
            refused_item = refused_item_data.to_dict()
            refused.append(refused_item)

        default: None | str | Unset
        if isinstance(self.default, Unset):
            default = UNSET
        else:
            default = self.default

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "defaults": defaults,
                "models": models,
                "refused": refused,
            }
        )
        if default is not UNSET:
            field_dict["default"] = default

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_info import ModelInfo  # noqa: PLC0415
        from ..models.model_list_defaults import ModelListDefaults  # noqa: PLC0415
        from ..models.refusal import Refusal  # noqa: PLC0415

        d = dict(src_dict)
        defaults = ModelListDefaults.from_dict(d.pop("defaults"))

        models = []
        _models = d.pop("models")
        for models_item_data in _models:
            models_item = ModelInfo.from_dict(models_item_data)

            models.append(models_item)

        refused = []
        _refused = d.pop("refused")
        for refused_item_data in _refused:
            refused_item = Refusal.from_dict(refused_item_data)

            refused.append(refused_item)

        def _parse_default(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        default = _parse_default(d.pop("default", UNSET))

        model_list = cls(
            defaults=defaults,
            models=models,
            refused=refused,
            default=default,
        )

        model_list.additional_properties = d
        return model_list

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

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Ready")


@_attrs_define
class Ready:
    """Readiness and what is degraded.

    Attributes:
        status (str): `ready` when every planner can run and models can be trained; `degraded` when hplsv
            (the default planner) cannot (no runtime, or no default model) or the models directory
            is gone, while astar, proxemic and oracle still serve. The answer is 503 while degraded
            (unless the server runs with `--ready-when-degraded`). Example: ready.
        onnx_runtime (bool): Whether ONNX Runtime is loaded. Example: True.
        models_dir (bool): Whether the models directory is there (training writes into it). Example: True.
        models_available (int): Models that can run now. Example: 1.
        models_refused (int): Model cards refused at load. Example: 0.
        plans_running (int): Plans computing now (never more than the planning slots). Example: 0.
        plans_running_peak (int): The most plans that have computed at once since the server started. Example: 2.
        plans_cancelled (int): Plans stopped early since the server started because their request's deadline passed
            or their client went away (the search ended, not only the request). Example: 0.
        onnx_runtime_detail (None | str | Unset): Why ONNX Runtime is not loaded, with the command that installs it.
        default_model (None | str | Unset): The default model's id, if one is set and installed. Example: queue-v8.
        scenarios_without_model (list[str] | Unset): Registered scenarios no default model covers: hplsv prices nothing
            for their norm
            (plans name them in `unpriced_layers`) until one is set (`PUT /v1/models/default`). Example: [].
    """

    status: str
    onnx_runtime: bool
    models_dir: bool
    models_available: int
    models_refused: int
    plans_running: int
    plans_running_peak: int
    plans_cancelled: int
    onnx_runtime_detail: None | str | Unset = UNSET
    default_model: None | str | Unset = UNSET
    scenarios_without_model: list[str] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        status = self.status

        onnx_runtime = self.onnx_runtime

        models_dir = self.models_dir

        models_available = self.models_available

        models_refused = self.models_refused

        plans_running = self.plans_running

        plans_running_peak = self.plans_running_peak

        plans_cancelled = self.plans_cancelled

        onnx_runtime_detail: None | str | Unset
        if isinstance(self.onnx_runtime_detail, Unset):
            onnx_runtime_detail = UNSET
        else:
            onnx_runtime_detail = self.onnx_runtime_detail

        default_model: None | str | Unset
        if isinstance(self.default_model, Unset):
            default_model = UNSET
        else:
            default_model = self.default_model

        scenarios_without_model: list[str] | Unset = UNSET
        if not isinstance(self.scenarios_without_model, Unset):
            scenarios_without_model = self.scenarios_without_model

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "status": status,
                "onnx_runtime": onnx_runtime,
                "models_dir": models_dir,
                "models_available": models_available,
                "models_refused": models_refused,
                "plans_running": plans_running,
                "plans_running_peak": plans_running_peak,
                "plans_cancelled": plans_cancelled,
            }
        )
        if onnx_runtime_detail is not UNSET:
            field_dict["onnx_runtime_detail"] = onnx_runtime_detail
        if default_model is not UNSET:
            field_dict["default_model"] = default_model
        if scenarios_without_model is not UNSET:
            field_dict["scenarios_without_model"] = scenarios_without_model

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        status = d.pop("status")

        onnx_runtime = d.pop("onnx_runtime")

        models_dir = d.pop("models_dir")

        models_available = d.pop("models_available")

        models_refused = d.pop("models_refused")

        plans_running = d.pop("plans_running")

        plans_running_peak = d.pop("plans_running_peak")

        plans_cancelled = d.pop("plans_cancelled")

        def _parse_onnx_runtime_detail(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        onnx_runtime_detail = _parse_onnx_runtime_detail(
            d.pop("onnx_runtime_detail", UNSET)
        )

        def _parse_default_model(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        default_model = _parse_default_model(d.pop("default_model", UNSET))

        scenarios_without_model = cast(
            list[str], d.pop("scenarios_without_model", UNSET)
        )

        ready = cls(
            status=status,
            onnx_runtime=onnx_runtime,
            models_dir=models_dir,
            models_available=models_available,
            models_refused=models_refused,
            plans_running=plans_running,
            plans_running_peak=plans_running_peak,
            plans_cancelled=plans_cancelled,
            onnx_runtime_detail=onnx_runtime_detail,
            default_model=default_model,
            scenarios_without_model=scenarios_without_model,
        )

        ready.additional_properties = d
        return ready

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.job_state import JobState
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.curve_point import CurvePoint
    from ..models.progress import Progress


T = TypeVar("T", bound="JobStatus")


@_attrs_define
class JobStatus:
    """A training job as the API shows it.

    Attributes:
        id (str): Job id: random, so that it cannot be guessed. Example: job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54.
        state (JobState): Where a job is. Example: running.
        scenario (str): The scenario trained. Example: queue.
        seed (int): Seed of the run. Example: 1.
        model_id (str): Id of the model the job writes; it is installed as a candidate, never as the default. Example:
            queue-job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54.
        progress (Progress): Live progress of a run. Example: {'elapsed_s': 4.1, 'episodes': 80, 'epsilon': 0.9,
            'eta_s': 78.0, 'loss': 0.05, 'loss_s': 0.01, 'mean_return': 3.2, 'social_penalty': 0.4, 'step': 5000,
            'steps_per_s': 1220.0, 'total_steps': 100000}.
        curve (list[CurvePoint]): Learning curve so far (up to 200 points). Example: [{'episodes': 80, 'mean_return':
            3.2, 'social_penalty': 0.4, 'step': 5000}].
        created_at (float): Unix time the job started, seconds. Example: 1765590000.0.
        error (None | str | Unset): Why the job failed, when it did.
        finished_at (float | None | Unset): Unix time the job ended, seconds.
    """

    id: str
    state: JobState
    scenario: str
    seed: int
    model_id: str
    progress: Progress
    curve: list[CurvePoint]
    created_at: float
    error: None | str | Unset = UNSET
    finished_at: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        state = self.state.value

        scenario = self.scenario

        seed = self.seed

        model_id = self.model_id

        progress = self.progress.to_dict()

        curve = []
        for curve_item_data in self.curve:
            curve_item = curve_item_data.to_dict()
            curve.append(curve_item)

        created_at = self.created_at

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        finished_at: float | None | Unset
        if isinstance(self.finished_at, Unset):
            finished_at = UNSET
        else:
            finished_at = self.finished_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "state": state,
                "scenario": scenario,
                "seed": seed,
                "model_id": model_id,
                "progress": progress,
                "curve": curve,
                "created_at": created_at,
            }
        )
        if error is not UNSET:
            field_dict["error"] = error
        if finished_at is not UNSET:
            field_dict["finished_at"] = finished_at

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.curve_point import CurvePoint  # noqa: PLC0415
        from ..models.progress import Progress  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        state = JobState(d.pop("state"))

        scenario = d.pop("scenario")

        seed = d.pop("seed")

        model_id = d.pop("model_id")

        progress = Progress.from_dict(d.pop("progress"))

        curve = []
        _curve = d.pop("curve")
        for curve_item_data in _curve:
            curve_item = CurvePoint.from_dict(curve_item_data)

            curve.append(curve_item)

        created_at = d.pop("created_at")

        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        def _parse_finished_at(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        finished_at = _parse_finished_at(d.pop("finished_at", UNSET))

        job_status = cls(
            id=id,
            state=state,
            scenario=scenario,
            seed=seed,
            model_id=model_id,
            progress=progress,
            curve=curve,
            created_at=created_at,
            error=error,
            finished_at=finished_at,
        )

        job_status.additional_properties = d
        return job_status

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.train_overrides import TrainOverrides


T = TypeVar("T", bound="TrainRequest")


@_attrs_define
class TrainRequest:
    """A training request.

    Example:
        {'config': {'steps': 20000}, 'scenario': 'queue', 'seed': 3}

    Attributes:
        scenario (str): The social scenario to train (see `GET /v1/scenarios`), or several joined by `+` for one
            model of several norms, e.g. `queue+groups`. Example: queue.
        seed (int | None | Unset): Seed of the run (overrides `config.seed`); the same config and seed give the same
            model. Example: 3.
        config (TrainOverrides | Unset): Overrides of the training config (the fields of models/*.toml; each example is
            its default). features: people-ego, people-ego-v2, people-ego-v3, people-ego-v4, people-cell or people-set over
            HTTP (v4 by default for any scenario but the queue). Unknown fields are a 422. Without id, the model is named
            <scenario>-<16 random hex digits> (not the job id, which only its owner knows).
    """

    scenario: str
    seed: int | None | Unset = UNSET
    config: TrainOverrides | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        scenario = self.scenario

        seed: int | None | Unset
        if isinstance(self.seed, Unset):
            seed = UNSET
        else:
            seed = self.seed

        config: dict[str, Any] | Unset = UNSET
        if not isinstance(self.config, Unset):
            config = self.config.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "scenario": scenario,
            }
        )
        if seed is not UNSET:
            field_dict["seed"] = seed
        if config is not UNSET:
            field_dict["config"] = config

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.train_overrides import TrainOverrides  # noqa: PLC0415

        d = dict(src_dict)
        scenario = d.pop("scenario")

        def _parse_seed(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        seed = _parse_seed(d.pop("seed", UNSET))

        _config = d.pop("config", UNSET)
        config: TrainOverrides | Unset
        if isinstance(_config, Unset):
            config = UNSET
        else:
            config = TrainOverrides.from_dict(_config)

        train_request = cls(
            scenario=scenario,
            seed=seed,
            config=config,
        )

        return train_request

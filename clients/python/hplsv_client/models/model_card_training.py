from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.curve_point import CurvePoint
    from ..models.model_card_training_ensemble import ModelCardTrainingEnsemble
    from ..models.train_config import TrainConfig


T = TypeVar("T", bound="ModelCardTraining")


@_attrs_define
class ModelCardTraining:
    """How the model was trained: the algorithm, the whole config, the seed, the ensemble, steps, wall time and the
    learning curve. Cards from other trainers may record other keys.

        Attributes:
            algorithm (str | Unset): The learning algorithm.
            config (TrainConfig | Unset): Overrides of the training config (the fields of models/*.toml; each example is its
                default). features: people-ego, people-ego-v2, people-ego-v3, people-ego-v4, people-cell or people-set over HTTP
                (v4 by default for any scenario but the queue). Unknown fields are a 422. Without id, the model is named
                <scenario>-<16 random hex digits> (not the job id, which only its owner knows).
            seed (int | Unset): The run's seed.
            ensemble (ModelCardTrainingEnsemble | Unset): The ensemble exported: its members, their seeds, and how they are
                combined.
            steps (int | Unset): Environment steps taken.
            episodes (int | Unset): Episodes run.
            updates (int | Unset): Gradient updates.
            wall_time_s (float | Unset): Wall time, seconds.
            env_steps_per_s (float | Unset): Environment steps per second.
            updates_per_s (float | Unset): Gradient updates per second.
            learning_curve (list[CurvePoint] | Unset): The learning curve, thinned.
    """

    algorithm: str | Unset = UNSET
    config: TrainConfig | Unset = UNSET
    seed: int | Unset = UNSET
    ensemble: ModelCardTrainingEnsemble | Unset = UNSET
    steps: int | Unset = UNSET
    episodes: int | Unset = UNSET
    updates: int | Unset = UNSET
    wall_time_s: float | Unset = UNSET
    env_steps_per_s: float | Unset = UNSET
    updates_per_s: float | Unset = UNSET
    learning_curve: list[CurvePoint] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        algorithm = self.algorithm

        config: dict[str, Any] | Unset = UNSET
        if not isinstance(self.config, Unset):
            config = self.config.to_dict()

        seed = self.seed

        ensemble: dict[str, Any] | Unset = UNSET
        if not isinstance(self.ensemble, Unset):
            ensemble = self.ensemble.to_dict()

        steps = self.steps

        episodes = self.episodes

        updates = self.updates

        wall_time_s = self.wall_time_s

        env_steps_per_s = self.env_steps_per_s

        updates_per_s = self.updates_per_s

        learning_curve: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.learning_curve, Unset):
            learning_curve = []
            for learning_curve_item_data in self.learning_curve:
                learning_curve_item = learning_curve_item_data.to_dict()
                learning_curve.append(learning_curve_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if algorithm is not UNSET:
            field_dict["algorithm"] = algorithm
        if config is not UNSET:
            field_dict["config"] = config
        if seed is not UNSET:
            field_dict["seed"] = seed
        if ensemble is not UNSET:
            field_dict["ensemble"] = ensemble
        if steps is not UNSET:
            field_dict["steps"] = steps
        if episodes is not UNSET:
            field_dict["episodes"] = episodes
        if updates is not UNSET:
            field_dict["updates"] = updates
        if wall_time_s is not UNSET:
            field_dict["wall_time_s"] = wall_time_s
        if env_steps_per_s is not UNSET:
            field_dict["env_steps_per_s"] = env_steps_per_s
        if updates_per_s is not UNSET:
            field_dict["updates_per_s"] = updates_per_s
        if learning_curve is not UNSET:
            field_dict["learning_curve"] = learning_curve

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.curve_point import CurvePoint  # noqa: PLC0415
        from ..models.model_card_training_ensemble import (
            ModelCardTrainingEnsemble,  # noqa: PLC0415
        )
        from ..models.train_config import TrainConfig  # noqa: PLC0415

        d = dict(src_dict)
        algorithm = d.pop("algorithm", UNSET)

        _config = d.pop("config", UNSET)
        config: TrainConfig | Unset
        if isinstance(_config, Unset):
            config = UNSET
        else:
            config = TrainConfig.from_dict(_config)

        seed = d.pop("seed", UNSET)

        _ensemble = d.pop("ensemble", UNSET)
        ensemble: ModelCardTrainingEnsemble | Unset
        if isinstance(_ensemble, Unset):
            ensemble = UNSET
        else:
            ensemble = ModelCardTrainingEnsemble.from_dict(_ensemble)

        steps = d.pop("steps", UNSET)

        episodes = d.pop("episodes", UNSET)

        updates = d.pop("updates", UNSET)

        wall_time_s = d.pop("wall_time_s", UNSET)

        env_steps_per_s = d.pop("env_steps_per_s", UNSET)

        updates_per_s = d.pop("updates_per_s", UNSET)

        _learning_curve = d.pop("learning_curve", UNSET)
        learning_curve: list[CurvePoint] | Unset = UNSET
        if _learning_curve is not UNSET:
            learning_curve = []
            for learning_curve_item_data in _learning_curve:
                learning_curve_item = CurvePoint.from_dict(learning_curve_item_data)

                learning_curve.append(learning_curve_item)

        model_card_training = cls(
            algorithm=algorithm,
            config=config,
            seed=seed,
            ensemble=ensemble,
            steps=steps,
            episodes=episodes,
            updates=updates,
            wall_time_s=wall_time_s,
            env_steps_per_s=env_steps_per_s,
            updates_per_s=updates_per_s,
            learning_curve=learning_curve,
        )

        model_card_training.additional_properties = d
        return model_card_training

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.train_request_config_card import TrainRequestConfigCard
    from ..models.train_request_config_dqn import TrainRequestConfigDqn
    from ..models.train_request_config_rewards import TrainRequestConfigRewards
    from ..models.train_request_config_scenes import TrainRequestConfigScenes


T = TypeVar("T", bound="TrainRequestConfig")


@_attrs_define
class TrainRequestConfig:
    """Overrides of the training config (the fields of models/*.toml; each example is its default). features: people-ego,
    people-ego-v2 or people-ego-v3 over HTTP (v3 by default for any scenario but the queue). Unknown fields are a 422.
    Without id, the model is named <scenario>-<job id>.

        Attributes:
            card (TrainRequestConfigCard | Unset):
            description (str | Unset):
            dqn (TrainRequestConfigDqn | Unset):
            ensemble (int | Unset):
            features (str | Unset):
            id (str | Unset):
            max_episode_steps (int | Unset):
            rewards (TrainRequestConfigRewards | Unset):
            scenarios (list[str] | Unset):
            scenes (TrainRequestConfigScenes | Unset):
            seed (int | Unset):
            steps (int | Unset):
    """

    card: TrainRequestConfigCard | Unset = UNSET
    description: str | Unset = UNSET
    dqn: TrainRequestConfigDqn | Unset = UNSET
    ensemble: int | Unset = UNSET
    features: str | Unset = UNSET
    id: str | Unset = UNSET
    max_episode_steps: int | Unset = UNSET
    rewards: TrainRequestConfigRewards | Unset = UNSET
    scenarios: list[str] | Unset = UNSET
    scenes: TrainRequestConfigScenes | Unset = UNSET
    seed: int | Unset = UNSET
    steps: int | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        card: dict[str, Any] | Unset = UNSET
        if not isinstance(self.card, Unset):
            card = self.card.to_dict()

        description = self.description

        dqn: dict[str, Any] | Unset = UNSET
        if not isinstance(self.dqn, Unset):
            dqn = self.dqn.to_dict()

        ensemble = self.ensemble

        features = self.features

        id = self.id

        max_episode_steps = self.max_episode_steps

        rewards: dict[str, Any] | Unset = UNSET
        if not isinstance(self.rewards, Unset):
            rewards = self.rewards.to_dict()

        scenarios: list[str] | Unset = UNSET
        if not isinstance(self.scenarios, Unset):
            scenarios = self.scenarios

        scenes: dict[str, Any] | Unset = UNSET
        if not isinstance(self.scenes, Unset):
            scenes = self.scenes.to_dict()

        seed = self.seed

        steps = self.steps

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if card is not UNSET:
            field_dict["card"] = card
        if description is not UNSET:
            field_dict["description"] = description
        if dqn is not UNSET:
            field_dict["dqn"] = dqn
        if ensemble is not UNSET:
            field_dict["ensemble"] = ensemble
        if features is not UNSET:
            field_dict["features"] = features
        if id is not UNSET:
            field_dict["id"] = id
        if max_episode_steps is not UNSET:
            field_dict["max_episode_steps"] = max_episode_steps
        if rewards is not UNSET:
            field_dict["rewards"] = rewards
        if scenarios is not UNSET:
            field_dict["scenarios"] = scenarios
        if scenes is not UNSET:
            field_dict["scenes"] = scenes
        if seed is not UNSET:
            field_dict["seed"] = seed
        if steps is not UNSET:
            field_dict["steps"] = steps

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.train_request_config_card import (
            TrainRequestConfigCard,  # noqa: PLC0415
        )
        from ..models.train_request_config_dqn import (
            TrainRequestConfigDqn,  # noqa: PLC0415
        )
        from ..models.train_request_config_rewards import (
            TrainRequestConfigRewards,  # noqa: PLC0415
        )
        from ..models.train_request_config_scenes import (
            TrainRequestConfigScenes,  # noqa: PLC0415
        )

        d = dict(src_dict)
        _card = d.pop("card", UNSET)
        card: TrainRequestConfigCard | Unset
        if isinstance(_card, Unset):
            card = UNSET
        else:
            card = TrainRequestConfigCard.from_dict(_card)

        description = d.pop("description", UNSET)

        _dqn = d.pop("dqn", UNSET)
        dqn: TrainRequestConfigDqn | Unset
        if isinstance(_dqn, Unset):
            dqn = UNSET
        else:
            dqn = TrainRequestConfigDqn.from_dict(_dqn)

        ensemble = d.pop("ensemble", UNSET)

        features = d.pop("features", UNSET)

        id = d.pop("id", UNSET)

        max_episode_steps = d.pop("max_episode_steps", UNSET)

        _rewards = d.pop("rewards", UNSET)
        rewards: TrainRequestConfigRewards | Unset
        if isinstance(_rewards, Unset):
            rewards = UNSET
        else:
            rewards = TrainRequestConfigRewards.from_dict(_rewards)

        scenarios = cast(list[str], d.pop("scenarios", UNSET))

        _scenes = d.pop("scenes", UNSET)
        scenes: TrainRequestConfigScenes | Unset
        if isinstance(_scenes, Unset):
            scenes = UNSET
        else:
            scenes = TrainRequestConfigScenes.from_dict(_scenes)

        seed = d.pop("seed", UNSET)

        steps = d.pop("steps", UNSET)

        train_request_config = cls(
            card=card,
            description=description,
            dqn=dqn,
            ensemble=ensemble,
            features=features,
            id=id,
            max_episode_steps=max_episode_steps,
            rewards=rewards,
            scenarios=scenarios,
            scenes=scenes,
            seed=seed,
            steps=steps,
        )

        return train_request_config

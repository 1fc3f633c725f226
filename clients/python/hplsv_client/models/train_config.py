from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.train_config_card import TrainConfigCard
    from ..models.train_config_dqn import TrainConfigDqn
    from ..models.train_config_rewards import TrainConfigRewards
    from ..models.train_config_scenes import TrainConfigScenes


T = TypeVar("T", bound="TrainConfig")


@_attrs_define
class TrainConfig:
    """Overrides of the training config (the fields of models/*.toml; each example is its default). features: people-ego,
    people-ego-v2, people-ego-v3, people-ego-v4, people-cell or people-set over HTTP (v4 by default for any scenario but
    the queue). Unknown fields are a 422. Without id, the model is named <scenario>-<16 random hex digits> (not the job
    id, which only its owner knows).

        Attributes:
            card (TrainConfigCard | Unset): Defaults written into the model card: w, k_thresh, horizon_m.
            description (str | Unset): The model card's description. Default: "Q_s of a DQN that sees the goal and the
                people, trained on the queue scenario".
            dqn (TrainConfigDqn | Unset): The DQN: hidden widths (and a set encoder's), learning rate, discount, batch,
                buffer, exploration, target updates, Polyak averaging.
            ensemble (int | Unset): Networks trained, member k with seed seed + k; the exported Q_s is their elementwise
                minimum. Default: 1.
            features (str | Unset): The feature layout the networks read: people-ego, people-ego-v2, people-ego-v3, people-
                ego-v4, people-cell (one row per cell, every heading's Q-values out) or people-set (a block per person, read by
                a set encoder of dqn.encoder's widths); queue-ego, which reads the zone, is an ablation for the CLI only.
                Default: "people-ego".
            id (str | Unset): Id of the model to write. Default: "queue-model".
            max_episode_steps (int | Unset): Step limit of one episode (a truncation, which bootstraps). Default: 150.
            rewards (TrainConfigRewards | Unset): The reward: k_g for reaching the goal, k_r per step, k_s per step into a
                zone.
            scenarios (list[str] | Unset): The scenarios trained on: each episode draws one of them for its scene, and the
                reward's virtual obstacle is the union of their zones. Default: ["queue"].
            scenes (TrainConfigScenes | Unset): The training scene generator: resolutions, sizes, queue lengths, spacing,
                walls, bystanders, starts.
            seed (int | Unset): Seed of the run; the same config and seed give the same model bytes. Default: 1.
            steps (int | Unset): Environment steps of each member. Default: 1200000.
    """

    card: TrainConfigCard | Unset = UNSET
    description: str | Unset = UNSET
    dqn: TrainConfigDqn | Unset = UNSET
    ensemble: int | Unset = UNSET
    features: str | Unset = UNSET
    id: str | Unset = UNSET
    max_episode_steps: int | Unset = UNSET
    rewards: TrainConfigRewards | Unset = UNSET
    scenarios: list[str] | Unset = UNSET
    scenes: TrainConfigScenes | Unset = UNSET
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
        from ..models.train_config_card import TrainConfigCard  # noqa: PLC0415
        from ..models.train_config_dqn import TrainConfigDqn  # noqa: PLC0415
        from ..models.train_config_rewards import TrainConfigRewards  # noqa: PLC0415
        from ..models.train_config_scenes import TrainConfigScenes  # noqa: PLC0415

        d = dict(src_dict)
        _card = d.pop("card", UNSET)
        card: TrainConfigCard | Unset
        if isinstance(_card, Unset):
            card = UNSET
        else:
            card = TrainConfigCard.from_dict(_card)

        description = d.pop("description", UNSET)

        _dqn = d.pop("dqn", UNSET)
        dqn: TrainConfigDqn | Unset
        if isinstance(_dqn, Unset):
            dqn = UNSET
        else:
            dqn = TrainConfigDqn.from_dict(_dqn)

        ensemble = d.pop("ensemble", UNSET)

        features = d.pop("features", UNSET)

        id = d.pop("id", UNSET)

        max_episode_steps = d.pop("max_episode_steps", UNSET)

        _rewards = d.pop("rewards", UNSET)
        rewards: TrainConfigRewards | Unset
        if isinstance(_rewards, Unset):
            rewards = UNSET
        else:
            rewards = TrainConfigRewards.from_dict(_rewards)

        scenarios = cast(list[str], d.pop("scenarios", UNSET))

        _scenes = d.pop("scenes", UNSET)
        scenes: TrainConfigScenes | Unset
        if isinstance(_scenes, Unset):
            scenes = UNSET
        else:
            scenes = TrainConfigScenes.from_dict(_scenes)

        seed = d.pop("seed", UNSET)

        steps = d.pop("steps", UNSET)

        train_config = cls(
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

        return train_config

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Progress")


@_attrs_define
class Progress:
    """Live progress of a run.

    Example:
        {'elapsed_s': 4.1, 'episodes': 80, 'epsilon': 0.9, 'eta_s': 78.0, 'loss': 0.05, 'loss_s': 0.01, 'mean_return':
            3.2, 'social_penalty': 0.4, 'step': 5000, 'steps_per_s': 1220.0, 'total_steps': 100000}

    Attributes:
        step (int): Environment steps done. Example: 5000.
        total_steps (int): Environment steps in the run. Example: 100000.
        episodes (int): Episodes finished. Example: 80.
        epsilon (float): Current exploration rate. Example: 0.9.
        mean_return (float): Mean return (r_n + r_s) of the last 50 episodes. Example: 3.2.
        social_penalty (float): Mean social penalty per episode (number of zone steps) of the last 50 episodes. Example:
            0.4.
        loss (float): Mean Huber loss of Q_T over the last updates. Example: 0.05.
        loss_s (float): Mean Huber loss of Q_s over the last updates. Example: 0.01.
        elapsed_s (float): Seconds since the start. Example: 4.1.
        eta_s (float): Estimated seconds to the end. Example: 78.0.
        steps_per_s (float): Environment steps per second so far. Example: 1220.0.
    """

    step: int
    total_steps: int
    episodes: int
    epsilon: float
    mean_return: float
    social_penalty: float
    loss: float
    loss_s: float
    elapsed_s: float
    eta_s: float
    steps_per_s: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        step = self.step

        total_steps = self.total_steps

        episodes = self.episodes

        epsilon = self.epsilon

        mean_return = self.mean_return

        social_penalty = self.social_penalty

        loss = self.loss

        loss_s = self.loss_s

        elapsed_s = self.elapsed_s

        eta_s = self.eta_s

        steps_per_s = self.steps_per_s

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "step": step,
                "total_steps": total_steps,
                "episodes": episodes,
                "epsilon": epsilon,
                "mean_return": mean_return,
                "social_penalty": social_penalty,
                "loss": loss,
                "loss_s": loss_s,
                "elapsed_s": elapsed_s,
                "eta_s": eta_s,
                "steps_per_s": steps_per_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        step = d.pop("step")

        total_steps = d.pop("total_steps")

        episodes = d.pop("episodes")

        epsilon = d.pop("epsilon")

        mean_return = d.pop("mean_return")

        social_penalty = d.pop("social_penalty")

        loss = d.pop("loss")

        loss_s = d.pop("loss_s")

        elapsed_s = d.pop("elapsed_s")

        eta_s = d.pop("eta_s")

        steps_per_s = d.pop("steps_per_s")

        progress = cls(
            step=step,
            total_steps=total_steps,
            episodes=episodes,
            epsilon=epsilon,
            mean_return=mean_return,
            social_penalty=social_penalty,
            loss=loss,
            loss_s=loss_s,
            elapsed_s=elapsed_s,
            eta_s=eta_s,
            steps_per_s=steps_per_s,
        )

        progress.additional_properties = d
        return progress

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

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainConfigDqn")


@_attrs_define
class TrainConfigDqn:
    """The DQN: hidden widths (and a set encoder's), learning rate, discount, batch, buffer, exploration, target updates,
    Polyak averaging.

        Attributes:
            all_actions (bool | Unset): Default: true.
            batch (int | Unset): Default: 64.
            buffer (int | Unset): Default: 300000.
            clip_norm (float | Unset): Default: 10.0.
            discount_per_metre (bool | Unset): Default: false.
            encoder (list[int] | Unset): Default: [32,32].
            eps_decay_steps (int | Unset): Default: 300000.
            eps_end (float | Unset): Default: 0.10000000149011612.
            eps_start (float | Unset): Default: 1.0.
            gamma (float | Unset): Default: 0.20000000298023224.
            hidden (list[int] | Unset): Default: [128,128].
            huber (float | Unset): Default: 1.0.
            learn_q_n (bool | Unset): Default: false.
            lr (float | Unset): Default: 0.0010000000474974513.
            polyak (float | Unset): Default: 0.0020000000949949026.
            target_every (int | Unset): Default: 500.
            train_every (int | Unset): Default: 2.
            warmup (int | Unset): Default: 1000.
    """

    all_actions: bool | Unset = UNSET
    batch: int | Unset = UNSET
    buffer: int | Unset = UNSET
    clip_norm: float | Unset = UNSET
    discount_per_metre: bool | Unset = UNSET
    encoder: list[int] | Unset = UNSET
    eps_decay_steps: int | Unset = UNSET
    eps_end: float | Unset = UNSET
    eps_start: float | Unset = UNSET
    gamma: float | Unset = UNSET
    hidden: list[int] | Unset = UNSET
    huber: float | Unset = UNSET
    learn_q_n: bool | Unset = UNSET
    lr: float | Unset = UNSET
    polyak: float | Unset = UNSET
    target_every: int | Unset = UNSET
    train_every: int | Unset = UNSET
    warmup: int | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        all_actions = self.all_actions

        batch = self.batch

        buffer = self.buffer

        clip_norm = self.clip_norm

        discount_per_metre = self.discount_per_metre

        encoder: list[int] | Unset = UNSET
        if not isinstance(self.encoder, Unset):
            encoder = self.encoder

        eps_decay_steps = self.eps_decay_steps

        eps_end = self.eps_end

        eps_start = self.eps_start

        gamma = self.gamma

        hidden: list[int] | Unset = UNSET
        if not isinstance(self.hidden, Unset):
            hidden = self.hidden

        huber = self.huber

        learn_q_n = self.learn_q_n

        lr = self.lr

        polyak = self.polyak

        target_every = self.target_every

        train_every = self.train_every

        warmup = self.warmup

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if all_actions is not UNSET:
            field_dict["all_actions"] = all_actions
        if batch is not UNSET:
            field_dict["batch"] = batch
        if buffer is not UNSET:
            field_dict["buffer"] = buffer
        if clip_norm is not UNSET:
            field_dict["clip_norm"] = clip_norm
        if discount_per_metre is not UNSET:
            field_dict["discount_per_metre"] = discount_per_metre
        if encoder is not UNSET:
            field_dict["encoder"] = encoder
        if eps_decay_steps is not UNSET:
            field_dict["eps_decay_steps"] = eps_decay_steps
        if eps_end is not UNSET:
            field_dict["eps_end"] = eps_end
        if eps_start is not UNSET:
            field_dict["eps_start"] = eps_start
        if gamma is not UNSET:
            field_dict["gamma"] = gamma
        if hidden is not UNSET:
            field_dict["hidden"] = hidden
        if huber is not UNSET:
            field_dict["huber"] = huber
        if learn_q_n is not UNSET:
            field_dict["learn_q_n"] = learn_q_n
        if lr is not UNSET:
            field_dict["lr"] = lr
        if polyak is not UNSET:
            field_dict["polyak"] = polyak
        if target_every is not UNSET:
            field_dict["target_every"] = target_every
        if train_every is not UNSET:
            field_dict["train_every"] = train_every
        if warmup is not UNSET:
            field_dict["warmup"] = warmup

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        all_actions = d.pop("all_actions", UNSET)

        batch = d.pop("batch", UNSET)

        buffer = d.pop("buffer", UNSET)

        clip_norm = d.pop("clip_norm", UNSET)

        discount_per_metre = d.pop("discount_per_metre", UNSET)

        encoder = cast(list[int], d.pop("encoder", UNSET))

        eps_decay_steps = d.pop("eps_decay_steps", UNSET)

        eps_end = d.pop("eps_end", UNSET)

        eps_start = d.pop("eps_start", UNSET)

        gamma = d.pop("gamma", UNSET)

        hidden = cast(list[int], d.pop("hidden", UNSET))

        huber = d.pop("huber", UNSET)

        learn_q_n = d.pop("learn_q_n", UNSET)

        lr = d.pop("lr", UNSET)

        polyak = d.pop("polyak", UNSET)

        target_every = d.pop("target_every", UNSET)

        train_every = d.pop("train_every", UNSET)

        warmup = d.pop("warmup", UNSET)

        train_config_dqn = cls(
            all_actions=all_actions,
            batch=batch,
            buffer=buffer,
            clip_norm=clip_norm,
            discount_per_metre=discount_per_metre,
            encoder=encoder,
            eps_decay_steps=eps_decay_steps,
            eps_end=eps_end,
            eps_start=eps_start,
            gamma=gamma,
            hidden=hidden,
            huber=huber,
            learn_q_n=learn_q_n,
            lr=lr,
            polyak=polyak,
            target_every=target_every,
            train_every=train_every,
            warmup=warmup,
        )

        return train_config_dqn

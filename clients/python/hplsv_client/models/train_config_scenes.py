from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.train_config_scenes_clutter import TrainConfigScenesClutter
    from ..models.train_config_scenes_crowd import TrainConfigScenesCrowd
    from ..models.train_config_scenes_groups import TrainConfigScenesGroups
    from ..models.train_config_scenes_moving import TrainConfigScenesMoving
    from ..models.train_config_scenes_walkers import TrainConfigScenesWalkers


T = TypeVar("T", bound="TrainConfigScenes")


@_attrs_define
class TrainConfigScenes:
    """The training scene generator: resolutions, sizes, queue lengths, spacing, walls, bystanders, starts.

    Attributes:
        bend_deg (float | Unset): Default: 20.0.
        bystander_m (list[float] | Unset): Default: [1.0,3.5].
        bystanders (list[int] | Unset): Default: [0,4].
        cells (list[int] | Unset): Default: [16,128].
        clutter (TrainConfigScenesClutter | Unset):
        corridor_prob (float | Unset): Default: 0.1.
        crowd (TrainConfigScenesCrowd | Unset):
        demo_fixed_start_episodes (int | Unset): Default: 20.
        demo_fraction (float | Unset): Default: 0.1.
        facing_goal_prob (float | Unset): Default: 0.4.
        facing_random_prob (float | Unset): Default: 0.25.
        groups (TrainConfigScenesGroups | Unset):
        lateral_jitter_m (float | Unset): Default: 0.15.
        moving (TrainConfigScenesMoving | Unset):
        near_m (float | Unset): Default: 2.0.
        near_start_prob (float | Unset): Default: 0.8.
        no_queue_prob (float | Unset): Default: 0.1.
        origin_m (float | Unset): Default: 30.0.
        other_norms (float | Unset): Default: 0.0.
        queue_len (list[int] | Unset): Default: [1,12].
        resolutions (list[float] | Unset): Default: [0.05,0.1,0.15,0.2,0.25,0.3,0.4,0.5,0.5,0.75,0.75,0.75,1.0,1.0,1.0].
        spacing_m (list[float] | Unset): Default: [0.5,2.2].
        walkers (TrainConfigScenesWalkers | Unset):
        wall_prob (float | Unset): Default: 0.15.
        window_m (list[float] | Unset): Default: [6.0,12.0].
    """

    bend_deg: float | Unset = UNSET
    bystander_m: list[float] | Unset = UNSET
    bystanders: list[int] | Unset = UNSET
    cells: list[int] | Unset = UNSET
    clutter: TrainConfigScenesClutter | Unset = UNSET
    corridor_prob: float | Unset = UNSET
    crowd: TrainConfigScenesCrowd | Unset = UNSET
    demo_fixed_start_episodes: int | Unset = UNSET
    demo_fraction: float | Unset = UNSET
    facing_goal_prob: float | Unset = UNSET
    facing_random_prob: float | Unset = UNSET
    groups: TrainConfigScenesGroups | Unset = UNSET
    lateral_jitter_m: float | Unset = UNSET
    moving: TrainConfigScenesMoving | Unset = UNSET
    near_m: float | Unset = UNSET
    near_start_prob: float | Unset = UNSET
    no_queue_prob: float | Unset = UNSET
    origin_m: float | Unset = UNSET
    other_norms: float | Unset = UNSET
    queue_len: list[int] | Unset = UNSET
    resolutions: list[float] | Unset = UNSET
    spacing_m: list[float] | Unset = UNSET
    walkers: TrainConfigScenesWalkers | Unset = UNSET
    wall_prob: float | Unset = UNSET
    window_m: list[float] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        bend_deg = self.bend_deg

        bystander_m: list[float] | Unset = UNSET
        if not isinstance(self.bystander_m, Unset):
            bystander_m = self.bystander_m

        bystanders: list[int] | Unset = UNSET
        if not isinstance(self.bystanders, Unset):
            bystanders = self.bystanders

        cells: list[int] | Unset = UNSET
        if not isinstance(self.cells, Unset):
            cells = self.cells

        clutter: dict[str, Any] | Unset = UNSET
        if not isinstance(self.clutter, Unset):
            clutter = self.clutter.to_dict()

        corridor_prob = self.corridor_prob

        crowd: dict[str, Any] | Unset = UNSET
        if not isinstance(self.crowd, Unset):
            crowd = self.crowd.to_dict()

        demo_fixed_start_episodes = self.demo_fixed_start_episodes

        demo_fraction = self.demo_fraction

        facing_goal_prob = self.facing_goal_prob

        facing_random_prob = self.facing_random_prob

        groups: dict[str, Any] | Unset = UNSET
        if not isinstance(self.groups, Unset):
            groups = self.groups.to_dict()

        lateral_jitter_m = self.lateral_jitter_m

        moving: dict[str, Any] | Unset = UNSET
        if not isinstance(self.moving, Unset):
            moving = self.moving.to_dict()

        near_m = self.near_m

        near_start_prob = self.near_start_prob

        no_queue_prob = self.no_queue_prob

        origin_m = self.origin_m

        other_norms = self.other_norms

        queue_len: list[int] | Unset = UNSET
        if not isinstance(self.queue_len, Unset):
            queue_len = self.queue_len

        resolutions: list[float] | Unset = UNSET
        if not isinstance(self.resolutions, Unset):
            resolutions = self.resolutions

        spacing_m: list[float] | Unset = UNSET
        if not isinstance(self.spacing_m, Unset):
            spacing_m = self.spacing_m

        walkers: dict[str, Any] | Unset = UNSET
        if not isinstance(self.walkers, Unset):
            walkers = self.walkers.to_dict()

        wall_prob = self.wall_prob

        window_m: list[float] | Unset = UNSET
        if not isinstance(self.window_m, Unset):
            window_m = self.window_m

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if bend_deg is not UNSET:
            field_dict["bend_deg"] = bend_deg
        if bystander_m is not UNSET:
            field_dict["bystander_m"] = bystander_m
        if bystanders is not UNSET:
            field_dict["bystanders"] = bystanders
        if cells is not UNSET:
            field_dict["cells"] = cells
        if clutter is not UNSET:
            field_dict["clutter"] = clutter
        if corridor_prob is not UNSET:
            field_dict["corridor_prob"] = corridor_prob
        if crowd is not UNSET:
            field_dict["crowd"] = crowd
        if demo_fixed_start_episodes is not UNSET:
            field_dict["demo_fixed_start_episodes"] = demo_fixed_start_episodes
        if demo_fraction is not UNSET:
            field_dict["demo_fraction"] = demo_fraction
        if facing_goal_prob is not UNSET:
            field_dict["facing_goal_prob"] = facing_goal_prob
        if facing_random_prob is not UNSET:
            field_dict["facing_random_prob"] = facing_random_prob
        if groups is not UNSET:
            field_dict["groups"] = groups
        if lateral_jitter_m is not UNSET:
            field_dict["lateral_jitter_m"] = lateral_jitter_m
        if moving is not UNSET:
            field_dict["moving"] = moving
        if near_m is not UNSET:
            field_dict["near_m"] = near_m
        if near_start_prob is not UNSET:
            field_dict["near_start_prob"] = near_start_prob
        if no_queue_prob is not UNSET:
            field_dict["no_queue_prob"] = no_queue_prob
        if origin_m is not UNSET:
            field_dict["origin_m"] = origin_m
        if other_norms is not UNSET:
            field_dict["other_norms"] = other_norms
        if queue_len is not UNSET:
            field_dict["queue_len"] = queue_len
        if resolutions is not UNSET:
            field_dict["resolutions"] = resolutions
        if spacing_m is not UNSET:
            field_dict["spacing_m"] = spacing_m
        if walkers is not UNSET:
            field_dict["walkers"] = walkers
        if wall_prob is not UNSET:
            field_dict["wall_prob"] = wall_prob
        if window_m is not UNSET:
            field_dict["window_m"] = window_m

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.train_config_scenes_clutter import (
            TrainConfigScenesClutter,  # noqa: PLC0415
        )
        from ..models.train_config_scenes_crowd import (
            TrainConfigScenesCrowd,  # noqa: PLC0415
        )
        from ..models.train_config_scenes_groups import (
            TrainConfigScenesGroups,  # noqa: PLC0415
        )
        from ..models.train_config_scenes_moving import (
            TrainConfigScenesMoving,  # noqa: PLC0415
        )
        from ..models.train_config_scenes_walkers import (
            TrainConfigScenesWalkers,  # noqa: PLC0415
        )

        d = dict(src_dict)
        bend_deg = d.pop("bend_deg", UNSET)

        bystander_m = cast(list[float], d.pop("bystander_m", UNSET))

        bystanders = cast(list[int], d.pop("bystanders", UNSET))

        cells = cast(list[int], d.pop("cells", UNSET))

        _clutter = d.pop("clutter", UNSET)
        clutter: TrainConfigScenesClutter | Unset
        if isinstance(_clutter, Unset):
            clutter = UNSET
        else:
            clutter = TrainConfigScenesClutter.from_dict(_clutter)

        corridor_prob = d.pop("corridor_prob", UNSET)

        _crowd = d.pop("crowd", UNSET)
        crowd: TrainConfigScenesCrowd | Unset
        if isinstance(_crowd, Unset):
            crowd = UNSET
        else:
            crowd = TrainConfigScenesCrowd.from_dict(_crowd)

        demo_fixed_start_episodes = d.pop("demo_fixed_start_episodes", UNSET)

        demo_fraction = d.pop("demo_fraction", UNSET)

        facing_goal_prob = d.pop("facing_goal_prob", UNSET)

        facing_random_prob = d.pop("facing_random_prob", UNSET)

        _groups = d.pop("groups", UNSET)
        groups: TrainConfigScenesGroups | Unset
        if isinstance(_groups, Unset):
            groups = UNSET
        else:
            groups = TrainConfigScenesGroups.from_dict(_groups)

        lateral_jitter_m = d.pop("lateral_jitter_m", UNSET)

        _moving = d.pop("moving", UNSET)
        moving: TrainConfigScenesMoving | Unset
        if isinstance(_moving, Unset):
            moving = UNSET
        else:
            moving = TrainConfigScenesMoving.from_dict(_moving)

        near_m = d.pop("near_m", UNSET)

        near_start_prob = d.pop("near_start_prob", UNSET)

        no_queue_prob = d.pop("no_queue_prob", UNSET)

        origin_m = d.pop("origin_m", UNSET)

        other_norms = d.pop("other_norms", UNSET)

        queue_len = cast(list[int], d.pop("queue_len", UNSET))

        resolutions = cast(list[float], d.pop("resolutions", UNSET))

        spacing_m = cast(list[float], d.pop("spacing_m", UNSET))

        _walkers = d.pop("walkers", UNSET)
        walkers: TrainConfigScenesWalkers | Unset
        if isinstance(_walkers, Unset):
            walkers = UNSET
        else:
            walkers = TrainConfigScenesWalkers.from_dict(_walkers)

        wall_prob = d.pop("wall_prob", UNSET)

        window_m = cast(list[float], d.pop("window_m", UNSET))

        train_config_scenes = cls(
            bend_deg=bend_deg,
            bystander_m=bystander_m,
            bystanders=bystanders,
            cells=cells,
            clutter=clutter,
            corridor_prob=corridor_prob,
            crowd=crowd,
            demo_fixed_start_episodes=demo_fixed_start_episodes,
            demo_fraction=demo_fraction,
            facing_goal_prob=facing_goal_prob,
            facing_random_prob=facing_random_prob,
            groups=groups,
            lateral_jitter_m=lateral_jitter_m,
            moving=moving,
            near_m=near_m,
            near_start_prob=near_start_prob,
            no_queue_prob=no_queue_prob,
            origin_m=origin_m,
            other_norms=other_norms,
            queue_len=queue_len,
            resolutions=resolutions,
            spacing_m=spacing_m,
            walkers=walkers,
            wall_prob=wall_prob,
            window_m=window_m,
        )

        return train_config_scenes

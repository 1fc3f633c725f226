from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.heuristic_kind import HeuristicKind
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.time_used import TimeUsed


T = TypeVar("T", bound="ParamsUsed")


@_attrs_define
class ParamsUsed:
    """The parameters the plan actually used, after defaults.

    Example:
        {'allow_reverse': True, 'cost_scaling_factor': 3.0, 'cost_travel_multiplier': 2.0, 'goal_tolerance': 0.25,
            'heuristic': 'obstacle_aware', 'inflation_radius': 0.55, 'k_thresh': 0.5, 'max_expansions': 8000000,
            'person_radius': 0.25, 'reverse_penalty': 3.0, 'robot_radius': 0.22, 'timeout_ms': 5000, 'turn_cost': 0.01, 'w':
            10.0, 'yaw_tolerance': 0.0}

    Attributes:
        w (float): Social weight. Example: 10.0.
        turn_cost (float): Turn cost, metres. Example: 0.01.
        person_radius (float): Person radius, metres. Example: 0.25.
        robot_radius (float): Robot radius, metres. Example: 0.22.
        inflation_radius (float): Inflation radius, metres. Example: 0.55.
        cost_scaling_factor (float): Inflation decay, 1/m. Example: 3.0.
        cost_travel_multiplier (float): Weight of the inflation cost in a move's cost. Example: 2.0.
        reverse_penalty (float): Multiplier on reverse moves. Example: 3.0.
        allow_reverse (bool): Whether reverse moves were allowed. Example: True.
        goal_tolerance (float): Goal x/y tolerance, metres. Example: 0.25.
        yaw_tolerance (float): Goal yaw tolerance, radians. Example: 0.0.
        heuristic (HeuristicKind): Which navigation heuristic the search uses. Example: obstacle_aware.
        max_expansions (int): Expansion cap. Example: 8000000.
        timeout_ms (int): Search time cap, ms. Example: 5000.
        k_thresh (float | None | Unset): Social heuristic threshold, or null when off. Example: 0.5.
        c_floor (float | None | Unset): The learned cost's noise floor (hplsv only; null for the other planners).
            Example: 0.03.
        social_resolution (float | None | Unset): The resolution the learned layers were computed at, metres (hplsv's
            lattice plans only;
            absent for the other planners and space-time plans). Example: 0.2.
        suboptimality (float | Unset): ε of the bounded-suboptimal search. Example: 0.01.
        reuse_within_m (float | None | Unset): How far people may have moved for a cached learned table to be reused,
            metres; absent
            when off. Example: 0.05.
        switch_margin (float | Unset): The share by which a new path must be cheaper than the previous one's rest.
            Example: 0.3.
        robot_speed (float | Unset): Robot speed, m/s. Example: 0.8.
        turn_rate (float | Unset): In-place turn rate, rad/s. Example: 1.5.
        time_aware (bool | Unset): Whether the plan was made in space-time (people walking and `time_aware`). Example:
            False.
        time (None | TimeUsed | Unset):
    """

    w: float
    turn_cost: float
    person_radius: float
    robot_radius: float
    inflation_radius: float
    cost_scaling_factor: float
    cost_travel_multiplier: float
    reverse_penalty: float
    allow_reverse: bool
    goal_tolerance: float
    yaw_tolerance: float
    heuristic: HeuristicKind
    max_expansions: int
    timeout_ms: int
    k_thresh: float | None | Unset = UNSET
    c_floor: float | None | Unset = UNSET
    social_resolution: float | None | Unset = UNSET
    suboptimality: float | Unset = UNSET
    reuse_within_m: float | None | Unset = UNSET
    switch_margin: float | Unset = UNSET
    robot_speed: float | Unset = UNSET
    turn_rate: float | Unset = UNSET
    time_aware: bool | Unset = UNSET
    time: None | TimeUsed | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.time_used import TimeUsed  # noqa: PLC0415

        w = self.w

        turn_cost = self.turn_cost

        person_radius = self.person_radius

        robot_radius = self.robot_radius

        inflation_radius = self.inflation_radius

        cost_scaling_factor = self.cost_scaling_factor

        cost_travel_multiplier = self.cost_travel_multiplier

        reverse_penalty = self.reverse_penalty

        allow_reverse = self.allow_reverse

        goal_tolerance = self.goal_tolerance

        yaw_tolerance = self.yaw_tolerance

        heuristic = self.heuristic.value

        max_expansions = self.max_expansions

        timeout_ms = self.timeout_ms

        k_thresh: float | None | Unset
        if isinstance(self.k_thresh, Unset):
            k_thresh = UNSET
        else:
            k_thresh = self.k_thresh

        c_floor: float | None | Unset
        if isinstance(self.c_floor, Unset):
            c_floor = UNSET
        else:
            c_floor = self.c_floor

        social_resolution: float | None | Unset
        if isinstance(self.social_resolution, Unset):
            social_resolution = UNSET
        else:
            social_resolution = self.social_resolution

        suboptimality = self.suboptimality

        reuse_within_m: float | None | Unset
        if isinstance(self.reuse_within_m, Unset):
            reuse_within_m = UNSET
        else:
            reuse_within_m = self.reuse_within_m

        switch_margin = self.switch_margin

        robot_speed = self.robot_speed

        turn_rate = self.turn_rate

        time_aware = self.time_aware

        time: dict[str, Any] | None | Unset
        if isinstance(self.time, Unset):
            time = UNSET
        elif isinstance(self.time, TimeUsed):
            time = self.time.to_dict()
        else:
            time = self.time

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "w": w,
                "turn_cost": turn_cost,
                "person_radius": person_radius,
                "robot_radius": robot_radius,
                "inflation_radius": inflation_radius,
                "cost_scaling_factor": cost_scaling_factor,
                "cost_travel_multiplier": cost_travel_multiplier,
                "reverse_penalty": reverse_penalty,
                "allow_reverse": allow_reverse,
                "goal_tolerance": goal_tolerance,
                "yaw_tolerance": yaw_tolerance,
                "heuristic": heuristic,
                "max_expansions": max_expansions,
                "timeout_ms": timeout_ms,
            }
        )
        if k_thresh is not UNSET:
            field_dict["k_thresh"] = k_thresh
        if c_floor is not UNSET:
            field_dict["c_floor"] = c_floor
        if social_resolution is not UNSET:
            field_dict["social_resolution"] = social_resolution
        if suboptimality is not UNSET:
            field_dict["suboptimality"] = suboptimality
        if reuse_within_m is not UNSET:
            field_dict["reuse_within_m"] = reuse_within_m
        if switch_margin is not UNSET:
            field_dict["switch_margin"] = switch_margin
        if robot_speed is not UNSET:
            field_dict["robot_speed"] = robot_speed
        if turn_rate is not UNSET:
            field_dict["turn_rate"] = turn_rate
        if time_aware is not UNSET:
            field_dict["time_aware"] = time_aware
        if time is not UNSET:
            field_dict["time"] = time

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.time_used import TimeUsed  # noqa: PLC0415

        d = dict(src_dict)
        w = d.pop("w")

        turn_cost = d.pop("turn_cost")

        person_radius = d.pop("person_radius")

        robot_radius = d.pop("robot_radius")

        inflation_radius = d.pop("inflation_radius")

        cost_scaling_factor = d.pop("cost_scaling_factor")

        cost_travel_multiplier = d.pop("cost_travel_multiplier")

        reverse_penalty = d.pop("reverse_penalty")

        allow_reverse = d.pop("allow_reverse")

        goal_tolerance = d.pop("goal_tolerance")

        yaw_tolerance = d.pop("yaw_tolerance")

        heuristic = HeuristicKind(d.pop("heuristic"))

        max_expansions = d.pop("max_expansions")

        timeout_ms = d.pop("timeout_ms")

        def _parse_k_thresh(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        k_thresh = _parse_k_thresh(d.pop("k_thresh", UNSET))

        def _parse_c_floor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        c_floor = _parse_c_floor(d.pop("c_floor", UNSET))

        def _parse_social_resolution(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        social_resolution = _parse_social_resolution(d.pop("social_resolution", UNSET))

        suboptimality = d.pop("suboptimality", UNSET)

        def _parse_reuse_within_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reuse_within_m = _parse_reuse_within_m(d.pop("reuse_within_m", UNSET))

        switch_margin = d.pop("switch_margin", UNSET)

        robot_speed = d.pop("robot_speed", UNSET)

        turn_rate = d.pop("turn_rate", UNSET)

        time_aware = d.pop("time_aware", UNSET)

        def _parse_time(data: object) -> None | TimeUsed | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                time_type_1 = TimeUsed.from_dict(data)

                return time_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | TimeUsed | Unset, data)

        time = _parse_time(d.pop("time", UNSET))

        params_used = cls(
            w=w,
            turn_cost=turn_cost,
            person_radius=person_radius,
            robot_radius=robot_radius,
            inflation_radius=inflation_radius,
            cost_scaling_factor=cost_scaling_factor,
            cost_travel_multiplier=cost_travel_multiplier,
            reverse_penalty=reverse_penalty,
            allow_reverse=allow_reverse,
            goal_tolerance=goal_tolerance,
            yaw_tolerance=yaw_tolerance,
            heuristic=heuristic,
            max_expansions=max_expansions,
            timeout_ms=timeout_ms,
            k_thresh=k_thresh,
            c_floor=c_floor,
            social_resolution=social_resolution,
            suboptimality=suboptimality,
            reuse_within_m=reuse_within_m,
            switch_margin=switch_margin,
            robot_speed=robot_speed,
            turn_rate=turn_rate,
            time_aware=time_aware,
            time=time,
        )

        params_used.additional_properties = d
        return params_used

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

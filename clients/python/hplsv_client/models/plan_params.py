from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.heuristic_kind import HeuristicKind
from ..models.plan_params_layers_type_0_item import PlanParamsLayersType0Item
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.groups_params import GroupsParams
    from ..models.queue_params import QueueParams
    from ..models.walkers_params import WalkersParams


T = TypeVar("T", bound="PlanParams")


@_attrs_define
class PlanParams:
    """Optional knobs of one plan; every one has a documented default. Each scenario's own knobs
    are the object `params.<scenario>` (e.g. `params.queue.margin`); any other field is a 422.

        Example:
            {'k_thresh': 0.5, 'queue': {'margin': 0.5}, 'w': 10.0}

        Attributes:
            w (float | None | Unset): Weight of the social objective. Default: the model card's for hplsv, 100 for oracle, 5
                for proxemic. Example: 10.0.
            k_thresh (float | None | Unset): Social heuristic threshold: h_s = c_s when c_s > k_thresh, in place of the
                heuristic's
                per-cell floor of the social cost. Default: off (the floor guides the search), but for
                hplsv's space-time plans, where the model card's is used. Example: 0.5.
            k_s (float | None | Unset): Penalty per zone step the model was trained with (hplsv only). Default: the model
                card's. Example: 1.0.
            c_floor (float | None | Unset): The learned cost's noise floor (hplsv only): c_s is max(0, c − c_floor)/(1 −
                c_floor) of
                the model's c, so the faint cost a network leaves round people neither lengthens paths
                nor widens the search. Default: the lowest of the model cards'. Example: 0.03.
            social_resolution (float | None | Unset): The resolution hplsv's learned layer is computed at, metres, whatever
                the map's: the
                networks are evaluated once per cell of this social grid within the people's reach, and
                each map cell reads the social cell it lies in, so a finer map costs no more rows. 0, or
                a map as coarse: the map's own cells. Default 0.2. Example: 0.2.
            turn_cost (float | None | Unset): Cost of one 45° in-place turn, metres of travel. Default 0.01. Example: 0.01.
            person_radius (float | None | Unset): A person is an obstacle disk of this radius, metres, inflated like any
                obstacle.
                Default 0.25. Example: 0.25.
            robot_radius (float | None | Unset): The robot's radius, metres (a circular footprint): a cell whose centre is
                within it of
                an obstacle cell's centre (or of a person's disk) is lethal, so no path puts the robot
                over an occupied cell. 0 plans for a point. Default 0.22 (a TurtleBot3-sized robot). Example: 0.22.
            inflation_radius (float | None | Unset): Nav2's inflation radius, metres: beyond `robot_radius` a cell's cost
                decays out to this
                distance from the nearest obstacle; farther cells cost nothing. Default 0.55. Example: 0.55.
            cost_scaling_factor (float | None | Unset): Nav2's `cost_scaling_factor`, 1/m: a cell d metres from an obstacle
                costs
                252·exp(−factor·(d − robot_radius)) in Nav2 values. Default 3. Example: 3.0.
            cost_travel_multiplier (float | None | Unset): How much the inflation cost weighs (Smac 2D's
                `cost_travel_multiplier`): a move into a
                cell of Nav2 cost c costs its length × (1 + multiplier·c/252) metres-equivalent, so a
                move beside a wall at the robot's radius costs up to 3× its length. 0 ignores the
                inflation (the lethal cells still block). Default 2. Example: 2.0.
            reverse_penalty (float | None | Unset): Multiplier on a reverse move's cost (as Smac's `reverse_penalty`).
                Default 3: reversing
                is taken only where it saves three times its length. Example: 3.0.
            allow_reverse (bool | None | Unset): Whether the robot may drive backwards at all. Default true. Example: True.
            goal_tolerance (float | None | Unset): Goal tolerance in x/y, metres (Nav2's GetPlan `tolerance`): when the goal
                cell is
                blocked for the robot or cannot be reached, the reachable free cell nearest the goal
                within this distance is the goal instead. 0: the goal cell or nothing. Default 0.25. Example: 0.25.
            yaw_tolerance (float | None | Unset): Goal yaw tolerance, radians, with a goal `yaw`: lattice headings (45°
                apart) within it
                of the goal's heading also count as arrived. Default 0 (the goal's heading exactly). Example: 0.8.
            heuristic (HeuristicKind | None | Unset):
            suboptimality (float | None | Unset): ε of the bounded-suboptimal search: the path's `cost` is at most (1 + ε) ×
                the optimal
                cost (for astar, proxemic and the oracle; hplsv's learned heuristic makes no such
                promise, at ε = 0 either), found after far fewer expansions on large maps. The
                response's `lower_bound` says how near the optimum this plan came. 0: the optimal
                search. Default 0.01. Example: 0.01.
            max_expansions (int | None | Unset): Expansion cap; a search that reaches it ends with reason `limit`. Default
                8,000,000. Example: 1000000.
            timeout_ms (int | None | Unset): Search time cap in ms; a search that reaches it ends with reason `limit`.
                Default 5000. Example: 2000.
            proxemic_amplitude (float | None | Unset): Proxemic peak cost, normalised (1 = lethal). Default 77/254. Example:
                0.303.
            proxemic_covariance (float | None | Unset): Proxemic Gaussian variance, m². Default 0.25. Example: 0.25.
            proxemic_cutoff (float | None | Unset): Proxemic cutoff, normalised. Default 10/254. Example: 0.039.
            proxemic_factor (float | None | Unset): Proxemic velocity factor (ROS ProxemicLayer `factor`): in front of a
                moving person the
                Gaussian's variance along their velocity is covariance·(1 + |v|·factor). Default 5. Example: 5.0.
            reuse_within_m (float | None | Unset): Lets hplsv reuse a learned cost's table built for people who have since
                moved a little:
                a table cached for the same map, goal, model and number of people, each of them within
                this many metres of where they are now (their yaw within the same number in radians,
                their velocity within it in m/s), is read instead of a new one being evaluated. The plan
                is then priced for the people where they stood when that table was built;
                `cost_map_reused_within_m` in the response says how far they have moved since. For a
                robot whose perception jitters by centimetres. Default: off (every table is exact). Example: 0.05.
            switch_margin (float | None | Unset): With `previous_path`: how much cheaper (a share of its cost) a new path
                must be than what
                is left of the previous one for the plan to switch to it, in [0, 1]; 0 takes the cheaper.
                Default 0.3. Example: 0.3.
            robot_speed (float | None | Unset): The robot's speed along a move, m/s: each pose's time in the response
                follows from it,
                and with people walking, where they will be when the robot arrives. Default 0.8. Example: 0.8.
            turn_rate (float | None | Unset): The robot's in-place turn rate, rad/s. Default 1.5 (a 45° turn in 0.52 s).
                Example: 1.5.
            time_aware (bool | None | Unset): Whether a scene with people walking (faster than 0.2 m/s) is planned in space-
                time:
                people are predicted forward at their velocity, each state is priced for the people
                where they will be when the robot arrives, walkers block the cells they will be in
                rather than where they stand now, and the robot may wait. Default true. A scene with
                nobody walking is planned exactly as without it. Example: True.
            allow_wait (bool | None | Unset): Whether a space-time plan may wait a `time_step_s` where it stands. Default
                true. Example: True.
            prediction_horizon_s (float | None | Unset): How far ahead people are predicted in a space-time plan, seconds;
                after it the scene
                stays as predicted for then. Default 6. Example: 6.0.
            time_step_s (float | None | Unset): The time step of a space-time plan, seconds: people are predicted every
                step, and a
                wait lasts one. Default 0.5. Example: 0.5.
            layers (list[PlanParamsLayersType0Item] | None | Unset): The scenarios whose layers apply, in any order.
                Default: every registered one (see
                `GET /v1/scenarios`).
            queue (QueueParams | Unset): The queue's knobs, `params.queue` in a plan request; `None` means the documented
                default. Example: {'margin': 0.5}.
            groups (GroupsParams | Unset): The groups' knobs, `params.groups` in a plan request; `None` means the documented
                default. Example: {'pair_distance': 1.8}.
            walkers (WalkersParams | Unset): The walkers' knobs, `params.walkers` in a plan request; `None` means the
                documented default. Example: {'horizon_s': 2.0}.
    """

    w: float | None | Unset = UNSET
    k_thresh: float | None | Unset = UNSET
    k_s: float | None | Unset = UNSET
    c_floor: float | None | Unset = UNSET
    social_resolution: float | None | Unset = UNSET
    turn_cost: float | None | Unset = UNSET
    person_radius: float | None | Unset = UNSET
    robot_radius: float | None | Unset = UNSET
    inflation_radius: float | None | Unset = UNSET
    cost_scaling_factor: float | None | Unset = UNSET
    cost_travel_multiplier: float | None | Unset = UNSET
    reverse_penalty: float | None | Unset = UNSET
    allow_reverse: bool | None | Unset = UNSET
    goal_tolerance: float | None | Unset = UNSET
    yaw_tolerance: float | None | Unset = UNSET
    heuristic: HeuristicKind | None | Unset = UNSET
    suboptimality: float | None | Unset = UNSET
    max_expansions: int | None | Unset = UNSET
    timeout_ms: int | None | Unset = UNSET
    proxemic_amplitude: float | None | Unset = UNSET
    proxemic_covariance: float | None | Unset = UNSET
    proxemic_cutoff: float | None | Unset = UNSET
    proxemic_factor: float | None | Unset = UNSET
    reuse_within_m: float | None | Unset = UNSET
    switch_margin: float | None | Unset = UNSET
    robot_speed: float | None | Unset = UNSET
    turn_rate: float | None | Unset = UNSET
    time_aware: bool | None | Unset = UNSET
    allow_wait: bool | None | Unset = UNSET
    prediction_horizon_s: float | None | Unset = UNSET
    time_step_s: float | None | Unset = UNSET
    layers: list[PlanParamsLayersType0Item] | None | Unset = UNSET
    queue: QueueParams | Unset = UNSET
    groups: GroupsParams | Unset = UNSET
    walkers: WalkersParams | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        w: float | None | Unset
        if isinstance(self.w, Unset):
            w = UNSET
        else:
            w = self.w

        k_thresh: float | None | Unset
        if isinstance(self.k_thresh, Unset):
            k_thresh = UNSET
        else:
            k_thresh = self.k_thresh

        k_s: float | None | Unset
        if isinstance(self.k_s, Unset):
            k_s = UNSET
        else:
            k_s = self.k_s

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

        turn_cost: float | None | Unset
        if isinstance(self.turn_cost, Unset):
            turn_cost = UNSET
        else:
            turn_cost = self.turn_cost

        person_radius: float | None | Unset
        if isinstance(self.person_radius, Unset):
            person_radius = UNSET
        else:
            person_radius = self.person_radius

        robot_radius: float | None | Unset
        if isinstance(self.robot_radius, Unset):
            robot_radius = UNSET
        else:
            robot_radius = self.robot_radius

        inflation_radius: float | None | Unset
        if isinstance(self.inflation_radius, Unset):
            inflation_radius = UNSET
        else:
            inflation_radius = self.inflation_radius

        cost_scaling_factor: float | None | Unset
        if isinstance(self.cost_scaling_factor, Unset):
            cost_scaling_factor = UNSET
        else:
            cost_scaling_factor = self.cost_scaling_factor

        cost_travel_multiplier: float | None | Unset
        if isinstance(self.cost_travel_multiplier, Unset):
            cost_travel_multiplier = UNSET
        else:
            cost_travel_multiplier = self.cost_travel_multiplier

        reverse_penalty: float | None | Unset
        if isinstance(self.reverse_penalty, Unset):
            reverse_penalty = UNSET
        else:
            reverse_penalty = self.reverse_penalty

        allow_reverse: bool | None | Unset
        if isinstance(self.allow_reverse, Unset):
            allow_reverse = UNSET
        else:
            allow_reverse = self.allow_reverse

        goal_tolerance: float | None | Unset
        if isinstance(self.goal_tolerance, Unset):
            goal_tolerance = UNSET
        else:
            goal_tolerance = self.goal_tolerance

        yaw_tolerance: float | None | Unset
        if isinstance(self.yaw_tolerance, Unset):
            yaw_tolerance = UNSET
        else:
            yaw_tolerance = self.yaw_tolerance

        heuristic: None | str | Unset
        if isinstance(self.heuristic, Unset):
            heuristic = UNSET
        elif isinstance(self.heuristic, HeuristicKind):
            heuristic = self.heuristic.value
        else:
            heuristic = self.heuristic

        suboptimality: float | None | Unset
        if isinstance(self.suboptimality, Unset):
            suboptimality = UNSET
        else:
            suboptimality = self.suboptimality

        max_expansions: int | None | Unset
        if isinstance(self.max_expansions, Unset):
            max_expansions = UNSET
        else:
            max_expansions = self.max_expansions

        timeout_ms: int | None | Unset
        if isinstance(self.timeout_ms, Unset):
            timeout_ms = UNSET
        else:
            timeout_ms = self.timeout_ms

        proxemic_amplitude: float | None | Unset
        if isinstance(self.proxemic_amplitude, Unset):
            proxemic_amplitude = UNSET
        else:
            proxemic_amplitude = self.proxemic_amplitude

        proxemic_covariance: float | None | Unset
        if isinstance(self.proxemic_covariance, Unset):
            proxemic_covariance = UNSET
        else:
            proxemic_covariance = self.proxemic_covariance

        proxemic_cutoff: float | None | Unset
        if isinstance(self.proxemic_cutoff, Unset):
            proxemic_cutoff = UNSET
        else:
            proxemic_cutoff = self.proxemic_cutoff

        proxemic_factor: float | None | Unset
        if isinstance(self.proxemic_factor, Unset):
            proxemic_factor = UNSET
        else:
            proxemic_factor = self.proxemic_factor

        reuse_within_m: float | None | Unset
        if isinstance(self.reuse_within_m, Unset):
            reuse_within_m = UNSET
        else:
            reuse_within_m = self.reuse_within_m

        switch_margin: float | None | Unset
        if isinstance(self.switch_margin, Unset):
            switch_margin = UNSET
        else:
            switch_margin = self.switch_margin

        robot_speed: float | None | Unset
        if isinstance(self.robot_speed, Unset):
            robot_speed = UNSET
        else:
            robot_speed = self.robot_speed

        turn_rate: float | None | Unset
        if isinstance(self.turn_rate, Unset):
            turn_rate = UNSET
        else:
            turn_rate = self.turn_rate

        time_aware: bool | None | Unset
        if isinstance(self.time_aware, Unset):
            time_aware = UNSET
        else:
            time_aware = self.time_aware

        allow_wait: bool | None | Unset
        if isinstance(self.allow_wait, Unset):
            allow_wait = UNSET
        else:
            allow_wait = self.allow_wait

        prediction_horizon_s: float | None | Unset
        if isinstance(self.prediction_horizon_s, Unset):
            prediction_horizon_s = UNSET
        else:
            prediction_horizon_s = self.prediction_horizon_s

        time_step_s: float | None | Unset
        if isinstance(self.time_step_s, Unset):
            time_step_s = UNSET
        else:
            time_step_s = self.time_step_s

        layers: list[str] | None | Unset
        if isinstance(self.layers, Unset):
            layers = UNSET
        elif isinstance(self.layers, list):
            layers = []
            for layers_type_0_item_data in self.layers:
                layers_type_0_item = layers_type_0_item_data.value
                layers.append(layers_type_0_item)

        else:
            layers = self.layers

        queue: dict[str, Any] | Unset = UNSET
        if not isinstance(self.queue, Unset):
            queue = self.queue.to_dict()

        groups: dict[str, Any] | Unset = UNSET
        if not isinstance(self.groups, Unset):
            groups = self.groups.to_dict()

        walkers: dict[str, Any] | Unset = UNSET
        if not isinstance(self.walkers, Unset):
            walkers = self.walkers.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if w is not UNSET:
            field_dict["w"] = w
        if k_thresh is not UNSET:
            field_dict["k_thresh"] = k_thresh
        if k_s is not UNSET:
            field_dict["k_s"] = k_s
        if c_floor is not UNSET:
            field_dict["c_floor"] = c_floor
        if social_resolution is not UNSET:
            field_dict["social_resolution"] = social_resolution
        if turn_cost is not UNSET:
            field_dict["turn_cost"] = turn_cost
        if person_radius is not UNSET:
            field_dict["person_radius"] = person_radius
        if robot_radius is not UNSET:
            field_dict["robot_radius"] = robot_radius
        if inflation_radius is not UNSET:
            field_dict["inflation_radius"] = inflation_radius
        if cost_scaling_factor is not UNSET:
            field_dict["cost_scaling_factor"] = cost_scaling_factor
        if cost_travel_multiplier is not UNSET:
            field_dict["cost_travel_multiplier"] = cost_travel_multiplier
        if reverse_penalty is not UNSET:
            field_dict["reverse_penalty"] = reverse_penalty
        if allow_reverse is not UNSET:
            field_dict["allow_reverse"] = allow_reverse
        if goal_tolerance is not UNSET:
            field_dict["goal_tolerance"] = goal_tolerance
        if yaw_tolerance is not UNSET:
            field_dict["yaw_tolerance"] = yaw_tolerance
        if heuristic is not UNSET:
            field_dict["heuristic"] = heuristic
        if suboptimality is not UNSET:
            field_dict["suboptimality"] = suboptimality
        if max_expansions is not UNSET:
            field_dict["max_expansions"] = max_expansions
        if timeout_ms is not UNSET:
            field_dict["timeout_ms"] = timeout_ms
        if proxemic_amplitude is not UNSET:
            field_dict["proxemic_amplitude"] = proxemic_amplitude
        if proxemic_covariance is not UNSET:
            field_dict["proxemic_covariance"] = proxemic_covariance
        if proxemic_cutoff is not UNSET:
            field_dict["proxemic_cutoff"] = proxemic_cutoff
        if proxemic_factor is not UNSET:
            field_dict["proxemic_factor"] = proxemic_factor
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
        if allow_wait is not UNSET:
            field_dict["allow_wait"] = allow_wait
        if prediction_horizon_s is not UNSET:
            field_dict["prediction_horizon_s"] = prediction_horizon_s
        if time_step_s is not UNSET:
            field_dict["time_step_s"] = time_step_s
        if layers is not UNSET:
            field_dict["layers"] = layers
        if queue is not UNSET:
            field_dict["queue"] = queue
        if groups is not UNSET:
            field_dict["groups"] = groups
        if walkers is not UNSET:
            field_dict["walkers"] = walkers

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.groups_params import GroupsParams  # noqa: PLC0415
        from ..models.queue_params import QueueParams  # noqa: PLC0415
        from ..models.walkers_params import WalkersParams  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_w(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        w = _parse_w(d.pop("w", UNSET))

        def _parse_k_thresh(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        k_thresh = _parse_k_thresh(d.pop("k_thresh", UNSET))

        def _parse_k_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        k_s = _parse_k_s(d.pop("k_s", UNSET))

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

        def _parse_turn_cost(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        turn_cost = _parse_turn_cost(d.pop("turn_cost", UNSET))

        def _parse_person_radius(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        person_radius = _parse_person_radius(d.pop("person_radius", UNSET))

        def _parse_robot_radius(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        robot_radius = _parse_robot_radius(d.pop("robot_radius", UNSET))

        def _parse_inflation_radius(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        inflation_radius = _parse_inflation_radius(d.pop("inflation_radius", UNSET))

        def _parse_cost_scaling_factor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cost_scaling_factor = _parse_cost_scaling_factor(
            d.pop("cost_scaling_factor", UNSET)
        )

        def _parse_cost_travel_multiplier(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cost_travel_multiplier = _parse_cost_travel_multiplier(
            d.pop("cost_travel_multiplier", UNSET)
        )

        def _parse_reverse_penalty(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reverse_penalty = _parse_reverse_penalty(d.pop("reverse_penalty", UNSET))

        def _parse_allow_reverse(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        allow_reverse = _parse_allow_reverse(d.pop("allow_reverse", UNSET))

        def _parse_goal_tolerance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        goal_tolerance = _parse_goal_tolerance(d.pop("goal_tolerance", UNSET))

        def _parse_yaw_tolerance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        yaw_tolerance = _parse_yaw_tolerance(d.pop("yaw_tolerance", UNSET))

        def _parse_heuristic(data: object) -> HeuristicKind | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                heuristic_type_1 = HeuristicKind(data)

                return heuristic_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(HeuristicKind | None | Unset, data)

        heuristic = _parse_heuristic(d.pop("heuristic", UNSET))

        def _parse_suboptimality(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        suboptimality = _parse_suboptimality(d.pop("suboptimality", UNSET))

        def _parse_max_expansions(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_expansions = _parse_max_expansions(d.pop("max_expansions", UNSET))

        def _parse_timeout_ms(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        timeout_ms = _parse_timeout_ms(d.pop("timeout_ms", UNSET))

        def _parse_proxemic_amplitude(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        proxemic_amplitude = _parse_proxemic_amplitude(
            d.pop("proxemic_amplitude", UNSET)
        )

        def _parse_proxemic_covariance(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        proxemic_covariance = _parse_proxemic_covariance(
            d.pop("proxemic_covariance", UNSET)
        )

        def _parse_proxemic_cutoff(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        proxemic_cutoff = _parse_proxemic_cutoff(d.pop("proxemic_cutoff", UNSET))

        def _parse_proxemic_factor(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        proxemic_factor = _parse_proxemic_factor(d.pop("proxemic_factor", UNSET))

        def _parse_reuse_within_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        reuse_within_m = _parse_reuse_within_m(d.pop("reuse_within_m", UNSET))

        def _parse_switch_margin(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        switch_margin = _parse_switch_margin(d.pop("switch_margin", UNSET))

        def _parse_robot_speed(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        robot_speed = _parse_robot_speed(d.pop("robot_speed", UNSET))

        def _parse_turn_rate(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        turn_rate = _parse_turn_rate(d.pop("turn_rate", UNSET))

        def _parse_time_aware(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        time_aware = _parse_time_aware(d.pop("time_aware", UNSET))

        def _parse_allow_wait(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        allow_wait = _parse_allow_wait(d.pop("allow_wait", UNSET))

        def _parse_prediction_horizon_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        prediction_horizon_s = _parse_prediction_horizon_s(
            d.pop("prediction_horizon_s", UNSET)
        )

        def _parse_time_step_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        time_step_s = _parse_time_step_s(d.pop("time_step_s", UNSET))

        def _parse_layers(
            data: object,
        ) -> list[PlanParamsLayersType0Item] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                layers_type_0 = []
                _layers_type_0 = data
                for layers_type_0_item_data in _layers_type_0:
                    layers_type_0_item = PlanParamsLayersType0Item(
                        layers_type_0_item_data
                    )

                    layers_type_0.append(layers_type_0_item)

                return layers_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[PlanParamsLayersType0Item] | None | Unset, data)

        layers = _parse_layers(d.pop("layers", UNSET))

        _queue = d.pop("queue", UNSET)
        queue: QueueParams | Unset
        if isinstance(_queue, Unset):
            queue = UNSET
        else:
            queue = QueueParams.from_dict(_queue)

        _groups = d.pop("groups", UNSET)
        groups: GroupsParams | Unset
        if isinstance(_groups, Unset):
            groups = UNSET
        else:
            groups = GroupsParams.from_dict(_groups)

        _walkers = d.pop("walkers", UNSET)
        walkers: WalkersParams | Unset
        if isinstance(_walkers, Unset):
            walkers = UNSET
        else:
            walkers = WalkersParams.from_dict(_walkers)

        plan_params = cls(
            w=w,
            k_thresh=k_thresh,
            k_s=k_s,
            c_floor=c_floor,
            social_resolution=social_resolution,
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
            suboptimality=suboptimality,
            max_expansions=max_expansions,
            timeout_ms=timeout_ms,
            proxemic_amplitude=proxemic_amplitude,
            proxemic_covariance=proxemic_covariance,
            proxemic_cutoff=proxemic_cutoff,
            proxemic_factor=proxemic_factor,
            reuse_within_m=reuse_within_m,
            switch_margin=switch_margin,
            robot_speed=robot_speed,
            turn_rate=turn_rate,
            time_aware=time_aware,
            allow_wait=allow_wait,
            prediction_horizon_s=prediction_horizon_s,
            time_step_s=time_step_s,
            layers=layers,
            queue=queue,
            groups=groups,
            walkers=walkers,
        )

        return plan_params

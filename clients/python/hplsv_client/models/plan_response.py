from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.planner_kind import PlannerKind
from ..models.reason import Reason
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.cost_map_out import CostMapOut
    from ..models.layer_out import LayerOut
    from ..models.nav_msgs_out import NavMsgsOut
    from ..models.params_used import ParamsUsed
    from ..models.pose import Pose
    from ..models.prediction_out import PredictionOut


T = TypeVar("T", bound="PlanResponse")


@_attrs_define
class PlanResponse:
    """A plan.

    Attributes:
        found (bool): Whether a path to the goal was found. Example: True.
        reason (Reason): Why a search ended. Example: reached.
        planner (PlannerKind): Which social cost the planner adds. Example: hplsv.
        path (list[Pose]): One pose per lattice state from start to goal: the cell centre and the heading.
            Consecutive poses differ by exactly one action, or are equal: a wait (space-time plans
            only). Example: [{'x': 15.5, 'y': 13.5, 'yaw': 1.57}, {'x': 15.5, 'y': 14.5, 'yaw': 1.57}].
        length_m (float): Path length in metres: the sum of the lengths of the path's segments, pose to pose
            (turns in place and waits add none). Example: 12.07.
        social_cost (float): g_s at the goal: the summed social cost c_s along the path (unweighted). Example: 0.0.
        violations (int): Path states whose cell centre lies in the zone of any layer (the goal cell excepted). Example:
            0.
        expanded (int): States expanded by the search. Example: 2310.
        heuristic_cells (int): Cells the obstacle-aware heuristic's backward search closed for this plan, to learn
            that the start can reach the goal and to guide the search (0 when its field for this
            map and goal already held them, or with the straight-line heuristic). Example: 800.
        timing_ms (float): Total planning time, ms. Example: 1.9.
        cost_map_ms (float): Time spent on the social cost, ms: preparing (or fetching) its table — a learned layer
            is computed whole before the search — and, for a space-time plan, filling the tiles the
            search read (evaluated where the search goes, during it). Example: 0.2.
        search_ms (float): Time spent in the search, less the time filling the social cost's tiles, ms. Example: 1.5.
        cost_map_cached (bool): Whether every social cost the plan read was already in the cache (nothing was
            evaluated). Example: True.
        rows_evaluated (int): Rows of the learned social cost evaluated for this plan (features written and inferred):
            what a cold plan paid for. A model of a state layout takes one row per (cell, heading),
            one of the `people-cell` layout one per cell. 0 for the planners that learn nothing and
            when everything came from the cache. Example: 512.
        layers (list[LayerOut]): Each applied scenario's reading of the scene, in layer order. Example: [{'members': [0,
            1], 'params': {'entry_half_width': 0.5, 'link_distance': 2.5, 'margin': 1.0}, 'scenario': 'queue', 'violations':
            0, 'zone_cells': [464, 465]}].
        params (ParamsUsed): The parameters the plan actually used, after defaults. Example: {'allow_reverse': True,
            'cost_scaling_factor': 3.0, 'cost_travel_multiplier': 2.0, 'goal_tolerance': 0.25, 'heuristic':
            'obstacle_aware', 'inflation_radius': 0.55, 'k_thresh': 0.5, 'max_expansions': 8000000, 'person_radius': 0.25,
            'reverse_penalty': 3.0, 'robot_radius': 0.22, 'timeout_ms': 5000, 'turn_cost': 0.01, 'w': 10.0, 'yaw_tolerance':
            0.0}.
        kept_previous (bool | Unset): With `previous_path`: whether `path` is what was left of it (kept: no new path was
            cheaper by `params.switch_margin`), not a new one. Example: False.
        cost (float | Unset): The objective the path costs, g_n + w·g_s at the goal (0 when none was found): what the
            search minimised, and what `previous_cost` is weighed against. Example: 14.2.
        lower_bound (float | Unset): A lower bound on the optimal cost of a path to this goal, from what the search left
            open (0 when none was found): the optimum lies between it and `cost`, so
            `cost / lower_bound` is how far from the optimum this plan may be, at most
            1 + `params.suboptimality` for astar, proxemic and the oracle (1 at ε = 0). Example: 12.31.
        previous_cost (float | None | Unset): With `previous_path`: what is left of it priced as this plan prices paths
            (its `cost`),
            or absent when it could not be kept (it leaves the start, runs into something now in
            the way, or ends elsewhere). Example: 12.4.
        model (None | str | Unset): The model used (hplsv only): the first of `models`. Example: queue-v8.
        models (list[str] | Unset): Every model used (hplsv only): each applied scenario's default, or the one named.
            Example: ['queue-v8'].
        times (list[float] | Unset): When the robot is at each pose of `path`, seconds from the start, at
            `params.robot_speed`
            and `params.turn_rate` (and a wait's time step). Example: [0.0, 1.25].
        waits (int | Unset): How many waits the path makes (space-time plans only; otherwise 0). Example: 0.
        predictions (list[PredictionOut] | Unset): A space-time plan's predictions of the people, one per time step from
            0 to the horizon. Example: [{'people': [{'x': 3.0, 'y': 2.0}], 't': 0.0}, {'people': [{'x': 3.4, 'y': 2.0}],
            't': 0.5}].
        travel_cost (float | Unset): The navigation part of `cost`, g_n: each move's length times its inflation factor
            (`cost_travel_multiplier`; × `reverse_penalty` backwards), plus the turns' cost (and a
            space-time plan's waits'), in metres of travel; 0 when no path was found. `cost` is this
            plus w·`social_cost`. Example: 13.9.
        goal_moved_m (float | None | Unset): When the goal cell was blocked for the robot or out of reach and
            `goal_tolerance` chose
            another: how far that cell's centre (the path's end) is from the requested goal, metres. Example: 0.07.
        features_ms (float | Unset): Of `cost_map_ms`, the time writing the learned layers' rows (their features), ms,
            summed
            over the threads that wrote them (a plan running alone computes its layers on every
            core, so this and `inference_ms` can add up to more than `cost_map_ms`); 0 for the
            planners that learn nothing, when everything came from the cache, and for the tiles of
            a space-time plan. Example: 0.05.
        inference_ms (float | Unset): Of `cost_map_ms`, the time running the learned layers' networks, ms, summed over
            the
            threads that ran them as `features_ms` is; 0 as for `features_ms`. Example: 0.1.
        social_cells (int | Unset): Cells of the learned layers' social grids evaluated for this plan (each one row, or
            one
            row per heading for a state layout); 0 as for `features_ms`. Example: 64.
        cost_map_reused_within_m (float | None | Unset): With `params.reuse_within_m`, when a table built for people
            elsewhere was reused: the
            farthest any person has moved since, metres. Absent when every table is exact. Example: 0.03.
        unpriced_layers (list[str] | Unset): hplsv only: the scenarios judged here whose norm no model priced, because
            no default
            model covers them (their violations still count in `layers`); set one with
            `PUT /v1/models/default`, or name a `model`. Absent when every one was priced. Example: ['walkers'].
        cost_map (CostMapOut | None | Unset):
        nav_msgs (NavMsgsOut | None | Unset):
    """

    found: bool
    reason: Reason
    planner: PlannerKind
    path: list[Pose]
    length_m: float
    social_cost: float
    violations: int
    expanded: int
    heuristic_cells: int
    timing_ms: float
    cost_map_ms: float
    search_ms: float
    cost_map_cached: bool
    rows_evaluated: int
    layers: list[LayerOut]
    params: ParamsUsed
    kept_previous: bool | Unset = UNSET
    cost: float | Unset = UNSET
    lower_bound: float | Unset = UNSET
    previous_cost: float | None | Unset = UNSET
    model: None | str | Unset = UNSET
    models: list[str] | Unset = UNSET
    times: list[float] | Unset = UNSET
    waits: int | Unset = UNSET
    predictions: list[PredictionOut] | Unset = UNSET
    travel_cost: float | Unset = UNSET
    goal_moved_m: float | None | Unset = UNSET
    features_ms: float | Unset = UNSET
    inference_ms: float | Unset = UNSET
    social_cells: int | Unset = UNSET
    cost_map_reused_within_m: float | None | Unset = UNSET
    unpriced_layers: list[str] | Unset = UNSET
    cost_map: CostMapOut | None | Unset = UNSET
    nav_msgs: NavMsgsOut | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.cost_map_out import CostMapOut  # noqa: PLC0415
        from ..models.nav_msgs_out import NavMsgsOut  # noqa: PLC0415

        found = self.found

        reason = self.reason.value

        planner = self.planner.value

        path = []
        for path_item_data in self.path:
            path_item = path_item_data.to_dict()
            path.append(path_item)

        length_m = self.length_m

        social_cost = self.social_cost

        violations = self.violations

        expanded = self.expanded

        heuristic_cells = self.heuristic_cells

        timing_ms = self.timing_ms

        cost_map_ms = self.cost_map_ms

        search_ms = self.search_ms

        cost_map_cached = self.cost_map_cached

        rows_evaluated = self.rows_evaluated

        layers = []
        for layers_item_data in self.layers:
            layers_item = layers_item_data.to_dict()
            layers.append(layers_item)

        params = self.params.to_dict()

        kept_previous = self.kept_previous

        cost = self.cost

        lower_bound = self.lower_bound

        previous_cost: float | None | Unset
        if isinstance(self.previous_cost, Unset):
            previous_cost = UNSET
        else:
            previous_cost = self.previous_cost

        model: None | str | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        else:
            model = self.model

        models: list[str] | Unset = UNSET
        if not isinstance(self.models, Unset):
            models = self.models

        times: list[float] | Unset = UNSET
        if not isinstance(self.times, Unset):
            times = self.times

        waits = self.waits

        predictions: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.predictions, Unset):
            predictions = []
            for predictions_item_data in self.predictions:
                predictions_item = predictions_item_data.to_dict()
                predictions.append(predictions_item)

        travel_cost = self.travel_cost

        goal_moved_m: float | None | Unset
        if isinstance(self.goal_moved_m, Unset):
            goal_moved_m = UNSET
        else:
            goal_moved_m = self.goal_moved_m

        features_ms = self.features_ms

        inference_ms = self.inference_ms

        social_cells = self.social_cells

        cost_map_reused_within_m: float | None | Unset
        if isinstance(self.cost_map_reused_within_m, Unset):
            cost_map_reused_within_m = UNSET
        else:
            cost_map_reused_within_m = self.cost_map_reused_within_m

        unpriced_layers: list[str] | Unset = UNSET
        if not isinstance(self.unpriced_layers, Unset):
            unpriced_layers = self.unpriced_layers

        cost_map: dict[str, Any] | None | Unset
        if isinstance(self.cost_map, Unset):
            cost_map = UNSET
        elif isinstance(self.cost_map, CostMapOut):
            cost_map = self.cost_map.to_dict()
        else:
            cost_map = self.cost_map

        nav_msgs: dict[str, Any] | None | Unset
        if isinstance(self.nav_msgs, Unset):
            nav_msgs = UNSET
        elif isinstance(self.nav_msgs, NavMsgsOut):
            nav_msgs = self.nav_msgs.to_dict()
        else:
            nav_msgs = self.nav_msgs

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "found": found,
                "reason": reason,
                "planner": planner,
                "path": path,
                "length_m": length_m,
                "social_cost": social_cost,
                "violations": violations,
                "expanded": expanded,
                "heuristic_cells": heuristic_cells,
                "timing_ms": timing_ms,
                "cost_map_ms": cost_map_ms,
                "search_ms": search_ms,
                "cost_map_cached": cost_map_cached,
                "rows_evaluated": rows_evaluated,
                "layers": layers,
                "params": params,
            }
        )
        if kept_previous is not UNSET:
            field_dict["kept_previous"] = kept_previous
        if cost is not UNSET:
            field_dict["cost"] = cost
        if lower_bound is not UNSET:
            field_dict["lower_bound"] = lower_bound
        if previous_cost is not UNSET:
            field_dict["previous_cost"] = previous_cost
        if model is not UNSET:
            field_dict["model"] = model
        if models is not UNSET:
            field_dict["models"] = models
        if times is not UNSET:
            field_dict["times"] = times
        if waits is not UNSET:
            field_dict["waits"] = waits
        if predictions is not UNSET:
            field_dict["predictions"] = predictions
        if travel_cost is not UNSET:
            field_dict["travel_cost"] = travel_cost
        if goal_moved_m is not UNSET:
            field_dict["goal_moved_m"] = goal_moved_m
        if features_ms is not UNSET:
            field_dict["features_ms"] = features_ms
        if inference_ms is not UNSET:
            field_dict["inference_ms"] = inference_ms
        if social_cells is not UNSET:
            field_dict["social_cells"] = social_cells
        if cost_map_reused_within_m is not UNSET:
            field_dict["cost_map_reused_within_m"] = cost_map_reused_within_m
        if unpriced_layers is not UNSET:
            field_dict["unpriced_layers"] = unpriced_layers
        if cost_map is not UNSET:
            field_dict["cost_map"] = cost_map
        if nav_msgs is not UNSET:
            field_dict["nav_msgs"] = nav_msgs

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cost_map_out import CostMapOut  # noqa: PLC0415
        from ..models.layer_out import LayerOut  # noqa: PLC0415
        from ..models.nav_msgs_out import NavMsgsOut  # noqa: PLC0415
        from ..models.params_used import ParamsUsed  # noqa: PLC0415
        from ..models.pose import Pose  # noqa: PLC0415
        from ..models.prediction_out import PredictionOut  # noqa: PLC0415

        d = dict(src_dict)
        found = d.pop("found")

        reason = Reason(d.pop("reason"))

        planner = PlannerKind(d.pop("planner"))

        path = []
        _path = d.pop("path")
        for path_item_data in _path:
            path_item = Pose.from_dict(path_item_data)

            path.append(path_item)

        length_m = d.pop("length_m")

        social_cost = d.pop("social_cost")

        violations = d.pop("violations")

        expanded = d.pop("expanded")

        heuristic_cells = d.pop("heuristic_cells")

        timing_ms = d.pop("timing_ms")

        cost_map_ms = d.pop("cost_map_ms")

        search_ms = d.pop("search_ms")

        cost_map_cached = d.pop("cost_map_cached")

        rows_evaluated = d.pop("rows_evaluated")

        layers = []
        _layers = d.pop("layers")
        for layers_item_data in _layers:
            layers_item = LayerOut.from_dict(layers_item_data)

            layers.append(layers_item)

        params = ParamsUsed.from_dict(d.pop("params"))

        kept_previous = d.pop("kept_previous", UNSET)

        cost = d.pop("cost", UNSET)

        lower_bound = d.pop("lower_bound", UNSET)

        def _parse_previous_cost(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        previous_cost = _parse_previous_cost(d.pop("previous_cost", UNSET))

        def _parse_model(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        model = _parse_model(d.pop("model", UNSET))

        models = cast(list[str], d.pop("models", UNSET))

        times = cast(list[float], d.pop("times", UNSET))

        waits = d.pop("waits", UNSET)

        _predictions = d.pop("predictions", UNSET)
        predictions: list[PredictionOut] | Unset = UNSET
        if _predictions is not UNSET:
            predictions = []
            for predictions_item_data in _predictions:
                predictions_item = PredictionOut.from_dict(predictions_item_data)

                predictions.append(predictions_item)

        travel_cost = d.pop("travel_cost", UNSET)

        def _parse_goal_moved_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        goal_moved_m = _parse_goal_moved_m(d.pop("goal_moved_m", UNSET))

        features_ms = d.pop("features_ms", UNSET)

        inference_ms = d.pop("inference_ms", UNSET)

        social_cells = d.pop("social_cells", UNSET)

        def _parse_cost_map_reused_within_m(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cost_map_reused_within_m = _parse_cost_map_reused_within_m(
            d.pop("cost_map_reused_within_m", UNSET)
        )

        unpriced_layers = cast(list[str], d.pop("unpriced_layers", UNSET))

        def _parse_cost_map(data: object) -> CostMapOut | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                cost_map_type_1 = CostMapOut.from_dict(data)

                return cost_map_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CostMapOut | None | Unset, data)

        cost_map = _parse_cost_map(d.pop("cost_map", UNSET))

        def _parse_nav_msgs(data: object) -> NavMsgsOut | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                nav_msgs_type_1 = NavMsgsOut.from_dict(data)

                return nav_msgs_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(NavMsgsOut | None | Unset, data)

        nav_msgs = _parse_nav_msgs(d.pop("nav_msgs", UNSET))

        plan_response = cls(
            found=found,
            reason=reason,
            planner=planner,
            path=path,
            length_m=length_m,
            social_cost=social_cost,
            violations=violations,
            expanded=expanded,
            heuristic_cells=heuristic_cells,
            timing_ms=timing_ms,
            cost_map_ms=cost_map_ms,
            search_ms=search_ms,
            cost_map_cached=cost_map_cached,
            rows_evaluated=rows_evaluated,
            layers=layers,
            params=params,
            kept_previous=kept_previous,
            cost=cost,
            lower_bound=lower_bound,
            previous_cost=previous_cost,
            model=model,
            models=models,
            times=times,
            waits=waits,
            predictions=predictions,
            travel_cost=travel_cost,
            goal_moved_m=goal_moved_m,
            features_ms=features_ms,
            inference_ms=inference_ms,
            social_cells=social_cells,
            cost_map_reused_within_m=cost_map_reused_within_m,
            unpriced_layers=unpriced_layers,
            cost_map=cost_map,
            nav_msgs=nav_msgs,
        )

        plan_response.additional_properties = d
        return plan_response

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.layer_out_params import LayerOutParams


T = TypeVar("T", bound="LayerOut")


@_attrs_define
class LayerOut:
    """How one scenario read the scene: who it involves, its zone and the path's violations of it.

    Example:
        {'members': [0, 1], 'params': {'entry_half_width': 0.5, 'link_distance': 2.5, 'margin': 1.0}, 'scenario':
            'queue', 'violation_poses': [], 'violations': 0, 'zone_cells': [464, 465]}

    Attributes:
        scenario (str): The scenario. Example: queue.
        members (list[int]): Indices into `people` of those it involves: queue members nearest the goal first,
            group members, walkers. Example: [0, 1].
        violations (int): Path states whose cell centre lies in this scenario's zone (the goal cell excepted). Example:
            0.
        zone_cells (list[int]): The zone as cells: indices `i + j·width` (like `map.data`) of the cells whose centre
            lies in it, the goal cell excepted: the cells `violations` counts. Example: [464, 465].
        params (LayerOutParams): The scenario's parameters after defaults (its `params.<scenario>` fields), and what it
            read (e.g. the groups found).
        violation_poses (list[int] | Unset): Where the path breaks this scenario's norm: indices into `path` of the
            poses
            `violations` counts (in a space-time plan, each against the zone of its time step). Example: [].
        cost_map (list[float] | None | Unset): This layer's own per-cell social cost, with `include_cost_map` and a
            planner that
            prices layers apart (oracle, and hplsv with one model per scenario).
    """

    scenario: str
    members: list[int]
    violations: int
    zone_cells: list[int]
    params: LayerOutParams
    violation_poses: list[int] | Unset = UNSET
    cost_map: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        scenario = self.scenario

        members = self.members

        violations = self.violations

        zone_cells = self.zone_cells

        params = self.params.to_dict()

        violation_poses: list[int] | Unset = UNSET
        if not isinstance(self.violation_poses, Unset):
            violation_poses = self.violation_poses

        cost_map: list[float] | None | Unset
        if isinstance(self.cost_map, Unset):
            cost_map = UNSET
        elif isinstance(self.cost_map, list):
            cost_map = self.cost_map

        else:
            cost_map = self.cost_map

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "scenario": scenario,
                "members": members,
                "violations": violations,
                "zone_cells": zone_cells,
                "params": params,
            }
        )
        if violation_poses is not UNSET:
            field_dict["violation_poses"] = violation_poses
        if cost_map is not UNSET:
            field_dict["cost_map"] = cost_map

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.layer_out_params import LayerOutParams  # noqa: PLC0415

        d = dict(src_dict)
        scenario = d.pop("scenario")

        members = cast(list[int], d.pop("members"))

        violations = d.pop("violations")

        zone_cells = cast(list[int], d.pop("zone_cells"))

        params = LayerOutParams.from_dict(d.pop("params"))

        violation_poses = cast(list[int], d.pop("violation_poses", UNSET))

        def _parse_cost_map(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                cost_map_type_0 = cast(list[float], data)

                return cost_map_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        cost_map = _parse_cost_map(d.pop("cost_map", UNSET))

        layer_out = cls(
            scenario=scenario,
            members=members,
            violations=violations,
            zone_cells=zone_cells,
            params=params,
            violation_poses=violation_poses,
            cost_map=cost_map,
        )

        layer_out.additional_properties = d
        return layer_out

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.point_out import PointOut
    from ..models.zone_out import ZoneOut


T = TypeVar("T", bound="PredictionOut")


@_attrs_define
class PredictionOut:
    """Where the scene's people are predicted to be at one time step of a space-time plan, and
    what the plan read of the scene then: each scenario's zone and, with `include_cost_map`,
    the social cost.

        Example:
            {'people': [{'x': 3.4, 'y': 2.0}, None], 't': 0.5, 'zones': [{'scenario': 'walkers', 'zone_cells': [464, 465]}]}

        Attributes:
            t (float): Seconds from the plan's start. Example: 0.5.
            people (list[None | PointOut]): Each person of the scene, in order, at that time; null where the predictor lost
                them. Example: [{'x': 3.4, 'y': 2.0}, None].
            zones (list[ZoneOut] | Unset): Each scenario's zone at this time step, in the order of `layers`: the zones a
                pose
                of this time step is counted against. Example: [{'scenario': 'walkers', 'zone_cells': [464, 465]}].
            cost_map (list[float] | None | Unset): With `include_cost_map`: the social cost of entering each cell at this
                time step, as
                `cost_map.data` is for the first (row-major from the map's origin).
    """

    t: float
    people: list[None | PointOut]
    zones: list[ZoneOut] | Unset = UNSET
    cost_map: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.point_out import PointOut  # noqa: PLC0415

        t = self.t

        people = []
        for people_item_data in self.people:
            people_item: dict[str, Any] | None
            if isinstance(people_item_data, PointOut):
                people_item = people_item_data.to_dict()
            else:
                people_item = people_item_data
            people.append(people_item)

        zones: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.zones, Unset):
            zones = []
            for zones_item_data in self.zones:
                zones_item = zones_item_data.to_dict()
                zones.append(zones_item)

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
                "t": t,
                "people": people,
            }
        )
        if zones is not UNSET:
            field_dict["zones"] = zones
        if cost_map is not UNSET:
            field_dict["cost_map"] = cost_map

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.point_out import PointOut  # noqa: PLC0415
        from ..models.zone_out import ZoneOut  # noqa: PLC0415

        d = dict(src_dict)
        t = d.pop("t")

        people = []
        _people = d.pop("people")
        for people_item_data in _people:

            def _parse_people_item(data: object) -> None | PointOut:
                if data is None:
                    return data
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    people_item_type_1 = PointOut.from_dict(data)

                    return people_item_type_1
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                return cast(None | PointOut, data)

            people_item = _parse_people_item(people_item_data)

            people.append(people_item)

        _zones = d.pop("zones", UNSET)
        zones: list[ZoneOut] | Unset = UNSET
        if _zones is not UNSET:
            zones = []
            for zones_item_data in _zones:
                zones_item = ZoneOut.from_dict(zones_item_data)

                zones.append(zones_item)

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

        prediction_out = cls(
            t=t,
            people=people,
            zones=zones,
            cost_map=cost_map,
        )

        prediction_out.additional_properties = d
        return prediction_out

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

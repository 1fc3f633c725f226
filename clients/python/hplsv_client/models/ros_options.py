from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.time import Time


T = TypeVar("T", bound="RosOptions")


@_attrs_define
class RosOptions:
    """Options of the ROS-shaped output (`output: "nav_msgs"`).

    Example:
        {'frame_id': 'map', 'turns_in_place': False}

    Attributes:
        frame_id (None | str | Unset): `header.frame_id` of the path and the grid. Default `map`. Example: map.
        stamp (None | Time | Unset):
        turns_in_place (bool | Unset): Keep the lattice's turn-in-place states as poses. Default false: a pose per move
            (each
            carrying its heading), the start pose and the goal pose. Example: False.
        costmap (bool | Unset): With `include_cost_map`, also the cost map as a nav2_msgs/Costmap (uint8 Nav2 costs).
            Default false (the nav_msgs/OccupancyGrid alone). Example: False.
        layer (None | str | Unset): `metadata.layer` of the nav2_msgs/Costmap. Default `hplsv`. Example: hplsv.
    """

    frame_id: None | str | Unset = UNSET
    stamp: None | Time | Unset = UNSET
    turns_in_place: bool | Unset = UNSET
    costmap: bool | Unset = UNSET
    layer: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.time import Time  # noqa: PLC0415

        frame_id: None | str | Unset
        if isinstance(self.frame_id, Unset):
            frame_id = UNSET
        else:
            frame_id = self.frame_id

        stamp: dict[str, Any] | None | Unset
        if isinstance(self.stamp, Unset):
            stamp = UNSET
        elif isinstance(self.stamp, Time):
            stamp = self.stamp.to_dict()
        else:
            stamp = self.stamp

        turns_in_place = self.turns_in_place

        costmap = self.costmap

        layer: None | str | Unset
        if isinstance(self.layer, Unset):
            layer = UNSET
        else:
            layer = self.layer

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if frame_id is not UNSET:
            field_dict["frame_id"] = frame_id
        if stamp is not UNSET:
            field_dict["stamp"] = stamp
        if turns_in_place is not UNSET:
            field_dict["turns_in_place"] = turns_in_place
        if costmap is not UNSET:
            field_dict["costmap"] = costmap
        if layer is not UNSET:
            field_dict["layer"] = layer

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.time import Time  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_frame_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        frame_id = _parse_frame_id(d.pop("frame_id", UNSET))

        def _parse_stamp(data: object) -> None | Time | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                stamp_type_1 = Time.from_dict(data)

                return stamp_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Time | Unset, data)

        stamp = _parse_stamp(d.pop("stamp", UNSET))

        turns_in_place = d.pop("turns_in_place", UNSET)

        costmap = d.pop("costmap", UNSET)

        def _parse_layer(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        layer = _parse_layer(d.pop("layer", UNSET))

        ros_options = cls(
            frame_id=frame_id,
            stamp=stamp,
            turns_in_place=turns_in_place,
            costmap=costmap,
            layer=layer,
        )

        return ros_options

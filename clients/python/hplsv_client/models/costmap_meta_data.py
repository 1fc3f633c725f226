from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.ros_pose import RosPose
    from ..models.time import Time


T = TypeVar("T", bound="CostmapMetaData")


@_attrs_define
class CostmapMetaData:
    """nav2_msgs/CostmapMetaData.

    Attributes:
        map_load_time (Time): A ROS time (builtin_interfaces/Time: int32 sec, uint32 nanosec). Example: {'nanosec': 0,
            'sec': 1765670400}.
        update_time (Time): A ROS time (builtin_interfaces/Time: int32 sec, uint32 nanosec). Example: {'nanosec': 0,
            'sec': 1765670400}.
        layer (str): The layer's name. Example: hplsv.
        resolution (float): Metres per cell. Example: 0.05.
        size_x (int): Cells along x. Example: 200.
        size_y (int): Cells along y. Example: 120.
        origin (RosPose): geometry_msgs/Pose. Example: {'orientation': {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0},
            'position': {'x': 1.0, 'y': 2.0, 'z': 0.0}}.
    """

    map_load_time: Time
    update_time: Time
    layer: str
    resolution: float
    size_x: int
    size_y: int
    origin: RosPose
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        map_load_time = self.map_load_time.to_dict()

        update_time = self.update_time.to_dict()

        layer = self.layer

        resolution = self.resolution

        size_x = self.size_x

        size_y = self.size_y

        origin = self.origin.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "map_load_time": map_load_time,
                "update_time": update_time,
                "layer": layer,
                "resolution": resolution,
                "size_x": size_x,
                "size_y": size_y,
                "origin": origin,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.ros_pose import RosPose  # noqa: PLC0415
        from ..models.time import Time  # noqa: PLC0415

        d = dict(src_dict)
        map_load_time = Time.from_dict(d.pop("map_load_time"))

        update_time = Time.from_dict(d.pop("update_time"))

        layer = d.pop("layer")

        resolution = d.pop("resolution")

        size_x = d.pop("size_x")

        size_y = d.pop("size_y")

        origin = RosPose.from_dict(d.pop("origin"))

        costmap_meta_data = cls(
            map_load_time=map_load_time,
            update_time=update_time,
            layer=layer,
            resolution=resolution,
            size_x=size_x,
            size_y=size_y,
            origin=origin,
        )

        costmap_meta_data.additional_properties = d
        return costmap_meta_data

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

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.header import Header
    from ..models.pose_stamped import PoseStamped


T = TypeVar("T", bound="NavPath")


@_attrs_define
class NavPath:
    """nav_msgs/Path.

    Attributes:
        header (Header): std_msgs/Header.
        poses (list[PoseStamped]): The start pose itself, a pose per move (cell centre, heading), and the goal pose (the
            goal's position, its yaw when given, otherwise the last heading). Empty when no path
            was found. Example: [{'header': {'frame_id': 'map', 'stamp': {'nanosec': 0, 'sec': 1765670400}}, 'pose':
            {'orientation': {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0}, 'position': {'x': 2.5, 'y': 2.5, 'z': 0.0}}}].
    """

    header: Header
    poses: list[PoseStamped]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        header = self.header.to_dict()

        poses = []
        for poses_item_data in self.poses:
            poses_item = poses_item_data.to_dict()
            poses.append(poses_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "header": header,
                "poses": poses,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.header import Header  # noqa: PLC0415
        from ..models.pose_stamped import PoseStamped  # noqa: PLC0415

        d = dict(src_dict)
        header = Header.from_dict(d.pop("header"))

        poses = []
        _poses = d.pop("poses")
        for poses_item_data in _poses:
            poses_item = PoseStamped.from_dict(poses_item_data)

            poses.append(poses_item)

        nav_path = cls(
            header=header,
            poses=poses,
        )

        nav_path.additional_properties = d
        return nav_path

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

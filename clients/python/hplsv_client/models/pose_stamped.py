from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.header import Header
    from ..models.ros_pose import RosPose


T = TypeVar("T", bound="PoseStamped")


@_attrs_define
class PoseStamped:
    """geometry_msgs/PoseStamped.

    Attributes:
        header (Header): std_msgs/Header.
        pose (RosPose): geometry_msgs/Pose. Example: {'orientation': {'w': 1.0, 'x': 0.0, 'y': 0.0, 'z': 0.0},
            'position': {'x': 1.0, 'y': 2.0, 'z': 0.0}}.
    """

    header: Header
    pose: RosPose
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        header = self.header.to_dict()

        pose = self.pose.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "header": header,
                "pose": pose,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.header import Header  # noqa: PLC0415
        from ..models.ros_pose import RosPose  # noqa: PLC0415

        d = dict(src_dict)
        header = Header.from_dict(d.pop("header"))

        pose = RosPose.from_dict(d.pop("pose"))

        pose_stamped = cls(
            header=header,
            pose=pose,
        )

        pose_stamped.additional_properties = d
        return pose_stamped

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

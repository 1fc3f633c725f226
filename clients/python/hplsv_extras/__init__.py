"""Hand-written helpers beside the generated client: map_server maps, nav_msgs conversions and
the training event stream. Nothing here needs ROS; the conversions take message classes."""

from .maps import load_map, upload_map
from .nav import (
    grid_from_occupancy_grid,
    path_from_response,
    pose_from_msg,
    quaternion_from_yaw,
    yaw_from_quaternion,
)
from .sse import follow_training

__all__ = [
    "follow_training",
    "grid_from_occupancy_grid",
    "load_map",
    "path_from_response",
    "pose_from_msg",
    "quaternion_from_yaw",
    "upload_map",
    "yaw_from_quaternion",
]

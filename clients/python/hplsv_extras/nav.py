"""nav_msgs conversions between the API's JSON and ROS messages. The message classes are
passed in (nav_msgs.msg.Path, geometry_msgs.msg.PoseStamped, ...), so the conversions run and
are tested without ROS; the rclpy example passes the real ones."""

from __future__ import annotations

import math
from typing import Any


def quaternion_from_yaw(yaw: float) -> dict[str, float]:
    """The rotation by `yaw` about +z, as geometry_msgs/Quaternion fields."""
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}


def yaw_from_quaternion(q: Any) -> float:
    """The yaw of a quaternion (a message or a dict), assuming a rotation about +z."""
    get = q.get if isinstance(q, dict) else lambda k: getattr(q, k)
    x, y, z, w = get("x"), get("y"), get("z"), get("w")
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def pose_from_msg(msg: Any) -> dict[str, float]:
    """A scene pose (x, y, yaw) from a geometry_msgs/PoseStamped or Pose."""
    pose = getattr(msg, "pose", msg)
    return {
        "x": float(pose.position.x),
        "y": float(pose.position.y),
        "yaw": yaw_from_quaternion(pose.orientation),
    }


def grid_from_occupancy_grid(msg: Any) -> dict[str, Any]:
    """A scene's `map` object from a nav_msgs/OccupancyGrid (e.g. map_server's /map)."""
    info = msg.info
    yaw = yaw_from_quaternion(info.origin.orientation)
    if abs(yaw) > 1e-9:
        raise ValueError("rotated maps are not supported: the grid's origin yaw must be 0")
    return {
        "width": int(info.width),
        "height": int(info.height),
        "resolution": float(info.resolution),
        "origin": {"x": float(info.origin.position.x), "y": float(info.origin.position.y)},
        "data": [int(v) for v in msg.data],
    }


def path_from_response(plan: dict[str, Any], types: Any) -> Any:
    """A nav_msgs/Path built from a plan response's `nav_msgs.path` (ask for it with
    `output: "nav_msgs"`). `types` has the attributes Path, PoseStamped, Header and Time (for
    ROS 2: nav_msgs.msg.Path, geometry_msgs.msg.PoseStamped, std_msgs.msg.Header,
    builtin_interfaces.msg.Time)."""
    nav = plan.get("nav_msgs")
    if nav is None:
        raise ValueError("the plan has no nav_msgs output: request it with output: 'nav_msgs'")

    def header(h: dict[str, Any]) -> Any:
        out = types.Header()
        out.frame_id = h["frame_id"]
        out.stamp = types.Time(sec=h["stamp"]["sec"], nanosec=h["stamp"]["nanosec"])
        return out

    path = types.Path()
    path.header = header(nav["path"]["header"])
    poses = []
    for p in nav["path"]["poses"]:
        ps = types.PoseStamped()
        ps.header = header(p["header"])
        pos, q = p["pose"]["position"], p["pose"]["orientation"]
        ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = pos["x"], pos["y"], pos["z"]
        o = ps.pose.orientation
        o.x, o.y, o.z, o.w = q["x"], q["y"], q["z"], q["w"]
        poses.append(ps)
    path.poses = poses
    return path

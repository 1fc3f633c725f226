"""Every `output: "nav_msgs"` response converts into real ROS 2 message classes without loss:
nav_msgs/Path, nav_msgs/OccupancyGrid and nav2_msgs/Costmap, built with the `rosbags`
package's Humble and Jazzy type stores, serialised to CDR and read back field for field."""

from __future__ import annotations

from pathlib import Path

import httpx
import numpy as np
import pytest
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from hplsv_extras import load_map, upload_map

ROOT = Path(__file__).resolve().parents[3]
NAV2_MAPS = ROOT / "examples" / "maps" / "nav2"

# nav2_msgs is not in rosbags' stores: its two message definitions, as navigation2 ships them
COSTMAP_METADATA = """
builtin_interfaces/Time map_load_time
builtin_interfaces/Time update_time
string layer
float32 resolution
uint32 size_x
uint32 size_y
geometry_msgs/Pose origin
"""
COSTMAP = """
std_msgs/Header header
nav2_msgs/CostmapMetaData metadata
uint8[] data
"""


def store(which):
    ts = get_typestore(which)
    types = {}
    types.update(get_types_from_msg(COSTMAP_METADATA, "nav2_msgs/msg/CostmapMetaData"))
    types.update(get_types_from_msg(COSTMAP, "nav2_msgs/msg/Costmap"))
    ts.register(types)
    return ts


STORES = {"humble": store(Stores.ROS2_HUMBLE), "jazzy": store(Stores.ROS2_JAZZY)}


def int_in(v, lo, hi, what):
    assert isinstance(v, int) and lo <= v <= hi, f"{what} = {v!r} is not in [{lo}, {hi}]"
    return v


def time(ts, t):
    T = ts.types["builtin_interfaces/msg/Time"]
    return T(sec=int_in(t["sec"], -(2**31), 2**31 - 1, "sec"), nanosec=int_in(t["nanosec"], 0, 2**32 - 1, "nanosec"))


def header(ts, h):
    return ts.types["std_msgs/msg/Header"](stamp=time(ts, h["stamp"]), frame_id=h["frame_id"])


def pose(ts, p):
    t = ts.types
    pos, q = p["position"], p["orientation"]
    return t["geometry_msgs/msg/Pose"](
        position=t["geometry_msgs/msg/Point"](x=pos["x"], y=pos["y"], z=pos["z"]),
        orientation=t["geometry_msgs/msg/Quaternion"](x=q["x"], y=q["y"], z=q["z"], w=q["w"]),
    )


def path_msg(ts, j):
    t = ts.types
    poses = [t["geometry_msgs/msg/PoseStamped"](header=header(ts, p["header"]), pose=pose(ts, p["pose"])) for p in j["poses"]]
    return t["nav_msgs/msg/Path"](header=header(ts, j["header"]), poses=poses)


def occupancy_msg(ts, j):
    t = ts.types
    info = j["info"]
    assert all(isinstance(v, int) and -1 <= v <= 100 for v in j["data"]), "OccupancyGrid data is int8 -1..100"
    return t["nav_msgs/msg/OccupancyGrid"](
        header=header(ts, j["header"]),
        info=t["nav_msgs/msg/MapMetaData"](
            map_load_time=time(ts, info["map_load_time"]),
            resolution=info["resolution"],
            width=int_in(info["width"], 0, 2**32 - 1, "width"),
            height=int_in(info["height"], 0, 2**32 - 1, "height"),
            origin=pose(ts, info["origin"]),
        ),
        data=np.array(j["data"], dtype=np.int8),
    )


def costmap_msg(ts, j):
    t = ts.types
    m = j["metadata"]
    assert all(isinstance(v, int) and 0 <= v <= 255 for v in j["data"]), "Costmap data is uint8"
    return t["nav2_msgs/msg/Costmap"](
        header=header(ts, j["header"]),
        metadata=t["nav2_msgs/msg/CostmapMetaData"](
            map_load_time=time(ts, m["map_load_time"]),
            update_time=time(ts, m["update_time"]),
            layer=m["layer"],
            resolution=m["resolution"],
            size_x=int_in(m["size_x"], 0, 2**32 - 1, "size_x"),
            size_y=int_in(m["size_y"], 0, 2**32 - 1, "size_y"),
            origin=pose(ts, m["origin"]),
        ),
        data=np.array(j["data"], dtype=np.uint8),
    )


def roundtrip(ts, msg, typename):
    raw = ts.serialize_cdr(msg, typename)
    return ts.deserialize_cdr(raw, typename)


def assert_header(h, j):
    assert (h.stamp.sec, h.stamp.nanosec, h.frame_id) == (j["stamp"]["sec"], j["stamp"]["nanosec"], j["frame_id"])


def assert_pose(p, j):
    assert (p.position.x, p.position.y, p.position.z) == (j["position"]["x"], j["position"]["y"], j["position"]["z"])
    o = j["orientation"]
    assert (p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w) == (o["x"], o["y"], o["z"], o["w"])


def check_response(plan):
    nav = plan["nav_msgs"]
    for name, ts in STORES.items():
        p = roundtrip(ts, path_msg(ts, nav["path"]), "nav_msgs/msg/Path")
        assert_header(p.header, nav["path"]["header"])
        assert len(p.poses) == len(nav["path"]["poses"]) > 0, name
        for got, want in zip(p.poses, nav["path"]["poses"]):
            assert_header(got.header, want["header"])
            assert_pose(got.pose, want["pose"])
        og = nav["occupancy_grid"]
        g = roundtrip(ts, occupancy_msg(ts, og), "nav_msgs/msg/OccupancyGrid")
        assert_header(g.header, og["header"])
        assert (g.info.width, g.info.height) == (og["info"]["width"], og["info"]["height"])
        assert g.info.resolution == np.float32(og["info"]["resolution"])
        assert_pose(g.info.origin, og["info"]["origin"])
        assert g.data.tolist() == og["data"]
        cm = nav["costmap"]
        c = roundtrip(ts, costmap_msg(ts, cm), "nav2_msgs/msg/Costmap")
        assert_header(c.header, cm["header"])
        md = cm["metadata"]
        assert (c.metadata.size_x, c.metadata.size_y, c.metadata.layer) == (md["size_x"], md["size_y"], md["layer"])
        assert c.metadata.resolution == np.float32(md["resolution"])
        assert_pose(c.metadata.origin, md["origin"])
        assert c.data.tolist() == cm["data"]
        assert len(c.data) == md["size_x"] * md["size_y"] == len(g.data)


def request(map_, start, goal, people, planner, **ros):
    return {
        "map": map_,
        "start": start,
        "goal": goal,
        "people": people,
        "planner": planner,
        "include_cost_map": True,
        "output": "nav_msgs",
        "ros": {"costmap": True, **ros},
    }


ROOM_PEOPLE = [{"x": 3.2, "y": y, "yaw": -1.57} for y in (-0.3, 0.4, 1.1)]


@pytest.mark.parametrize("planner", ["astar", "proxemic", "oracle", "hplsv"])
def test_the_room_converts_for_every_planner(server, planner):
    upload_map(server, "room", ROOT / "examples" / "maps" / "room.yaml")
    body = request({"name": "room"}, {"x": 0.0, "y": 0.0, "yaw": 0.0}, {"x": 3.2, "y": -1.0}, ROOM_PEOPLE, planner, frame_id="map", layer="social")
    r = httpx.post(f"{server}/v1/plan", json=body, timeout=60)
    assert r.status_code == 200, r.text
    plan = r.json()
    assert plan["found"]
    check_response(plan)
    data = plan["nav_msgs"]["occupancy_grid"]["data"]
    # walls are lethal (100), the inflation around them between
    assert 100 in data and any(0 < v < 99 for v in data)


def test_a_nav2_map_with_unknown_cells_and_stamps_at_int32_ends(server):
    m = load_map(NAV2_MAPS / "tb3_sandbox.yaml")
    assert -1 in m["data"]
    for sec in (-(2**31), -1, 2**31 - 1):
        body = request(m, {"x": -2.0, "y": -0.5, "yaw": 0.0}, {"x": 1.5, "y": 0.5}, [], "oracle", stamp={"sec": sec, "nanosec": 999_999_999})
        r = httpx.post(f"{server}/v1/plan", json=body, timeout=60)
        assert r.status_code == 200, r.text
        plan = r.json()
        check_response(plan)
        assert plan["nav_msgs"]["path"]["header"]["stamp"]["sec"] == sec
        assert -1 in plan["nav_msgs"]["occupancy_grid"]["data"]
        assert 255 in plan["nav_msgs"]["costmap"]["data"]


@pytest.mark.parametrize("sec", [2**31, 3_000_000_000, -(2**31) - 1])
def test_a_stamp_outside_int32_is_refused(server, sec):
    body = request({"name": "room"}, {"x": 0.0, "y": 0.0, "yaw": 0.0}, {"x": 3.2, "y": -1.0}, [], "astar", stamp={"sec": sec, "nanosec": 0})
    upload_map(server, "room", ROOT / "examples" / "maps" / "room.yaml")
    r = httpx.post(f"{server}/v1/plan", json=body, timeout=60)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")

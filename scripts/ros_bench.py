"""The node's planning_time against the HTTP API's timing_ms on equal work: the depot map
with a queue of 4 at the goal, planner hplsv, cost map on (the node publishes it), the same
start, goal and people, N plans each, both servers from one binary, in one run.

  unshare -n bash -c 'ip link set lo mtu 1500 up && HPLSV_BIN=target/release/hplsv \\
    .tools/ros/bin/python scripts/ros_bench.py 20'
"""

import json
import math
import os
import statistics
import subprocess
import sys
import threading
import urllib.request

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "ros"))
import ros_types as T  # noqa: E402
import test_node as tn  # noqa: E402

N = int(sys.argv[1]) if len(sys.argv) > 1 else 20
occ, res, origin = tn.load_map("depot")
robot = tn.Robot()
robot.map_w = robot.writer("/map", T.OccupancyGrid, tn.LATCHED)
robot.map_w.write(tn.grid_msg(occ, res, origin))
diag = robot.reader("/diagnostics", T.DiagnosticArray, tn.Qos(tn.RELIABLE, tn.Policy.History.KeepLast(10)))
node = tn.start_node(tn.PARAMS)
robot.ready()
tn.diagnostics(diag, lambda v: v.get("maps_received") == "1")
people = robot.writer("/people_poses", T.PoseArray, tn.VOLATILE)
tn.wait_matched(people)
queue = T.PoseArray(header=T.Header(frame_id="map"), poses=[
    T.Pose(T.Point(x, y, 0.0), tn.yaw_q(math.pi)) for (x, y, _) in tn.QUEUE])
tn.publish_until(people, queue, diag, lambda v: v.get("people") == "4")
# a tracker publishes at 10 Hz; the node forgets people heard longer than 2 s ago
stop = threading.Event()
threading.Thread(target=lambda: [people.write(queue) for _ in iter(lambda: stop.wait(0.1), True)],
                 daemon=True).start()
ros = []
for _ in range(N + 1):
    ok, status, r, _ = robot.plan(tn.stamped(*tn.GOAL, yaw=0.0), start=tn.stamped(2.0, 2.0, 0.0), planner_id="hplsv")
    assert status == tn.SUCCEEDED, r.error_msg
    ros.append(r.planning_time.sec + r.planning_time.nanosec * 1e-9)
stop.set()
node.terminate()
node.wait()

server = subprocess.Popen([tn.BIN, "serve", "--addr", "127.0.0.1:0", "--models-dir", os.path.join(tn.ROOT, "models")],
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
base = None
while base is None:
    line = server.stdout.readline()
    if line.startswith("hplsv listening on "):
        base = line.split("hplsv listening on ", 1)[1].strip()
h, w = occ.shape
body = json.dumps({
    # the resolution as the OccupancyGrid carried it to the node (float32), so both plan one map
    "map": {"width": w, "height": h, "resolution": float(np.float32(res)), "origin": {"x": origin[0], "y": origin[1]},
            "data": occ.reshape(-1).tolist()},
    "start": {"x": 2.0, "y": 2.0, "yaw": 0.0},
    "goal": {"x": tn.GOAL[0], "y": tn.GOAL[1], "yaw": 0.0},
    "people": [{"x": x, "y": y, "yaw": math.pi} for (x, y, _) in tn.QUEUE],
    "planner": "hplsv",
    "params": {"robot_radius": 0.22, "inflation_radius": 0.55},
    "include_cost_map": True, "output": "nav_msgs", "ros": {"frame_id": "map", "costmap": True, "layer": "hplsv"},
}).encode()
http = []
for _ in range(N + 1):
    req = urllib.request.Request(base + "/v1/plan", data=body, headers={"content-type": "application/json"})
    r = json.load(urllib.request.urlopen(req))
    assert r["found"], r
    http.append(r["timing_ms"] / 1e3)
    if os.environ.get("VERBOSE"):
        print({k: r.get(k) for k in ("timing_ms", "cost_map_ms", "search_ms", "expanded", "cached", "features_ms", "inference_ms", "heuristic_cells")})
server.terminate()
server.wait()
# the first of each is cold (the static layer and heuristic field are built); reported apart
m_ros, m_http = statistics.median(ros[1:]), statistics.median(http[1:])
print(f"depot, queue of 4 at the goal, hplsv, cost map on, {N} warm plans each (the first, cold: ROS {ros[0]*1e3:.1f} ms, HTTP {http[0]*1e3:.1f} ms)")
print(f"  ROS planning_time median {m_ros*1e3:.1f} ms (p95 {sorted(ros[1:])[int(0.95*(N-1))]*1e3:.1f})")
print(f"  HTTP timing_ms    median {m_http*1e3:.1f} ms (p95 {sorted(http[1:])[int(0.95*(N-1))]*1e3:.1f})")
print(f"  ratio {m_ros/m_http:.3f}")

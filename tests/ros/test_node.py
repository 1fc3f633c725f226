"""`hplsv ros` against Eclipse Cyclone DDS: a robot written with Cyclone's Python binding
publishes a Nav2 map (transient-local), TF and people under ROS 2's topic and type names,
asks for paths through the ROS 2 action protocol (send_goal / get_result / cancel_goal with
rmw_cyclonedds's request header), and checks what comes back; rosbags (an independent
implementation of the ROS message definitions) checks the bytes. Runs inside a network
namespace of its own (scripts/ros.sh), loopback only, no multicast."""

import math
import os
import subprocess
import threading
import time
import uuid

import numpy as np
import pytest

# Cyclone on loopback, unicast discovery of peers there; set before the participant exists
os.environ["CYCLONEDDS_URI"] = (
    "<CycloneDDS><Domain id='any'><General><Interfaces><NetworkInterface address='127.0.0.1'/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>"
    "<Peers><Peer address='127.0.0.1'/></Peers></Discovery>" + os.environ.get('HPLSV_CYCLONE_EXTRA', '') + "</Domain></CycloneDDS>"
)

from cyclonedds.core import DDSStatus, Policy, Qos, WaitSet  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

import ros_types as T  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("HPLSV_BIN", os.path.join(ROOT, "target", "debug", "hplsv"))
DOMAIN = 42
WAIT = 60.0  # seconds any one event may take on a loaded 2-core machine (debug build)

SUCCEEDED, CANCELED, ABORTED = 4, 5, 6

RELIABLE = Policy.Reliability.Reliable(duration(seconds=1))
LATCHED = Qos(RELIABLE, Policy.Durability.TransientLocal, Policy.History.KeepLast(1))
VOLATILE = Qos(RELIABLE, Policy.Durability.Volatile, Policy.History.KeepLast(10))
SERVICE = Qos(RELIABLE, Policy.Durability.Volatile, Policy.History.KeepLast(10))


def load_map(name):
    """A map_server map (trinary, negate 0) as an OccupancyGrid, read here independently of
    the server's own reader."""
    meta = {}
    for line in open(os.path.join(ROOT, "examples/maps/nav2", name + ".yaml")):
        k, _, v = line.partition(":")
        meta[k.strip()] = v.strip()
    raw = open(os.path.join(ROOT, "examples/maps/nav2", meta["image"]), "rb").read()
    # a binary PGM's header: magic, width, height, maxval, with `#` comments between them
    tokens, pos = [], 0
    while len(tokens) < 4:
        while raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b"#":
            pos = raw.index(b"\n", pos) + 1
            continue
        end = pos
        while not raw[end:end + 1].isspace():
            end += 1
        tokens.append(raw[pos:end])
        pos = end
    assert tokens[0] == b"P5" and tokens[3] == b"255", tokens
    w, h = int(tokens[1]), int(tokens[2])
    img = np.frombuffer(raw[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)
    p = (255 - img.astype(float)) / 255
    occ = np.where(p > float(meta["occupied_thresh"]), 100, np.where(p < float(meta["free_thresh"]), 0, -1))
    occ = occ[::-1].astype(np.int8)  # row 0 is the bottom row, as in nav_msgs
    res = float(meta["resolution"])
    ox, oy, _ = (float(v) for v in meta["origin"].strip("[]").split(","))
    return occ, res, (ox, oy)


def grid_msg(occ, res, origin, stamp_sec=1):
    h, w = occ.shape
    return T.OccupancyGrid(
        header=T.Header(stamp=T.Time(stamp_sec, 0), frame_id="map"),
        info=T.MapMetaData(
            map_load_time=T.Time(stamp_sec, 0),
            resolution=res,
            width=w,
            height=h,
            origin=T.Pose(position=T.Point(origin[0], origin[1], 0.0)),
        ),
        data=occ.reshape(-1).tolist(),
    )


def yaw_q(yaw):
    return T.Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def stamped(x, y, yaw=None, frame="map"):
    q = yaw_q(yaw) if yaw is not None else T.Quaternion(0.0, 0.0, 0.0, 0.0)
    return T.PoseStamped(header=T.Header(frame_id=frame), pose=T.Pose(T.Point(x, y, 0.0), q))


def wait_matched(entity, n=1, timeout=WAIT):
    """Waits (on the entity's status, not by sleeping) until it has matched n peers."""
    writer = isinstance(entity, DataWriter)
    entity.set_status_mask(DDSStatus.PublicationMatched if writer else DDSStatus.SubscriptionMatched)
    ws = WaitSet(entity.participant)
    ws.attach(entity)
    end = time.monotonic() + timeout
    while True:
        count = len(entity.get_matched_subscriptions() if writer else entity.get_matched_publications())
        if count >= n:
            return
        left = end - time.monotonic()
        assert left > 0, f"{entity.topic.name}: matched {count} of {n} peers in {timeout} s"
        ws.wait(duration(seconds=min(left, 1.0)))
        entity.take_status()


class Service:
    """A ROS 2 service client over rmw_cyclonedds's mapping: a request writer on `rq/…Request`
    and a reply reader on `rr/…Reply`, replies matched by (client guid, sequence number)."""

    def __init__(self, dp, name, req_t, rep_t):
        self.req = DataWriter(dp, Topic(dp, f"rq/{name}Request", req_t, qos=SERVICE), qos=SERVICE)
        self.rep = DataReader(dp, Topic(dp, f"rr/{name}Reply", rep_t, qos=SERVICE), qos=SERVICE)
        self.guid = int.from_bytes(os.urandom(8), "little")
        self.seq = 0
        self.lock = threading.Lock()

    def ready(self):
        wait_matched(self.req)
        wait_matched(self.rep)

    def call(self, req, timeout=WAIT):
        with self.lock:
            self.seq += 1
            req.client_guid, req.seq = self.guid, self.seq
        self.req.write(req)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                r = self.rep.take_one(timeout=duration(seconds=max(0.001, end - time.monotonic())))
            except StopIteration:  # the wait timed out
                break
            if r is not None and r.client_guid == self.guid and r.seq == req.seq:
                return r
        raise AssertionError(f"no reply to {type(req).__name__} within {timeout} s")


def diagnostics(reader, until, timeout=WAIT):
    """Reads the node's /diagnostics (published at 1 Hz and after every goal) until `until`
    holds for a status's values (a dict); returns those values."""
    end = time.monotonic() + timeout
    seen = None
    while time.monotonic() < end:
        try:
            m = reader.take_one(timeout=duration(seconds=max(0.001, end - time.monotonic())))
        except StopIteration:
            break
        for st in (m.status if m else []):
            seen = {kv.key: kv.value for kv in st.values}
            seen["level"], seen["message"] = st.level, st.message
            if until(seen):
                return seen
    raise AssertionError(f"diagnostics never said so in {timeout} s; last: {seen}")


def publish_until(writer, msg, diag, until, timeout=WAIT):
    """Publishes `msg` as a tracker does, again and again, until the node's diagnostics show
    `until`: a volatile sample written before the node's reader has matched the writer is
    never delivered, and matching is not seen the same moment on both sides."""
    end = time.monotonic() + timeout
    while True:
        writer.write(msg)
        try:
            return diagnostics(diag, until, timeout=min(1.5, max(0.1, end - time.monotonic())))
        except AssertionError:
            if time.monotonic() > end:
                raise


class Robot:
    """The robot's side: its map, TF and people, an action client and the node's outputs."""

    def __init__(self, action="compute_path_to_pose"):
        self.dp = DomainParticipant(DOMAIN)
        dp = self.dp
        base = f"{action}/_action/"
        self.send_goal = Service(dp, base + "send_goal", T.SendGoalRequest, T.SendGoalReply)
        self.get_result = Service(dp, base + "get_result", T.GetResultRequest, T.GetResultReply)
        self.cancel_goal = Service(dp, base + "cancel_goal", T.CancelGoalRequest, T.CancelGoalReply)
        self.map_w = None
        self.writers = {}
        self.topics = {}

    def topic(self, name, ty):
        # one Topic a name: its readers and writers each bring their own QoS
        if name not in self.topics:
            self.topics[name] = Topic(self.dp, "rt" + name, ty)
        return self.topics[name]

    def writer(self, name, ty, qos):
        if name not in self.writers:
            self.writers[name] = DataWriter(self.dp, self.topic(name, ty), qos=qos)
        return self.writers[name]

    def reader(self, name, ty, qos):
        return DataReader(self.dp, self.topic(name, ty), qos=qos)

    def ready(self):
        for s in (self.send_goal, self.get_result, self.cancel_goal):
            s.ready()

    def plan(self, goal, start=None, planner_id="", use_start=None):
        """Sends a goal and waits for its result: (accepted, status, result, seconds)."""
        gid = T.UUID(list(uuid.uuid4().bytes))
        self.last_goal_id = list(gid.uuid)
        g = T.ComputePathToPoseGoal(
            goal=goal,
            start=start or T.PoseStamped(),
            planner_id=planner_id,
            use_start=bool(start) if use_start is None else use_start,
        )
        t0 = time.monotonic()
        rep = self.send_goal.call(T.SendGoalRequest(goal_id=gid, goal=g))
        if not rep.accepted:
            return False, None, None, time.monotonic() - t0
        res = self.get_result.call(T.GetResultRequest(goal_id=gid))
        return True, res.status, res.result, time.monotonic() - t0


NODES = iter(range(1000))


def start_node(params, domain=DOMAIN, extra=()):
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"hplsv-ros-{os.getpid()}-{next(NODES)}.yaml")
    with open(path, "w") as f:
        f.write(params)
    env = dict(os.environ, RUST_LOG="warn,hplsv=info,rustdds=error,ros2_client=error")
    # the node's log goes to a file: a pipe nobody reads would fill and stall it
    log = open(path + ".log", "w+")
    p = subprocess.Popen(
        [BIN, "ros", "--params-file", path, "--domain-id", str(domain), "--localhost-only", "1",
         "--models-dir", os.path.join(ROOT, "models"), *extra],
        stdout=subprocess.PIPE, stderr=log, text=True, env=env,
    )
    line = p.stdout.readline()  # blocks until the node says it serves (or exits)
    if line.strip() != "hplsv_planner ready":
        p.kill()
        log.seek(0)
        raise AssertionError(f"the node did not start: {line!r} {log.read()[-2000:]}")
    p.log = log
    return p


# people are published once a test and must not go stale on a loaded machine meanwhile
PARAMS = """hplsv_planner:
  ros__parameters:
    planner: hplsv
    service_mapping: cyclone
    people_poses_topic: /people_poses
    people_timeout_s: 30.0
    robot_radius: 0.22
    inflation_radius: 0.55
"""


def occupied_near(occ, res, origin, x, y, radius):
    """Whether any occupied cell of the map lies within `radius` of (x, y) (cell centres)."""
    h, w = occ.shape
    i, j = int((x - origin[0]) / res), int((y - origin[1]) / res)
    k = int(math.ceil(radius / res)) + 1
    for jj in range(max(0, j - k), min(h, j + k + 1)):
        for ii in range(max(0, i - k), min(w, i + k + 1)):
            cx, cy = origin[0] + (ii + 0.5) * res, origin[1] + (jj + 0.5) * res
            if occ[jj, ii] >= 65 and math.hypot(cx - x, cy - y) < radius:
                return True
    return False


@pytest.fixture(scope="module")
def world():
    occ, res, origin = load_map("depot")
    robot = Robot()
    # the map is latched before the node exists: it must come by durability (a late joiner)
    robot.map_w = robot.writer("/map", T.OccupancyGrid, LATCHED)
    robot.map_w.write(grid_msg(occ, res, origin))
    tf_static = robot.writer("/tf_static", T.TFMessage, LATCHED)
    tf_static.write(T.TFMessage([T.TransformStamped(
        header=T.Header(stamp=T.Time(1, 0), frame_id="map"), child_frame_id="odom",
        transform=T.Transform(T.Vector3(1.0, 1.0, 0.0), yaw_q(0.0)))]))
    diag = robot.reader("/diagnostics", T.DiagnosticArray, Qos(RELIABLE, Policy.History.KeepLast(10)))
    node = start_node(PARAMS)
    robot.ready()
    # the latched map reaches the late-joining node, and diagnostics say so
    d = diagnostics(diag, lambda v: v.get("maps_received") == "1")
    assert d["level"] == 0 and d["map"] == "604x307 at 0.05000000074505806 m", d
    # odom → base_link at 20 Hz, as a robot's odometry: the robot at (2, 2) in the map
    tf = robot.writer("/tf", T.TFMessage, VOLATILE)
    stop = threading.Event()

    def odometry():
        k = 0
        while not stop.wait(0.05):
            k += 1
            tf.write(T.TFMessage([T.TransformStamped(
                header=T.Header(stamp=T.Time(2 + k // 20, (k % 20) * 50_000_000), frame_id="odom"),
                child_frame_id="base_link",
                transform=T.Transform(T.Vector3(1.0, 1.0, 0.0), yaw_q(0.0)))]))

    threading.Thread(target=odometry, daemon=True).start()
    plan_r = robot.reader("/plan", T.Path, Qos(RELIABLE, Policy.Durability.Volatile, Policy.History.KeepLast(5)))
    wait_matched(plan_r)
    yield dict(robot=robot, node=node, occ=occ, res=res, origin=origin, plan_r=plan_r, diag=diag)
    stop.set()
    node.terminate()
    node.wait(timeout=WAIT)


GOAL = (25.0, 12.0)
QUEUE = [(GOAL[0] + 0.8 * k, GOAL[1], 0.0) for k in range(1, 5)]  # behind the goal, facing it


def test_a_goal_on_the_depot_with_a_queue_gets_a_valid_path(world):
    robot, occ, res, origin = world["robot"], world["occ"], world["res"], world["origin"]
    people = robot.writer("/people_poses", T.PoseArray, VOLATILE)
    wait_matched(people)
    publish_until(people, T.PoseArray(header=T.Header(frame_id="map"), poses=[
        T.Pose(T.Point(x, y, 0.0), yaw_q(math.pi)) for (x, y, _) in QUEUE]),
        world["diag"], lambda v: v.get("people") == "4")
    ok, status, result, _ = robot.plan(stamped(*GOAL, yaw=0.0), planner_id="hplsv", use_start=False)
    assert ok and status == SUCCEEDED, (status, result and result.error_msg)
    assert result.error_code == 0 and result.error_msg == ""
    poses = result.path.poses
    assert len(poses) > 10
    # the start is the robot's pose by TF: map → odom (1, 1) · odom → base_link (1, 1)
    first = poses[0].pose.position
    assert math.hypot(first.x - 2.0, first.y - 2.0) < 1e-9, first
    last = poses[-1].pose.position
    assert math.hypot(last.x - GOAL[0], last.y - GOAL[1]) < 1e-9
    assert result.path.header.frame_id == "map"
    # no pose within the robot's radius of a wall, none on a queue member
    for p in poses:
        x, y = p.pose.position.x, p.pose.position.y
        assert not occupied_near(occ, res, origin, x, y, 0.22), (x, y)
        for (qx, qy, _) in QUEUE:
            assert math.hypot(qx - x, qy - y) > 0.22, (x, y)
    # stamps: the path's own, then each pose's arrival, increasing, as fast as the robot goes
    stamps = [p.header.stamp.sec + p.header.stamp.nanosec * 1e-9 for p in poses]
    h = result.path.header.stamp
    assert stamps[0] == h.sec + h.nanosec * 1e-9
    assert all(b >= a for a, b in zip(stamps, stamps[1:])) and stamps[-1] > stamps[0]
    length = sum(math.hypot(b.pose.position.x - a.pose.position.x, b.pose.position.y - a.pose.position.y)
                 for a, b in zip(poses, poses[1:]))
    assert stamps[-1] - stamps[0] >= length / 0.8 - 1e-6  # the default robot_speed is 0.8 m/s
    assert result.planning_time.sec + result.planning_time.nanosec > 0
    # the plan was published too, the same path
    got = next(world["plan_r"].take_iter(timeout=duration(seconds=WAIT)), None)
    assert got is not None and len(got.poses) == len(poses)
    publish_until(people, T.PoseArray(header=T.Header(frame_id="map"), poses=[]),
                  world["diag"], lambda v: v.get("people") == "0")


@pytest.mark.parametrize("topic", ["/people_poses", "/people"])
def test_the_path_goes_round_a_person_only_once_the_person_is_heard(world, topic):
    """astar ignores the norms, not the people as obstacles: with somebody standing on the
    straight line the path goes round them, so hearing them changed the plan. People come as a
    PoseArray or as people_msgs/People (a standing person, facing by their `yaw` tag)."""
    robot = world["robot"]
    if topic == "/people":
        w = robot.writer(topic, T.People, VOLATILE)
        msg = lambda xs: T.People(header=T.Header(frame_id="map"), people=[  # noqa: E731
            T.Person(name=f"p{k}", position=T.Point(x, y, 0.0), tagnames=["yaw"], tags=["0.0"])
            for k, (x, y) in enumerate(xs)])
    else:
        w = robot.writer(topic, T.PoseArray, VOLATILE)
        msg = lambda xs: T.PoseArray(header=T.Header(frame_id="map"), poses=[  # noqa: E731
            T.Pose(T.Point(x, y, 0.0), yaw_q(0.0)) for (x, y) in xs])
    wait_matched(w)
    publish_until(w, msg([]), world["diag"], lambda v: v.get("people") == "0")
    goal, start = stamped(14.0, 2.0), stamped(6.0, 2.0, 0.0)
    ok, status, free, _ = robot.plan(goal, start=start, planner_id="astar")
    assert ok and status == SUCCEEDED
    assert min(math.hypot(p.pose.position.x - 10.0, p.pose.position.y - 2.0) for p in free.path.poses) < 0.1
    publish_until(w, msg([(10.0, 2.0)]), world["diag"], lambda v: v.get("people") == "1")
    ok, status, blocked, _ = robot.plan(goal, start=start, planner_id="astar")
    assert ok and status == SUCCEEDED
    near = min(math.hypot(p.pose.position.x - 10.0, p.pose.position.y - 2.0) for p in blocked.path.poses)
    assert near > 0.4, near
    publish_until(w, msg([]), world["diag"], lambda v: v.get("people") == "0")


def test_the_nodes_own_action_client_gets_a_path(world):
    """`hplsv ros-goal`, RustDDS on both sides, against the node the Cyclone robot uses."""
    out = subprocess.run(
        [BIN, "ros-goal", "--goal", "10,10", "--start", "2,2,0", "--planner-id", "astar",
         "--service-mapping", "cyclone", "--domain-id", str(DOMAIN), "--localhost-only", "1",
         "--timeout-s", str(WAIT)],
        capture_output=True, text=True, timeout=WAIT + 30,
    )
    assert out.returncode == 0 and out.stdout.strip(), (out.stdout, out.stderr[-2000:])
    import json
    r = json.loads(out.stdout)
    assert r["accepted"] and r["status"] == "succeeded" and r["error_code"] == 0, r
    poses = r["poses"]
    assert (poses[0]["x"], poses[0]["y"]) == (2.0, 2.0) and (poses[-1]["x"], poses[-1]["y"]) == (10.0, 10.0)
    assert all(b["stamp"] >= a["stamp"] for a, b in zip(poses, poses[1:]))
    assert r["frame_id"] == "map" and r["planning_time_s"] > 0
    # a goal off the map: the code comes back through the client too
    out = subprocess.run(
        [BIN, "ros-goal", "--goal", "-50,2", "--start", "2,2,0", "--planner-id", "astar",
         "--service-mapping", "cyclone", "--domain-id", str(DOMAIN), "--localhost-only", "1"],
        capture_output=True, text=True, timeout=WAIT + 30,
    )
    assert out.returncode == 0 and out.stdout.strip(), (out.stdout, out.stderr[-2000:])
    r = json.loads(out.stdout)
    assert r["status"] == "aborted" and r["error_code"] == 204, r


def test_the_status_topic_reports_each_goal_as_the_action_protocol_says(world):
    """action_msgs/GoalStatusArray on `_action/status` (transient-local): the goal is listed,
    and SUCCEEDED once its result is sent."""
    robot = world["robot"]
    status_r = robot.reader("/compute_path_to_pose/_action/status", T.GoalStatusArray, LATCHED)
    wait_matched(status_r)
    ok, status, _, _ = robot.plan(stamped(10.0, 10.0), start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == SUCCEEDED
    end = time.monotonic() + WAIT
    seen = []
    while time.monotonic() < end:
        m = next(status_r.take_iter(timeout=duration(seconds=max(0.001, end - time.monotonic()))), None)
        if m is None:
            break
        seen = [s.status for s in m.status_list if list(s.goal_info.goal_id.uuid) == robot.last_goal_id]
        if SUCCEEDED in seen:
            break
    assert seen == [SUCCEEDED], seen


def test_failures_carry_nav2_error_codes(world):
    robot, occ, res, origin = world["robot"], world["occ"], world["res"], world["origin"]
    # a goal in a wall far from any free cell: GOAL_OCCUPIED (or a tolerated goal nearby)
    js, is_ = np.nonzero(occ >= 65)
    k = 0
    gx, gy = origin[0] + (is_[k] + 0.5) * res, origin[1] + (js[k] + 0.5) * res
    ok, status, result, _ = robot.plan(stamped(gx, gy), start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert ok
    if status != SUCCEEDED:
        assert status == ABORTED and result.error_code == 206, (result.error_code, result.error_msg)
        assert result.error_msg.startswith("goal_occupied")
    # off the map: GOAL_OUTSIDE_MAP; a start in a wall: START_OCCUPIED; an unknown planner
    ok, status, result, _ = robot.plan(stamped(-50.0, 2.0), start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == ABORTED and result.error_code == 204, result.error_msg
    ok, status, result, _ = robot.plan(stamped(10.0, 10.0), start=stamped(gx, gy, 0.0), planner_id="astar")
    assert status == ABORTED and result.error_code == 205, result.error_msg
    ok, status, result, _ = robot.plan(stamped(10.0, 10.0), start=stamped(2.0, 2.0, 0.0), planner_id="navfn")
    assert status == ABORTED and result.error_code == 201, result.error_msg
    # a goal in a frame TF does not know: TF_ERROR
    ok, status, result, _ = robot.plan(stamped(10.0, 10.0, frame="elsewhere"), start=stamped(2.0, 2.0, 0.0))
    assert status == ABORTED and result.error_code == 202, result.error_msg


def test_a_map_update_is_used_by_the_next_goal(world):
    robot, occ, res, origin = world["robot"], world["occ"], world["res"], world["origin"]
    goal = stamped(10.0, 10.0)
    ok, status, result, _ = robot.plan(goal, start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == SUCCEEDED
    walled = occ.copy()
    i, j = int((10.0 - origin[0]) / res), int((10.0 - origin[1]) / res)
    walled[j - 20:j + 21, i - 20:i + 21] = 100  # a 2 m block over the goal
    maps = int(diagnostics(world["diag"], lambda v: "maps_received" in v)["maps_received"])
    robot.map_w.write(grid_msg(walled, res, origin, stamp_sec=2))
    diagnostics(world["diag"], lambda v: int(v["maps_received"]) == maps + 1)
    ok, status, result, _ = robot.plan(goal, start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == ABORTED and result.error_code == 206, (status, result.error_msg)
    robot.map_w.write(grid_msg(occ, res, origin, stamp_sec=3))
    diagnostics(world["diag"], lambda v: int(v["maps_received"]) == maps + 2)
    ok, status, result, _ = robot.plan(goal, start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == SUCCEEDED


def test_a_volatile_subscriber_misses_the_latched_costmap_a_transient_local_one_gets_it(world):
    robot = world["robot"]
    ok, status, _, _ = robot.plan(stamped(10.0, 10.0), start=stamped(2.0, 2.0, 0.0), planner_id="oracle")
    assert status == SUCCEEDED
    late_latched = robot.reader("/social_costmap_raw", T.Costmap, LATCHED)
    late_volatile = robot.reader("/social_costmap_raw", T.Costmap,
                                 Qos(RELIABLE, Policy.Durability.Volatile, Policy.History.KeepLast(1)))
    wait_matched(late_latched)
    wait_matched(late_volatile)
    got = next(late_latched.take_iter(timeout=duration(seconds=WAIT)), None)
    assert got is not None
    h, w = world["occ"].shape
    assert (got.metadata.size_x, got.metadata.size_y) == (w, h) and len(got.data) == w * h
    assert got.metadata.layer == "hplsv"
    assert max(got.data) == 254  # walls are lethal
    assert late_volatile.take() == []  # published before it joined: not delivered to it


def test_the_messages_bytes_are_what_rosbags_reads(world):
    """The robot's IDL types written here and the node's agree with rosbags' own message
    definitions: the Path the node sent, serialised by Cyclone, deserialises in rosbags."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    robot = world["robot"]
    ok, status, result, _ = robot.plan(stamped(10.0, 10.0, 0.5), start=stamped(2.0, 2.0, 0.0), planner_id="astar")
    assert status == SUCCEEDED
    store = get_typestore(Stores.ROS2_JAZZY)
    # nav2_msgs is not among rosbags' stores: its result as Nav2's .action (Jazzy) defines it
    store.register(get_types_from_msg(
        "nav_msgs/Path path\nbuiltin_interfaces/Duration planning_time\nuint16 error_code\nstring error_msg\n",
        "nav2_msgs/action/ComputePathToPose_Result"))
    msg = store.deserialize_cdr(result.path.serialize(), "nav_msgs/msg/Path")
    assert len(msg.poses) == len(result.path.poses)
    assert msg.poses[-1].pose.position.x == result.path.poses[-1].pose.position.x
    # the goal's yaw came through as a quaternion
    q = msg.poses[-1].pose.orientation
    assert abs(2 * math.atan2(q.z, q.w) - 0.5) < 1e-9
    res = store.deserialize_cdr(result.serialize(), "nav2_msgs/action/ComputePathToPose_Result")
    assert res.error_code == 0 and len(res.path.poses) == len(result.path.poses)


def side_node(prefix, map_topic, params="", extra=()):
    """A node of its own beside the fixture's, every name under `prefix`, and a robot for it:
    (robot, diagnostics reader, node)."""
    robot = Robot(action=f"{prefix}/compute_path_to_pose")
    diag = robot.reader("/diagnostics", T.DiagnosticArray, Qos(RELIABLE, Policy.History.KeepLast(10)))
    node = start_node(
        "hplsv_planner:\n  ros__parameters:\n    service_mapping: cyclone\n"
        f"    map_topic: {map_topic}\n    action_name: {prefix}/compute_path_to_pose\n"
        f"    plan_topic: {prefix}/plan\n    costmap_topic: {prefix}/social_costmap\n" + params,
        domain=DOMAIN, extra=extra)
    return robot, diag, node


def test_ten_goals_on_the_warehouse_need_the_map_once():
    occ, res, origin = load_map("warehouse")
    # the map, latched, written once
    robot, diag, node = side_node("wh", "/wh_map", "    publish_costmap: false\n")
    w = robot.writer("/wh_map", T.OccupancyGrid, LATCHED)
    w.write(grid_msg(occ, res, origin))
    try:
        robot.ready()
        diagnostics(diag, lambda v: v.get("maps_received") == "1")
        free = np.argwhere(occ == 0)
        rng = np.random.default_rng(3)
        done = 0
        for _ in range(10):
            a, b = free[rng.integers(len(free))], free[rng.integers(len(free))]
            s = stamped(origin[0] + (a[1] + 0.5) * res, origin[1] + (a[0] + 0.5) * res, 0.0)
            g = stamped(origin[0] + (b[1] + 0.5) * res, origin[1] + (b[0] + 0.5) * res)
            ok, status, result, _ = robot.plan(g, start=s, planner_id="astar")
            assert ok and status in (SUCCEEDED, ABORTED)
            assert status == SUCCEEDED or result.error_code in (205, 206, 208), result.error_msg
            done += 1
        assert done == 10
        # the map was written once; the node took it in once and planned every goal on it
        d = diagnostics(diag, lambda v: v.get("goals") == "10")
        assert d["maps_received"] == "1" and int(d["succeeded"]) >= 1, d
    finally:
        node.terminate()
        node.wait(timeout=WAIT)


def test_nav2s_costmap_is_planned_on_as_its_costs_without_a_second_inflation():
    """With `nav2_costmap_topic`, a nav2_msgs/Costmap (as Nav2's global costmap publishes it,
    latched) is the static layer as it is: a wall of lethal cells with no inflation round it
    is passed close by, where inflating it again for a 0.22 m robot would keep the path off."""
    res, w, h = 0.05, 100, 80
    costs = np.zeros((h, w), dtype=np.uint8)
    costs[0:60, 50] = 254  # a wall at x = 2.5 m from y = 0 to 3 m; free above it
    costs[70:80, 0:10] = 255  # unknown in a corner (free: allow_unknown)
    robot, diag, node = side_node(
        "cm", "/cm_map", "    nav2_costmap_topic: /global_costmap/costmap_raw\n    planner: astar\n"
        "    robot_radius: 0.22\n    inflation_radius: 0.55\n    use_sim_time: true\n")
    cm = robot.writer("/global_costmap/costmap_raw", T.Costmap, LATCHED)
    cm.write(T.Costmap(
        header=T.Header(stamp=T.Time(1, 0), frame_id="map"),
        metadata=T.CostmapMetaData(layer="master", resolution=res, size_x=w, size_y=h,
                                   origin=T.Pose(position=T.Point(0.0, 0.0, 0.0))),
        data=costs.reshape(-1).tolist()))
    try:
        robot.ready()
        diagnostics(diag, lambda v: v.get("costmaps_received") == "1")
        # simulated time: the plan is stamped with /clock's time, not the wall clock's
        clock = robot.writer("/clock", T.Clock, Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(1)))
        publish_until(clock, T.Clock(T.Time(1234, 500_000_000)), diag, lambda v: v.get("sim_time") == "1234.500")
        ok, status, result, _ = robot.plan(stamped(4.0, 1.0), start=stamped(1.0, 1.0, 0.0))
        assert ok and status == SUCCEEDED, result.error_msg
        assert (result.path.header.stamp.sec, result.path.header.stamp.nanosec) == (1234, 500_000_000)
        walls = [((50 + 0.5) * res, (j + 0.5) * res) for j in range(60)]
        gap = min(math.hypot(p.pose.position.x - x, p.pose.position.y - y)
                  for p in result.path.poses for (x, y) in walls)
        # no pose on a wall cell, and closer to it than a second inflation would allow
        assert 0.03 < gap < 0.2, gap
        # a goal on the wall: GOAL_OCCUPIED (or a tolerated goal beside it)
        ok, status, result, _ = robot.plan(stamped(2.525, 1.0), start=stamped(1.0, 1.0, 0.0))
        assert status == SUCCEEDED or result.error_code == 206, result.error_msg
        # the unknown corner is crossable (allow_unknown, as Nav2's planners read it)
        ok, status, result, _ = robot.plan(stamped(0.2, 3.8), start=stamped(1.0, 1.0, 0.0))
        assert status == SUCCEEDED, result.error_msg
    finally:
        node.terminate()
        node.wait(timeout=WAIT)


def test_a_cancelled_goal_is_cancelled():
    """With planning held until cancelled (a debug build's test hook), a cancel request for
    the goal ends it CANCELED, and the node takes the next goal."""
    if "debug" not in BIN:
        pytest.skip("the stall hook exists in debug builds only")
    occ, res, origin = load_map("depot")
    robot, diag, node = side_node("stall", "/stall_map", "    planner: astar\n",
                                  extra=["--test-stall-searches"])
    w = robot.writer("/stall_map", T.OccupancyGrid, LATCHED)
    w.write(grid_msg(occ, res, origin))
    try:
        robot.ready()
        diagnostics(diag, lambda v: v.get("maps_received") == "1")
        gid = T.UUID(list(uuid.uuid4().bytes))
        g = T.ComputePathToPoseGoal(goal=stamped(25.0, 12.0), start=stamped(2.0, 2.0, 0.0), use_start=True)
        rep = robot.send_goal.call(T.SendGoalRequest(goal_id=gid, goal=g))
        assert rep.accepted
        t0 = time.monotonic()
        c = robot.cancel_goal.call(T.CancelGoalRequest(goal_info=T.GoalInfo(goal_id=gid)))
        assert c.return_code == 0 and [list(x.goal_id.uuid) for x in c.goals_canceling] == [list(gid.uuid)]
        res_ = robot.get_result.call(T.GetResultRequest(goal_id=gid))
        took = time.monotonic() - t0
        assert res_.status == CANCELED and res_.result.path.poses == []
        print(f"cancel to result: {took * 1e3:.1f} ms")
    finally:
        node.terminate()
        node.wait(timeout=WAIT)

"""The generated client and the hand-written helpers against a real hplsv server."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import types
from pathlib import Path

import httpx
import pytest

import hplsv_client
from hplsv_client import Client, ProblemError
from hplsv_client.api.health import metrics, readyz
from hplsv_client.api.maps import get_map, get_thumbnail, list_maps
from hplsv_client.api.models import list_models
from hplsv_client.api.plan import plan as plan_api
from hplsv_client.api.plan import plan_batch
from hplsv_client.api.train import job_events, start_job
from hplsv_client.models import BatchResponse, PlanBatch, PlanRequest, PlanResponse, TrainRequest
from hplsv_extras import (
    follow_training,
    grid_from_occupancy_grid,
    load_map,
    path_from_response,
    pose_from_msg,
    quaternion_from_yaw,
    upload_map,
    yaw_from_quaternion,
)

ROOT = Path(__file__).resolve().parents[3]
ROOM = ROOT / "examples" / "maps" / "room.yaml"


def scene(map_: dict, **extra) -> dict:
    s = {
        "map": map_,
        "start": {"x": 0.0, "y": 0.0, "yaw": 0.0},
        "goal": {"x": 3.2, "y": -1.0},
        "people": [{"x": 3.2, "y": y, "yaw": -1.57} for y in (-0.3, 0.4, 1.1)],
    }
    s.update(extra)
    return s


def test_typed_models_and_readiness(server):
    c = Client(base_url=server)
    ready = readyz.sync(client=c)
    assert ready.status == "ready"
    models = list_models.sync(client=c)
    assert models.models, "the shipped models are listed"
    card = models.models[0].card
    # evaluation and training are typed: their rows and config are objects, not raw dicts
    rows = card.evaluation.rows
    assert rows and all(isinstance(r.cut_pct, float) for r in rows)
    assert card.training.config.dqn.hidden


def test_a_map_server_map_plans_inline_and_stored_alike(server, tmp_path):
    c = Client(base_url=server)
    inline = load_map(ROOM)
    assert (inline["width"], inline["height"]) == (120, 80)
    info = upload_map(server, "room", ROOM)
    assert (info["width"], info["height"]) == (120, 80)
    stored = get_map.sync(client=c, name="room")
    assert stored.meta.origin == [-1.0, -2.0, 0.0]
    assert [m.name for m in list_maps.sync(client=c).maps] == ["room"]
    # the server's decoding and the client's agree cell for cell
    grid = httpx.get(f"{server}/v1/maps/room/grid").json()
    assert grid["data"] == inline["data"]
    a = plan_api.sync(client=c, body=PlanRequest.from_dict(scene(inline, planner="oracle")))
    b = plan_api.sync(client=c, body=PlanRequest.from_dict(scene({"name": "room"}, planner="oracle")))
    assert isinstance(a, PlanResponse) and isinstance(b, PlanResponse)
    assert a.found and a.violations == 0
    assert [(p.x, p.y) for p in a.path] == [(p.x, p.y) for p in b.path]
    # a refusal raises the server's problem
    with pytest.raises(ProblemError) as e:
        plan_api.sync(client=c, body=PlanRequest.from_dict(scene({"name": "nope"})))
    assert e.value.status == 404 and "nope" in (e.value.detail or "")
    # a batch on the stored map: the scene once, the plans in order, each as it plans alone
    batch = plan_batch.sync(
        client=c,
        body=PlanBatch.from_dict(scene({"name": "room"}, plans=[{"planner": "astar"}, {"planner": "oracle"}])),
    )
    assert isinstance(batch, BatchResponse)
    assert [i.planner for i in batch.plans] == ["astar", "oracle"]
    assert [(p.x, p.y) for p in batch.plans[1].plan.path] == [(p.x, p.y) for p in b.path]
    # the map's picture: a PNG of its size (120×80 cells, under the 128 px default)
    png = get_thumbnail.sync(client=c, name="room").payload.read()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(png[16:20], "big") == 120 and int.from_bytes(png[20:24], "big") == 80


def test_nav_msgs_output_becomes_ros_messages(server):
    c = Client(base_url=server)
    body = PlanRequest.from_dict(scene({"name": "room"}, planner="hplsv", output="nav_msgs", include_cost_map=True, ros={"frame_id": "map"}))
    r = plan_api.sync_detailed(client=c, body=body)
    assert r.status_code == 200
    plan = json.loads(r.content)
    msg = path_from_response(plan, FakeRos)
    assert msg.header.frame_id == "map"
    assert (msg.poses[0].pose.position.x, msg.poses[0].pose.position.y) == (0.0, 0.0)
    last = msg.poses[-1].pose
    assert (last.position.x, last.position.y) == (3.2, -1.0)
    grid = plan["nav_msgs"]["occupancy_grid"]
    assert grid["info"]["width"] == 120 and max(grid["data"]) == 100
    assert plan["violations"] == 0


def test_training_events_stream_until_the_job_ends(server):
    c = Client(base_url=server)
    req = TrainRequest.from_dict({"scenario": "queue", "config": {"steps": 300, "scenes": {"cells": [12, 20]}, "dqn": {"hidden": [16], "warmup": 100, "buffer": 1000}}})
    job = start_job.sync(client=c, body=req)
    states = [j["state"] for j in follow_training(server, job.id, timeout=120)]
    assert states[-1] == "succeeded", states
    assert len(states) >= 2
    # the generated call reads the (finished) stream whole, as text
    text = job_events.sync(client=c, job=job.id)
    assert isinstance(text, str) and "event: progress" in text and '"state":"succeeded"' in text
    text = metrics.sync(client=c)
    assert 'hplsv_plans_total{planner="oracle",outcome="found"}' in text


# ---- conversions, without ROS ----


class _Msg(types.SimpleNamespace):
    pass


def _pose():
    return _Msg(position=_Msg(x=0.0, y=0.0, z=0.0), orientation=_Msg(x=0.0, y=0.0, z=0.0, w=1.0))


class FakeRos:
    """Stand-ins with the fields of nav_msgs/Path, geometry_msgs/PoseStamped, std_msgs/Header
    and builtin_interfaces/Time."""

    @staticmethod
    def Path():
        return _Msg(header=None, poses=[])

    @staticmethod
    def PoseStamped():
        return _Msg(header=None, pose=_pose())

    @staticmethod
    def Header():
        return _Msg(frame_id="", stamp=None)

    @staticmethod
    def Time(sec, nanosec):
        return _Msg(sec=sec, nanosec=nanosec)


@pytest.mark.parametrize("yaw", [0.0, 0.3, -1.2, 3.0, -3.0])
def test_quaternions_round_trip(yaw):
    q = quaternion_from_yaw(yaw)
    assert abs(q["z"] ** 2 + q["w"] ** 2 - 1) < 1e-12
    assert abs(yaw_from_quaternion(q) - yaw) < 1e-12
    msg = _Msg(pose=_Msg(position=_Msg(x=1.0, y=2.0, z=0.0), orientation=_Msg(**q)))
    assert pose_from_msg(msg) == pytest.approx({"x": 1.0, "y": 2.0, "yaw": yaw})


def test_occupancy_grid_messages_become_scene_maps():
    info = _Msg(width=2, height=1, resolution=0.05, origin=_Msg(position=_Msg(x=-1.0, y=2.0, z=0.0), orientation=_Msg(x=0.0, y=0.0, z=0.0, w=1.0)))
    m = grid_from_occupancy_grid(_Msg(info=info, data=[0, 100]))
    assert m == {"width": 2, "height": 1, "resolution": 0.05, "origin": {"x": -1.0, "y": 2.0}, "data": [0, 100]}
    info.origin.orientation = _Msg(**quaternion_from_yaw(0.5))
    with pytest.raises(ValueError, match="rotated"):
        grid_from_occupancy_grid(_Msg(info=info, data=[0, 100]))


def test_load_map_follows_map_io(tmp_path):
    (tmp_path / "m.pgm").write_bytes(b"P5\n3 2\n255\n" + bytes([254, 0, 205, 0, 254, 254]))
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    m = load_map(tmp_path / "m.yaml")
    assert m["data"] == [100, 0, 0, 0, 100, -1]
    (tmp_path / "r.yaml").write_text("image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0.4]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n")
    with pytest.raises(ValueError, match="rotated"):
        load_map(tmp_path / "r.yaml")


def test_a_refused_request_raises_the_servers_problem_with_its_field(server):
    """A 422 raises (it used to come back as a `Problem` value, on which `.length_m` was an
    AttributeError), carrying the status, type, detail and the field at fault; `sync` never
    returns None; the package is typed and versioned."""
    c = Client(base_url=server)
    body = PlanRequest.from_dict(scene(load_map(ROOM), planner="oracle", params={"w": -1.0}))
    for call in (plan_api.sync, plan_api.sync_detailed):
        with pytest.raises(ProblemError) as e:
            call(client=c, body=body)
        assert e.value.status == 422
        assert e.value.field == "params.w"
        assert e.value.type.startswith("urn:hplsv:problem:")
        assert e.value.detail and e.value.problem["status"] == 422
        assert e.value.response.headers["content-type"].startswith("application/problem+json")
        assert "params.w" in str(e.value)
    ok = plan_api.sync(client=c, body=PlanRequest.from_dict(scene(load_map(ROOM), planner="astar")))
    assert ok.found and ok.length_m > 0
    assert hplsv_client.__version__ == "0.1.0"
    root = Path(hplsv_client.__file__).parent
    assert (root / "py.typed").exists()


def test_the_readme_example_runs_against_a_server(server):
    """clients/python/examples/plan.py (which mypy --strict checks) prints a length and the 422's field."""
    example = Path(__file__).resolve().parents[1] / "examples" / "plan.py"
    out = subprocess.run([sys.executable, str(example), server], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].endswith(" m") and float(lines[0].split()[0]) > 3.0
    assert lines[1].startswith("422 params.w:")

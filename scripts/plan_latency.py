#!/usr/bin/env python3
"""Plan latency with and without a training job: p50/p99 of POST /v1/plan against a running
server, idle, then while a training job at the server's default caps runs (2 members of three
256-unit layers, 2M steps). Usage: scripts/plan_latency.py [BASE_URL] [N]; the admin token, if
the server has one, from $HPLSV_ADMIN_TOKEN. Loopback servers only."""
import json, os, sys, time, urllib.parse, urllib.request

base = sys.argv[1] if len(sys.argv) > 1 else "http://127.0.0.1:8080"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 300
scene = json.load(open("examples/demo-30x30.json"))
scene["planner"] = "hplsv"

if urllib.parse.urlparse(base).hostname not in ("127.0.0.1", "localhost", "::1"):
    sys.exit("plan_latency.py: loopback servers only")
auth = {"authorization": "Bearer " + os.environ["HPLSV_ADMIN_TOKEN"]} if os.environ.get("HPLSV_ADMIN_TOKEN") else {}

def post(path, body):
    req = urllib.request.Request(base + path, json.dumps(body).encode(), {"content-type": "application/json", **auth})
    with urllib.request.urlopen(req) as r:
        return r.status, json.loads(r.read()), {k.lower(): v for k, v in r.headers.items()}

def pct(times, q):
    t = sorted(times)
    return t[min(len(t) - 1, int(len(t) * q))]

def p99(times):
    return pct(times, 0.99)

def measure(label):
    times = []
    for k in range(n):
        scene["start"] = {"x": 1.5 + (k % 25), "y": 1.5 + (k * 7 % 13), "yaw": 0.0}
        t = time.perf_counter()
        post("/v1/plan", scene)
        times.append((time.perf_counter() - t) * 1e3)
    print(f"{label}: {n} plans, p50 {pct(times, 0.5):.2f} ms, p99 {p99(times):.2f} ms")
    return times

def wait_until_idle(loc):
    while True:
        with urllib.request.urlopen(base + loc) as r:
            if json.loads(r.read())["state"] != "running":
                return
        time.sleep(0.2)

measure("warm-up (cost map cached after the first)")
# idle before and after the job, pooled, so that drift of the machine shows on both sides
idle_times = measure("idle, before")
status, job, headers = post("/v1/train", {"scenario": "queue", "config": {
    "steps": 2_000_000, "ensemble": int(os.environ.get("ENSEMBLE", "2")),
    "dqn": {"hidden": [256, 256, 256]}, "id": f"latency-probe-{int(time.time())}"}})
assert status == 202, status
time.sleep(2)
busy_times = measure("during training")
req = urllib.request.Request(base + headers["location"], method="DELETE", headers=auth)
urllib.request.urlopen(req)
wait_until_idle(headers["location"])
idle_times += measure("idle, after")
idle, busy = p99(idle_times), p99(busy_times)
print(f"pooled idle p99 {idle:.2f} ms, during training p99 {busy:.2f} ms, ratio {busy / idle:.2f}")

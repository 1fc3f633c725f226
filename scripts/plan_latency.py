#!/usr/bin/env python3
"""Plan latency with and without a training job: p50/p99 of POST /v1/plan against a running
server, idle, then while POST /v1/train runs. Usage: scripts/plan_latency.py [BASE_URL] [N]."""
import json, sys, time, urllib.request

base = sys.argv[1] if len(sys.argv) > 1 else "http://127.0.0.1:8080"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 300
scene = json.load(open("examples/demo-30x30.json"))
scene["planner"] = "hplsv"

def post(path, body):
    req = urllib.request.Request(base + path, json.dumps(body).encode(), {"content-type": "application/json"})
    with urllib.request.urlopen(req) as r:
        return r.status, json.loads(r.read()), {k.lower(): v for k, v in r.headers.items()}

def measure(label):
    times = []
    for k in range(n):
        scene["start"] = {"x": 1.5 + (k % 25), "y": 1.5 + (k * 7 % 13), "yaw": 0.0}
        t = time.perf_counter()
        post("/v1/plan", scene)
        times.append((time.perf_counter() - t) * 1e3)
    times.sort()
    p50, p99 = times[len(times) // 2], times[int(len(times) * 0.99) - 1]
    print(f"{label}: {n} plans, p50 {p50:.2f} ms, p99 {p99:.2f} ms")
    return p99

measure("warm-up (cost map cached after the first)")
idle = measure("idle")
status, job, headers = post("/v1/train", {"scenario": "queue", "config": {"steps": 5_000_000, "id": f"latency-probe-{int(time.time())}"}})
assert status == 202, status
time.sleep(2)
busy = measure("during training")
req = urllib.request.Request(base + headers["location"], method="DELETE")
urllib.request.urlopen(req)
print(f"p99 ratio during training / idle: {busy / idle:.2f}")

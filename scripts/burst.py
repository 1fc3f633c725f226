#!/usr/bin/env python3
"""Load test of bounded work: many clients post large walled maps to a server on loopback whose
request timeout is shorter than the search; prints the statuses, the most plans that ever ran at
once (from /readyz), and the server's peak and final RSS (from /proc, so the server must run on
this machine).

  scripts/burst.py --url http://127.0.0.1:8080 --pid <server pid> [--clients 80] [--side 2048]

Loopback only: the script refuses any other host. Bounded: --clients × --rounds requests.
"""
import argparse
import http.client
import json
import threading
import time
import urllib.parse


def walled_map(side):
    """A free map with a wall across the middle and a gap at the far end: A* must flood most of
    it, so the search outlives any short request timeout."""
    data = bytearray(side * side)
    j = side // 2
    for i in range(side - 2):
        data[i + j * side] = 100
    cells = ",".join("100" if v else "0" for v in data)
    return (
        '{"map":{"width":%d,"height":%d,"resolution":0.05,"data":[%s]},'
        '"start":{"x":0.5,"y":0.5,"yaw":0},"goal":{"x":0.5,"y":%f},"planner":"astar"}'
        % (side, side, cells, side * 0.05 - 0.5)
    ).encode()


def rss_kib(pid):
    out = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            k, _, v = line.partition(":")
            if k in ("VmRSS", "VmHWM"):
                out[k] = int(v.split()[0])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", required=True)
    ap.add_argument("--pid", type=int, required=True)
    ap.add_argument("--clients", type=int, default=80)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--side", type=int, default=2048)
    a = ap.parse_args()
    u = urllib.parse.urlparse(a.url)
    if u.hostname not in ("127.0.0.1", "localhost", "::1"):
        raise SystemExit("burst.py: loopback addresses only")
    body = walled_map(a.side)
    statuses = {}
    lock = threading.Lock()
    peak_rss = [0]

    def client():
        for _ in range(a.rounds):
            c = http.client.HTTPConnection(u.hostname, u.port, timeout=120)
            try:
                try:
                    c.request("POST", "/v1/plan", body, {"content-type": "application/json"})
                except BrokenPipeError:
                    # the server answered (and closed) before reading the whole body: a request
                    # not admitted in time; its answer is still there to read
                    pass
                st = c.getresponse().status
            except Exception as e:  # a refused or reset connection is a result too
                st = type(e).__name__
            finally:
                c.close()
            with lock:
                statuses[st] = statuses.get(st, 0) + 1

    stop = [False]

    def watch():
        while not stop[0]:
            peak_rss[0] = max(peak_rss[0], rss_kib(a.pid)["VmRSS"])
            time.sleep(0.05)

    w = threading.Thread(target=watch)
    w.start()
    t0 = time.time()
    ts = [threading.Thread(target=client) for _ in range(a.clients)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    wall = time.time() - t0
    time.sleep(1.0)
    stop[0] = True
    w.join()
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.request("GET", "/readyz")
    ready = json.loads(c.getresponse().read())
    r = rss_kib(a.pid)
    print(json.dumps({
        "clients": a.clients, "rounds": a.rounds, "side": a.side, "body_bytes": len(body),
        "statuses": {str(k): v for k, v in statuses.items()}, "wall_s": round(wall, 2),
        "plans_running_peak": ready.get("plans_running_peak"), "plans_running_after": ready.get("plans_running"),
        "peak_rss_mib_sampled": round(peak_rss[0] / 1024), "vm_hwm_mib": round(r["VmHWM"] / 1024),
        "rss_after_mib": round(r["VmRSS"] / 1024),
    }))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Hostile load against a local hplsv server (loopback only, bounded in count and time), for
issue 39's targets: a small plan's and /healthz's latency from another address while bodies
stall (64 small ones, 4 with no length), while 2,200 requests from 10 addresses trickle their
bodies, while one client keeps 200 heavy plans queued; /healthz and answers while 150 clients
read a 2048² grid at once; the server's resident memory while 250 clients never read theirs.
Each attack reopens what the server closes, for as long as it is measured.

Usage: scripts/hostile.py http://127.0.0.1:PORT SERVER_PID   (needs h2load: apt-get install nghttp2-client)
Prints one Markdown row per situation (for docs/operations.md). The 2048² map is stored as
`hostile-big` first (PUT /v1/maps/hostile-big, from loopback: no token needed).
"""

import asyncio
import json
import select
import socket
import sys
import time
import urllib.parse
from pathlib import Path

BASE = sys.argv[1]
PID = int(sys.argv[2])
U = urllib.parse.urlparse(BASE)
HOST, PORT = U.hostname, U.port
assert HOST in ("127.0.0.1", "localhost"), "loopback only"
OTHER = "127.0.0.2"

SMALL = json.dumps({
    "map": {"width": 30, "height": 30, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}},
    "start": {"x": 2.5, "y": 2.5, "yaw": 0.0}, "goal": {"x": 15.5, "y": 15.5},
    "people": [{"x": 15.5, "y": 17.5, "yaw": 1.57}], "planner": "astar",
}).encode()
# 480 KB: a 600 × 400 map's cells written out
BIG = json.dumps({
    "map": {"width": 600, "height": 400, "resolution": 0.1, "origin": {"x": 0.0, "y": 0.0},
            "data": [0] * (600 * 400)},
    "start": {"x": 2.5, "y": 2.5, "yaw": 0.0}, "goal": {"x": 15.5, "y": 15.5},
    "planner": "astar",
}).encode()
# a heavy plan: across a free 1000² map at 0.05 m
HEAVY = json.dumps({
    "map": {"width": 1000, "height": 1000, "resolution": 0.05, "origin": {"x": 0.0, "y": 0.0}},
    "start": {"x": 1.0, "y": 1.0, "yaw": 0.0}, "goal": {"x": 48.0, "y": 47.0},
    "people": [{"x": 25.0, "y": 25.0, "yaw": 0.0}, {"x": 25.0, "y": 26.0, "yaw": 3.1}],
    "planner": "proxemic",
}).encode()


def post(body: bytes, path=b"/v1/plan") -> bytes:
    return (b"POST " + path + b" HTTP/1.1\r\nhost: x\r\nconnection: close\r\n"
            b"content-type: application/json\r\ncontent-length: %d\r\n\r\n" % len(body)) + body


HEALTHZ = b"GET /healthz HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n"


async def one(req: bytes, timeout=60.0, src=None) -> tuple[int, float]:
    t0 = time.perf_counter()
    try:
        r, w = await asyncio.wait_for(
            asyncio.open_connection(HOST, PORT, local_addr=(src, 0) if src else None), timeout)
        w.write(req)
        await w.drain()
        data = await asyncio.wait_for(r.read(), timeout)
        w.close()
        status = int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/") else 0
    except (OSError, asyncio.TimeoutError, ValueError, IndexError):
        status = 0
    return status, time.perf_counter() - t0


def q(v, p):
    return sorted(v)[min(len(v) - 1, int(p * len(v)))] * 1e3 if v else float("nan")


def probe_blocking(req: bytes, timeout=60.0) -> tuple[int, float]:
    """One request from OTHER on a blocking socket, in the probe process."""
    t0 = time.perf_counter()
    try:
        with socket.create_connection((HOST, PORT), timeout, source_address=(OTHER, 0)) as c:
            c.sendall(req)
            data = b""
            while chunk := c.recv(65536):
                data += chunk
        status = int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/") else 0
    except (OSError, ValueError, IndexError):
        status = 0
    return status, time.perf_counter() - t0


def probe_main(mode: str, big: bool):
    """The measuring client, in a process of its own so that the attackers' event loop (one
    Python thread driving thousands of connections) is not part of what it measures. `fixed`:
    100 /healthz then 40 small plans (and five 480 KB plans); `loop`: /healthz until stdin closes."""
    out = {"health": [], "plan": [], "big": []}
    if mode == "fixed":
        out["health"] = [probe_blocking(HEALTHZ) for _ in range(100)]
        out["plan"] = [probe_blocking(post(SMALL)) for _ in range(40)]
        if big:
            out["big"] = [probe_blocking(post(BIG)) for _ in range(5)]
    else:
        while not select.select([sys.stdin], [], [], 0)[0]:
            out["health"].append(probe_blocking(HEALTHZ))
    print(json.dumps(out), flush=True)


async def run_probe(mode="fixed", big=False, until=None) -> dict:
    """Start the probe process; for `loop`, close its stdin once `until` is done."""
    proc = await asyncio.create_subprocess_exec(
        sys.executable, __file__, BASE, str(PID), "--probe", mode, "big" if big else "small",
        stdin=asyncio.subprocess.PIPE, stdout=asyncio.subprocess.PIPE)
    if until is not None:
        await until
        proc.stdin.close()
    out, _ = await proc.communicate()
    return json.loads(out)


def probe_row(res: dict, big=False) -> str:
    ok_h = [t for s, t in res["health"] if s == 200]
    ok_p = [t for s, t in res["plan"] if s == 200]
    row = (f"{len(ok_h)}/{len(res['health'])} | {q(ok_h, .5):.2f} | {q(ok_h, .99):.2f} | "
           f"{len(ok_p)}/{len(res['plan'])} | {q(ok_p, .5):.2f} | {q(ok_p, .99):.2f}")
    if big:
        ok_b = [t for s, t in res["big"] if s == 200]
        row += f" | 480 KB plan {len(ok_b)}/5, max {max(ok_b) * 1e3 if ok_b else float('nan'):.0f} ms"
    return row


async def probe(big=False) -> str:
    return probe_row(await run_probe(big=big), big)


async def attack(n, make, stop: asyncio.Event, opened: list):
    """n tasks, each running `make(reader, writer)` on a connection, reopened when it ends."""
    async def task(k):
        while not stop.is_set():
            try:
                r, w = await asyncio.open_connection(HOST, PORT, local_addr=make.src(k))
            except OSError:
                await asyncio.sleep(0.05)
                continue
            opened[0] += 1
            try:
                await make(r, w, stop)
            except (OSError, asyncio.IncompleteReadError, ConnectionError):
                pass
            finally:
                w.close()
    return [asyncio.create_task(task(k)) for k in range(n)]


class Stalled:
    """A plan head declaring `length` (or chunked, for None) and one byte, then nothing."""
    def __init__(self, length):
        self.length = length

    def src(self, k):
        return None

    async def __call__(self, r, w, stop):
        if self.length is None:
            w.write(b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
                    b"transfer-encoding: chunked\r\n\r\n1\r\n{\r\n")
        else:
            w.write(b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
                    b"content-length: %d\r\n\r\n{" % self.length)
        await w.drain()
        # until the server closes it
        while await r.read(4096):
            pass


class Trickle:
    """From one of 10 addresses: a plan head, then one body byte every 2 s."""
    def src(self, k):
        return (f"127.0.0.{11 + k % 10}", 0)

    async def __call__(self, r, w, stop):
        w.write(b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
                b"content-length: 100000\r\n\r\n")
        await w.drain()
        while not stop.is_set():
            w.write(b" ")
            await w.drain()
            try:
                if not await asyncio.wait_for(r.read(4096), 2.0):
                    return
                return
            except asyncio.TimeoutError:
                pass


class Queue:
    """One client keeping heavy plans (or batches) queued: a new one whenever one is answered."""
    def __init__(self, req=None):
        self.req = req or post(HEAVY)

    def src(self, k):
        return None

    async def __call__(self, r, w, stop):
        w.write(self.req)
        await w.drain()
        await r.read()


async def h2_queue(n=200):
    """One HTTP/2 connection (h2load from nghttp2-client: prior knowledge, `n` streams at once
    on one connection) asking for `n` warehouse hplsv plans, again whenever they are all
    answered; the probe meanwhile. (curl 7.88's HTTP/2 fails every reuse of a prior-knowledge
    connection with "Error in the HTTP2 framing layer", so it cannot be the client here.)"""
    import re
    import tempfile
    body = json.dumps({**warehouse_scene(), "planner": "hplsv"})
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "plan.json").write_text(body)
        stop = asyncio.Event()
        runs, codes = [0], {"2xx": 0, "4xx": 0, "5xx": 0, "failed": 0}

        async def loop():
            while not stop.is_set():
                p = await asyncio.create_subprocess_exec(
                    "h2load", "-n", str(n), "-c", "1", "-m", str(n), "-d", f"{d}/plan.json",
                    "-H", "content-type: application/json", f"{BASE}/v1/plan",
                    stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.DEVNULL)
                try:
                    out, _ = await p.communicate()
                except asyncio.CancelledError:
                    p.kill()
                    await p.wait()
                    raise
                text = out.decode()
                if m := re.search(r"status codes: (\d+) 2xx, \d+ 3xx, (\d+) 4xx, (\d+) 5xx", text):
                    for k, v in zip(("2xx", "4xx", "5xx"), m.groups()):
                        codes[k] += int(v)
                if m := re.search(r"(\d+) failed", text):
                    codes["failed"] += int(m.group(1))
                runs[0] += 1
        task = asyncio.create_task(loop())
        await asyncio.sleep(3.0)
        row = await probe()
        stop.set()
        # the run under way ends with its plans (queued ones time out at their deadline)
        await asyncio.gather(task, return_exceptions=True)
    print(f"| one HTTP/2 connection keeping {n} warehouse hplsv plans queued | 1 a run "
          f"({runs[0]} runs; answers {codes}) | {row} |", flush=True)


async def situation(name, n, make, settle=1.0, big=False):
    stop = asyncio.Event()
    opened = [0]
    tasks = await attack(n, make, stop, opened)
    await asyncio.sleep(settle)
    row = await probe(big=big)
    stop.set()
    for t in tasks:
        t.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    print(f"| {name} | {opened[0]} | {row} |", flush=True)


def rss_mib() -> float:
    with open(f"/proc/{PID}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


async def store_map(name: str, yaml: bytes, pgm: bytes):
    """PUT a map_server pair as `name` (from loopback: no token needed)."""
    b = b"hplsvhostileboundary"
    body = (b"--" + b + b"\r\ncontent-disposition: form-data; name=\"yaml\"; filename=\"m.yaml\"\r\n\r\n"
            + yaml + b"\r\n--" + b + b"\r\ncontent-disposition: form-data; name=\"image\"; filename=\"%s.pgm\"\r\n"
            b"content-type: application/octet-stream\r\n\r\n" % name.encode() + pgm + b"\r\n--" + b + b"--\r\n")
    head = (b"PUT /v1/maps/%s HTTP/1.1\r\nhost: x\r\nconnection: close\r\n" % name.encode()
            + b"content-type: multipart/form-data; boundary=" + b + b"\r\ncontent-length: %d\r\n\r\n" % len(body))
    s, _ = await one(head + body)
    assert s in (200, 201), f"storing {name}: {s}"


async def store_big_map():
    side = 2048
    pgm = b"P5\n%d %d\n255\n" % (side, side) + bytes([254]) * (side * side)
    yaml = (b"image: hostile-big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            b"occupied_thresh: 0.65\nfree_thresh: 0.25\n")
    await store_map("hostile-big", yaml, pgm)


# Nav2's warehouse (1006 × 1674 at 0.03 m), stored as `hostile-warehouse`: the heavy plans and
# batches run on it, as in the figures.
NAV2 = Path(__file__).resolve().parent.parent / "examples/maps/nav2"


def warehouse_scene() -> dict:
    """The stored warehouse, a start and goal on free cells ~0.6 m clear of walls, far apart
    (the same pair every run), and a queue of 5 near the goal (as on the page)."""
    data = (NAV2 / "warehouse.pgm").read_bytes()
    head = data.split(b"\n", 4)
    w, h = map(int, head[2].split())
    img = head[4]
    res, ox, oy = 0.03, -15.1, -25.0
    clear = 20  # cells: 0.6 m

    def free(cx, cy):
        if not (clear <= cx < w - clear and clear <= cy < h - clear):
            return False
        # image rows run top to bottom; the map's y up
        for dy in range(-clear, clear + 1, 4):
            row = (h - 1 - (cy + dy)) * w
            if min(img[row + cx - clear: row + cx + clear + 1]) < 230:
                return False
        return True

    cands = [(cx, cy) for cy in range(clear, h - clear, 37) for cx in range(clear, w - clear, 37)
             if free(cx, cy)]
    a = min(cands, key=lambda c: c[0] + c[1])
    b = max(cands, key=lambda c: c[0] + c[1])
    to_m = lambda c: (ox + (c[0] + 0.5) * res, oy + (c[1] + 0.5) * res)
    (sx, sy), (gx, gy) = to_m(a), to_m(b)
    people = [{"x": gx - 0.6 * (i + 1), "y": gy, "yaw": 0.0} for i in range(5)]
    return {"map": {"name": "hostile-warehouse"}, "start": {"x": sx, "y": sy, "yaw": 0.0},
            "goal": {"x": gx - 0.3, "y": gy - 0.8}, "people": people}


async def store_warehouse():
    yaml = (NAV2 / "warehouse.yaml").read_bytes().replace(b"image: warehouse.pgm",
                                                          b"image: hostile-warehouse.pgm")
    await store_map("hostile-warehouse", yaml, (NAV2 / "warehouse.pgm").read_bytes())


GRID = b"GET /v1/maps/hostile-big/grid HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n"


async def grid_readers(n=150):
    """n clients reading the grid at once; /healthz from another address meanwhile."""
    reads = [asyncio.create_task(one(GRID, timeout=120)) for _ in range(n)]
    probed = await run_probe("loop", until=asyncio.gather(*reads))
    hs = [t if s == 200 else float("inf") for s, t in probed["health"]]
    res = [t.result() for t in reads]
    codes = {}
    for s, _ in res:
        codes[s] = codes.get(s, 0) + 1
    print(f"| {n} concurrent grid reads (2048²) | answers {codes} | /healthz p50 {q(hs, .5):.2f} ms, "
          f"p99 {q(hs, .99):.2f} ms, {len(hs)} probes |", flush=True)


async def non_readers(n=250, req=None, what="2048² grids", secs=15):
    """n clients (from 10 addresses) that ask for a large answer (the grid, unless `req`) and never
    read it; the server's RSS at its highest over `secs`."""
    base = rss_mib()
    conns = []
    for k in range(n):
        r, w = await asyncio.open_connection(HOST, PORT, local_addr=(f"127.0.0.{11 + k % 10}", 0))
        sock = w.get_extra_info("socket")
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        w.write(req or GRID)
        await w.drain()
        conns.append((r, w))
    peak = [base]

    async def sample():
        t_end = time.time() + secs
        while time.time() < t_end:
            peak[0] = max(peak[0], rss_mib())
            await asyncio.sleep(0.05)
    probed = await run_probe("loop", until=sample())
    peak = peak[0]
    hs = [t if s == 200 else float("inf") for s, t in probed["health"]]
    for _, w in conns:
        w.close()
    print(f"| {n} clients not reading {what} | RSS {base:.0f} → peak {peak:.0f} MiB | "
          f"/healthz p99 {q(hs, .99):.2f} ms |", flush=True)


async def main():
    print("| attack | connections opened | /healthz ok | p50 ms | p99 ms | small plan ok | p50 ms | p99 ms |")
    print("|---|---|---|---|---|---|---|---|", flush=True)
    print(f"| none (baseline) | 0 | {await probe(big=True)} |", flush=True)
    await situation("64 stalled 256 KiB plan bodies", 64, Stalled(262144))
    await situation("4 stalled chunked plan bodies", 4, Stalled(None), big=True)
    await situation("2,200 trickling bodies from 10 addresses", 2200, Trickle(), settle=5.0)
    await situation("one client keeping 200 heavy plans queued", 200, Queue(), settle=2.0)
    await store_warehouse()
    await h2_queue()
    batch = json.dumps({**warehouse_scene(), "plans": [
        {"planner": p, "include_cost_map": True} for p in ("astar", "proxemic", "oracle", "hplsv") * 2]})
    await situation("six heavy batches (8 warehouse plans with cost maps)", 6,
                    Queue(post(batch.encode(), b"/v1/plan/batch")), settle=3.0)
    print(f"| none (baseline, again) | 0 | {await probe()} |", flush=True)
    print()
    plan_cm = json.dumps({**warehouse_scene(), "planner": "astar", "include_cost_map": True})
    await non_readers(req=post(plan_cm.encode()), what="warehouse plans with cost maps", secs=30)
    await store_big_map()
    await grid_readers()
    await non_readers()


if len(sys.argv) > 3 and sys.argv[3] == "--probe":
    probe_main(sys.argv[4], sys.argv[5] == "big")
else:
    asyncio.run(main())

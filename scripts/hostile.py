#!/usr/bin/env python3
"""Hostile load against a local hplsv server (loopback only, bounded in count and time), for
issue 39's targets: a small plan's and /healthz's latency from another address while bodies
stall (64 small ones, 4 with no length), while 2,200 requests from 10 addresses trickle their
bodies, while one client keeps 200 heavy plans queued; /healthz and answers while 150 clients
read a 2048² grid at once; the server's resident memory while 250 clients never read theirs.
Each attack reopens what the server closes, for as long as it is measured.

Usage: scripts/hostile.py http://127.0.0.1:PORT SERVER_PID
Prints one Markdown row per situation (for docs/operations.md). The 2048² map is stored as
`hostile-big` first (PUT /v1/maps/hostile-big, from loopback: no token needed).
"""

import asyncio
import json
import sys
import time
import urllib.parse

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


async def probe(n_health=100, n_plan=40, big=False) -> str:
    hs = [await one(HEALTHZ, src=OTHER) for _ in range(n_health)]
    ps = [await one(post(SMALL), src=OTHER) for _ in range(n_plan)]
    ok_h = [t for s, t in hs if s == 200]
    ok_p = [t for s, t in ps if s == 200]
    row = (f"{len(ok_h)}/{n_health} | {q(ok_h, .5):.2f} | {q(ok_h, .99):.2f} | "
           f"{len(ok_p)}/{n_plan} | {q(ok_p, .5):.2f} | {q(ok_p, .99):.2f}")
    if big:
        bs = [await one(post(BIG), src=OTHER) for _ in range(5)]
        ok_b = [t for s, t in bs if s == 200]
        row += f" | 480 KB plan {len(ok_b)}/5, max {max(ok_b) * 1e3 if ok_b else float('nan'):.0f} ms"
    return row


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
    """One client keeping heavy plans queued: a new one whenever one is answered."""
    def src(self, k):
        return None

    async def __call__(self, r, w, stop):
        w.write(post(HEAVY))
        await w.drain()
        await r.read()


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


async def store_big_map():
    side = 2048
    pgm = b"P5\n%d %d\n255\n" % (side, side) + bytes([254]) * (side * side)
    yaml = (b"image: hostile-big.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            b"occupied_thresh: 0.65\nfree_thresh: 0.25\n")
    b = b"hplsvhostileboundary"
    body = (b"--" + b + b"\r\ncontent-disposition: form-data; name=\"yaml\"; filename=\"m.yaml\"\r\n\r\n"
            + yaml + b"\r\n--" + b + b"\r\ncontent-disposition: form-data; name=\"image\"; filename=\"hostile-big.pgm\"\r\n"
            b"content-type: application/octet-stream\r\n\r\n" + pgm + b"\r\n--" + b + b"--\r\n")
    head = (b"PUT /v1/maps/hostile-big HTTP/1.1\r\nhost: x\r\nconnection: close\r\n"
            b"content-type: multipart/form-data; boundary=" + b + b"\r\ncontent-length: %d\r\n\r\n" % len(body))
    s, _ = await one(head + body)
    assert s in (200, 201), f"storing the map: {s}"


GRID = b"GET /v1/maps/hostile-big/grid HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n"


async def grid_readers(n=150):
    """n clients reading the grid at once; /healthz from another address meanwhile."""
    reads = [asyncio.create_task(one(GRID, timeout=120)) for _ in range(n)]
    hs = []
    while not all(t.done() for t in reads):
        s, t = await one(HEALTHZ, src=OTHER)
        hs.append(t if s == 200 else float("inf"))
    res = [t.result() for t in reads]
    codes = {}
    for s, _ in res:
        codes[s] = codes.get(s, 0) + 1
    print(f"| {n} concurrent grid reads (2048²) | answers {codes} | /healthz p50 {q(hs, .5):.2f} ms, "
          f"p99 {q(hs, .99):.2f} ms, {len(hs)} probes |", flush=True)


async def non_readers(n=250):
    """n clients that ask for the grid and never read; the server's RSS at its highest."""
    base = rss_mib()
    conns = []
    for _ in range(n):
        r, w = await asyncio.open_connection(HOST, PORT)
        sock = w.get_extra_info("socket")
        import socket
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        w.write(GRID)
        await w.drain()
        conns.append((r, w))
    peak = base
    hs = []
    t_end = time.time() + 15
    while time.time() < t_end:
        peak = max(peak, rss_mib())
        s, t = await one(HEALTHZ, src=OTHER)
        hs.append(t if s == 200 else float("inf"))
        await asyncio.sleep(0.05)
    for _, w in conns:
        w.close()
    print(f"| {n} clients not reading 2048² grids | RSS {base:.0f} → peak {peak:.0f} MiB | "
          f"/healthz p99 {q(hs, .99):.2f} ms |", flush=True)


async def main():
    print("| attack | connections opened | /healthz ok | p50 ms | p99 ms | small plan ok | p50 ms | p99 ms |")
    print("|---|---|---|---|---|---|---|---|", flush=True)
    print(f"| none (baseline) | 0 | {await probe(big=True)} |", flush=True)
    await situation("64 stalled 256 KiB plan bodies", 64, Stalled(262144))
    await situation("4 stalled chunked plan bodies", 4, Stalled(None), big=True)
    await situation("2,200 trickling bodies from 10 addresses", 2200, Trickle(), settle=5.0)
    await situation("one client keeping 200 heavy plans queued", 200, Queue(), settle=2.0)
    print(f"| none (baseline, again) | 0 | {await probe()} |", flush=True)
    print()
    await store_big_map()
    await grid_readers()
    await non_readers()


asyncio.run(main())

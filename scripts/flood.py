#!/usr/bin/env python3
"""Connection-level load against a local hplsv server (loopback only, bounded in count and
time), for issue 25's targets: /healthz p99 and a small plan's latency while 2,000 idle HTTP/1
connections are held or reopened as they are closed, or 2,000 idle h2c connections answer
pings; a small plan's latency while 4 uploads announcing 32 MiB stall; /metrics' size after
requests with random methods and paths.

Usage: scripts/flood.py http://127.0.0.1:PORT [idle connections, default 2000]
Prints one Markdown row per situation (for docs/operations.md).

A flood of reopened connections keeps this process's event loop busy, which would time the
client rather than the server; those rows are measured with the flood and the probe in two
processes:
  scripts/flood.py URL 2000 storm reopen h1|h2 SECONDS   # the flood alone
  scripts/flood.py URL 0 probe [SOURCE ADDRESS]          # one row of probes
"""

import asyncio
import json
import random
import statistics
import string
import sys
import time
import urllib.parse

BASE = sys.argv[1]
IDLE = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
U = urllib.parse.urlparse(BASE)
# a second loopback address: another client, as the server sees it
OTHER = "127.0.0.2"
HOST, PORT = U.hostname, U.port
assert HOST in ("127.0.0.1", "localhost", "::1"), "loopback only"

PLAN = json.dumps({
    "map": {"width": 30, "height": 30, "resolution": 1.0, "origin": {"x": 0.0, "y": 0.0}},
    "start": {"x": 2.5, "y": 2.5, "yaw": 0.0},
    "goal": {"x": 15.5, "y": 15.5},
    "people": [{"x": 15.5, "y": 17.5, "yaw": 1.57}],
    "planner": "astar",
}).encode()


async def one(head: bytes, body: bytes = b"", timeout: float = 5.0, src=None) -> tuple[int, float]:
    """One request on a new connection (from source address `src`): (status, seconds); status 0
    when refused or timed out."""
    t0 = time.perf_counter()
    try:
        local = (src, 0) if src else None
        r, w = await asyncio.wait_for(asyncio.open_connection(HOST, PORT, local_addr=local), timeout)
        w.write(head + body)
        await w.drain()
        data = await asyncio.wait_for(r.read(), timeout)
        w.close()
        status = int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/") else 0
    except (OSError, asyncio.TimeoutError, ValueError, IndexError):
        status = 0
    return status, time.perf_counter() - t0


def healthz_head() -> bytes:
    return b"GET /healthz HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n"


def plan_head() -> bytes:
    return (b"POST /v1/plan HTTP/1.1\r\nhost: x\r\nconnection: close\r\n"
            b"content-type: application/json\r\ncontent-length: %d\r\n\r\n" % len(PLAN))


async def probe(n_health=200, n_plan=20, src=None) -> dict:
    hs = [await one(healthz_head(), src=src) for _ in range(n_health)]
    ps = [await one(plan_head(), PLAN, src=src) for _ in range(n_plan)]
    ok_h = [t for s, t in hs if s == 200]
    ok_p = [t for s, t in ps if s == 200]
    q = lambda v, p: sorted(v)[min(len(v) - 1, int(p * len(v)))] * 1e3 if v else float("nan")
    return {
        "healthz_ok": f"{len(ok_h)}/{n_health}",
        "healthz_p50": q(ok_h, 0.5), "healthz_p99": q(ok_h, 0.99),
        "healthz_max": max(ok_h) * 1e3 if ok_h else float("nan"),
        "plan_ok": f"{len(ok_p)}/{n_plan}",
        "plan_p50": q(ok_p, 0.5), "plan_max": max(ok_p) * 1e3 if ok_p else float("nan"),
    }


async def hold_idle(n, stop: asyncio.Event, reopen: bool, h2: bool, opened: list):
    """n connections that send nothing (or only the h2c preface, answering pings); with reopen,
    each closed one is opened again at once."""
    preface = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])

    async def conn():
        while not stop.is_set():
            try:
                r, w = await asyncio.open_connection(HOST, PORT)
            except OSError:
                await asyncio.sleep(0.05)
                continue
            opened[0] += 1
            try:
                if h2:
                    w.write(preface)
                    await w.drain()
                while not stop.is_set():
                    if h2:
                        hdr = await r.readexactly(9)
                        ln = int.from_bytes(hdr[:3], "big")
                        payload = await r.readexactly(ln) if ln else b""
                        if hdr[3] == 6 and not hdr[4] & 1:  # PING: answer it
                            w.write(bytes([0, 0, 8, 6, 1, 0, 0, 0, 0]) + payload)
                            await w.drain()
                        elif hdr[3] == 4 and not hdr[4] & 1:  # SETTINGS: acknowledge
                            w.write(bytes([0, 0, 0, 4, 1, 0, 0, 0, 0]))
                            await w.drain()
                    else:
                        if not await r.read(1024):
                            break
            except (OSError, asyncio.IncompleteReadError):
                pass
            finally:
                w.close()
            if not reopen:
                # held: a closed one stays closed (the server chose to close it)
                await stop.wait()
                return

    return [asyncio.create_task(conn()) for _ in range(n)]


async def situation(name, reopen=False, h2=False):
    stop = asyncio.Event()
    opened = [0]
    tasks = await hold_idle(IDLE, stop, reopen, h2, opened)
    # let the flood arrive: until every connection has been opened once
    t0 = time.monotonic()
    while opened[0] < IDLE and time.monotonic() - t0 < 30:
        await asyncio.sleep(0.05)
    same = await probe()
    other = await probe(src=OTHER)
    stop.set()
    for t in tasks:
        t.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    return [(name + ", probe from the flood's address", same, opened[0]),
            (name + f", probe from {OTHER}", other, opened[0])]


async def stalled():
    conns = []
    head = (b"POST /v1/plan HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\n"
            b"content-length: 33554432\r\n\r\n{")
    for _ in range(4):
        r, w = await asyncio.open_connection(HOST, PORT)
        w.write(head)
        await w.drain()
        conns.append(w)
    await asyncio.sleep(0.5)
    res = await probe(n_health=50, n_plan=20)
    for w in conns:
        w.close()
    return res


async def metrics_size() -> tuple[int, int]:
    async def size():
        r, w = await asyncio.open_connection(HOST, PORT)
        w.write(b"GET /metrics HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n")
        data = await r.read()
        w.close()
        return len(data.split(b"\r\n\r\n", 1)[1])
    before = await size()
    rng = random.Random(7)
    for _ in range(2000):
        m = "".join(rng.choices(string.ascii_uppercase, k=8)).encode()
        p = "/" + "".join(rng.choices(string.ascii_lowercase, k=12))
        await one(m + b" " + p.encode() + b" HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n")
    return before, await size()


def show(rows):
    for name, r, opened in rows:
        print(f"| {name} | {opened} | {r['healthz_ok']} | {r['healthz_p50']:.2f} | {r['healthz_p99']:.2f} | "
              f"{r['healthz_max']:.2f} | {r['plan_ok']} | {r['plan_p50']:.2f} | {r['plan_max']:.2f} |",
              flush=True)


async def main():
    print("| flood | opened | /healthz ok | p50 ms | p99 ms | max ms | plan ok | plan p50 ms | plan max ms |")
    print("|---|---|---|---|---|---|---|---|---|", flush=True)
    show([("none (baseline)", await probe(), 0)])
    show(await situation(f"{IDLE} idle HTTP/1, held"))
    show(await situation(f"{IDLE} idle h2c answering pings, held", h2=True))
    show([("4 stalled 32 MiB uploads", await stalled(), 4)])
    show([("none (baseline, again)", await probe(), 0)])
    b, a = await metrics_size()
    print(f"\n/metrics: {b} bytes before, {a} after 2,000 requests with random methods and paths")


async def storm(reopen: bool, h2: bool, secs: float):
    stop = asyncio.Event()
    opened = [0]
    tasks = await hold_idle(IDLE, stop, reopen, h2, opened)
    await asyncio.sleep(secs)
    stop.set()
    for t in tasks:
        t.cancel()
    await asyncio.gather(*tasks, return_exceptions=True)
    print(f"storm: {opened[0]} connections opened in {secs:.0f} s", file=sys.stderr)


if len(sys.argv) > 3 and sys.argv[3] == "storm":
    asyncio.run(storm(sys.argv[4] == "reopen", sys.argv[5] == "h2", float(sys.argv[6])))
elif len(sys.argv) > 3 and sys.argv[3] == "probe":
    src = sys.argv[4] if len(sys.argv) > 4 else None
    show([(f"probe from {src or HOST}", asyncio.run(probe(src=src)), 0)])
else:
    asyncio.run(main())

#!/usr/bin/env python3
"""kill -9 a local hplsv server at chosen moments of a training job's install, restart it on the
same models directory, and check what it finds (issue 39's crash-consistency target).

Each round starts `hplsv serve` on a copy of models/, asks for a small training job, watches the
models directory in a tight loop and kills the server the moment the install reaches the round's
target: (onnx-tmp) the ONNX's temporary file exists; (onnx-alone) the ONNX is renamed in and no
card yet; (card-tmp) the card's temporary file exists; (card-in) the card is renamed in and the
job's record still says running. A round whose job ends before its moment is seen is a miss and
is tried again (at most 4 tries a target). After each kill the server is restarted and must say:
the job `succeeded` exactly when its model is installed (card and ONNX, listed by GET /v1/models),
otherwise `interrupted` with neither file; no temporary file left in the models directory or the
job records.

Usage: scripts/crash_installs.py [--hplsv target/release/hplsv] [--rounds 20]
Loopback only; every server is stopped at the end. Prints one line per round and a summary.
"""

import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGETS = ["onnx-tmp", "onnx-alone", "card-tmp", "card-in"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def call(port, method, path, body=None):
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", method=method,
                                 data=json.dumps(body).encode() if body is not None else None,
                                 headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def start(hplsv, models, port):
    env = dict(os.environ, RUST_LOG="warn")
    p = subprocess.Popen([hplsv, "serve", "--addr", f"127.0.0.1:{port}", "--models-dir", str(models)],
                         env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t_end = time.time() + 60
    while time.time() < t_end:
        try:
            if call(port, "GET", "/healthz")[0] == 200:
                return p
        except OSError:
            pass
        time.sleep(0.05)
    p.kill()
    raise SystemExit("the server did not start")


def temporaries(models: Path) -> list[str]:
    out = []
    for d in (models, models / ".jobs"):
        if d.is_dir():
            out += [f"{d.name}/{n}" for n in os.listdir(d)
                    if n.startswith(".") and (".tmp-" in n or n.endswith(".tmp"))]
    return out


def record_state(models: Path, job: str):
    try:
        return json.loads((models / ".jobs" / f"{job}.json").read_text())["state"]
    except (OSError, ValueError, KeyError):
        return None


def reached(target, names, model, models, job):
    if target == "onnx-tmp":
        return any(n.startswith(f".{model}.onnx.tmp-") for n in names)
    if target == "onnx-alone":
        return f"{model}.onnx" in names and f"{model}.json" not in names
    if target == "card-tmp":
        return any(n.startswith(f".{model}.json.tmp-") for n in names)
    return f"{model}.json" in names and record_state(models, job) == "running"


def round_(hplsv, models, target, seed):
    port = free_port()
    p = start(hplsv, models, port)
    try:
        # a wider network than the tests' tiny one: a larger ONNX, so the install's steps
        # last long enough to be seen from here
        cfg = {"steps": 600, "scenes": {"cells": [12, 20]},
               "dqn": {"hidden": [256, 256], "warmup": 100, "buffer": 1000}}
        s, h, b = call(port, "POST", "/v1/train", {"scenario": "queue", "seed": seed, "config": cfg})
        assert s == 202, (s, b)
        job = h["location"].rsplit("/", 1)[1]
        model = None
        while model is None:
            st = json.loads(call(port, "GET", f"/v1/train/{job}")[2])
            model = st.get("model_id")
        hit = False
        t_end = time.time() + 300
        while time.time() < t_end:
            names = os.listdir(models)
            if reached(target, names, model, models, job):
                os.kill(p.pid, signal.SIGKILL)
                hit = True
                break
            if record_state(models, job) in ("succeeded", "failed", "cancelled"):
                break
        p.wait()
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    if not hit:
        return None
    # restart on the same directory and look
    port = free_port()
    p = start(hplsv, models, port)
    try:
        state = json.loads(call(port, "GET", f"/v1/train/{job}")[2])["state"]
        listed = any(m["card"]["id"] == model for m in json.loads(call(port, "GET", "/v1/models")[2])["models"])
    finally:
        p.send_signal(signal.SIGTERM)
        p.wait()
    card, onnx = (models / f"{model}.json").exists(), (models / f"{model}.onnx").exists()
    left = temporaries(models)
    ok = ((state == "succeeded" and card and onnx and listed)
          or (state == "interrupted" and not card and not onnx and not listed)) and not left
    return {"target": target, "job": job, "model": model, "state": state, "card": card,
            "onnx": onnx, "listed": listed, "temporaries": left, "consistent": ok}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hplsv", default=str(ROOT / "target/release/hplsv"))
    ap.add_argument("--rounds", type=int, default=20)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        models = Path(d) / "models"
        shutil.copytree(ROOT / "models", models)
        results, misses = [], 0
        for k in range(a.rounds):
            target = TARGETS[k % len(TARGETS)]
            for attempt in range(4):
                r = round_(a.hplsv, models, target, seed=1000 + 10 * k + attempt)
                if r is not None:
                    break
                misses += 1
            if r is None:
                print(f"round {k}: {target}: not seen in 4 tries", flush=True)
                continue
            results.append(r)
            print(f"round {k}: {target}: after restart {r['state']}, card {r['card']}, onnx {r['onnx']}, "
                  f"listed {r['listed']}, temporaries {r['temporaries']} -> "
                  f"{'consistent' if r['consistent'] else 'INCONSISTENT'}", flush=True)
        bad = [r for r in results if not r["consistent"]]
        by = {t: sum(1 for r in results if r["target"] == t) for t in TARGETS}
        states = {s: sum(1 for r in results if r["state"] == s) for s in ("succeeded", "interrupted")}
        print(f"\n{len(results)} kills {by} ({misses} rounds missed their moment and were run again); "
              f"after restart {states}; inconsistent {len(bad)}; "
              f"temporaries left {sum(len(r['temporaries']) for r in results)}")
        raise SystemExit(1 if bad or len(results) < a.rounds else 0)


if __name__ == "__main__":
    main()

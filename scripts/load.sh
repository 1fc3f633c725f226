#!/usr/bin/env bash
# HTTP load bench against a local server (loopback only, bounded in time): plans/s, p50 and p99
# for astar and hplsv on the demo, warm (the same scene every request: cached) and with moving
# people (every request's people moved within ±5 cm: nothing cached), at 1, 16 and 64 clients;
# then the same plans in-process on the same cores (`cargo bench --bench plan -- throughput`),
# and /healthz latency while a 2048² plan runs. Installs wrk (Debian) if missing.
#
# Usage: scripts/load.sh [seconds per run, default 8]. Prints Markdown rows for docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
SECS="${1:-8}"

if ! command -v wrk >/dev/null; then
  echo "installing wrk" >&2
  apt-get install -y -qq wrk >/dev/null
fi
./scripts/setup-ort.sh >/dev/null
export ORT_DYLIB_PATH="$PWD/.ort/libonnxruntime.so"
cargo build -q --release --bin hplsv

WORK="$(mktemp -d)"
PORT=$((20000 + RANDOM % 20000))
URL="http://127.0.0.1:$PORT"
RUST_LOG=warn ./target/release/hplsv serve --addr "127.0.0.1:$PORT" >"$WORK/server.log" 2>&1 &
SERVER=$!
trap 'kill $SERVER 2>/dev/null || true; rm -rf "$WORK"' EXIT
for _ in $(seq 100); do
  curl -sf "$URL/readyz" >/dev/null && break
  sleep 0.1
done
curl -sf "$URL/readyz" >/dev/null || { cat "$WORK/server.log"; exit 1; }

# the demo of GET /v1/scenes/demo: 30×30 at 1 m, two people above the goal
cat >"$WORK/plan.lua" <<'LUA'
local planner = os.getenv("PLANNER")
local moving = os.getenv("MOVING") == "1"
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
local function body(dx1, dy1, dx2, dy2)
  return string.format(
    '{"map":{"width":30,"height":30,"resolution":1.0,"origin":{"x":0.0,"y":0.0}},' ..
    '"start":{"x":1.5,"y":1.5,"yaw":0.0},"goal":{"x":15.5,"y":15.5},' ..
    '"people":[{"x":%.4f,"y":%.4f,"yaw":1.5707963},{"x":%.4f,"y":%.4f,"yaw":1.5707963}],' ..
    '"planner":"%s"}', 15.5 + dx1, 17.5 + dy1, 15.5 + dx2, 19.5 + dy2, planner)
end
-- requests are formatted up front: formatting one per request in Lua made wrk, not the server,
-- the bottleneck. Moving people: 40,000 scenes per wrk thread, each thread seeded
-- apart, more than a run plans (a repeated scene would be a cache hit)
local function jitter() return math.random() * 0.1 - 0.05 end
local reqs = {}
local threads = 0
function setup(thread)
  threads = threads + 1
  thread:set("id", threads)
end
function init(args)
  math.randomseed((id or 1) * 7919)
  for i = 1, (moving and 40000 or 0) do
    reqs[i] = wrk.format(nil, "/v1/plan", nil, body(jitter(), jitter(), jitter(), jitter()))
  end
end
-- warm: one static request, which wrk sends without calling into Lua at all
wrk.path = "/v1/plan"
wrk.body = body(0, 0, 0, 0)
if moving then
  local n = 0
  request = function()
    n = n % #reqs + 1
    return reqs[n]
  end
end
done = function(summary, latency, requests)
  io.write(string.format("RESULT %.1f %.3f %.3f %d %d\n",
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000,
    summary.errors.status + summary.errors.connect + summary.errors.read + summary.errors.write
      + summary.errors.timeout, summary.requests))
end
LUA

echo "| case | plans/s | p50 | p99 | notes |"
echo "|---|---|---|---|---|"
for planner in astar hplsv; do
  for moving in 0 1; do
    for clients in 1 16 64; do
      threads=$((clients < 2 ? 1 : 2))
      out="$(PLANNER=$planner MOVING=$moving wrk -t"$threads" -c"$clients" -d"${SECS}s" \
        --timeout 10s -s "$WORK/plan.lua" "$URL" | grep '^RESULT')"
      read -r _ rps p50 p99 errors total <<<"$out"
      label="warm"
      [ "$moving" = 1 ] && label="people moving"
      echo "| HTTP demo 30×30, $planner, $label, $clients clients | $rps | $p50 ms | $p99 ms | $total requests in ${SECS} s, $errors errors |"
    done
  done
done

# the same plans in-process on the same cores
cargo bench -q --bench plan -- throughput 2>/dev/null | grep '^| in-process' || true

# /healthz while a 2048² plan runs: a walled-in goal, so the search floods the whole map
python3 - "$WORK/big.json" <<'PY'
import json, sys
n = 2048
data = bytearray(n * n)
gi, gj = n - 20, n - 20
for d in range(-3, 4):
    for (i, j) in [(gi + d, gj - 3), (gi + d, gj + 3), (gi - 3, gj + d), (gi + 3, gj + d)]:
        data[i + j * n] = 100
req = {"map": {"width": n, "height": n, "resolution": 0.05, "origin": {"x": 0, "y": 0},
               "data": list(data)},
       "start": {"x": 1.0, "y": 1.0, "yaw": 0}, "goal": {"x": (gi + 0.5) * 0.05, "y": (gj + 0.5) * 0.05},
       "planner": "astar", "params": {"timeout_ms": 30000, "max_expansions": 50000000}}
open(sys.argv[1], "w").write(json.dumps(req))
PY
cat >"$WORK/health.lua" <<'LUA'
done = function(summary, latency, requests)
  io.write(string.format("RESULT %.3f %.3f %.3f %d\n", latency:percentile(50) / 1000,
    latency:percentile(99) / 1000, latency.max / 1000, summary.requests))
end
LUA
t0=$(date +%s.%N)
curl -s -o "$WORK/big.out" -w '%{http_code} %{time_total}\n' -H 'Content-Type: application/json' \
  --data-binary @"$WORK/big.json" "$URL/v1/plan" >"$WORK/big.status" &
BIG=$!
sleep 0.2
out="$(wrk -t1 -c1 -d"${SECS}s" -s "$WORK/health.lua" "$URL/healthz" | grep '^RESULT')"
wait $BIG || true
read -r _ p50 p99 max total <<<"$out"
read -r code took <"$WORK/big.status"
echo "| /healthz during a 2048² plan | | $p50 ms | $p99 ms | max $max ms over $total probes; the plan answered $code in ${took} s |"

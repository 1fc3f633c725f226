#!/usr/bin/env bash
# Builds the container image from the Dockerfile and smoke-tests it as deploy/ runs it (read-only
# root, no capabilities, no privilege escalation): /readyz 200 with the bundled model and ONNX
# Runtime, the demo planned with hplsv. Needs a container engine (a Docker daemon, or podman)
# and the base images' registry; where the machine has neither it says why and builds nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
engine=
if docker info >/dev/null 2>&1; then
  engine=docker
elif command -v podman >/dev/null && podman info >/dev/null 2>&1; then
  engine=podman
fi
if [ -z "$engine" ]; then
  why=$(docker info 2>&1 | grep -m1 -i 'cannot connect' || true)
  [ -n "$why" ] || why="no docker or podman installed"
  echo "image.sh: not built: no container engine here ($why)"
  exit 0
fi
base=$(sed -n 's/^FROM \([^ ]*\).*/\1/p' Dockerfile | head -1)
if ! $engine pull -q "$base" >/dev/null 2>&1 && ! $engine image inspect "$base" >/dev/null 2>&1; then
  echo "image.sh: not built: the base image $base cannot be pulled from here"
  exit 0
fi
tag=hplsv:image-test
$engine build -q -t "$tag" . >/dev/null
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
cid=$($engine run -d --rm -p "127.0.0.1:$port:8080" --read-only --tmpfs /tmp --cap-drop ALL \
  --security-opt no-new-privileges "$tag")
trap '$engine stop "$cid" >/dev/null 2>&1 || true' EXIT
for _ in $(seq 300); do
  [ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/readyz")" = 200 ] && break
  sleep 0.2
done
curl -fsS "http://127.0.0.1:$port/readyz" | python3 -c 'import json,sys; r=json.load(sys.stdin); assert r["status"]=="ready", r'
curl -fsS -H 'content-type: application/json' -X POST "http://127.0.0.1:$port/v1/plan" \
  -d "$(python3 -c 'import json; d=json.load(open("examples/demo-30x30.json")); d["planner"]="hplsv"; print(json.dumps(d))')" \
  | python3 -c 'import json,sys; r=json.load(sys.stdin); assert r["found"] and r["violations"]==0, r'
echo "image.sh: $engine built $tag; it runs read-only without capabilities, is ready and plans with hplsv"

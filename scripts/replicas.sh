#!/usr/bin/env bash
# The deployment of deploy/compose.yaml on loopback, without containers: a trainer and two plan
# replicas sharing one models directory behind nginx (Debian's) with deploy/nginx.conf, its
# upstream names pointed at 127.0.0.1 ports. Trains a small model through nginx, then checks that
# both replicas serve it (and a stored map) without a restart, and that plans were spread.
#   HPLSV_BIN=target/debug/hplsv scripts/replicas.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${HPLSV_BIN:-target/debug/hplsv}"
if ! command -v nginx >/dev/null && [ ! -x /usr/sbin/nginx ]; then
  echo "replicas.sh: installing nginx from Debian" >&2
  apt-get install -y -qq nginx-light >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq nginx-light >/dev/null; }
fi
nginx_bin=$(command -v nginx || echo /usr/sbin/nginx)
work=$(mktemp -d)
# start() runs in $(…), a subshell, so the servers' pids go to a file, not to a variable
cleanup() {
  if [ -f "$work/pids" ]; then
    while read -r p; do kill "$p" 2>/dev/null || true; done <"$work/pids"
  fi
  [ -f "$work/nginx.pid" ] && kill "$(cat "$work/nginx.pid")" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
mkdir "$work/models"
cp models/*.json models/*.onnx models/DEFAULT "$work/models/"
token=replicas-test-token-0123456789
start() { # name, extra args...
  local name=$1; shift
  HPLSV_ADMIN_TOKEN=$token "$bin" serve --addr 127.0.0.1:0 --models-dir "$work/models" \
    --frontend-dir frontend --models-poll-ms 300 "$@" >"$work/$name.out" 2>"$work/$name.log" &
  echo $! >>"$work/pids"
  for _ in $(seq 600); do grep -q "listening on" "$work/$name.out" 2>/dev/null && break; sleep 0.1; done
  sed -n 's|^hplsv listening on http://||p' "$work/$name.out"
}
trainer=$(start trainer --max-training-jobs 1 --max-train-steps 2000 --training-priority normal)
p1=$(start planner-1 --max-training-jobs 0)
p2=$(start planner-2 --max-training-jobs 0)
[ -n "$trainer" ] && [ -n "$p1" ] && [ -n "$p2" ] || { echo "replicas.sh: a server did not start" >&2; cat "$work"/*.log >&2; exit 1; }
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
sed -e "s/planner-1:8080/$p1/; s/planner-2:8080/$p2/; s/trainer:8080/$trainer/; s/listen 8080;/listen 127.0.0.1:$port;/" \
  deploy/nginx.conf >"$work/site.conf"
cat >"$work/nginx.conf" <<CONF
pid $work/nginx.pid;
error_log $work/nginx-error.log warn;
events {}
http {
  access_log $work/nginx-access.log;
  client_body_temp_path $work/body;
  proxy_temp_path $work/proxy;
  include $work/site.conf;
}
CONF
"$nginx_bin" -c "$work/nginx.conf" -t 2>"$work/nginx-t.log" || { cat "$work/nginx-t.log" >&2; exit 1; }
"$nginx_bin" -c "$work/nginx.conf"
base="http://127.0.0.1:$port"
for _ in $(seq 600); do curl -fsS "$base/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
auth=(-H "Authorization: Bearer $token")

# training through nginx lands on the trainer; the job is followed there too
job=$(curl -fsS "${auth[@]}" -H 'content-type: application/json' -X POST "$base/v1/train" \
  -d '{"scenario": "queue", "config": {"steps": 300, "scenes": {"cells": [12, 20]}, "dqn": {"hidden": [16], "warmup": 100, "buffer": 1000}}}')
id=$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["id"])' "$job")
# a deadline for a job that hangs (10 minutes), not for one on a busy machine
for _ in $(seq 3000); do
  state=$(curl -fsS "$base/v1/train/$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])')
  [ "$state" != running ] && break
  sleep 0.2
done
[ "$state" = succeeded ] || { echo "replicas.sh: training ended $state" >&2; exit 1; }
model=$(curl -fsS "$base/v1/train/$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["model_id"])')

# both plan replicas pick it up by themselves
for p in "$p1" "$p2"; do
  for _ in $(seq 600); do curl -fsS "http://$p/v1/models/$model" >/dev/null 2>&1 && break; sleep 0.1; done
  curl -fsS "http://$p/v1/models/$model" >/dev/null || { echo "replicas.sh: $p never saw $model" >&2; exit 1; }
done
# a map stored through nginx is planned on by whichever replica answers
printf 'P5\n8 8\n255\n' >"$work/m.pgm"; head -c 64 /dev/zero | tr '\0' '\376' >>"$work/m.pgm"
printf 'image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n' >"$work/m.yaml"
curl -fsS "${auth[@]}" -X PUT "$base/v1/maps/yard" -F "yaml=@$work/m.yaml" -F "image=@$work/m.pgm" >/dev/null
plan=$(printf '{"map": {"name": "yard"}, "start": {"x": 0.25, "y": 0.25, "yaw": 0}, "goal": {"x": 3.75, "y": 3.75}, "planner": "hplsv", "model": "%s"}' "$model")
for k in $(seq 20); do
  out=$(curl -fsS -H 'content-type: application/json' -H "x-request-id: replicas-$k" -X POST "$base/v1/plan" -d "$plan")
  python3 -c 'import json,sys; r=json.loads(sys.argv[1]); assert r["found"] and r["model"]==sys.argv[2], r' "$out" "$model"
done
served() { curl -fsS "http://$1/metrics" | sed -n 's/^hplsv_plans_total{planner="hplsv",outcome="found"} //p'; }
n1=$(served "$p1"); n2=$(served "$p2")
echo "replicas.sh: plans served: planner-1 ${n1:-0}, planner-2 ${n2:-0} (of 20 through nginx)"
[ "${n1:-0}" -gt 0 ] && [ "${n2:-0}" -gt 0 ] || { echo "replicas.sh: nginx did not spread the plans" >&2; exit 1; }
grep -q 'replicas-7' "$work/planner-1.log" "$work/planner-2.log" || { echo "replicas.sh: the request id did not reach a replica's log" >&2; exit 1; }
echo "replicas.sh: trained through nginx, served by both replicas without a restart"

# a replica that cannot plan with hplsv (no ONNX Runtime: 503) hands its plans to the other:
# planner-2 is replaced on its port by a server without the runtime
kill "$(sed -n 3p "$work/pids")"
for _ in $(seq 600); do curl -fsS "http://$p2/healthz" >/dev/null 2>&1 || break; sleep 0.1; done
HPLSV_ADMIN_TOKEN=$token "$bin" serve --addr "$p2" --models-dir "$work/models" \
  --ort-dylib "$work/no-libonnxruntime.so" --frontend-dir frontend --max-training-jobs 0 >"$work/degraded.out" 2>"$work/degraded.log" &
echo $! >>"$work/pids"
for _ in $(seq 600); do grep -q "listening on" "$work/degraded.out" 2>/dev/null && break; sleep 0.1; done
code=$(curl -s -o /dev/null -w '%{http_code}' "http://$p2/readyz")
[ "$code" = 503 ] || { echo "replicas.sh: a replica without ONNX Runtime answers /readyz $code, not 503" >&2; exit 1; }
code=$(curl -s -o /dev/null -w '%{http_code}' -H 'content-type: application/json' -X POST "http://$p2/v1/plan" -d "$plan")
[ "$code" = 503 ] || { echo "replicas.sh: the degraded replica planned hplsv ($code)" >&2; exit 1; }
for k in $(seq 10); do
  curl -fsS -H 'content-type: application/json' -X POST "$base/v1/plan" -d "$plan" >/dev/null \
    || { echo "replicas.sh: a plan through nginx failed while one replica could not take it" >&2; exit 1; }
done
# the retry was exercised: the degraded replica refused some of them, and nginx passed them on
refused=$(grep -c 'status=503' "$work/degraded.log" || true)
[ "${refused:-0}" -gt 2 ] || { echo "replicas.sh: no plan reached the degraded replica (${refused:-0} refused): the retry went untested" >&2; exit 1; }
echo "replicas.sh: 10 of 10 plans through nginx answered with one replica degraded (it refused $((refused - 2)) of them, nginx passed them on)"
# every server and nginx stop with the script: none is left behind
cleanup_dir=$work
trap - EXIT
cleanup
# the event: every server has exited (SIGTERM lets requests finish: up to 30 s by design)
for _ in $(seq 600); do
  pgrep -f -- "--models-dir $cleanup_dir/models" >/dev/null || break
  sleep 0.1
done
if pgrep -f -- "--models-dir $cleanup_dir/models" >/dev/null; then
  echo "replicas.sh: a server outlived the script" >&2
  pkill -f -- "--models-dir $cleanup_dir/models" || true
  exit 1
fi

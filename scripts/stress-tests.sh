#!/usr/bin/env bash
# Runs the tests over and over on a loaded machine, to show they hold whatever the speed:
# the whole `cargo test` N times, then tests/connections.rs alone CONN times (default 5 N) and
# tests/e2e.rs alone N times, each with two busy loops beside it taking the cores. A failing
# run's output is kept in target/stress/; a summary closes the run, and the exit status is
# non-zero if any run failed.
#   scripts/stress-tests.sh 10          # 10 full runs, 50 of connections, 10 of e2e
#   CONN=20 scripts/stress-tests.sh 3
#   BUSY=0 scripts/stress-tests.sh 5    # without the busy loops
set -uo pipefail
cd "$(dirname "$0")/.."
n=${1:-10}
conn=${CONN:-$((5 * n))}
busy=${BUSY:-2}
case "$n$conn$busy" in *[!0-9]*) echo "usage: scripts/stress-tests.sh N (a whole number)" >&2; exit 2 ;; esac

./scripts/setup-ort.sh || exit 1
export ORT_DYLIB_PATH="$PWD/.ort/libonnxruntime.so"
out=target/stress
mkdir -p "$out"
rm -f "$out"/*.log

echo "stress: building the tests once"
cargo test --locked --no-run -q 2>&1 | tail -n 3 || exit 1

loops=()
stop_loops() {
  for p in "${loops[@]}"; do kill "$p" 2>/dev/null || true; done
  loops=()
}
trap stop_loops EXIT
for _ in $(seq "$busy"); do
  # a process of its own that spins: it competes for a core like any other work would
  bash -c 'while :; do :; done' &
  loops+=($!)
done
echo "stress: $busy busy loops beside the tests (pids ${loops[*]:-none})"

declare -A runs fails
# one NAME ARGS...: one run of cargo test ARGS; its output is kept if it fails
one() {
  local name=$1; shift
  local k=$((${runs[$name]:-0} + 1))
  runs[$name]=$k
  local log="$out/$name-$k.log"
  local t0=$SECONDS
  if cargo test --locked --no-fail-fast "$@" >"$log" 2>&1; then
    rm -f "$log"
    echo "stress: $name run $k ok ($((SECONDS - t0)) s)"
  else
    fails[$name]=$((${fails[$name]:-0} + 1))
    echo "stress: $name run $k FAILED ($((SECONDS - t0)) s), output in $log:"
    grep -E '^(test .* FAILED|---- |thread .* panicked|error)' "$log" | head -n 20 | sed 's/^/  /'
  fi
}

for _ in $(seq "$n"); do one full; done
for _ in $(seq "$conn"); do one connections --test connections; done
for _ in $(seq "$n"); do one e2e --test e2e; done
stop_loops

echo
echo "== stress summary ($busy busy loops)"
total_fail=0
total_runs=0
for name in full connections e2e; do
  r=${runs[$name]:-0}
  f=${fails[$name]:-0}
  total_runs=$((total_runs + r))
  total_fail=$((total_fail + f))
  printf '%-12s %3d runs, %d failed\n' "$name" "$r" "$f"
done
echo "runs: $((total_runs - total_fail)) passed, $total_fail failed"
[ "$total_fail" -eq 0 ]

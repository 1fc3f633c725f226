#!/usr/bin/env bash
# Fuzzes every operation of a real server against its own OpenAPI document with Schemathesis
# (pinned, pip-installed into .tools/st), all checks on; fails on any failure or on fewer than
# MIN_CASES generated requests. The server runs on loopback with a scratch copy of models/ and
# a small training cap, so the fuzzer's training jobs stay short and nothing shipped changes.
#   HPLSV_BIN=target/debug/hplsv scripts/schemathesis.sh
set -euo pipefail
cd "$(dirname "$0")/.."

ST_VERSION="${ST_VERSION:-4.32.5}"
MIN_CASES="${MIN_CASES:-1000}"
bin="${HPLSV_BIN:-target/debug/hplsv}"
venv=.tools/st
if [ ! -x "$venv/bin/st" ] || [ "$("$venv/bin/st" --version 2>/dev/null)" != "st, version $ST_VERSION" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "schemathesis==$ST_VERSION"
fi

work=$(mktemp -d)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
mkdir "$work/models"
cp models/*.json models/*.onnx models/DEFAULT "$work/models/"
"$bin" serve --addr 127.0.0.1:0 --models-dir "$work/models" --frontend-dir frontend \
  --max-train-steps 20000 >"$work/stdout" 2>"$work/server.log" &
server_pid=$!
# a deadline for a server that never starts (a minute), not a measure of how fast it does
for _ in $(seq 600); do
  grep -q "listening on" "$work/stdout" 2>/dev/null && break
  sleep 0.1
done
base=$(sed -n 's/^hplsv listening on //p' "$work/stdout")
[ -n "$base" ] || { echo "schemathesis.sh: the server did not start" >&2; cat "$work/server.log" >&2; exit 1; }

# a fixed seed: the same cases on every run, so a failure reproduces; one worker, because
# hypothesis's lambda-source parsing races under Python 3.11 threads (an internal error seen once).
# use_after_free is excluded (here: `--checks all` overrides the config file): DELETE /v1/train/{job}
# cancels, and the cancelled job stays readable by design (see schemathesis.toml)
st="$PWD/$venv/bin/st"
run() { # name, then st's extra arguments; runs in the current directory
  local name=$1; shift
  "$st" run "$base/openapi.json" --url "$base" --checks all --max-examples 80 --workers 1 \
    --seed 20261213 --no-color "$@" | tee "$work/st-$name.out"
  local cases
  cases=$(sed -n 's/^ *\([0-9][0-9]*\) generated.*/\1/p' "$work/st-$name.out" | tail -n 1)
  if [ -z "$cases" ] || [ "$cases" -lt "$MIN_CASES" ]; then
    echo "schemathesis.sh ($name): only ${cases:-0} requests generated; at least $MIN_CASES are required" >&2
    exit 1
  fi
  echo "schemathesis.sh ($name): $cases requests, no failures"
}
# with the repository's schemathesis.toml
run config --exclude-checks use_after_free
# and with no config at all (from a directory without it): every check with its defaults but
# two that fail there by design (docs/operations.md): positive_data_acceptance, on what JSON
# Schema cannot say (a goal off the map, a buffer smaller than the batch, a YAML part that is
# not map_server's: 4 of 4,661 cases on 2026-12-22), and use_after_free (a cancelled job stays
# readable); the config above keeps the first on with those statuses allowed
(cd "$work" && run bare --exclude-checks positive_data_acceptance,use_after_free)
if grep -q "panicked" "$work/server.log"; then
  echo "schemathesis.sh: the server panicked:" >&2
  grep -B2 -A8 "panicked" "$work/server.log" >&2
  exit 1
fi
echo "schemathesis.sh: both runs without failures"

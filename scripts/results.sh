#!/usr/bin/env bash
# Runs every `hplsv eval` that docs/results.md reports and prints its tables: the reporting
# seeds 201-203 (100 cases per set) and 104 (50), each with the shipped defaults, the one-model
# variants (mixed-v2; mixed-v1 on 201-202), the zone-reading ablation, and h_s switched off on
# seed 201. Usage: scripts/results.sh OUT_DIR (the JSON files are kept there). About 8 minutes
# on a 2-core machine; run ./scripts/setup-ort.sh first.
set -euo pipefail
out=${1:?usage: scripts/results.sh OUT_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
bin=$root/target/release/hplsv
export ORT_DYLIB_PATH=${ORT_DYLIB_PATH:-$root/.ort/libonnxruntime.so}
ev() { "$bin" eval --models-dir "$root/models" "$@" >/dev/null; }
for seed in 201 202 203; do
  ev --seed $seed --per-set 100 --json "$out/F$seed.json"
  ev --seed $seed --per-set 100 --planners astar,oracle,hplsv --model mixed-v2 --json "$out/M$seed.json"
  "$bin" eval --seed $seed --per-set 100 --planners astar,oracle,hplsv \
    --models-dir "$root/models/ablations" --model queue-v5-zone --json "$out/abl$seed.json" >/dev/null
done
for seed in 201 202; do
  ev --seed $seed --per-set 100 --planners astar,oracle,hplsv --model mixed-v1 --json "$out/V$seed.json"
done
ev --seed 104 --per-set 50 --planners astar,oracle,hplsv --json "$out/F104.json"
ev --seed 201 --per-set 100 --planners astar,oracle,hplsv --k-thresh 1 --json "$out/K201.json"
python3 "$root/scripts/results_summary.py" "$out"

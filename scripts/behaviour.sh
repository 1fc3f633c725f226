#!/usr/bin/env bash
# Records what the product does, to compare two builds (a refactor must not change it):
# every training config in models/ trained for a few steps (ONNX bytes), and `hplsv eval` on
# the reporting seeds 201-203 (every planner, 30 cases per set) without its timings.
# Usage: scripts/behaviour.sh OUT_DIR [STEPS]; then `diff -r DIR_A DIR_B`.
# About 10 minutes on a 2-core machine; run ./scripts/setup-ort.sh first.
set -euo pipefail
out=${1:?usage: scripts/behaviour.sh OUT_DIR [STEPS]}
steps=${2:-20000}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out/models"
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
bin=$root/target/release/hplsv
export ORT_DYLIB_PATH=${ORT_DYLIB_PATH:-$root/.ort/libonnxruntime.so}
for cfg in "$root"/models/*.toml; do
  id=$(basename "$cfg" .toml)
  "$bin" train --config "$cfg" --steps "$steps" --id "chk-$id" --out "$out/models" >/dev/null
done
(cd "$out/models" && sha256sum ./*.onnx > ../onnx.sha256)
for seed in 201 202 203; do
  "$bin" eval --models-dir "$root/models" --seed $seed --per-set 30 --json "$out/eval$seed.json" >/dev/null
  "$bin" eval --models-dir "$root/models" --seed $seed --per-set 30 --model mixed-v2 \
    --planners astar,oracle,hplsv --json "$out/mixed$seed.json" >/dev/null
done
# timings differ run to run: drop them
python3 - "$out" <<'PY'
import json, pathlib, sys
for p in pathlib.Path(sys.argv[1]).glob("*.json"):
    rows = json.loads(p.read_text())
    for r in rows:
        r.pop("mean_ms", None)
    p.with_suffix(".figures").write_text(json.dumps(rows, indent=1, sort_keys=True))
    p.unlink()
PY
rm -rf "$out/models"
echo "recorded in $out"

#!/usr/bin/env bash
# Builds and runs the server with the models in models/ (extra arguments go to `hplsv serve`,
# e.g. --addr 0.0.0.0:8080). Installs ONNX Runtime from PyPI first if it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup-ort.sh
export ORT_DYLIB_PATH="$PWD/.ort/libonnxruntime.so"
exec cargo run --release --locked -- serve "$@"

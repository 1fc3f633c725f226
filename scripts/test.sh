#!/usr/bin/env bash
# Runs every check and test of the project: formatting, lints, unit, integration and
# end-to-end tests. Installs what it needs first (ONNX Runtime from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/setup-ort.sh
export ORT_DYLIB_PATH="$PWD/.ort/libonnxruntime.so"

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy (all targets, warnings are errors)"
cargo clippy --all-targets --locked -- -D warnings
echo "== cargo test (benches are built by clippy above and run with cargo bench)"
cargo test --locked

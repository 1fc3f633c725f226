#!/usr/bin/env bash
# Runs every check and test of the project: formatting, lints, unit, integration and
# end-to-end tests, a Schemathesis run against the OpenAPI document, and the page in headless
# chromium, the generated clients, and the replicas behind nginx. Installs what it needs first
# (ONNX Runtime, Schemathesis and the client generator from PyPI, chromium and nginx from
# Debian, playwright-core, Spectral and the TypeScript tools from npm).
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

cargo build --locked --bin hplsv
echo "== schemathesis: every operation fuzzed against the OpenAPI document, all checks"
HPLSV_BIN="$PWD/target/debug/hplsv" ./scripts/schemathesis.sh

echo "== clients: Spectral, the TypeScript and Python clients generated from the document and used"
HPLSV_BIN="$PWD/target/debug/hplsv" ./scripts/clients.sh

echo "== replicas: a trainer and two plan replicas on one models dir behind nginx (deploy/nginx.conf)"
HPLSV_BIN="$PWD/target/debug/hplsv" ./scripts/replicas.sh

echo "== browser tests (Debian chromium + playwright-core against a real server)"
./scripts/setup-browser.sh
HPLSV_BIN="$PWD/target/debug/hplsv" HPLSV_SCREENSHOTS="$PWD/target/screenshots" \
  node --test --test-concurrency=1 tests/browser/page.test.mjs
echo "== screenshots of the page: target/screenshots/"

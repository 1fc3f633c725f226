#!/usr/bin/env bash
# Runs every check and test of the project: formatting, lints, unit, integration and
# end-to-end tests, a Schemathesis run against the OpenAPI document, and the page in headless
# chromium, the generated clients, and the replicas behind nginx. Installs what it needs first
# (ONNX Runtime, Schemathesis, the client generator and Cyclone DDS from PyPI, chromium and
# nginx from Debian, playwright-core, Spectral and the TypeScript tools from npm).
#
# Every stage runs even when one before it failed (and `cargo test --no-fail-fast` runs every
# test binary), so one failure does not hide the others; a summary of the stages closes the
# run, and the exit status is non-zero if any failed.
set -uo pipefail
cd "$(dirname "$0")/.."

results=()
failed=0
# stage NAME COMMAND...: runs one stage, remembers how it went and how long it took
stage() {
  local name=$1; shift
  echo "== $name"
  local t0=$SECONDS
  if "$@"; then
    results+=("ok      $(printf '%4d' $((SECONDS - t0))) s  $name")
  else
    local rc=$?
    results+=("FAILED  $(printf '%4d' $((SECONDS - t0))) s  $name (exit $rc)")
    failed=$((failed + 1))
  fi
}

summary() {
  echo
  echo "== summary"
  printf '%s\n' "${results[@]}"
  echo "stages: $((${#results[@]} - failed)) passed, $failed failed"
}

# without ONNX Runtime nothing below can run: that one stops the run at once
./scripts/setup-ort.sh || { echo "test.sh: ONNX Runtime could not be installed" >&2; exit 1; }
export ORT_DYLIB_PATH="$PWD/.ort/libonnxruntime.so"
bin="$PWD/target/debug/hplsv"

stage "cargo fmt --check" cargo fmt --all -- --check
stage "cargo clippy (all targets, warnings are errors)" \
  cargo clippy --all-targets --locked -- -D warnings
# benches are built by clippy above and run with cargo bench
stage "cargo test (every test binary, however many fail)" cargo test --locked --no-fail-fast
# the binary cargo test built (target/debug/hplsv, with the test build's features): a plain
# `cargo build` unifies features without the dev-dependencies and compiled hyper, axum and the
# crate a second time (337 s on a loaded machine) for the same program
stage "the binary the scripts below start (cargo test's build of it)" \
  cargo test --locked --no-run -q
stage "schemathesis: every operation fuzzed against the OpenAPI document, all checks" \
  env HPLSV_BIN="$bin" ./scripts/schemathesis.sh
stage "clients: Spectral, the TypeScript and Python clients generated from the document and used" \
  env HPLSV_BIN="$bin" ./scripts/clients.sh
stage "replicas: a trainer and two plan replicas on one models dir behind nginx (deploy/nginx.conf)" \
  env HPLSV_BIN="$bin" ./scripts/replicas.sh
stage "deployment files: Kubernetes schemas, the restricted Pod Security Standard, compose limits" \
  ./scripts/deploy-check.sh
stage "container image: built and smoke-tested where a container engine runs (else why not)" \
  ./scripts/image.sh
stage "ros: the ROS 2 node against a Cyclone DDS robot (tests/ros), in a network namespace" \
  env HPLSV_BIN="$bin" ./scripts/ros.sh
stage "browser setup (Debian chromium + playwright-core)" ./scripts/setup-browser.sh
stage "browser tests against a real server (screenshots: target/screenshots/)" \
  env HPLSV_BIN="$bin" HPLSV_SCREENSHOTS="$PWD/target/screenshots" \
  node --test --test-concurrency=1 tests/browser/page.test.mjs

summary
[ "$failed" -eq 0 ]

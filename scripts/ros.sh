#!/usr/bin/env bash
# The ROS 2 node against Eclipse Cyclone DDS (tests/ros): installs cyclonedds, rosbags and
# pytest from PyPI into .tools/ros, then runs the robot's tests in a network namespace of
# their own (loopback only, so no DDS traffic, multicast or not, reaches the machine's
# interfaces). Where namespaces cannot be made, both sides are still pinned to 127.0.0.1 with
# multicast off. HPLSV_BIN names the binary (default target/debug/hplsv).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${HPLSV_BIN:-$PWD/target/debug/hplsv}
[ -x "$bin" ] || { echo "ros.sh: no binary at $bin (cargo build first)" >&2; exit 1; }
CYCLONEDDS_VERSION=11.0.1
ROSBAGS_VERSION=0.11.9
venv=.tools/ros
if ! "$venv/bin/pip" show cyclonedds 2>/dev/null | grep -q "^Version: $CYCLONEDDS_VERSION$" \
   || ! "$venv/bin/pip" show rosbags 2>/dev/null | grep -q "^Version: $ROSBAGS_VERSION$" \
   || ! "$venv/bin/pip" show pytest >/dev/null 2>&1; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "cyclonedds==$CYCLONEDDS_VERSION" \
    "rosbags==$ROSBAGS_VERSION" "pytest==8.4.2"
fi
export HPLSV_BIN="$bin" ORT_DYLIB_PATH="${ORT_DYLIB_PATH:-$PWD/.ort/libonnxruntime.so}"
run=("$venv/bin/pytest" -q -s -p no:cacheprovider tests/ros "$@")
if unshare -n true 2>/dev/null; then
  exec unshare -n bash -c 'ip link set lo mtu 1500 up && exec "$@"' _ "${run[@]}"
fi
echo "ros.sh: no network namespace here; running on loopback with multicast off" >&2
exec "${run[@]}"

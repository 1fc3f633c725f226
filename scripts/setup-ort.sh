#!/usr/bin/env bash
# Installs libonnxruntime.so into .ort/ from the onnxruntime wheel on PyPI (ort's load-dynamic
# needs it at run time; ort itself downloads nothing). Idempotent: does nothing when present.
set -euo pipefail
cd "$(dirname "$0")/.."

# ort 2.0.0-rc.15 speaks the ONNX Runtime 1.31 API
ORT_VERSION="${ORT_VERSION:-1.31.1}"
dest=.ort
lib="$dest/libonnxruntime.so"
if [ -f "$lib" ] && [ -f "$dest/VERSION" ] && [ "$(cat "$dest/VERSION")" = "$ORT_VERSION" ]; then
  exit 0
fi
py=$(command -v python3 || command -v python) || { echo "setup-ort: python3 with pip is needed" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "setup-ort: fetching onnxruntime==$ORT_VERSION from PyPI" >&2
"$py" -m pip download --quiet --no-deps --only-binary=:all: -d "$tmp" "onnxruntime==$ORT_VERSION"
wheel=$(ls "$tmp"/onnxruntime-*.whl | head -n 1)
mkdir -p "$dest"
"$py" - "$wheel" "$dest" <<'PY'
import sys, zipfile, os, shutil
wheel, dest = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(wheel) as z:
    names = [n for n in z.namelist() if os.path.basename(n).startswith("libonnxruntime.so")]
    if not names:
        sys.exit("setup-ort: no libonnxruntime.so in " + wheel)
    src = sorted(names, key=len)[-1]
    tmp = os.path.join(dest, ".libonnxruntime.so.part")
    with z.open(src) as f, open(tmp, "wb") as out:
        shutil.copyfileobj(f, out)
    os.replace(tmp, os.path.join(dest, "libonnxruntime.so"))
PY
echo "$ORT_VERSION" > "$dest/VERSION"
echo "setup-ort: installed $lib (ONNX Runtime $ORT_VERSION)" >&2

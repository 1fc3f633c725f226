"""The real hplsv server every client test talks to."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def server():
    bin_ = os.environ.get("HPLSV_BIN", str(ROOT / "target" / "debug" / "hplsv"))
    work = Path(tempfile.mkdtemp())
    models = work / "models"
    models.mkdir()
    for f in ROOT.joinpath("models").iterdir():
        if f.suffix in (".json", ".onnx") or f.name == "DEFAULT":
            shutil.copy(f, models)
    env = dict(os.environ, ORT_DYLIB_PATH=str(ROOT / ".ort" / "libonnxruntime.so"), RUST_LOG="warn")
    p = subprocess.Popen(
        [bin_, "serve", "--addr", "127.0.0.1:0", "--models-dir", str(models), "--frontend-dir", "/nonexistent", "--max-train-steps", "2000", "--training-priority", "normal"],
        stdout=subprocess.PIPE,
        env=env,
        text=True,
    )
    line = p.stdout.readline()
    assert line.startswith("hplsv listening on "), line
    yield line.split("listening on ")[1].strip()
    p.terminate()
    p.wait(60)
    shutil.rmtree(work)

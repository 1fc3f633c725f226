#!/usr/bin/env python3
"""Cheaper-inference variants of shipped models, for `hplsv eval` to judge (issue 24, item 2).

Writes into OUT (a scratch models directory: a copy of models/ plus the variants) for each
model given:
  <scenario>-i8<version>   ONNX Runtime's dynamic int8 quantization (per tensor)
  <scenario>-pc<version>   the same, per channel
  <scenario>-f16<version>  weights in float16, inputs and outputs kept float32
  <scenario>-m0<version>   ensemble member 0 alone (no minimum over the two DQNs)
each with a card copied from the original (its id, ONNX file and digest changed), then prints
the per-row inference time of every variant next to the original's on one thread (Gaussian
rows; the time does not depend on the values), and the original's at batch sizes 16–4096.

Needs `pip install onnxruntime==$(cat .ort/VERSION) onnx onnxconverter-common`. Then, e.g.:

  python3 scripts/inference_variants.py /tmp/variants queue-v9 groups-v1 walkers-v4
  hplsv eval --models-dir /tmp/variants --seed 7 --per-set 40 --planners oracle,hplsv \
      --default-model queue-i8v9,groups-i8v1,walkers-i8v4 --json /tmp/i8.json
"""

import hashlib
import json
import pathlib
import shutil
import sys
import time

import numpy as np
import onnx
import onnxruntime as ort
from onnxruntime.quantization import QuantType, quantize_dynamic

MODELS = pathlib.Path(__file__).resolve().parent.parent / "models"


def card_for(src_id: str, variant: str, out: pathlib.Path) -> str:
    """Writes the variant's card beside its ONNX file; returns its id."""
    scenario, version = src_id.rsplit("-", 1)
    vid = f"{scenario}-{variant}{version}"
    card = json.loads((MODELS / f"{src_id}.json").read_text())
    card["id"] = vid
    card["onnx"] = f"{vid}.onnx"
    card["onnx_sha256"] = hashlib.sha256((out / f"{vid}.onnx").read_bytes()).hexdigest()
    (out / f"{vid}.json").write_text(json.dumps(card, indent=2))
    return vid


def member(src: pathlib.Path, prefix: str) -> onnx.ModelProto:
    """The graph of one ensemble member (nodes named `<prefix>_…`) writing the model's output."""
    g = onnx.load(src)
    out_name = g.graph.output[0].name
    nodes = [n for n in g.graph.node if n.name.startswith(prefix + "_")]
    if not nodes:
        raise SystemExit(f"{src}: no nodes named {prefix}_*")
    nodes[-1].output[0] = out_name
    del g.graph.node[:]
    g.graph.node.extend(nodes)
    used = {i for n in nodes for i in n.input}
    inits = [t for t in g.graph.initializer if t.name in used]
    del g.graph.initializer[:]
    g.graph.initializer.extend(inits)
    onnx.checker.check_model(g)
    return g


def f32_output(g: onnx.ModelProto) -> onnx.ModelProto:
    """The model contract's output is f32: the converter leaves the final Min in f16, so it is
    cast back."""
    out = g.graph.output[0]
    if out.type.tensor_type.elem_type == onnx.TensorProto.FLOAT:
        return g
    inner = out.name + "_f16"
    for n in g.graph.node:
        n.output[:] = [inner if o == out.name else o for o in n.output]
    g.graph.node.append(onnx.helper.make_node("Cast", [inner], [out.name], to=onnx.TensorProto.FLOAT))
    out.type.tensor_type.elem_type = onnx.TensorProto.FLOAT
    onnx.checker.check_model(g)
    return g


def variants(src_id: str, out: pathlib.Path) -> dict:
    src = MODELS / f"{src_id}.onnx"
    scenario, version = src_id.rsplit("-", 1)
    path = lambda v: out / f"{scenario}-{v}{version}.onnx"  # noqa: E731
    quantize_dynamic(src, path("i8"), weight_type=QuantType.QInt8)
    quantize_dynamic(src, path("pc"), weight_type=QuantType.QInt8, per_channel=True)
    from onnxconverter_common import float16

    onnx.save(f32_output(float16.convert_float_to_float16(onnx.load(src), keep_io_types=True)), path("f16"))
    onnx.save(member(src, "m0"), path("m0"))
    return {v: card_for(src_id, v, out) for v in ["i8", "pc", "f16", "m0"]}


def per_row_us(session: ort.InferenceSession, x: np.ndarray) -> float:
    """Best of three half-second runs, microseconds per row."""
    name = session.get_inputs()[0].name
    best = float("inf")
    for _ in range(3):
        t, n = time.perf_counter(), 0
        while time.perf_counter() - t < 0.5:
            session.run(None, {name: x})
            n += 1
        best = min(best, (time.perf_counter() - t) / n / len(x) * 1e6)
    return best


def main() -> None:
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    out = pathlib.Path(sys.argv[1])
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(MODELS, out)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    rng = np.random.default_rng(0)
    for src_id in sys.argv[2:]:
        made = variants(src_id, out)
        base = ort.InferenceSession(MODELS / f"{src_id}.onnx", opts)
        dim = base.get_inputs()[0].shape[1]
        x = rng.normal(size=(128, dim)).astype(np.float32)
        ref = base.run(None, {base.get_inputs()[0].name: x})[0]
        print(f"{src_id}: {per_row_us(base, x):.2f} µs/row (128-row batches, one thread)")
        # what batching tiles across the frontier could buy: a tile is 4×4 cells × 8 headings
        by_batch = []
        for rows in [16, 32, 64, 128, 256, 512, 1024, 4096]:
            xb = rng.normal(size=(rows, dim)).astype(np.float32)
            by_batch.append(f"{rows}: {per_row_us(base, xb):.2f}")
        print("  µs/row by batch rows: " + ", ".join(by_batch))
        for v, vid in made.items():
            s = ort.InferenceSession(out / f"{vid}.onnx", opts)
            y = s.run(None, {s.get_inputs()[0].name: x})[0]
            print(f"  {vid}: {per_row_us(s, x):.2f} µs/row, mean |ΔQ| {np.abs(y - ref).mean():.4f}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""What one row per cell would cost (issue 24, item 2), before anything is trained: ONNX Runtime's
time a row for untrained networks of the shipped shape (two members, the minimum exported) with
today's inputs and outputs (one row per (cell, heading), 4 Q-values) and with a cell's (the 9
points' blocks in one row, 8 headings × 4 actions out), on one thread. Quality needs training;
this is only the cost side. Needs `pip install onnxruntime==$(cat .ort/VERSION) onnx numpy`.

Usage: python3 scripts/cell_rows_cost.py
"""
import time

import numpy as np
import onnxruntime as ort
from onnx import TensorProto, helper, numpy_helper


def net(din, hidden, dout, members=2, seed=0):
    rng = np.random.default_rng(seed)
    nodes, inits, outs = [], [], []
    for m in range(members):
        prev, dims = "obs", [din] + hidden + [dout]
        for k in range(len(dims) - 1):
            w = (rng.normal(size=(dims[k], dims[k + 1])) * 0.05).astype(np.float32)
            b = np.zeros(dims[k + 1], np.float32)
            wn, bn = f"m{m}_w{k}", f"m{m}_b{k}"
            inits += [numpy_helper.from_array(w, wn), numpy_helper.from_array(b, bn)]
            o = f"m{m}_g{k}"
            nodes.append(helper.make_node("Gemm", [prev, wn, bn], [o]))
            if k < len(dims) - 2:
                nodes.append(helper.make_node("Relu", [o], [o + "r"]))
                o += "r"
            prev = o
        outs.append(prev)
    nodes.append(helper.make_node("Min", outs, ["q"]))
    g = helper.make_graph(
        nodes,
        "n",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["N", din])],
        [helper.make_tensor_value_info("q", TensorProto.FLOAT, ["N", dout])],
        inits,
    )
    model = helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    return model


def per_row_us(model, din, rows):
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    s = ort.InferenceSession(model.SerializeToString(), opts)
    x = np.random.default_rng(1).normal(size=(rows, din)).astype(np.float32)
    best = float("inf")
    for _ in range(3):
        t, n = time.perf_counter(), 0
        while time.perf_counter() - t < 0.4:
            s.run(None, {"obs": x})
            n += 1
        best = min(best, (time.perf_counter() - t) / n / rows * 1e6)
    return best


# (what, inputs, hidden, outputs, rows a 4×4 tile hands the network)
CASES = [
    ("state row, people-ego v1 (today)", 140, [128, 128], 4, 128),
    ("state row, people-ego v4 (today)", 221, [128, 128], 4, 128),
    ("cell row, v1's blocks for 9 points", 220, [128, 128], 32, 16),
    ("cell row, v4's blocks for 9 points", 415, [128, 128], 32, 16),
    ("cell row, v4's blocks, 256 wide", 415, [256, 256], 32, 16),
]

if __name__ == "__main__":
    for what, din, hidden, dout, rows in CASES:
        us = per_row_us(net(din, hidden, dout), din, rows)
        state = us if dout == 4 else us / 8
        print(f"{what}: D = {din}, hidden {hidden}, {dout} out: {us:.2f} µs a row, {state:.2f} µs a (cell, heading)")

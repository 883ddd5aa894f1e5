#!/usr/bin/python3
"""Checks an exported policy graph with Debian's python3-onnx and evaluates it.

usage: onnx_reference.py MODEL.onnx OBSERVATIONS.txt OUT.txt

onnx.checker.check_model (full check, shape inference included) must accept the model. Debian's
onnx 1.12 has no onnx.reference evaluator, so the graph is run by the small numpy interpreter below,
which implements the ONNX operator semantics of the ops the exporter uses (Sub, Div, Clip, Gemm,
Tanh), node by node from the parsed graph. OBSERVATIONS.txt: one observation per line; OUT.txt gets
one action mean per line (repr precision). Exit status 1 with a message on any problem.
"""
import sys

import numpy as np
import onnx
from onnx import numpy_helper


def gemm(inputs, attrs):
    a, b = inputs[0], inputs[1]
    if attrs.get("transA", 0):
        a = a.T
    if attrs.get("transB", 0):
        b = b.T
    y = attrs.get("alpha", 1.0) * (a @ b)
    if len(inputs) > 2:
        y = y + attrs.get("beta", 1.0) * inputs[2]
    return y


OPS = {
    "Sub": lambda i, a: i[0] - i[1],
    "Div": lambda i, a: i[0] / i[1],
    "Clip": lambda i, a: np.minimum(np.maximum(i[0], i[1]), i[2]),
    "Gemm": gemm,
    "Tanh": lambda i, a: np.tanh(i[0]),
}


def run(model, x):
    values = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    values[model.graph.input[0].name] = x
    for n in model.graph.node:
        if n.op_type not in OPS:
            raise ValueError("operator %s is not one this check knows" % n.op_type)
        attrs = {a.name: onnx.helper.get_attribute_value(a) for a in n.attribute}
        values[n.output[0]] = OPS[n.op_type]([values[i] for i in n.input], attrs)
    return values[model.graph.output[0].name]


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 1
    model = onnx.load(sys.argv[1])
    onnx.checker.check_model(model, full_check=True)
    inferred = onnx.shape_inference.infer_shapes(model, strict_mode=True)
    out_type = inferred.graph.output[0].type.tensor_type
    if out_type.elem_type != onnx.TensorProto.DOUBLE:
        raise ValueError("the output is not double")
    x = np.loadtxt(sys.argv[2], ndmin=2, dtype=np.float64)
    y = run(model, x)
    if y.dtype != np.float64 or y.shape[0] != x.shape[0]:
        raise ValueError("unexpected output %s %s" % (y.dtype, y.shape))
    with open(sys.argv[3], "w") as f:
        for row in y:
            f.write(" ".join(repr(float(v)) for v in row) + "\n")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # a clear message for the calling test
        print("onnx_reference.py: %s" % e, file=sys.stderr)
        sys.exit(1)

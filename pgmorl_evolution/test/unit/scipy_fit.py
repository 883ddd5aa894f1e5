#!/usr/bin/python3
"""Second method for the prediction-model fit test: scipy's least_squares (method 'trf', the
solver of the PGMORL authors' implementation) on data sets written by test_prediction.cpp.

Input lines:  n x_1..x_n y_1..y_n s_1..s_n   (weight component, improvement, importance)
Output lines: cost A a b c                   (scipy's cost = sum C^2 (sqrt(1 + (r/C)^2) - 1))

The model, residuals, bounds, start and loss follow pgmorl_evolution/prediction.h: residual
r_i = s_i (A tanh(a (x_i - b) / 2) + c - y_i), evaluated through exp as the authors do, soft_l1
with f_scale 20, start (1, 1, 1, 1) and bounds A in [0, clip(max y - min y, 1, 500)], a in
[0.1, 20], b in [-5, 5], c in [-500, 500].
"""
import sys

import numpy as np
from scipy.optimize import least_squares


def fit(x, y, s):
    # the model in the exponential form the PGMORL authors evaluate it in: (e^z - 1) / (e^z + 1)
    # is tanh(z / 2), but where tanh saturates to 1 its a and b derivatives stay tiny instead of 0,
    # and the solver's steps depend on that (pgmorl_evolution/src/core/trf_fit.cpp)
    def residuals(p):
        A, a, b, c = p
        e = np.exp(a * (x - b))
        return s * (A * (e - 1.0) / (e + 1.0) + c - y)

    def jacobian(p):
        A, a, b, c = p
        e = np.exp(a * (x - b))
        dt = 2.0 * e / (e + 1.0) ** 2
        return np.stack([s * (e - 1.0) / (e + 1.0), s * A * (x - b) * dt, -s * A * a * dt, s], axis=1)

    hi_A = float(np.clip(y.max() - y.min(), 1.0, 500.0))
    res = least_squares(residuals, np.ones(4), jac=jacobian, loss="soft_l1", f_scale=20.0,
                        bounds=([0.0, 0.1, -5.0, -500.0], [hi_A, 20.0, 5.0, 500.0]))
    return res.cost, res.x


def main():
    src = open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin
    out = open(sys.argv[2], "w") if len(sys.argv) > 2 else sys.stdout
    for line in src:
        v = line.split()
        if not v:
            continue
        n = int(v[0])
        data = np.array([float(t) for t in v[1:]])
        if data.size != 3 * n:
            sys.exit("scipy_fit.py: a line has %d values after n = %d, expected %d" % (data.size, n, 3 * n))
        cost, p = fit(data[:n], data[n:2 * n], data[2 * n:])
        out.write("%.17g %.17g %.17g %.17g %.17g\n" % (cost, p[0], p[1], p[2], p[3]))


if __name__ == "__main__":
    main()

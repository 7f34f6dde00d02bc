#!/usr/bin/python3
"""The baseline of bench_trainer: scikit-learn GaussianProcessRegressor fits of the training sets it wrote.

Each set (CSV: inputs..., y; '# lower' and '# upper' lines give the input box) is scaled to the unit box as the
C++ fits scale it, y standardised, and fitted with ConstantKernel * RBF (anisotropic) + a fixed WhiteKernel
nugget, length-scale bounds from the theta bounds (l = 1 / sqrt(2 theta)), n_restarts_optimizer = starts - 1.
The sets are fitted on 2 worker processes (the C++ side uses 2 threads). Prints the wall time in seconds.
"""
import argparse
import glob
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def fit(path, starts, theta_lo, theta_hi):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    with open(path) as f:
        lower = np.array([float(v) for v in f.readline().split()[2:]])
        upper = np.array([float(v) for v in f.readline().split()[2:]])
    data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    x = (data[:, :-1] - lower) / (upper - lower)
    y = data[:, -1]
    y = (y - y.mean()) / (y.std() or 1.0)
    d = x.shape[1]
    l_lo, l_hi = 1 / math.sqrt(2 * theta_hi), 1 / math.sqrt(2 * theta_lo)
    kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(np.full(d, 0.5), (l_lo, l_hi)) + WhiteKernel(1e-8, "fixed")
    GaussianProcessRegressor(kernel, n_restarts_optimizer=max(0, starts - 1), random_state=0).fit(x, y)
    return len(y)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--starts", type=int, default=4)
    p.add_argument("--theta", type=float, nargs=2, default=(1e-3, 1e2))
    a = p.parse_args()
    sets = sorted(glob.glob(os.path.join(a.dir, "set*.csv")))
    t0 = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(fit, sets, [a.starts] * len(sets), [a.theta[0]] * len(sets), [a.theta[1]] * len(sets)))
    print(f"{time.perf_counter() - t0:.3f}")


if __name__ == "__main__":
    sys.exit(main())

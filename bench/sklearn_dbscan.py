#!/usr/bin/python3
"""scikit-learn's DBSCAN on a packed float32 xyz file, for bench/dbscan_bench side by side.

usage: sklearn_dbscan.py POINTS.bin EPS MIN_POINTS REPEATS OUT_PREFIX
Writes OUT_PREFIX.labels (int32) and OUT_PREFIX.core (uint8); prints the median fit time in
seconds on stdout. Only `fit` is timed, not Python start-up or file reading.
"""
import sys
import time

import numpy as np
from sklearn.cluster import DBSCAN


def main():
    path, eps, min_pts, reps, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    pts = np.fromfile(path, dtype=np.float32).reshape(-1, 3).astype(np.float64)
    times = []
    model = None
    for _ in range(reps):
        model = DBSCAN(eps=eps, min_samples=min_pts)
        t0 = time.perf_counter()
        model.fit(pts)
        times.append(time.perf_counter() - t0)
    model.labels_.astype(np.int32).tofile(out + ".labels")
    core = np.zeros(len(pts), dtype=np.uint8)
    core[model.core_sample_indices_] = 1
    core.tofile(out + ".core")
    print(sorted(times)[len(times) // 2])


if __name__ == "__main__":
    main()

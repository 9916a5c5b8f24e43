#!/usr/bin/python3
"""The Python peer of bench/jenks.sh: scikit-learn's KMeans(n_clusters=5, n_init=20) on the
non-zero values of a metric .npy (the thesis code's way of binning), timed in-process.

    /usr/bin/python3 bench/jenks_vs_kmeans.py METRIC.npy [CLUSTERS=5] [N_INIT=20]

Prints one line: seconds=... wss=... (the within-cluster sum of squares, sklearn's inertia_).
"""
import sys
import time

import numpy as np
from sklearn.cluster import KMeans


def main(argv):
    x = np.load(argv[1]).astype(np.float64)
    clusters = int(argv[2]) if len(argv) > 2 else 5
    n_init = int(argv[3]) if len(argv) > 3 else 20
    values = x[np.isfinite(x) & (x != 0)].reshape(-1, 1)
    start = time.perf_counter()
    km = KMeans(n_clusters=clusters, n_init=n_init, random_state=0).fit(values)
    seconds = time.perf_counter() - start
    print("seconds=%.3f wss=%.10g values=%d" % (seconds, km.inertia_, len(values)))


if __name__ == "__main__":
    main(sys.argv)

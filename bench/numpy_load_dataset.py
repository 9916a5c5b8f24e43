#!/usr/bin/python3
"""The peer of bench/audit.sh: numpy.load of every shard of every field of a tensor dataset,
one shard in memory at a time, as training code reads it.

    /usr/bin/python3 bench/numpy_load_dataset.py DIR
"""
import glob
import sys

import numpy as np


def main(argv):
    rows = 0
    for path in sorted(glob.glob(argv[1] + "/tensors/*.npz")):
        with np.load(path) as archive:
            rows += archive["arr_0"].shape[0]
    print("rows=%d" % rows)


if __name__ == "__main__":
    main(sys.argv)

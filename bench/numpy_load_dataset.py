#!/usr/bin/python3
"""The peer of bench/audit.sh: numpy.load of every shard of every field of a tensor dataset (or
of the fields named), one shard in memory at a time, as training code reads it.

    /usr/bin/python3 bench/numpy_load_dataset.py DIR [FIELD,...]
"""
import glob
import os
import re
import sys

import numpy as np


def main(argv):
    wanted = set(argv[2].split(",")) if len(argv) > 2 else None
    rows = 0
    for path in sorted(glob.glob(argv[1] + "/tensors/*.npz")):
        field = re.sub(r"_\d{5,}\.npz$", "", os.path.basename(path))
        if wanted is not None and field not in wanted:
            continue
        with np.load(path) as archive:
            rows += archive["arr_0"].shape[0]
    print("rows=%d" % rows)


if __name__ == "__main__":
    main(sys.argv)

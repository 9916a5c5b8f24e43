#!/usr/bin/python3
"""A Dex-Net 2.0 style tensor dataset for bench/audit.sh: SHARDS shards of 1000 datapoints with
the fields gqcnn trains on (depth_ims_tf_table float32 32x32x1, hand_poses float32 7,
robust_ferrari_canny float32, collision_free uint32), written as numpy.savez_compressed does.

    /usr/bin/python3 bench/make_bench_dataset.py DIR SHARDS
"""
import os
import sys

import numpy as np


def main(argv):
    out, shards = argv[1], int(argv[2])
    os.makedirs(out + "/tensors", exist_ok=True)
    rng = np.random.default_rng(3)
    for s in range(shards):
        n = 1000
        free = (rng.random(n) < 0.8).astype(np.uint32)
        metric = (rng.gamma(1.5, 0.001, n) * free).astype(np.float32)
        images = (0.6 + 0.05 * rng.random((n, 32, 32, 1))).astype(np.float32)
        poses = rng.random((n, 7)).astype(np.float32)
        for name, array in (("robust_ferrari_canny", metric), ("collision_free", free),
                            ("depth_ims_tf_table", images), ("hand_poses", poses)):
            np.savez_compressed("%s/tensors/%s_%05d.npz" % (out, name, s), array)


if __name__ == "__main__":
    main(sys.argv)

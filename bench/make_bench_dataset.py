#!/usr/bin/python3
"""A Dex-Net 2.0 style tensor dataset for bench/audit.sh: SHARDS shards of ROWS (1000) datapoints
with the fields gqcnn trains on (depth_ims_tf_table float32 32x32x1, hand_poses float32 7,
robust_ferrari_canny float32, collision_free uint32), written as numpy.savez_compressed does.
With --linked-images every shard's depth_ims_tf_table file is a hard link to shard 0's (a
Dex-Net-sized dataset without 27 GB of images, for audits that skip them); with --metric-only
only robust_ferrari_canny and collision_free are written.

    /usr/bin/python3 bench/make_bench_dataset.py DIR SHARDS [ROWS] [--linked-images|--metric-only]
"""
import os
import sys

import numpy as np


def main(argv):
    flags = [a for a in argv[1:] if a.startswith("--")]
    args = [a for a in argv[1:] if not a.startswith("--")]
    out, shards = args[0], int(args[1])
    n = int(args[2]) if len(args) > 2 else 1000
    os.makedirs(out + "/tensors", exist_ok=True)
    rng = np.random.default_rng(3)
    for s in range(shards):
        free = (rng.random(n) < 0.8).astype(np.uint32)
        metric = (rng.gamma(1.5, 0.001, n) * free).astype(np.float32)
        fields = [("robust_ferrari_canny", metric), ("collision_free", free)]
        if "--metric-only" not in flags:
            fields.append(("hand_poses", rng.random((n, 7)).astype(np.float32)))
            if "--linked-images" not in flags or s == 0:
                images = (0.6 + 0.05 * rng.random((n, 32, 32, 1))).astype(np.float32)
                fields.append(("depth_ims_tf_table", images))
            else:
                os.link("%s/tensors/depth_ims_tf_table_00000.npz" % out,
                        "%s/tensors/depth_ims_tf_table_%05d.npz" % (out, s))
        for name, array in fields:
            np.savez_compressed("%s/tensors/%s_%05d.npz" % (out, name, s), array)


if __name__ == "__main__":
    main(sys.argv)

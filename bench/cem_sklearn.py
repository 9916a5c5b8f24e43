"""The CEM stage of a session the way gqcnn's CrossEntropyRobustGraspingPolicy does it: for each
iteration with a mixture in results.json, standardise its elites' [p1x, p1y, p2x, p2y, depth],
fit sklearn.mixture.GaussianMixture with the same number of components, reg_covar and uniform
initial weights, and draw the next iteration's number of candidates. Times the whole stage (all
iterations) `writes` times; prints median_s=... min_s=...

    python3 bench/cem_sklearn.py RESULTS.json [REPEATS=21]
"""
import json
import sys
import time

import numpy as np
from sklearn.mixture import GaussianMixture


def stage(iterations, reg_covar, rng):
    for it, nxt in zip(iterations[:-1], iterations[1:]):
        elites = np.array([c["grasp"]["jaws"][0] + c["grasp"]["jaws"][1] + [c["grasp"]["depth"]]
                           for c in it["candidates"] if c["elite"]])
        mean, std = elites.mean(0), elites.std(0)
        std[std == 0] = 1.0
        p = len(it["gmm"]["weights"])
        gmm = GaussianMixture(n_components=p, weights_init=np.ones(p) / p, reg_covar=reg_covar,
                              random_state=rng)
        gmm.fit((elites - mean) / std)
        gmm.sample(len(nxt["candidates"]))


def main():
    results = json.load(open(sys.argv[1]))
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 21
    its = results["iterations"]
    reg_covar = results["session"]["cem"]["reg_covar"]
    rng = np.random.RandomState(0)
    stage(its, reg_covar, rng)  # warm-up: imports and first calls
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        stage(its, reg_covar, rng)
        times.append(time.perf_counter() - t0)
    print(f"median_s={np.median(times):.5f} min_s={min(times):.5f} repeats={repeats}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The Python peer of bench/cem_figure.sh: the CEM snapshot grid drawn with matplotlib (Agg) the
way it is made in Python: per iteration a subplot with the depth in gray_r (faded by alpha over the
white axes, no return in its own colour), the grasp glyphs (jaw line and two jaw bars) as one
LineCollection coloured by E in viridis in ascending E, elites over a white outline, the guard's
outliers as red crosses, the best grasp in red in the last panel, and one colour bar. Times the
drawing and savefig of each write (not the imports or reading the files); prints the median.

    /usr/bin/python3 bench/cem_figure_matplotlib.py DEPTH.npy GRASPS.npy OUT.png \
        WIDTH_IN HEIGHT_IN CROP_X,CROP_Y,CROP_W,CROP_H WRITES

GRASPS: N x 9 rows [iteration, centre x, centre y, angle, depth, width, E, elite, outlier].
"""
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

FX = 525.0  # gqcnn's Primesense camera, as bench_cem_figure uses
JAW_LENGTH = 0.02  # metres, the default gripper's
NO_RETURN = (214 / 255, 96 / 255, 77 / 255)


def glyph_segments(g):
    """Three segments per grasp: the line between the jaws and a bar across each jaw."""
    cx, cy, angle, depth, width = g[:, 1], g[:, 2], g[:, 3], g[:, 4], g[:, 5]
    axis = np.stack([np.cos(angle), np.sin(angle)], 1)
    across = np.stack([-axis[:, 1], axis[:, 0]], 1)
    half = (0.5 * width * FX / depth)[:, None] * axis
    bar = (0.5 * JAW_LENGTH * FX / depth)[:, None] * across
    c = np.stack([cx, cy], 1)
    p1, p2 = c - half, c + half
    return np.concatenate([np.stack([p1, p2], 1), np.stack([p1 - bar, p1 + bar], 1),
                           np.stack([p2 - bar, p2 + bar], 1)])


def draw(depth, grasps, out, size, crop):
    x, y, w, h = crop
    returns = depth[depth > 0]
    lo, hi = float(returns.min()), float(max(returns.max(), returns.min() + 1e-3))
    gray = plt.get_cmap("gray_r").copy()
    gray.set_bad(NO_RETURN)
    masked = np.ma.masked_where(~(depth > 0), depth)
    iterations = int(grasps[:, 0].max()) + 1
    fig, axes = plt.subplots(1, iterations, figsize=size)
    fig.subplots_adjust(left=0.01, right=0.91, top=0.8, bottom=0.12, wspace=0.04)
    norm = plt.Normalize(0, 1)
    last = grasps[grasps[:, 0] == iterations - 1]
    best = last[np.argmax(last[:, 6])]
    for i, ax in enumerate(axes):
        g = grasps[grasps[:, 0] == i]
        g = g[np.argsort(g[:, 6], kind="stable")]
        ax.imshow(masked, cmap=gray, vmin=lo, vmax=hi, alpha=0.55, interpolation="nearest")
        ax.set_xlim(x - 0.5, x + w - 0.5)
        ax.set_ylim(y + h - 0.5, y - 0.5)
        ax.set_xticks([])
        ax.set_yticks([])
        n = len(g)
        segments = glyph_segments(g)
        colours = np.tile(plt.get_cmap("viridis")(norm(g[:, 6])), (3, 1))
        widths = np.tile(np.where(g[:, 7] > 0, 1.5, 1.0), 3)
        elite = np.tile(g[:, 7] > 0, 3)
        ax.add_collection(LineCollection(segments[elite], colors="white", linewidths=3.3,
                                         capstyle="round"))
        ax.add_collection(LineCollection(segments, colors=colours, linewidths=widths,
                                         capstyle="round"))
        out_g = g[g[:, 8] > 0]
        ax.scatter(out_g[:, 1], out_g[:, 2], marker="x", c="#e41a1c", s=30, linewidths=1.4)
        title = "seeds: %d candidates" % n if i == 0 else "iteration %d: %d" % (i, n)
        ax.set_title("(%s) %s, best E %.2f" % (chr(65 + i), title, g[:, 6].max()), fontsize=9,
                     loc="left")
        if i == iterations - 1:
            ax.add_collection(LineCollection(glyph_segments(best[None]), colors="#e41a1c",
                                             linewidths=3.0, capstyle="round"))
            ax.text(0, -0.04, "best grasp (red): depth %.3f m, E = %.3f" % (best[4], best[6]),
                    transform=ax.transAxes, fontsize=9, va="top")
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap="viridis"), ax=list(axes),
                       fraction=0.02, pad=0.01)
    bar.set_label("expected quality")
    fig.suptitle("CEM: the seeds and %d iterations, coloured by expected quality"
                 % (iterations - 1), x=0.01, ha="left", fontsize=11)
    fig.text(0.01, 0.02, "white outline: elite (refits the mixture)    red x: outlier (dropped "
             "by the guard)    red: best grasp", fontsize=9)
    fig.savefig(out, dpi=150)
    plt.close(fig)


def main(argv):
    depth, grasps = np.load(argv[1]), np.load(argv[2])
    size = (float(argv[4]), float(argv[5]))
    crop = [int(v) for v in argv[6].split(",")]
    seconds = []
    for _ in range(int(argv[7])):
        start = time.perf_counter()
        draw(depth, grasps, argv[3], size, crop)
        seconds.append(time.perf_counter() - start)
    print("median_s=%.4f min_s=%.4f writes=%d" % (np.median(seconds), min(seconds), len(seconds)))


if __name__ == "__main__":
    main(sys.argv)

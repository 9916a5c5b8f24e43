#!/usr/bin/python3
"""The Python peer of bench/figures.sh: each figure kind of `graspscope figure` drawn with
matplotlib (Agg) from the same saved session (results.json and the .npy files beside it), at the
page size and DPI graspscope's figure has, the way it is made in Python: the depth in gray_r with
imshow, grasp glyphs (jaw line and two jaw bars) as one LineCollection coloured by E in viridis,
elites over a white outline, outliers crossed, the best in red, colour bars, legends, panel
titles. Times the drawing and savefig of each of WRITES writes (not the imports or the loading)
and prints their median, and the seconds the imports and loading took.

    /usr/bin/python3 bench/figures_matplotlib.py KIND SESSION_FOLDER OUT.png WIDTH_IN HEIGHT_IN DPI WRITES

A kind is one function below, KINDS maps its name to it: to add a kind (the audit's histogram,
edges, counts and samples, confusion's matrix, the seeds, the section), write its function from
the same inputs graspscope reads and add it to KINDS, then its line to bench/figures.sh.
"""
import json
import sys
import time

T0 = time.perf_counter()
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from scipy.ndimage import map_coordinates  # noqa: E402

plt.rcParams.update({"font.family": "DejaVu Sans", "font.size": 7})
JAW_LENGTH = 0.02  # metres, the default gripper's
NO_RETURN = (214 / 255, 96 / 255, 77 / 255)


class Session:
    def __init__(self, folder):
        self.r = json.load(open(folder + "/results.json"))
        self.depth = np.load(folder + "/depth.npy")
        self.folder = folder
        self.fx = self.r["camera"]["intrinsics"]["_fx"]  # autolab_core's .intr keys
        returns = self.depth[self.depth > 0]
        self.lo, self.hi = float(returns.min()), float(returns.max())
        gray = plt.get_cmap("gray_r").copy()
        gray.set_bad(NO_RETURN)
        self.gray = gray
        self.masked = np.ma.masked_where(~(self.depth > 0), self.depth)

    def runs(self):
        out = [(self.r["scorer"]["name"], self.r["iterations"], self.r["best"])]
        if self.r.get("comparison"):
            c = self.r["comparison"]
            out.append((c["scorer"]["name"], c["iterations"], c["best"]))
        return out


def grasp_rows(candidates):
    """N x 7 [x, y, angle, depth, width_px, E, flags(1 elite, 2 outlier)]."""
    return np.array([[c["grasp"]["center"][0], c["grasp"]["center"][1], c["grasp"]["angle"],
                      c["grasp"]["depth"], c["grasp"]["width_px"], c["expected"],
                      (1 if c["elite"] else 0) + (2 if c["outlier"] else 0)] for c in candidates])


def glyph_segments(g, fx):
    axis = np.stack([np.cos(g[:, 2]), np.sin(g[:, 2])], 1)
    across = np.stack([-axis[:, 1], axis[:, 0]], 1)
    half = (0.5 * g[:, 4])[:, None] * axis
    bar = (0.5 * JAW_LENGTH * fx / g[:, 3])[:, None] * across
    c = g[:, :2]
    p1, p2 = c - half, c + half
    return np.concatenate([np.stack([p1, p2], 1), np.stack([p1 - bar, p1 + bar], 1),
                           np.stack([p2 - bar, p2 + bar], 1)])


def depth_panel(ax, s, title):
    # gray_r as graspscope draws it: near light, the far table mid-grey.
    ax.imshow(s.masked, cmap=s.gray, vmin=s.lo - 0.1 * (s.hi - s.lo), vmax=s.hi + (s.hi - s.lo), interpolation="nearest")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=7, loc="left")


def scale_bar(ax, s):
    length = 0.1 * s.fx / float(np.median(s.depth[s.depth > 0]))
    w, h = s.depth.shape[1], s.depth.shape[0]
    ax.plot([w * 0.95 - length, w * 0.95], [h * 0.93, h * 0.93], color="k", lw=2)
    ax.text(w * 0.95 - length / 2, h * 0.9, "10 cm", ha="center", va="bottom", fontsize=6,
            bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 1})


def glyphs(ax, s, candidates, best=None, marks=True):
    g = grasp_rows(candidates)
    order = np.argsort(g[:, 5], kind="stable")
    g = g[order]
    n = len(g)
    segments = glyph_segments(g, s.fx)
    colours = np.tile(plt.get_cmap("viridis")(g[:, 5]), (3, 1))
    if marks:
        elite = np.tile(g[:, 6] % 2 == 1, 3)
        if elite.any():
            ax.add_collection(LineCollection(segments[elite], colors="white", linewidths=2.2))
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=1.0))
    if marks:
        out = g[g[:, 6] >= 2]
        if len(out):
            ax.scatter(out[:, 0], out[:, 1], marker="x", c="k", s=10, linewidths=0.8)
    if best is not None:
        b = grasp_rows([best])
        ax.add_collection(LineCollection(glyph_segments(b, s.fx), colors="#d62728", linewidths=2))
    return n


def colour_bar(fig, mappable_axes, cax=None):
    sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(0, 1))
    bar = fig.colorbar(sm, ax=mappable_axes, cax=cax, fraction=0.05, pad=0.02)
    bar.set_label("expected quality")
    return bar


def legend(fig):
    handles = [Line2D([], [], color=plt.get_cmap("viridis")(0.5), lw=1, label="candidate"),
               Line2D([], [], color=plt.get_cmap("viridis")(0.8), lw=2.2, label="elite (refits the mixture)"),
               Line2D([], [], color="k", marker="x", lw=0, label="outlier (dropped by the guard)"),
               Line2D([], [], color="#d62728", lw=2, label="best grasp")]
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=6, frameon=False)


def draw_grasps(s, fig):
    ax = fig.add_subplot(1, 1, 1)
    last = s.r["iterations"][-1]["candidates"]
    best = s.r["best"]
    depth_panel(ax, s, f"final iteration: {len(last)} candidates coloured by E")
    glyphs(ax, s, last, best, marks=False)
    scale_bar(ax, s)
    colour_bar(fig, ax)
    ax.set_xlabel(f"best grasp (red): depth {best['grasp']['depth']:.3f} m, E = {best['expected']:.3f}")


def draw_sampling(s, fig):
    edges = np.load(s.folder + "/sampler_edges.npy")
    axes = fig.subplots(1, 3)
    axes[0].imshow(np.zeros_like(s.depth), cmap="gray", vmin=0, vmax=1)
    axes[0].scatter(edges[:, 0], edges[:, 1], s=0.3, c="white", marker="s", linewidths=0)
    axes[0].set_xticks([])
    axes[0].set_yticks([])
    axes[0].set_title(f"(A) edge map: {len(edges)} px", fontsize=7, loc="left")
    depth_panel(axes[1], s, "(B) edge normals")
    axes[1].quiver(edges[:, 0], edges[:, 1], edges[:, 2], -edges[:, 3], color="#1f77b4",
                   scale=40, width=0.004)
    seeds = s.r["iterations"][0]["candidates"]
    depth_panel(axes[2], s, f"(C) {len(seeds)} grasps")
    axes[2].add_collection(LineCollection(glyph_segments(grasp_rows(seeds), s.fx), colors="#ff7f0e", linewidths=0.6))
    scale_bar(axes[2], s)


def cem_row(s, axes, iterations, best):
    for i, (ax, it) in enumerate(zip(axes, iterations)):
        c = it["candidates"]
        title = (f"seeds: {len(c)} candidates" if i == 0 else f"iteration {i}: {len(c)}") + \
            f", best E {max(x['expected'] for x in c):.2f}"
        depth_panel(ax, s, f"({chr(65 + i)}) {title}")
        glyphs(ax, s, c, best if i == len(iterations) - 1 else None)


def draw_cem(s, fig):
    iterations = s.r["iterations"]
    columns = 2 if fig.get_figwidth() < 5 and len(iterations) > 2 else len(iterations)
    rows = -(-len(iterations) // columns)
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    cem_row(s, axes, iterations, s.r["best"])
    scale_bar(axes[len(iterations) - 1], s)
    colour_bar(fig, list(axes))
    legend(fig)
    fig.suptitle(f"CEM: the seeds and {len(iterations) - 1} iterations, coloured by expected quality", fontsize=7)


def draw_compare(s, fig):
    runs = s.runs()
    columns = len(runs[0][1])
    axes = fig.subplots(len(runs), columns, squeeze=False)
    for r, (name, iterations, best) in enumerate(runs):
        cem_row(s, axes[r], iterations, best)
        axes[r][0].set_ylabel(name, fontsize=6)
    colour_bar(fig, list(axes.ravel()))
    legend(fig)
    fig.suptitle(" vs ".join(name for name, _, _ in runs) + " through the CEM", fontsize=7)


def draw_heatmap(s, fig):
    f = s.r["grasp_function"]
    axes = fig.subplots(1, 2)
    step, (ox, oy) = f["step"], f["origin"]
    extent = [ox - step / 2, ox + (f["cols"] - 0.5) * step, oy + (f["rows"] - 0.5) * step, oy - step / 2]
    for ax, which, title in ((axes[0], "raw", "(A) raw, best jaw angle per centre"),
                             (axes[1], "smoothed", "(B) smoothed by the pose uncertainty")):
        depth_panel(ax, s, title)
        grid = np.load(s.folder + "/" + f["files"][which])
        ax.imshow(grid, cmap="viridis", vmin=0, vmax=1, alpha=0.7, extent=extent, interpolation="nearest")
        peak = f[which + "_peak"]["pixel"]
        ax.scatter([peak[0]], [peak[1]], marker="x" if which == "raw" else "o", s=20,
                   facecolors="none", edgecolors="#d62728", c=None if which != "raw" else "#d62728")
        ax.set_xlim(0, s.depth.shape[1])
        ax.set_ylim(s.depth.shape[0], 0)
    axes[0].set_xlabel(f"centres {step} px apart, {f['grasps_scored']} grasps scored", fontsize=6)
    axes[1].set_xlabel(f"sigma = {f['sigma_px']:.1f} px at {f['grasp_depth']:.2f} m", fontsize=6)
    scale_bar(axes[1], s)
    colour_bar(fig, list(axes))
    fig.suptitle(f"grasp function: E over {f['cols']} x {f['rows']} grasp centres", fontsize=7)


def aligned_crop(depth, c, size=32, window=96):
    """The depth around the grasp centre turned so that the jaw axis lies along x, window pixels
    wide, sampled to size x size (bilinear)."""
    x, y, angle = c["grasp"]["center"][0], c["grasp"]["center"][1], c["grasp"]["angle"]
    u = (np.arange(size) + 0.5) / size * window - window / 2
    uu, vv = np.meshgrid(u, u)
    cos, sin = np.cos(angle), np.sin(angle)
    xs = x + uu * cos - vv * sin
    ys = y + uu * sin + vv * cos
    return map_coordinates(depth, [ys, xs], order=1, mode="nearest")


def draw_crops(s, fig):
    # The best 24 of every iteration's candidates, as graspscope's crops figure shows them.
    every = {c["id"]: c for it in s.r["iterations"] for c in it["candidates"]}
    last = sorted(every.values(), key=lambda c: (-c["expected"], c["id"]))[:24]
    columns = 8
    rows = -(-len(last) // columns)
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    for ax in axes:
        ax.axis("off")
    for ax, c in zip(axes, last):
        crop = aligned_crop(s.depth, c)
        ax.imshow(crop, cmap="gray_r", interpolation="nearest")
        ax.set_title(f"#{c['id']}: class {c['class']}\nE = {c['expected']:.2f}", fontsize=6)
    fig.suptitle("the best candidates: aligned 32 x 32 crops, jaw axis along x", fontsize=7)


KINDS = {"grasps": draw_grasps, "sampling": draw_sampling, "cem": draw_cem, "compare": draw_compare,
         "heatmap": draw_heatmap, "crops": draw_crops}


def main():
    kind, folder, out = sys.argv[1:4]
    width, height, dpi = (float(v) for v in sys.argv[4:7])
    writes = int(sys.argv[7])
    session = Session(folder)
    loaded = time.perf_counter() - T0
    seconds = []
    for _ in range(writes):
        start = time.perf_counter()
        fig = plt.figure(figsize=(width, height), dpi=dpi)
        KINDS[kind](session, fig)
        fig.savefig(out, dpi=dpi)
        plt.close(fig)
        seconds.append(time.perf_counter() - start)
    print(f"median_s={np.median(seconds):.5f} imports_and_loading_s={loaded:.3f} writes={writes}")


if __name__ == "__main__":
    main()

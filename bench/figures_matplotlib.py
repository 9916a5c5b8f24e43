#!/usr/bin/python3
"""The Python peer of bench/figures.sh: each figure kind of `graspscope figure` drawn with
matplotlib (Agg) from the same saved files graspscope reads (a session's results.json and the .npy
files beside it, a `sample` folder's grasps.json, a `score` folder's qualities.json, an audit.json
and the dataset it names, a confusion's metrics.json), at the page size and DPI graspscope's
figure has, the way it is made in Python: the depth in gray_r with imshow, grasp glyphs (jaw line
and two jaw bars) as one LineCollection coloured by E in viridis, elites over a white outline,
outliers crossed, the best in red, colour bars, legends, panel titles; histograms, bar charts and
annotated matrices with matplotlib's own calls. Times the drawing and savefig of each of WRITES
writes (not the imports or the loading, except for grasps@score, whose loading is in each write as
graspscope's write_qualities_figure reads its files in each) and prints their median, and the
seconds the imports and loading took.

    /usr/bin/python3 bench/figures_matplotlib.py KIND IN OUT.png WIDTH_IN HEIGHT_IN DPI WRITES

KIND is a figure kind, with @sample (IN a `sample` folder's grasps.json) or @score (a `score`
folder's qualities.json) for the kinds that read another file than results.json. A kind is one
loader and one drawing function below, KINDS maps its name to them: to add a kind, write its
functions from the same inputs graspscope reads and add it to KINDS, then its name to
bench/figures.sh.
"""
import json
import os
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


class Depth:
    """A depth image with the gray_r map graspscope draws it in."""

    def __init__(self, depth, fx):
        self.depth = depth
        self.fx = fx
        returns = self.depth[self.depth > 0]
        self.lo, self.hi = float(returns.min()), float(returns.max())
        gray = plt.get_cmap("gray_r").copy()
        gray.set_bad(NO_RETURN)
        self.gray = gray
        self.masked = np.ma.masked_where(~(self.depth > 0), self.depth)


class Session(Depth):
    def __init__(self, results_json):
        self.r = json.load(open(results_json))
        self.folder = os.path.dirname(os.path.abspath(results_json))
        super().__init__(np.load(self.folder + "/depth.npy"),
                         self.r["camera"]["intrinsics"]["_fx"])  # autolab_core's .intr keys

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
    (x0, x1), (y1, y0) = ax.get_xlim(), ax.get_ylim()  # the view, y down
    x, y = x0 + 0.95 * (x1 - x0), y0 + 0.93 * (y1 - y0)
    ax.plot([x - length, x], [y, y], color="k", lw=2)
    ax.text(x - length / 2, y - 0.03 * (y1 - y0), "10 cm", ha="center", va="bottom", fontsize=6,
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
    axes = fig.subplots(2, 1) if fig.get_figwidth() < 5 else fig.subplots(1, 2)  # as graspscope wraps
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


def draw_seeds(s, fig):
    seeds = s.r["iterations"][0]["candidates"]
    k = len(s.r["scorer"]["class_values"])
    classes = np.array([c["class"] for c in seeds])
    colours = plt.get_cmap("viridis")(classes / max(k - 1, 1))
    ax = fig.add_axes([0.04, 0.05, 0.66, 0.8])
    depth_panel(ax, s, f"{len(seeds)} seeds coloured by their most likely class")
    ax.add_collection(LineCollection(glyph_segments(grasp_rows(seeds), s.fx),
                                     colors=np.tile(colours, (3, 1)), linewidths=1.0))
    scale_bar(ax, s)
    handles = [Line2D([], [], color=plt.get_cmap("viridis")(c / max(k - 1, 1)), marker="s", lw=0,
                      markersize=8, label=f"class {c}: {int((classes == c).sum())}") for c in range(k)]
    fig.legend(handles=handles, loc="upper right", frameon=False, fontsize=7)


def draw_section(s, fig):
    f = s.r["grasp_function"]
    raw = np.load(s.folder + "/" + f["files"]["raw"])
    smoothed = np.load(s.folder + "/" + f["files"]["smoothed"])
    step, (ox, oy) = f["step"], f["origin"]
    peak_x, peak_y = f["smoothed_peak"]["pixel"]
    row = int(round((peak_y - oy) / step))
    x = ox + step * np.arange(f["cols"])
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(x, raw[row], color="#1f77b4", lw=0.8, marker="o", markersize=1.5, label="raw")
    ax.plot(x, smoothed[row], color="#d62728", lw=2, label=f"smoothed, sigma {f['sigma_px']:.1f} px")
    kernel = np.exp(-0.5 * ((x - peak_x) / f["sigma_px"]) ** 2) * np.nanmax(raw[row])
    ax.plot(x, kernel, ":", color="0.3", label="kernel, scaled")
    ax.axvline(peak_x, ls="--", color="#d62728", lw=0.8, label="smoothed peak")
    drawn = x[(np.nan_to_num(raw[row]) > 0) | (np.nan_to_num(smoothed[row]) > 0.01)]
    ax.set_xlim(drawn.min() - 3 * step, drawn.max() + 3 * step)
    ax.set_ylim(0, 1.4 * np.nanmax(raw[row]))
    ax.grid(axis="y", color="0.9")
    ax.spines[["top", "right"]].set_visible(False)
    ax.set_xlabel(f"image x, px ({0.01 * s.fx / f['grasp_depth']:.1f} px = 1 cm)")
    ax.set_ylabel("nominal E")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"the grasp function along grid row {row} (at y {oy + step * row:.0f} px), "
                 "through the smoothed peak", fontsize=7, loc="left", wrap=True)


class Sample(Depth):
    """A `sample` folder: grasps.json, depth.npy and (with edges) sampler_edges.npy."""

    def __init__(self, grasps_json, edges=True):
        self.g = json.load(open(grasps_json))
        folder = os.path.dirname(os.path.abspath(grasps_json))
        super().__init__(np.load(folder + "/depth.npy"), self.g["camera"]["intrinsics"]["_fx"])
        if edges:
            self.edges = np.load(folder + "/sampler_edges.npy")


def sample_rows(grasps):
    """grasps.json's grasps as grasp_rows lays them out (E and flags 0)."""
    return np.array([[g["center"][0], g["center"][1], g["angle"], g["depth"], g["width_px"], 0, 0]
                     for g in grasps])


def zoom(axes, s, rows):
    """The view graspscope draws a `sample` or `score` folder in: the grasps' box with a margin."""
    ends = glyph_segments(rows, s.fx).reshape(-1, 2)
    lo, hi = ends.min(0), ends.max(0)
    margin = 0.15 * (hi - lo).max()
    for ax in axes:
        ax.set_xlim(lo[0] - margin, hi[0] + margin)
        ax.set_ylim(hi[1] + margin, lo[1] - margin)


def draw_sample_sampling(s, fig):
    axes = fig.subplots(2, 2).ravel()
    axes[3].axis("off")
    axes[0].imshow(np.zeros_like(s.depth), cmap="gray", vmin=0, vmax=1)
    axes[0].scatter(s.edges[:, 0], s.edges[:, 1], s=0.3, c="white", marker="s", linewidths=0)
    axes[0].set_xticks([])
    axes[0].set_yticks([])
    axes[0].set_title(f"(A) edge map: {len(s.edges)} px", fontsize=7, loc="left")
    depth_panel(axes[1], s, "(B) edge normals")
    axes[1].quiver(s.edges[:, 0], s.edges[:, 1], s.edges[:, 2], -s.edges[:, 3], color="#1f77b4",
                   scale=40, width=0.004)
    grasps = s.g["grasps"]
    depth_panel(axes[2], s, f"(C) {len(grasps)} grasps")
    hit = np.array([g["collision"] for g in grasps])
    rows = sample_rows(grasps)
    for mask, colour in ((~hit, "#2ca02c"), (hit, "#d62728")):
        if mask.any():
            axes[2].add_collection(LineCollection(glyph_segments(rows[mask], s.fx), colors=colour,
                                                  linewidths=0.8))
    zoom(axes[:3], s, rows)
    scale_bar(axes[2], s)
    fig.legend(handles=[Line2D([], [], color="#2ca02c", lw=2, label=f"free: {int((~hit).sum())}"),
                        Line2D([], [], color="#d62728", lw=2, label=f"in collision: {int(hit.sum())}")],
               loc="lower left", ncol=2, frameon=False, fontsize=7)


def draw_score_grasps(qualities_json, fig):
    # Loaded in each write, as write_qualities_figure reads its files in each.
    q = json.load(open(qualities_json))
    s = Sample(os.path.dirname(os.path.abspath(qualities_json)) + "/grasps.json", edges=False)
    by_id = {g["id"]: g for g in s.g["grasps"]}
    e = np.array([g["expected_quality"] for g in q["grasps"]])
    rows = sample_rows([by_id[g["id"]] for g in q["grasps"]])
    order = np.argsort(e, kind="stable")
    rows, e = rows[order], e[order]
    ax = fig.add_subplot(1, 1, 1)
    depth_panel(ax, s, f"{len(rows)} grasps coloured by expected quality")
    ax.add_collection(LineCollection(glyph_segments(rows, s.fx),
                                     colors=np.tile(plt.get_cmap("viridis")(e), (3, 1)), linewidths=1.0))
    best = glyph_segments(rows[-1:], s.fx)
    ax.add_collection(LineCollection(best, colors="white", linewidths=4))
    ax.add_collection(LineCollection(best, colors="#d62728", linewidths=2.5))
    zoom([ax], s, rows)
    scale_bar(ax, s)
    colour_bar(fig, ax)
    ax.set_xlabel(f"best grasp (red): depth {rows[-1, 3]:.3f} m, E = {e[-1]:.3f}")


def audit_histogram(ax, a, colour="#1f77b4", label=True):
    h = a["histogram"]
    edges, counts = np.array(h["edges"]), np.array(h["counts"])
    ax.bar(edges[:-1], counts, width=np.diff(edges), align="edge", color=colour,
           label=f"{int(counts.sum())} grasps not in collision" if label else None)
    ax.spines[["top", "right"]].set_visible(False)
    ax.grid(axis="y", color="0.9")
    ax.set_axisbelow(True)
    ax.set_ylabel("grasps")
    return counts


def threshold_arrow(ax, a, counts):
    t = a["threshold"]
    top = counts.max()
    ax.annotate(f"threshold {t:g}", xy=(t, 0.15 * top), xytext=(t, 1.1 * top), ha="center",
                fontsize=6, arrowprops={"arrowstyle": "-|>", "color": "k"})


def draw_histogram(a, fig):
    ax = fig.add_subplot(1, 1, 1)
    counts = audit_histogram(ax, a)
    threshold_arrow(ax, a, counts)
    ax.plot([], [], " ", label=f"{a['collisions']} in collision, not shown")
    ax.legend(loc="upper left", fontsize=6)
    ax.set_xlabel(a["metric"])
    ax.set_title(f"{a['metric']} of {a['count']} grasps", fontsize=7)


METHODS = ("percentile", "log", "jenks", "jenks-normalised")
METHOD_COLOURS = ("#ff7f0e", "#2ca02c", "#d62728", "#9467bd")


def draw_edges(a, fig):
    methods = [m for m in METHODS if m in a["methods"]]
    axes = fig.subplots(len(methods) + 1, 1, sharex=True)
    counts = audit_histogram(axes[0], a)
    threshold_arrow(axes[0], a, counts)
    axes[0].legend(loc="upper left", fontsize=6)
    axes[0].set_title(f"{a['metric']} of {a['count']} grasps", fontsize=7)
    for i, (ax, m, colour) in enumerate(zip(axes[1:], methods, METHOD_COLOURS)):
        audit_histogram(ax, a, colour="0.78", label=False)
        for e in a["methods"][m]["edges"]:
            ax.axvline(e, color=colour, lw=1.5)
        ax.set_title(f"{m}: {len(a['methods'][m]['edges'])} edges", fontsize=7)
    for i, ax in enumerate(axes):
        ax.text(-0.12, 1.05, f"({chr(65 + i)})", transform=ax.transAxes, fontweight="bold")
    axes[-1].set_xlabel(a["metric"])


def draw_counts(a, fig):
    methods = [m for m in METHODS if m in a["methods"]]
    ax = fig.add_subplot(1, 1, 1)
    values = a["methods"][methods[0]]["class_values"]
    x = np.arange(len(values))
    width = 0.8 / len(methods)
    for i, (m, colour) in enumerate(zip(methods, METHOD_COLOURS)):
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, np.maximum(a["methods"][m]["counts"], 0.5),
               width, color=colour, label=m)
    ax.set_yscale("log")
    ax.set_ylim(1, 3 * a["count"])
    ax.set_xticks(x, [f"{v:.1f}" + (" (collision)" if k == 0 else "") for k, v in enumerate(values)],
                  rotation=30, ha="right")
    ax.spines[["top", "right"]].set_visible(False)
    ax.grid(axis="y", color="0.9")
    ax.set_axisbelow(True)
    ax.legend(loc="upper left", fontsize=6)
    ax.set_xlabel("class")
    ax.set_ylabel("grasps")
    ax.set_title("grasps per quality class", fontsize=7)


class Audit(dict):
    """audit.json, with the class samples' crops read from the dataset it names."""

    def __init__(self, audit_json):
        super().__init__(json.load(open(audit_json)))
        samples = self["class_samples"]
        shards = {}
        self.crops = []
        for c in samples["classes"]:
            row = []
            for x in c["samples"]:
                if x["shard"] not in shards:
                    shards[x["shard"]] = np.load(
                        f"{self['dataset']}/tensors/{samples['image_field']}_{x['shard']:05d}.npz")["arr_0"]
                row.append(np.squeeze(shards[x["shard"]][x["row"]]))
            self.crops.append(row)


def draw_samples(a, fig):
    classes = a["class_samples"]["classes"]
    columns = min(6 if fig.get_figwidth() < 5 else 8, max(len(c["samples"]) for c in classes))
    every = np.concatenate([np.ravel(c) for row in a.crops for c in row])
    lo, hi = float(every.min()), float(every.max())
    axes = fig.subplots(len(classes), columns, squeeze=False)
    for r, (c, crops) in enumerate(zip(classes, a.crops)):
        for k, ax in enumerate(axes[r]):
            ax.set_xticks([])
            ax.set_yticks([])
            if k >= len(crops):
                ax.axis("off")
                continue
            image = ax.imshow(crops[k], cmap="gray_r", vmin=lo, vmax=hi, interpolation="nearest")
            ax.set_xlabel(f"class {c['label']}\n({c['value']:.1f})" if k == 0 else
                          f"#{c['samples'][k]['index']}", fontsize=7, loc="left")
    bar = fig.colorbar(image, ax=list(axes.ravel()), fraction=0.05, pad=0.02)
    bar.set_label("depth (m)")
    fig.suptitle(f"random samples per class ({a['class_samples']['method']})", fontsize=7)


def load_json(path):
    return json.load(open(path))


def draw_confusion(m, fig):
    models = m["models"]
    axes = fig.subplots(len(models), 1, squeeze=False).ravel()
    for ax, model in zip(axes, models):
        share = 100 * np.array(model["row_normalised"])
        counts = np.array(model["matrix"])
        image = ax.imshow(share, cmap="viridis", vmin=0, vmax=100)
        for (i, j), n in np.ndenumerate(counts):
            ax.text(j, i, f"{n}\n{share[i, j]:.0f}%", ha="center", va="center", fontsize=6,
                    color="black" if share[i, j] > 60 else "white")
        ticks = range(len(model["names"]))
        ax.set_xticks(ticks, model["names"])
        ax.set_yticks(ticks, model["names"])
        ax.set_xlabel("predicted bin")
        ax.set_ylabel("true bin")
        ax.set_title(f"$\\bf{{{model['name']}}}$\naccuracy {model['accuracy']:.3f}, MAE "
                     f"{model['mae']:.3f} bins,\nQWK {model['qwk']:.3f}", fontsize=7)
    bar = fig.colorbar(image, ax=axes[0], fraction=0.05, pad=0.04)
    bar.set_label("share of the true bin (%)")


def draw_differences(m, fig):
    models = m["models"]
    ax = fig.add_subplot(1, 1, 1)
    n = len(models[0]["difference_counts"])
    x = np.arange(n) - n // 2
    width = 0.8 / len(models)
    for i, model in enumerate(models):
        share = 100 * np.array(model["difference_counts"]) / model["samples"]
        ax.bar(x + (i - (len(models) - 1) / 2) * width, share, width, label=model["name"])
    ax.set_xticks(x, [f"{d:+d}" if d else "0" for d in x])
    ax.spines[["top", "right"]].set_visible(False)
    ax.grid(axis="y", color="0.9")
    ax.set_axisbelow(True)
    ax.legend(fontsize=6)
    ax.set_xlabel("predicted bin - true bin")
    ax.set_ylabel("samples (%)")
    ax.set_title("spread around the diagonal", fontsize=7)


# name: (loader of IN, drawing function of the loaded data and the figure)
KINDS = {"grasps": (Session, draw_grasps), "sampling": (Session, draw_sampling),
         "cem": (Session, draw_cem), "compare": (Session, draw_compare),
         "heatmap": (Session, draw_heatmap), "crops": (Session, draw_crops),
         "seeds": (Session, draw_seeds), "section": (Session, draw_section),
         "sampling@sample": (Sample, draw_sample_sampling), "grasps@score": (str, draw_score_grasps),
         "histogram": (load_json, draw_histogram), "edges": (load_json, draw_edges),
         "counts": (load_json, draw_counts), "samples": (Audit, draw_samples),
         "confusion": (load_json, draw_confusion), "differences": (load_json, draw_differences)}


def main():
    kind, path, out = sys.argv[1:4]
    width, height, dpi = (float(v) for v in sys.argv[4:7])
    writes = int(sys.argv[7])
    load, draw = KINDS[kind]
    data = load(path)
    loaded = time.perf_counter() - T0
    seconds = []
    for _ in range(writes):
        start = time.perf_counter()
        fig = plt.figure(figsize=(width, height), dpi=dpi)
        draw(data, fig)
        fig.savefig(out, dpi=dpi)
        plt.close(fig)
        seconds.append(time.perf_counter() - start)
    print(f"median_s={np.median(seconds):.5f} imports_and_loading_s={loaded:.3f} writes={writes}")


if __name__ == "__main__":
    main()

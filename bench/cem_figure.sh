#!/usr/bin/env bash
# A CEM snapshot grid (thesis Figures 5.4-5.6): 4 panels of 250 grasps each over a 640 x 480
# depth image, written as PNG at 150 dpi. In-process, one core each (taskset):
# graspscope's write_cem_figure (bench_cem_figure) against matplotlib (Agg) drawing the same
# figure from the same files (bench/cem_figure_matplotlib.py: imshow in gray_r, the glyphs as
# LineCollections in viridis, elites outlined, outliers crossed, the best in red, a colour bar).
# Each tool times WRITES writes of the figure and reports their median; the driver runs that
# REPEATS times and prints the medians of those as markdown. Then the PNG compressors on the
# figure's own scanlines (bench_png_deflate: run_deflate, libdeflate level 2, zlib's default).
#   bench/cem_figure.sh [BUILD_DIR=build] [REPEATS=5] [WRITES=21]   (KEEP=DIR keeps both PNGs)
set -euo pipefail
source "$(dirname "$0")/common.sh" cem_figure 5 "$@"
writes=${bench_args[0]:-21}
writes=${writes#WRITES=}

# A table at 0.70 m with a box and a cylinder, a few pixels without a return; candidates that
# close in on the box's best region over the iterations, the top quarter elites but those far
# from their consensus (the guard's outliers).
/usr/bin/python3 - "$work" <<'EOF'
import sys
import numpy as np

work = sys.argv[1]
rng = np.random.default_rng(11)
h, w = 480, 640
y, x = np.mgrid[0:h, 0:w]
depth = 0.70 + 0.00002 * (y - 240)
box = (abs(x - 300) < 55) & (abs(y - 235) < 45)
can = (x - 415) ** 2 + (y - 260) ** 2 < 42 ** 2
depth[box] = 0.64
depth[can] = 0.655 + 0.0001 * np.sqrt((x[can] - 415) ** 2 + (y[can] - 260) ** 2)
depth[(abs(x - 356) < 3) & (abs(y - 235) < 45)] = 0  # the box's shadowed edge
depth[rng.random((h, w)) < 0.003] = 0
np.save(work + "/depth.npy", depth.astype(np.float32))

on = np.argwhere(box | can)
rows = []
mode, second = np.array([300.0, 228.0]), np.array([415.0, 260.0])
for it in range(4):
    if it == 0:
        c = on[rng.integers(0, len(on), 250)][:, ::-1].astype(float) + rng.random((250, 2))
    else:
        spread = 45.0 / it
        c = np.where(rng.random((250, 1)) < 0.8, mode, second) + rng.normal(0, spread, (250, 2))
    angle = rng.uniform(0, np.pi, 250)
    d = depth[np.clip(c[:, 1].astype(int), 0, h - 1), np.clip(c[:, 0].astype(int), 0, w - 1)]
    d = np.where(d > 0, d, 0.64) + 0.02
    e = (0.72 * np.exp(-((c - mode) ** 2).sum(1) / (2 * 35.0 ** 2))
         + 0.45 * np.exp(-((c - second) ** 2).sum(1) / (2 * 25.0 ** 2))
         + 0.12 * np.abs(np.cos(angle)) + rng.normal(0, 0.04, 250))
    e = np.clip(e, 0, 1)
    elite = np.zeros(250)
    outlier = np.zeros(250)
    if it < 3:
        top = np.argsort(-e)[:63]
        far = np.linalg.norm(c[top] - np.median(c[top], 0), axis=1) > 70
        outlier[top[far]] = 1
        elite[top[~far]] = 1
    rows.append(np.column_stack([np.full(250, it), c, angle, d, np.full(250, 0.05), e, elite,
                                 outlier]))
np.save(work + "/grasps.npy", np.concatenate(rows))
EOF

ours=() theirs=()
for ((r = 1; r <= repeats; r++)); do
  cpp=$(taskset -c 0 "$build_dir/bin/bench_cem_figure" "$work/depth.npy" "$work/grasps.npy" "$work/ours.png" "$writes")
  size=$(sed -n 's/.*width_in=\([0-9.]*\) height_in=\([0-9.]*\) crop=\([0-9,]*\).*/\1 \2 \3/p' <<<"$cpp")
  py=$(taskset -c 0 /usr/bin/python3 "$repo/bench/cem_figure_matplotlib.py" "$work/depth.npy" \
    "$work/grasps.npy" "$work/matplotlib.png" $size "$writes")
  echo "repeat $r: graspscope $cpp | matplotlib $py" >&2
  ours+=("$(field median_s <<<"$cpp")") theirs+=("$(field median_s <<<"$py")")
done
if [[ -n "${KEEP:-}" ]]; then cp "$work/ours.png" "$work/matplotlib.png" "$KEEP"/; fi
o=$(median "${ours[@]}") t=$(median "${theirs[@]}")
echo "### CEM snapshot grid, 4 panels x 250 grasps, PNG at 150 dpi, in-process, median of $repeats runs of $writes writes"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), one core each (taskset); $(date -u +%Y-%m-%d)."
echo
echo "| tool | seconds per figure |"
echo "|---|---:|"
echo "| graspscope write_cem_figure (layout, cairo, PNG, atomic write) | $o |"
echo "| matplotlib (Agg): imshow + LineCollection + colorbar, savefig | $t |"
awk -v a="$o" -v b="$t" 'BEGIN {printf "\nmatplotlib / graspscope: %.1fx\n", b / a}'

echo
deflate=$(taskset -c 0 "$build_dir/bin/bench_png_deflate" "$work/ours.png" 41)
echo "PNG compression of graspscope's figure ($(sed -n 's/scanlines bytes=//p' <<<"$deflate")" \
  "bytes of filtered scanlines), median of 41:"
echo
echo "| compressor | ms | bytes |"
echo "|---|---:|---:|"
grep median_ms <<<"$deflate" |
  sed 's/^\([a-z_0-9]*\) median_ms=\([0-9.]*\) bytes=\([0-9]*\)/| \1 | \2 | \3 |/'

#!/usr/bin/env bash
# Every figure kind of `graspscope figure` at a paper's column width (3.5 in, 7 pt text), PNG at
# 150 dpi, against matplotlib (Agg) drawing the same figure from the same saved files
# (bench/figures_matplotlib.py) at the same page size, side by side in one run, one core each
# (taskset). The inputs are made here: the demo session (results.json), `sample` of the box with
# a Dex-Net dataset (grasps.json), `score` of those grasps (qualities.json), `audit` of the
# dataset (audit.json) and a two-model `confusion` of numpy-made truth and predictions
# (metrics.json). Both in-process: graspscope's writer as `figure` calls it (bench_figures:
# layout, cairo, PNG, atomic write, after reading its input once; grasps@score's writer reads
# its files in each write, and so does its peer), matplotlib's drawing and savefig (after its
# imports and loading). Beside them, what a user waits for: the whole `graspscope figure`
# command (process start, reading the input, the figure), and Python's imports and loading
# before matplotlib's first figure. Each repeat times WRITES writes
# and takes their median; the table gives the medians of REPEATS repeats. A kind whose text does
# not fit the column runs at the smallest width graspscope names (the table says so).
#   bench/figures.sh [BUILD_DIR=build] [REPEATS=5] [WRITES=7]   (KEEP=DIR keeps every PNG,
#   KINDS="cem crops" runs those kinds only)
# A kind is KIND, or KIND@sample / KIND@score where `figure KIND` reads a `sample` or `score`
# folder. To add a kind: its name in KINDS below (its input in input_of, and a branch in
# bench_figures.cpp where `figure` calls another writer) and its loader and function in
# figures_matplotlib.py's KINDS.
set -euo pipefail
source "$(dirname "$0")/common.sh" figures 5 "$@"
writes=${bench_args[0]:-7}
writes=${writes#WRITES=}
exe="$build_dir/bin/graspscope"
dpi=150

"$exe" demo --out "$work/demo" >/dev/null 2>&1
"$exe" sample "$repo/assets/meshes/box.obj" --grasps 400 --gripper-width 0.08 \
  --out "$work/sampled" --dataset "$work/ds" >/dev/null 2>&1
"$exe" score "$work/sampled/grasps.json" --scene "$work/sampled/scene.yaml" \
  --out "$work/scored" >/dev/null 2>&1
"$exe" audit "$work/ds" --out "$work/audit" >/dev/null 2>&1
/usr/bin/python3 - "$work" <<'EOF'
import sys, numpy as np
rng = np.random.default_rng(3)
t = rng.integers(0, 6, 1500)
np.save(sys.argv[1] + "/truth.npy", t)
for name, spread in (("gudnt", 1.2), ("guant", 0.7)):
    p = np.clip(np.rint(t + rng.normal(0, spread, t.size)), 0, 5).astype(np.int64)
    np.save(sys.argv[1] + "/" + name + ".npy", p)
EOF
"$exe" confusion --truth "$work/truth.npy" --pred "$work/gudnt.npy" --pred2 "$work/guant.npy" \
  --names GUDNT,GUANT --out "$work/confusion" >/dev/null 2>&1
# KINDS="cem crops" runs those only.
KINDS=${KINDS:-grasps sampling cem compare heatmap crops seeds section sampling@sample grasps@score \
histogram edges counts samples confusion differences}

# The file a kind is drawn from.
input_of() {
  case $1 in
    *@sample) echo "$work/sampled/grasps.json" ;;
    *@score) echo "$work/scored/qualities.json" ;;
    histogram | edges | counts | samples) echo "$work/audit/audit.json" ;;
    confusion | differences) echo "$work/confusion/metrics.json" ;;
    *) echo "$work/demo/results.json" ;;
  esac
}

# The page of a PNG in inches from IHDR and pHYs: "W H".
page_inches() {
  /usr/bin/python3 - "$1" <<'EOF'
import struct, sys
b = open(sys.argv[1], "rb").read()
w, h = struct.unpack(">II", b[16:24])
i = 8
while b[i + 4:i + 8] != b"pHYs":
    i += 12 + struct.unpack(">I", b[i:i + 4])[0]
x, y, _ = struct.unpack(">IIB", b[i + 8:i + 17])
print(f"{w / (x * 0.0254):.4f} {h / (y * 0.0254):.4f}")
EOF
}

# Seconds of one command, from bash's clock.
seconds_of() {
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.5f", b - a}'
}

rows=()
for id in $KINDS; do
  kind=${id%@*} in=$(input_of "$id") name=${id/@/_}
  size=column note=""
  if ! err=$("$exe" figure "$kind" --in "$in" --out "$work/ours_$name.png" \
    --size column --dpi "$dpi" 2>&1 >/dev/null); then
    size=$(sed -n 's/.*smallest width that holds them is \([0-9.]*\).*/\1/p' <<<"$err")
    [[ -n "$size" ]] || { echo "figure $kind: $err" >&2; exit 1; }
    note=" (column too narrow: $size in)"
    "$exe" figure "$kind" --in "$in" --out "$work/ours_$name.png" \
      --size "$size" --dpi "$dpi" >/dev/null 2>&1
  fi
  read -r width_in height_in < <(page_inches "$work/ours_$name.png")
  width=$([[ $size == column ]] && echo 3.5 || echo "$size")
  ours=() theirs=() command=() startup=()
  for ((r = 1; r <= repeats; r++)); do
    cpp=$(taskset -c 0 "$build_dir/bin/bench_figures" "$in" "$kind" \
      "$work/ours_$name.png" "$width" 7 "$dpi" "$writes" 2>/dev/null)
    py=$(taskset -c 0 /usr/bin/python3 "$repo/bench/figures_matplotlib.py" "$id" "$in" \
      "$work/matplotlib_$name.png" "$width_in" "$height_in" "$dpi" "$writes")
    one=()
    for ((w = 1; w <= writes; w++)); do
      one+=("$(seconds_of taskset -c 0 "$exe" figure "$kind" --in "$in" \
        --out "$work/command_$name.png" --size "$size" --dpi "$dpi")")
    done
    ours+=("$(field median_s <<<"$cpp")") theirs+=("$(field median_s <<<"$py")")
    command+=("$(median "${one[@]}")") startup+=("$(field imports_and_loading_s <<<"$py")")
    echo "$id repeat $r: graspscope $cpp | matplotlib $py | figure command $(median "${one[@]}") s" >&2
  done
  o=$(median "${ours[@]}") t=$(median "${theirs[@]}") c=$(median "${command[@]}") s=$(median "${startup[@]}")
  rows+=("| $id$note | $width_in x $height_in | $o | $t | $(awk -v a="$o" -v b="$t" 'BEGIN {printf "%.1fx", b / a}') | $c | $s |")
done
if [[ -n "${KEEP:-}" ]]; then cp "$work"/ours_*.png "$work"/matplotlib_*.png "$KEEP"/; fi

echo "### Every figure kind at column width, PNG at $dpi dpi, median of $repeats repeats of $writes writes"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) vCPU shared with other" \
  "work, one core each (taskset); $(date -u +%Y-%m-%d)."
echo
echo "| kind | page (in) | graspscope, in-process (s) | matplotlib draw + savefig (s) | matplotlib / graspscope | \`graspscope figure\` command (s) | matplotlib imports + loading (s) |"
echo "|---|---|---:|---:|---:|---:|---:|"
printf '%s\n' "${rows[@]}"

#!/usr/bin/env bash
# Whole-process time to write a confusion-matrix PNG (1500 samples, 6 bins, the thesis's
# evaluation size): `graspscope confusion --out` (metrics.json, the annotated heatmap, the spread
# figure and report.html) against scikit-learn's ConfusionMatrixDisplay with matplotlib
# (bench/confusion_matplotlib.py, one figure), each a fresh process as a batch script runs them.
# Prints medians as markdown.
#   bench/confusion_figure.sh [BUILD_DIR=build] [REPEATS=5]
set -euo pipefail
source "$(dirname "$0")/common.sh" confusion 5 "$@"

/usr/bin/python3 -c "
import numpy as np
rng = np.random.default_rng(5)
t = rng.choice(6, 1500, p=[0.4, 0.2, 0.15, 0.1, 0.1, 0.05])
p = np.clip(t + rng.choice([-1, 0, 0, 0, 1], 1500), 0, 5)
np.save('$work/truth.npy', t); np.save('$work/pred.npy', p)"

seconds() { local s e; s=$(date +%s.%N); "$@" >/dev/null; e=$(date +%s.%N); awk -v a="$s" -v b="$e" 'BEGIN {print b - a}'; }

ours=() theirs=()
for ((r = 1; r <= repeats; r++)); do
  rm -rf "$work/out"
  ours+=("$(seconds "$build_dir/bin/graspscope" confusion --truth "$work/truth.npy" --pred "$work/pred.npy" --out "$work/out")")
  theirs+=("$(seconds /usr/bin/python3 "$repo/bench/confusion_matplotlib.py" "$work/truth.npy" "$work/pred.npy" "$work/mpl.png")")
  echo "repeat $r: graspscope ${ours[-1]} s | matplotlib ${theirs[-1]} s" >&2
done
o=$(median "${ours[@]}") t=$(median "${theirs[@]}")
echo "### Confusion figure, whole process, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; $(date -u +%Y-%m-%d)."
echo
echo "| tool | seconds per process |"
echo "|---|---:|"
echo "| graspscope confusion --out (heatmap, spread, metrics.json, report.html) | $o |"
echo "| scikit-learn ConfusionMatrixDisplay + matplotlib (heatmap only) | $t |"
awk -v a="$o" -v b="$t" 'BEGIN {printf "\nmatplotlib / graspscope: %.1fx\n", b / a}'

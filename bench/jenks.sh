#!/usr/bin/env bash
# Exact Jenks on a Dex-Net-sized metric (6.7 million robust-epsilon-like values, Gamma
# distributed, none zero: the hardest case, every value binned) into 5 non-collision classes:
# in-process (bench_jenks: sort, collapse ties, the exact programme) and the whole
# `graspscope bins --method jenks` process (reading the .npy, binning, labelling, statistics),
# against scikit-learn's KMeans(n_clusters=5, n_init=20) fitted on the same values in-process
# (bench/jenks_vs_kmeans.py), with both within-class sums of squares. One core each
# (taskset; OMP_NUM_THREADS=1 for scikit-learn), and the bins process on all cores too (the same
# edges), with peak resident memory by GNU time. Prints medians as a markdown table.
#   bench/jenks.sh [BUILD_DIR=build] [REPEATS=3] [VALUES=6700000]
set -euo pipefail
source "$(dirname "$0")/common.sh" jenks 3 "$@"
values=${bench_args[0]:-6700000}
values=${values#VALUES=}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

/usr/bin/python3 -c "
import numpy as np
rng = np.random.default_rng(7)
np.save('$work/metric.npy', rng.gamma(1.5, 0.001, $values).astype(np.float32))"

ours=() theirs=() inprocess=() peak=() every=() every_peak=()
for ((r = 1; r <= repeats; r++)); do
  timing=$(taskset -c 0 "$build_dir/bin/bench_jenks" "$work/metric.npy" 5)
  inprocess+=("$(field total_s <<<"$timing")")
  /usr/bin/time -f "%e %M" -o "$work/time.txt" taskset -c 0 "$build_dir/bin/graspscope" bins \
    "$work/metric.npy" --method jenks --json >"$work/bins.json"
  read -r s kib <"$work/time.txt"
  ours+=("$s") peak+=("$kib")
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$build_dir/bin/graspscope" bins \
    "$work/metric.npy" --method jenks --json >"$work/bins_every_core.json"
  read -r s kib <"$work/time.txt"
  every+=("$s") every_peak+=("$kib")
  /usr/bin/python3 -c "
import json, sys
one, every = (json.load(open(f))['edges'] for f in sys.argv[1:])
sys.exit(0 if one == every else 'jenks: the edges on one core and on all differ')" \
    "$work/bins.json" "$work/bins_every_core.json"
  py=$(taskset -c 0 /usr/bin/python3 "$repo/bench/jenks_vs_kmeans.py" "$work/metric.npy")
  echo "repeat $r: graspscope $timing, bins ${ours[-1]} s ${peak[-1]} KiB, on all cores" \
    "${every[-1]} s ${every_peak[-1]} KiB | scikit-learn $py" >&2
  theirs+=("$(field seconds <<<"$py")")
  kmeans_wss=$(field wss <<<"$py")
done
jenks_wss=$(/usr/bin/python3 -c "
import json; r = json.load(open('$work/bins.json')); print('%.10g' % sum(r['wss'][1:]))")
o=$(median "${ours[@]}") t=$(median "${theirs[@]}") i=$(median "${inprocess[@]}")
m=$(awk -v k="$(median "${peak[@]}")" 'BEGIN {printf "%.0f", k / 1024}')
e=$(median "${every[@]}")
em=$(awk -v k="$(median "${every_peak[@]}")" 'BEGIN {printf "%.0f", k / 1024}')
echo "### Exact Jenks into 5 classes, $values values, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), one core each (taskset) but the all-cores row; $(date -u +%Y-%m-%d)."
echo
echo "| method | seconds | within-class sum of squares |"
echo "|---|---:|---:|"
echo "| graspscope exact Jenks, in-process (sort + programme) | $i | $jenks_wss |"
echo "| graspscope bins --method jenks (whole process, peak $m MiB) | $o | $jenks_wss |"
echo "| the same on all $(getconf _NPROCESSORS_ONLN) cores (peak $em MiB) | $e | $jenks_wss |"
echo "| scikit-learn KMeans(5, n_init=20), fit only | $t | $kmeans_wss |"
awk -v a="$o" -v b="$t" -v c="$i" 'BEGIN {printf "\nscikit-learn / graspscope time: %.1fx in-process, %.1fx whole process\n", b / c, b / a}'

#!/usr/bin/env bash
# Audit throughput and memory, whole processes under GNU time (seconds and peak resident memory),
# side by side with numpy.load of the same files (bench/numpy_load_dataset.py), medians:
#  1. the full audit (every shard of every field read and checked, every binning method with
#     edge stability, the shuffle check, the class samples, figures and report) of 100 shards of
#     1000 datapoints, on all cores and with --threads 1;
#  2. the metric-only audit (--fields robust_ferrari_canny: the metric and collision_free read,
#     the images skipped) of a Dex-Net 2.0-sized dataset, 6,700 shards of 1000 datapoints (their
#     depth image files hard links to one shard's, as the audit does not read them);
#  3. peak memory against the number of shards: metric-only datasets of 1,000 and TINY (100,000)
#     shards of 10 datapoints.
#   bench/audit.sh [BUILD_DIR=build] [REPEATS=3]      env: DEXNET_SHARDS=6700 TINY=100000
set -euo pipefail
source "$(dirname "$0")/common.sh" audit 3 "$@"
dexnet=${DEXNET_SHARDS:-6700}
tiny=${TINY:-100000}
graspscope=$build_dir/bin/graspscope
make_dataset() { /usr/bin/python3 "$repo/bench/make_bench_dataset.py" "$@"; }

# Runs a command under GNU time; prints "seconds peak_kib".
measure() {
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null
  cat "$work/time.txt"
}
# The medians of REPEATS runs of a command: "seconds peak_mib".
medians() {
  local s=() m=() a b
  for ((r = 1; r <= repeats; r++)); do
    read -r a b < <(measure "$@")
    s+=("$a") m+=("$b")
    echo "  $*: $a s, $b KiB" >&2
  done
  echo "$(median "${s[@]}") $(awk -v k="$(median "${m[@]}")" 'BEGIN {printf "%.0f", k / 1024}')"
}

echo "### Dataset audit, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; $(date -u +%Y-%m-%d)."
echo

echo "generating 100 full shards, $dexnet metric shards (linked images), 1000 and $tiny tiny ones" >&2
make_dataset "$work/full" 100
make_dataset "$work/dexnet" "$dexnet" --linked-images
make_dataset "$work/tiny1k" 1000 10 --metric-only
make_dataset "$work/tiny" "$tiny" 10 --metric-only

metric=robust_ferrari_canny,collision_free
read -r full_s full_m < <(medians "$graspscope" audit "$work/full" --out "$work/a1")
read -r one_s one_m < <(medians "$graspscope" audit "$work/full" --threads 1 --out "$work/a2")
read -r np_s np_m < <(medians /usr/bin/python3 "$repo/bench/numpy_load_dataset.py" "$work/full")
read -r dx_s dx_m < <(medians "$graspscope" audit "$work/dexnet" --fields robust_ferrari_canny \
  --out "$work/a3")
read -r npdx_s npdx_m < <(medians /usr/bin/python3 "$repo/bench/numpy_load_dataset.py" \
  "$work/dexnet" "$metric")
read -r t1_s t1_m < <(medians "$graspscope" audit "$work/tiny1k" --out "$work/a4")
read -r t2_s t2_m < <(medians "$graspscope" audit "$work/tiny" --out "$work/a5")

echo "| audit | datapoints | graspscope s | numpy.load s | numpy / graspscope | graspscope peak MiB | numpy peak MiB |"
echo "|---|---:|---:|---:|---:|---:|---:|"
row() { awk -v l="$1" -v n="$2" -v a="$3" -v b="$4" -v ma="$5" -v mb="$6" \
  'BEGIN {printf "| %s | %d | %.2f | %s | %s | %d | %s |\n", l, n, a, b, b == "-" ? "-" : sprintf("%.2fx", b / a), ma, mb}'; }
row "full, 100 shards, all cores" 100000 "$full_s" "$np_s" "$full_m" "$np_m"
row "full, 100 shards, --threads 1" 100000 "$one_s" "$np_s" "$one_m" "$np_m"
row "metric only, $dexnet shards" $((dexnet * 1000)) "$dx_s" "$npdx_s" "$dx_m" "$npdx_m"
row "metric only, 1,000 shards of 10" 10000 "$t1_s" - "$t1_m" -
row "metric only, $tiny shards of 10" $((tiny * 10)) "$t2_s" - "$t2_m" -
awk -v s="$full_s" -v n="$dexnet" 'BEGIN {printf "\nFull audit extrapolated to %d shards (Dex-Net 2.0, 6.7 M datapoints) at the 100-shard rate: %.0f s (%.1f min)\n", n, s / 100 * n, s / 100 * n / 60}'

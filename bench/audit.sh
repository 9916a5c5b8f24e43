#!/usr/bin/env bash
# Audit throughput and memory: `graspscope audit` (whole process: every shard of every field read
# and checked, every binning method with edge stability, the shuffle check, the class samples)
# on Dex-Net-style datasets of 25 and 100 shards of 1000 datapoints, side by side with numpy.load
# of the same shards (bench/numpy_load_dataset.py), with the peak resident memory of each (GNU
# time). Peak memory must not grow with the number of shards. Prints medians as markdown.
#   bench/audit.sh [BUILD_DIR=build] [REPEATS=3]
set -euo pipefail
source "$(dirname "$0")/common.sh" audit 3 "$@"

# Runs a command under GNU time; prints "seconds peak_kib".
measure() {
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null
  cat "$work/time.txt"
}

echo "### Dataset audit, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; $(date -u +%Y-%m-%d)."
echo
echo "| shards (x 1000 datapoints) | graspscope audit s | numpy.load s | ratio | graspscope peak MiB | numpy peak MiB |"
echo "|---:|---:|---:|---:|---:|---:|"
for shards in 25 100; do
  /usr/bin/python3 "$repo/bench/make_bench_dataset.py" "$work/ds$shards" "$shards"
  ours=() theirs=() our_mem=() their_mem=()
  for ((r = 1; r <= repeats; r++)); do
    read -r s m < <(measure "$build_dir/bin/graspscope" audit "$work/ds$shards" --out "$work/audit$shards")
    ours+=("$s") our_mem+=("$m")
    read -r s m < <(measure /usr/bin/python3 "$repo/bench/numpy_load_dataset.py" "$work/ds$shards")
    theirs+=("$s") their_mem+=("$m")
    echo "$shards shards, repeat $r: graspscope ${ours[-1]} s ${our_mem[-1]} KiB | numpy ${theirs[-1]} s ${their_mem[-1]} KiB" >&2
  done
  awk -v n="$shards" -v a="$(median "${ours[@]}")" -v b="$(median "${theirs[@]}")" \
    -v ma="$(median "${our_mem[@]}")" -v mb="$(median "${their_mem[@]}")" \
    'BEGIN {printf "| %d | %.2f | %.2f | %.2fx | %.0f | %.0f |\n", n, a, b, b / a, ma / 1024, mb / 1024}'
done

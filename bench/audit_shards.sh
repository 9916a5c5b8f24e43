#!/usr/bin/env bash
# A sharded audit against the single process, whole processes timed, medians: the full audit of
# SHARDS (200) shards of 1000 datapoints (bench/make_bench_dataset.py) by one process on all
# cores and with --threads 1, against 2 parts (--shard 0/2 and 1/2, --threads 1 each) run side by
# side and then `audit merge`. Checks that the merged audit.json is the single process's. Also
# the merge's parts: the merge of parts audited with --samples 0 (no class sample images read
# from the dataset) and with --samples 0 --bootstraps 0 (no edge stability).
#   bench/audit_shards.sh [BUILD_DIR=build] [REPEATS=3]      env: SHARDS=200
set -euo pipefail
source "$(dirname "$0")/common.sh" audit_shards 3 "$@"
shards=${SHARDS:-200}
graspscope=$build_dir/bin/graspscope

now() { date +%s.%N; }
# Seconds of one run of a command line (eval'd, so that it may hold `&` and `wait`).
seconds() {
  local t0
  t0=$(now)
  eval "$1" >/dev/null
  awk -v a="$t0" -v b="$(now)" 'BEGIN {printf "%.3f", b - a}'
}

echo "generating $shards shards of 1000 datapoints" >&2
/usr/bin/python3 "$repo/bench/make_bench_dataset.py" "$work/ds" "$shards"

one=() single=() parts=() merge=() total=()
for ((r = 1; r <= repeats; r++)); do
  rm -rf "$work"/a1 "$work"/a2 "$work"/p0 "$work"/p1 "$work"/m
  one+=("$(seconds "\"$graspscope\" audit \"$work/ds\" --threads 1 --out \"$work/a1\"")")
  single+=("$(seconds "\"$graspscope\" audit \"$work/ds\" --out \"$work/a2\"")")
  parts+=("$(seconds "\"$graspscope\" audit \"$work/ds\" --threads 1 --shard 0/2 --out \"$work/p0\" &
    \"$graspscope\" audit \"$work/ds\" --threads 1 --shard 1/2 --out \"$work/p1\" & wait")")
  merge+=("$(seconds "\"$graspscope\" audit merge \"$work/p0\" \"$work/p1\" --out \"$work/m\"")")
  total+=("$(awk -v a="${parts[-1]}" -v b="${merge[-1]}" 'BEGIN {print a + b}')")
  cmp "$work/a2/audit.json" "$work/m/audit.json"
  echo "  run $r: --threads 1 ${one[-1]} s, all cores ${single[-1]} s, 2 parts ${parts[-1]} s, merge ${merge[-1]} s" >&2
done
# What the merge's time is made of.
"$graspscope" audit "$work/ds" --samples 0 --shard 0/2 --out "$work/s0" >/dev/null
"$graspscope" audit "$work/ds" --samples 0 --shard 1/2 --out "$work/s1" >/dev/null
"$graspscope" audit "$work/ds" --samples 0 --bootstraps 0 --shard 0/2 --out "$work/b0" >/dev/null
"$graspscope" audit "$work/ds" --samples 0 --bootstraps 0 --shard 1/2 --out "$work/b1" >/dev/null
nosamples=() nostability=()
for ((r = 1; r <= repeats; r++)); do
  nosamples+=("$(seconds "\"$graspscope\" audit merge \"$work/s0\" \"$work/s1\" --out \"$work/ms\"")")
  nostability+=("$(seconds "\"$graspscope\" audit merge \"$work/b0\" \"$work/b1\" --out \"$work/mb\"")")
done
one_s=$(median "${one[@]}")
single_s=$(median "${single[@]}")
parts_s=$(median "${parts[@]}")
merge_s=$(median "${merge[@]}")
total_s=$(median "${total[@]}")

echo "### Sharded audit, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; $(date -u +%Y-%m-%d)."
echo
echo "| $shards shards of 1000 | seconds | single process (all cores) / this |"
echo "|---|---:|---:|"
row() { awk -v l="$1" -v s="$2" -v b="$single_s" 'BEGIN {printf "| %s | %.2f | %.2fx |\n", l, s, b / s}'; }
row "one process, --threads 1" "$one_s"
row "one process, all cores" "$single_s"
row "2 parts side by side (--threads 1 each)" "$parts_s"
row "audit merge of the 2 parts" "$merge_s"
row "2 parts + merge (each run's sum)" "$total_s"
row "audit merge, parts of --samples 0" "$(median "${nosamples[@]}")"
row "audit merge, parts of --samples 0 --bootstraps 0" "$(median "${nostability[@]}")"

#!/usr/bin/env bash
# graspscope batch, whole processes, medians:
#  1. items/s of `batch --jobs 2` against `--jobs 1` on the same 24 items (2 meshes x 2 scorers
#     x 6 seeds, a 320 x 240 camera, 60 seeds, 2 CEM iterations), each in a fresh folder;
#  2. the batch's own overhead per item: `batch --jobs 1` against the same items' specs run one
#     after another by `graspscope run specs/ID.yaml` in a shell loop (the same threads);
#  3. the report of a 1,000-item batch (tiny items: a 96 x 72 camera, 8 seeds, 1 iteration):
#     `batch report DIR`;
#  4. on a single-node Slurm started here (bench/batch_slurm.py): an audit of SHARDS (200)
#     shards of 1000 datapoints in 2 parts on 2 array tasks, joined by the merge job, against the
#     audit in one task.
#   bench/batch.sh [BUILD_DIR=build] [REPEATS=3]      env: REPORT_ITEMS=1000 SHARDS=200
set -euo pipefail
source "$(dirname "$0")/common.sh" batch 3 "$@"
graspscope=$build_dir/bin/graspscope
report_items=${REPORT_ITEMS:-1000}
shards=${SHARDS:-200}
mkdir -p "$work/meshes"
cp "$repo/assets/meshes/box.obj" "$repo/assets/meshes/cylinder.stl" "$work/meshes/"

# A batch file of two meshes x two scorers x SEEDS seeds at a camera of W x H.
write_batch() {  # FILE W H SESSION_SEEDS ITERATIONS SEEDS
  local fx
  fx=$(awk -v w="$2" 'BEGIN {print 525 * w / 640}')
  cat > "$1" <<EOF
session:
  scene:
    camera: {image_width: $2, image_height: $3, fx: $fx, fy: $fx, cx: $(( $2 / 2 )), cy: $(( $3 / 2 )), height: 0.5}
  sampler: {min_distance_from_border: $(( $2 / 16 ))}
  cem: {seeds: $4, samples: 20, iterations: $5}
  grasp_function: {enabled: false}
objects:
  - mesh: $work/meshes/*
scorers:
  - {name: robust, kind: analytic, analytic: {samples: 10}}
  - {name: nominal, kind: analytic, analytic: {samples: 1}}
seeds: [$(seq -s, 0 $(( $6 - 1 )))]
EOF
}

seconds() {  # the wall time of a command, in seconds
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1 || true
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", b - a}'
}

write_batch "$work/items.yaml" 320 240 60 2 6
items=24
one=() two=() serial=() direct=()
for ((r = 1; r <= repeats; r++)); do
  rm -rf "$work/j1" "$work/j2" "$work/s1" "$work/direct"
  one+=("$(seconds "$graspscope" batch "$work/items.yaml" --out "$work/j1" --jobs 1)")
  serial+=("$(seconds "$graspscope" batch "$work/items.yaml" --out "$work/s1" --jobs 1 --threads 1)")
  two+=("$(seconds "$graspscope" batch "$work/items.yaml" --out "$work/j2" --jobs 2)")
  # The same items without the batch: each spec run on its own, with the threads --jobs 1 gives.
  direct+=("$(seconds bash -c "for s in '$work'/j1/specs/*.yaml; do '$graspscope' run \"\$s\" --out '$work'/direct/\$(basename \"\$s\" .yaml) --threads $(nproc) || exit 1; done")")
  echo "  run $r: jobs 1 ${one[-1]} s, jobs 1 threads 1 ${serial[-1]} s, jobs 2 ${two[-1]} s, direct loop ${direct[-1]} s" >&2
done
t1=$(median "${one[@]}") t2=$(median "${two[@]}") ts=$(median "${serial[@]}") td=$(median "${direct[@]}")

rm -rf "$work/report"
write_batch "$work/report.yaml" 96 72 8 1 $(( report_items / 4 ))
echo "  running the $report_items-item batch once (for its report)" >&2
made=$(seconds "$graspscope" batch "$work/report.yaml" --out "$work/report" --jobs "$(nproc)")
done_items=$(grep -c '"state": "done"' "$work/report/summary.json" || true)
report=()
for ((r = 1; r <= repeats; r++)); do
  report+=("$(seconds "$graspscope" batch report "$work/report")")
done
tr=$(median "${report[@]}")

echo "### graspscope batch, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs; $(date -u +%Y-%m-%d)."
echo
echo "| what | seconds | per item | ratio |"
echo "|---|---|---|---|"
awk -v t1="$t1" -v t2="$t2" -v ts="$ts" -v td="$td" -v n="$items" 'BEGIN {
  printf "| %d items, `--jobs 1` (each item on 2 threads) | %.2f | %.3f s | 1 |\n", n, t1, t1 / n
  printf "| %d items, `--jobs 1 --threads 1` | %.2f | %.3f s | %.2f |\n", n, ts, ts / n, t1 / ts
  printf "| %d items, `--jobs 2` (each item on 1 thread) | %.2f | %.3f s | %.2fx the items/s of `--jobs 1`, %.2fx of `--jobs 1 --threads 1` |\n", n, t2, t2 / n, t1 / t2, ts / t2
  printf "| the same specs, `graspscope run` in a shell loop | %.2f | %.3f s | batch overhead %.0f ms an item |\n", td, td / n, 1000 * (t1 - td) / n
}'
awk -v tr="$tr" -v n="$report_items" -v d="$done_items" -v made="$made" 'BEGIN {
  printf "| `batch report` of %d items (%d done; the batch itself took %.0f s) | %.2f | %.2f ms | |\n", n, d, made, tr, 1000 * tr / n
}'
if command -v slurmctld >/dev/null || [ -x /usr/sbin/slurmctld ]; then
  echo "  generating $shards shards of 1000 datapoints for the Slurm audit" >&2
  /usr/bin/python3 "$repo/bench/make_bench_dataset.py" "$work/ds" "$shards"
  slurm=$(/usr/bin/python3 "$repo/bench/batch_slurm.py" "$graspscope" "$work" "$work/ds" "$repeats")
  awk -v a="$(echo "$slurm" | field slurm_one_task_s)" -v b="$(echo "$slurm" | field slurm_two_tasks_s)" \
      -v c="$(echo "$slurm" | field slurm_one_task_pass1_s)" -v d="$(echo "$slurm" | field slurm_two_tasks_pass1_s)" -v n="$shards" 'BEGIN {
    printf "| audit of %d shards, one Slurm task | %.2f | | 1 |\n", n, a
    printf "| the same in 2 parts on 2 Slurm tasks, joined by the merge job | %.2f | | %.2fx |\n", b, a / b
    printf "| audit of %d shards with `samples: 0, bootstraps: 0`, one Slurm task | %.2f | | 1 |\n", n, c
    printf "| the same in 2 parts on 2 Slurm tasks, joined by the merge job | %.2f | | %.2fx |\n", d, c / d
  }'
fi

#!/usr/bin/env bash
# The demo session (assets/sessions/demo.yaml: six objects, 200 antipodal seeds, robust analytic
# scoring with 25 perturbations, three CEM iterations of 50, the same seeds through the CEM with
# the nominal metric for comparison, the grasp function, figures, report)
# run by `graspscope demo` on one core (taskset, --threads 1) and on all cores, REPEATS times
# (results.json must be the same bytes both ways): the processes' wall times and each
# stage's seconds from timings.json, as medians. Side by side for the CEM stage: scikit-learn's
# GaussianMixture (gqcnn's policy fits and samples with it) fitting and sampling the same elites
# with the same sizes (bench/cem_sklearn.py, on the run's results.json).
#   bench/demo_session.sh [BUILD_DIR=build] [REPEATS=5]
set -euo pipefail
source "$(dirname "$0")/common.sh" demo_session 5 "$@"

stages=(scene render sample score cem compare grasp_function results figures report)
declare -A seconds
walls=() all_cores=() sklearn=()
for ((r = 1; r <= repeats; r++)); do
  # Every core (the default --threads 0), then one core, whose stages are the table's.
  rm -rf "$work/all"
  start=$(date +%s.%N)
  "$build_dir/bin/graspscope" demo --out "$work/all" > /dev/null 2> "$work/err" ||
    { cat "$work/err"; exit 1; }
  end=$(date +%s.%N)
  all_cores+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
  rm -rf "$work/demo"
  start=$(date +%s.%N)
  taskset -c 0 "$build_dir/bin/graspscope" demo --threads 1 --out "$work/demo" > /dev/null 2> "$work/err" ||
    { cat "$work/err"; exit 1; }
  end=$(date +%s.%N)
  walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
  cmp -s "$work/all/results.json" "$work/demo/results.json" ||
    { echo "results.json differs between all cores and one" >&2; exit 1; }
  for s in "${stages[@]}"; do
    v=$(/usr/bin/python3 -c "import json,sys; t=json.load(open(sys.argv[1])); print(sum(x['seconds'] for x in t['stages'] if x['stage']==sys.argv[2]))" "$work/demo/timings.json" "$s")
    seconds[$s]+="$v "
  done
  sklearn+=("$(taskset -c 0 /usr/bin/python3 "$repo/bench/cem_sklearn.py" "$work/demo/results.json" | field median_s)")
  echo "repeat $r: wall ${walls[-1]} s on one core, ${all_cores[-1]} s on $(nproc), sklearn CEM stage ${sklearn[-1]} s" >&2
done

echo "### The demo session, one core, median of $repeats runs"
echo
echo "Machine: $(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1), one core (taskset); $(date +%F)."
echo
echo "| stage | seconds |"
echo "|---|---:|"
for s in "${stages[@]}"; do
  # shellcheck disable=SC2086
  printf '| %s | %.3f |\n' "$s" "$(median ${seconds[$s]})"
done
printf '| whole process (wall, incl. start-up and exit) | %.3f |\n' "$(median "${walls[@]}")"
printf '| whole process on all %d cores (--threads 0; same results.json bytes) | %.3f |\n' "$(nproc)" "$(median "${all_cores[@]}")"
echo
printf 'CEM stage (3 mixture fits and 150 draws, without the scoring): graspscope %.4f s, scikit-learn GaussianMixture %.4f s\n' \
  "$(median ${seconds[cem]})" "$(median "${sklearn[@]}")"

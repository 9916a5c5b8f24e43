#!/usr/bin/env bash
# Grasps sampled per second and aligned crops per second on the demo scene's depth image, for
# graspscope (bench_sampler, in-process, one thread) and a Python NumPy/SciPy/OpenCV version of
# the same steps written the way gqcnn and dex-net write them (bench/gqcnn_style_sampler.py), side
# by side in one run. Prints medians and ratios as a markdown table.
#   bench/sample_grasps.sh [BUILD_DIR=build] [REPEATS=5]
set -euo pipefail
source "$(dirname "$0")/common.sh" sample 5 "$@"

"$build_dir/bin/graspscope" demo --out "$work/demo" >/dev/null 2>&1
depth="$work/demo/depth.npy"
grasps=200
calls=5  # sampler calls per repeat

cpp_grasps=() cpp_crops=() py_grasps=() py_crops=()
for ((r = 1; r <= repeats; r++)); do
  cpp=$("$build_dir/bin/bench_sampler" "$depth" "$grasps" "$calls")
  py=$(/usr/bin/python3 "$repo/bench/gqcnn_style_sampler.py" "$depth" "$grasps" "$calls")
  echo "repeat $r: graspscope $cpp | python $py" >&2
  cpp_grasps+=("$(field grasps_per_s <<<"$cpp")") cpp_crops+=("$(field crops_per_s <<<"$cpp")")
  py_grasps+=("$(field grasps_per_s <<<"$py")") py_crops+=("$(field crops_per_s <<<"$py")")
done
edges=$(field edges <<<"$cpp")
cg=$(median "${cpp_grasps[@]}") cc=$(median "${cpp_crops[@]}")
pg=$(median "${py_grasps[@]}") pc=$(median "${py_crops[@]}")
echo "### Antipodal sampling and crops on the demo scene (640 x 480, $edges edge pixels), median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs, one thread each; $(date -u +%Y-%m-%d)."
echo
echo "| step | graspscope | Python (gqcnn's way) | ratio |"
echo "|---|---:|---:|---:|"
awk -v a="$cg" -v b="$pg" 'BEGIN {printf "| grasps sampled per second (%d per call) | %.0f | %.0f | %.1fx |\n", '"$grasps"', a, b, a / b}'
awk -v a="$cc" -v b="$pc" 'BEGIN {printf "| 32 x 32 aligned crops per second | %.0f | %.0f | %.1fx |\n", a, b, a / b}'

#!/usr/bin/env bash
# Ferrari-Canny epsilon evaluations per second on one core for each demo object, graspscope
# (bench_epsilon: Embree contacts + the expanding wrench hull) side by side with the NumPy +
# SciPy version written dex-net's way (bench/ferrari_canny_numpy.py: vectorised ray casting,
# scipy.spatial.ConvexHull), on the same 1000 random grasps per object; and robust epsilons
# (25 perturbations) per second. Checks that both give the same epsilons. Prints medians and
# ratios as a markdown table.
#   bench/epsilon.sh [BUILD_DIR=build] [REPEATS=3]
set -euo pipefail
source "$(dirname "$0")/common.sh" epsilon 3 "$@"
grasps=1000

echo "### Ferrari-Canny epsilon, $grasps random grasps per demo object, median of $repeats"
echo
echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -n 1), $(nproc) CPUs, one thread each; $(date -u +%Y-%m-%d)."
echo
echo "| object | triangles | force closure | graspscope eps/s | Python eps/s | ratio | graspscope robust (25) grasps/s | largest difference |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for mesh in box.obj cylinder.stl mug.obj l_shape.off sphere.ply plate.stl; do
  cpp_eps=() cpp_robust=() py_eps=()
  for ((r = 1; r <= repeats; r++)); do
    cpp=$("$build_dir/bin/bench_epsilon" "$repo/assets/meshes/$mesh" "$work" "$grasps" 2)
    py=$(/usr/bin/python3 "$repo/bench/ferrari_canny_numpy.py" --mesh "$work/mesh.obj" \
      --grasps "$work/grasps.npy" --out "$work/python_eps.npy" --seconds 2)
    echo "$mesh repeat $r: graspscope $cpp | python $py" >&2
    cpp_eps+=("$(field evaluations_per_s <<<"$cpp")") cpp_robust+=("$(field robust_grasps_per_s <<<"$cpp")")
    py_eps+=("$(json_field evaluations_per_second <<<"$py")")
  done
  # Agreement: epsilons below 1e-9 are the origin on the hull's boundary, zero for both.
  check=$(/usr/bin/python3 -c "
import numpy as np
a = np.load('$work/eps.npy'); b = np.load('$work/python_eps.npy')
print('%d %.1e' % ((a > 1e-9).sum(), np.abs(a - b).max()))")
  read -r closure difference <<<"$check"
  triangles=$(field triangles <<<"$cpp")
  ce=$(median "${cpp_eps[@]}") cr=$(median "${cpp_robust[@]}") pe=$(median "${py_eps[@]}")
  awk -v m="${mesh%.*}" -v t="$triangles" -v f="$closure" -v a="$ce" -v b="$pe" -v r="$cr" -v d="$difference" \
    'BEGIN {printf "| %s | %d | %d | %.0f | %.0f | %.1fx | %.0f | %s |\n", m, t, f, a, b, a / b, r, d}'
done

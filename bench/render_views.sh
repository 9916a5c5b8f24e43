#!/usr/bin/env bash
# Benchmarks views/s of `graspscope render MESH --views N --formats npy --out DIR` (640x480) against
# its peers on three closed spheres (~1k, 10k, 100k triangles): the raw C++ OSMesa loop
# (bench_raw_osmesa, with tuned and with default glibc malloc) and the same loop in PyOpenGL.
# Every repeat runs all of them side by side, so drift hits each alike; the medians and the ratios
# graspscope/raw and graspscope/python are printed as markdown tables on stdout, progress on stderr.
#
# Usage: bench/render_views.sh [BUILD_DIR=build] [REPEATS=5]
#   BUILD_DIR holds bin/bench_raw_osmesa and bin/graspscope ("build" or "BUILD_DIR=build").
#   VIEWS="400 200 40" (environment) overrides the views per run for the 1k, 10k and 100k meshes.
# Without BUILD_DIR/bin/graspscope the graspscope column is skipped with a message.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
python=/usr/bin/python3

build_dir=build
repeats=5
positional=0
for arg in "$@"; do
  case "$arg" in
    -h | --help)
      sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    BUILD_DIR=*) build_dir=${arg#BUILD_DIR=} ;;
    REPEATS=*) repeats=${arg#REPEATS=} ;;
    *)
      positional=$((positional + 1))
      if [[ $positional -eq 1 ]]; then
        build_dir=$arg
      elif [[ $positional -eq 2 ]]; then
        repeats=$arg
      else
        echo "render_views.sh: too many arguments" >&2
        exit 2
      fi
      ;;
  esac
done
if ! [[ "$repeats" =~ ^[1-9][0-9]*$ ]]; then
  echo "render_views.sh: REPEATS must be a positive integer, got '$repeats'" >&2
  exit 2
fi
# A relative BUILD_DIR is taken from the current directory if it is there, else from the repo root.
if [[ "$build_dir" != /* && ! -d "$build_dir" ]]; then
  build_dir="$repo/$build_dir"
fi
if [[ ! -d "$build_dir" ]]; then
  echo "render_views.sh: build directory not found: $build_dir" >&2
  exit 2
fi
build_dir=$(cd "$build_dir" && pwd)

raw_bin="$build_dir/bin/bench_raw_osmesa"
gs_bin="$build_dir/bin/graspscope"
if [[ ! -x "$raw_bin" ]]; then
  echo "render_views.sh: $raw_bin is missing; build it with" >&2
  echo "  cmake --build $build_dir --target bench_raw_osmesa" >&2
  exit 2
fi
have_gs=1
if [[ ! -x "$gs_bin" ]]; then
  have_gs=0
  echo "render_views.sh: $gs_bin not found: SKIPPING the graspscope column (c);" \
    "only the raw and PyOpenGL loops are measured." >&2
fi

read -r -a views_per_mesh <<<"${VIEWS:-400 200 40}"
meshes=(sphere_1k sphere_10k sphere_100k)
if [[ ${#views_per_mesh[@]} -ne ${#meshes[@]} ]]; then
  echo "render_views.sh: VIEWS needs ${#meshes[@]} numbers" >&2
  exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/graspscope_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$python" "$repo/bench/make_bench_meshes.py" "$work/meshes" >&2

now_ns() { date +%s%N; }
# views/s from a view count and a start and end time in nanoseconds.
rate() { awk -v n="$1" -v t0="$2" -v t1="$3" 'BEGIN { printf "%.2f", n / ((t1 - t0) / 1e9) }'; }
median() {
  printf '%s\n' "$@" | sort -g |
    awk '{ a[NR] = $1 }
      END {
        if (NR % 2) print a[(NR + 1) / 2]
        else printf "%.2f\n", (a[NR / 2] + a[NR / 2 + 1]) / 2
      }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "n/a" }'; }
# Reads the fps= field of a loop's "frames=N seconds=S fps=F" line.
fps_of() { sed -n 's/.*fps=\([0-9.]*\).*/\1/p' "$1" | tail -n 1; }

# Runs a loop program; prints "LOOP_FPS PROCESS_VIEWS_PER_S" or fails with its log.
run_loop() {
  local label=$1 n=$2
  shift 2
  local t0 t1 fps
  t0=$(now_ns)
  if ! "$@" >"$work/out.txt" 2>"$work/err.txt"; then
    echo "render_views.sh: $label failed:" >&2
    cat "$work/out.txt" "$work/err.txt" >&2
    exit 1
  fi
  t1=$(now_ns)
  fps=$(fps_of "$work/out.txt")
  if [[ -z "$fps" ]]; then
    echo "render_views.sh: $label printed no fps= line" >&2
    exit 1
  fi
  echo "$fps $(rate "$n" "$t0" "$t1")"
}

renderer=""
declare -A med
for i in "${!meshes[@]}"; do
  name=${meshes[$i]}
  n=${views_per_mesh[$i]}
  mesh="$work/meshes/$name.ply"
  raw=() raw_p=() raw_d=() raw_dp=() py=() py_p=() gs_runs=() gs_table_runs=()
  for ((r = 1; r <= repeats; r++)); do
    echo "== $name ($n views) repeat $r/$repeats" >&2
    res=$(run_loop "bench_raw_osmesa" "$n" "$raw_bin" "$mesh" "$n")
    read -r f p <<<"$res"
    raw+=("$f") raw_p+=("$p")
    [[ -n "$renderer" ]] || renderer=$(sed -n 's/^renderer=\(.*\) version=.*/\1/p' "$work/err.txt")
    res=$(run_loop "bench_raw_osmesa (default malloc)" "$n" \
      env BENCH_DEFAULT_MALLOC=1 "$raw_bin" "$mesh" "$n")
    read -r f p <<<"$res"
    raw_d+=("$f") raw_dp+=("$p")
    res=$(run_loop "pyopengl_osmesa_loop.py" "$n" \
      "$python" "$repo/bench/pyopengl_osmesa_loop.py" "$mesh" "$n")
    read -r f p <<<"$res"
    py+=("$f") py_p+=("$p")
    echo "   raw ${raw[-1]}  raw-default-malloc ${raw_d[-1]}  python ${py[-1]} views/s" >&2
    if [[ $have_gs -eq 1 ]]; then
      # --no-table draws what the peers draw (the mesh alone); the second run adds the table
      # plane under it, as users render by default.
      for table in no yes; do
        out="$work/gs_out"
        rm -rf "$out"
        flags=(--views "$n" --formats npy --out "$out")
        [[ $table == yes ]] || flags+=(--no-table)
        t0=$(now_ns)
        if ! "$gs_bin" render "$mesh" "${flags[@]}" >"$work/gs.log" 2>&1; then
          echo "render_views.sh: graspscope render failed:" >&2
          tail -n 30 "$work/gs.log" >&2
          exit 1
        fi
        t1=$(now_ns)
        npy_count=$( (find "$out" -name '*.npy' 2>/dev/null || true) | wc -l)
        [[ $npy_count -eq $n ]] || echo "render_views.sh: warning: graspscope wrote $npy_count of $n .npy files" >&2
        if [[ $table == yes ]]; then
          gs_table_runs+=("$(rate "$n" "$t0" "$t1")")
          echo "   graspscope on a table ${gs_table_runs[-1]} views/s (whole process)" >&2
        else
          gs_runs+=("$(rate "$n" "$t0" "$t1")")
          echo "   graspscope ${gs_runs[-1]} views/s (whole process, $npy_count .npy files)" >&2
        fi
      done
    fi
  done
  tris=$(sed -n 's/^element face \([0-9]*\).*/\1/p' "$mesh" | head -n 1)
  med[$name.tris]=$tris
  med[$name.n]=$n
  med[$name.raw]=$(median "${raw[@]}")
  med[$name.raw_p]=$(median "${raw_p[@]}")
  med[$name.raw_d]=$(median "${raw_d[@]}")
  med[$name.raw_dp]=$(median "${raw_dp[@]}")
  med[$name.py]=$(median "${py[@]}")
  med[$name.py_p]=$(median "${py_p[@]}")
  if [[ $have_gs -eq 1 ]]; then
    med[$name.gs]=$(median "${gs_runs[@]}")
    med[$name.gs_table]=$(median "${gs_table_runs[@]}")
  else
    med[$name.gs]=skipped
    med[$name.gs_table]=skipped
  fi
done

cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)
echo "### render --views, 640 x 480, median of $repeats (views/s)"
echo
echo "Machine: ${cpu:-unknown CPU}, $(nproc) CPUs; renderer: ${renderer:-unknown};" \
  "LP_NUM_THREADS=${LP_NUM_THREADS:-unset}; $(date -u +%Y-%m-%d)."
echo
echo "| mesh | triangles | views | raw C++ loop | raw, default malloc | PyOpenGL loop" \
  "| graspscope | graspscope/raw | graspscope/python |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for name in "${meshes[@]}"; do
  gs_med=${med[$name.gs]}
  if [[ $gs_med == skipped ]]; then
    r_raw=n/a r_py=n/a
  else
    r_raw=$(ratio "$gs_med" "${med[$name.raw]}")
    r_py=$(ratio "$gs_med" "${med[$name.py]}")
  fi
  echo "| $name | ${med[$name.tris]} | ${med[$name.n]} | ${med[$name.raw]} | ${med[$name.raw_d]}" \
    "| ${med[$name.py]} | $gs_med | $r_raw | $r_py |"
done
echo
echo "Raw and PyOpenGL columns: the render loop only (context, mesh load and upload excluded)."
echo "graspscope: the whole process, mesh load and .npy writing included. The same, whole process:"
echo
echo "| mesh | raw C++ process | raw, default malloc, process | PyOpenGL process | graspscope" \
  "| graspscope/raw | graspscope/python | graspscope on a table |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for name in "${meshes[@]}"; do
  gs_med=${med[$name.gs]}
  if [[ $gs_med == skipped ]]; then
    r_raw=n/a r_py=n/a
  else
    r_raw=$(ratio "$gs_med" "${med[$name.raw_p]}")
    r_py=$(ratio "$gs_med" "${med[$name.py_p]}")
  fi
  echo "| $name | ${med[$name.raw_p]} | ${med[$name.raw_dp]} | ${med[$name.py_p]}" \
    "| $gs_med | $r_raw | $r_py | ${med[$name.gs_table]} |"
done
if [[ $have_gs -eq 0 ]]; then
  echo
  echo "graspscope was not measured: $gs_bin does not exist."
fi

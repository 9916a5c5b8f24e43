#!/usr/bin/env bash
# Benchmarks views/s of `graspscope render MESH --views N --formats npy --out DIR` (640x480) on
# each of its back ends (osmesa, egl, raycast) against its peers on three closed spheres (~1k, 10k,
# 100k triangles): the raw C++ OSMesa loop (bench_raw_osmesa, with tuned and with default glibc
# malloc) and the same loop in PyOpenGL. graspscope's back ends are timed twice: in the raw loop's
# loop (bench_renderer_loop: same cameras, depth only, context and mesh load untimed) and as whole
# processes, without and with the table. Every repeat runs all of them side by side, so drift hits
# each alike; the medians and ratios are printed as markdown tables on stdout, progress on stderr.
#
# Usage: bench/render_views.sh [BUILD_DIR=build] [REPEATS=5]
#   BUILD_DIR holds bin/bench_raw_osmesa, bin/bench_renderer_loop and bin/graspscope.
#   VIEWS="400 200 40" (environment) overrides the views per run for the 1k, 10k and 100k meshes.
#   BACKENDS="osmesa egl raycast" (environment) picks graspscope's back ends.
# Without BUILD_DIR/bin/graspscope or bin/bench_renderer_loop those columns are skipped with a
# message.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
python=/usr/bin/python3

build_dir=build
repeats=5
positional=0
for arg in "$@"; do
  case "$arg" in
    -h | --help)
      sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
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
loop_bin="$build_dir/bin/bench_renderer_loop"
read -r -a backends <<<"${BACKENDS:-osmesa egl raycast}"
if [[ ! -x "$raw_bin" ]]; then
  echo "render_views.sh: $raw_bin is missing; build it with" >&2
  echo "  cmake --build $build_dir --target bench_raw_osmesa" >&2
  exit 2
fi
have_gs=1
if [[ ! -x "$gs_bin" ]]; then
  have_gs=0
  echo "render_views.sh: $gs_bin not found: SKIPPING the graspscope process columns." >&2
fi
have_loop=1
if [[ ! -x "$loop_bin" ]]; then
  have_loop=0
  echo "render_views.sh: $loop_bin not found: SKIPPING the graspscope loop columns." >&2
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

# graspscope render on MESH with N views and extra flags; prints views/s of the whole process.
run_graspscope() {
  local mesh=$1 n=$2
  shift 2
  local out="$work/gs_out" t0 t1 npy_count
  rm -rf "$out"
  t0=$(now_ns)
  if ! "$gs_bin" render "$mesh" --views "$n" --formats npy --out "$out" "$@" >"$work/gs.log" 2>&1; then
    echo "render_views.sh: graspscope render $* failed:" >&2
    tail -n 30 "$work/gs.log" >&2
    exit 1
  fi
  t1=$(now_ns)
  npy_count=$( (find "$out" -name '*.npy' 2>/dev/null || true) | wc -l)
  [[ $npy_count -eq $n ]] || echo "render_views.sh: warning: graspscope wrote $npy_count of $n .npy files" >&2
  rate "$n" "$t0" "$t1"
}

renderer=""
declare -A med runs
for i in "${!meshes[@]}"; do
  name=${meshes[$i]}
  n=${views_per_mesh[$i]}
  mesh="$work/meshes/$name.ply"
  runs=()
  for ((r = 1; r <= repeats; r++)); do
    echo "== $name ($n views) repeat $r/$repeats" >&2
    res=$(run_loop "bench_raw_osmesa" "$n" "$raw_bin" "$mesh" "$n")
    read -r f p <<<"$res"
    runs[raw]+=" $f" runs[raw_p]+=" $p"
    [[ -n "$renderer" ]] || renderer=$(sed -n 's/^renderer=\(.*\) version=.*/\1/p' "$work/err.txt")
    res=$(run_loop "bench_raw_osmesa (default malloc)" "$n" \
      env BENCH_DEFAULT_MALLOC=1 "$raw_bin" "$mesh" "$n")
    read -r f p <<<"$res"
    runs[raw_d]+=" $f" runs[raw_dp]+=" $p"
    res=$(run_loop "pyopengl_osmesa_loop.py" "$n" \
      "$python" "$repo/bench/pyopengl_osmesa_loop.py" "$mesh" "$n")
    read -r f p <<<"$res"
    runs[py]+=" $f" runs[py_p]+=" $p"
    line="   raw $(echo ${runs[raw]} | awk '{print $NF}')  python $(echo ${runs[py]} | awk '{print $NF}')"
    for b in "${backends[@]}"; do
      if [[ $have_loop -eq 1 ]]; then
        res=$(run_loop "bench_renderer_loop $b" "$n" "$loop_bin" "$mesh" "$n" "$b")
        read -r f p <<<"$res"
        runs[loop_$b]+=" $f"
        line+="  $b loop $f"
      fi
      if [[ $have_gs -eq 1 ]]; then
        # --no-table draws what the peers draw (the mesh alone); the second run adds the table
        # plane under it, as users render by default.
        f=$(run_graspscope "$mesh" "$n" --backend "$b" --no-table)
        runs[gs_$b]+=" $f"
        f=$(run_graspscope "$mesh" "$n" --backend "$b")
        runs[table_$b]+=" $f"
        line+="  $b process ${runs[gs_$b]##* }, on a table $f"
      fi
    done
    echo "$line views/s" >&2
  done
  med[$name.tris]=$(sed -n 's/^element face \([0-9]*\).*/\1/p' "$mesh" | head -n 1)
  med[$name.n]=$n
  for key in "${!runs[@]}"; do
    # shellcheck disable=SC2086
    med[$name.$key]=$(median ${runs[$key]})
  done
done

cell() { echo "${med[$1]:-n/a}"; }
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -n 1)
echo "### render --views, 640 x 480, median of $repeats (views/s)"
echo
echo "Machine: ${cpu:-unknown CPU}, $(nproc) CPUs; OpenGL renderer: ${renderer:-unknown};" \
  "LP_NUM_THREADS=${LP_NUM_THREADS:-unset}; $(date -u +%Y-%m-%d)."
echo
echo "Render loops (context, mesh load and upload excluded; depth read back every frame):"
echo
header="| mesh | triangles | views | raw C++ loop | raw, default malloc | PyOpenGL loop"
rule="|---|---:|---:|---:|---:|---:"
for b in "${backends[@]}"; do header+=" | $b loop"; rule+="|---:"; done
for b in "${backends[@]}"; do header+=" | $b/raw"; rule+="|---:"; done
echo "$header |"
echo "$rule|"
for name in "${meshes[@]}"; do
  row="| $name | ${med[$name.tris]} | ${med[$name.n]} | $(cell $name.raw) | $(cell $name.raw_d) | $(cell $name.py)"
  for b in "${backends[@]}"; do row+=" | $(cell $name.loop_$b)"; done
  for b in "${backends[@]}"; do row+=" | $(ratio "$(cell $name.loop_$b)" "$(cell $name.raw)")"; done
  echo "$row |"
done
echo
echo "Whole processes (start-up, mesh load, mass properties, stable poses, context; graspscope"
echo "also writes one depth.npy per view), the mesh alone, and graspscope on a table:"
echo
header="| mesh | raw C++ process | raw, default malloc | PyOpenGL process"
rule="|---|---:|---:|---:"
for b in "${backends[@]}"; do header+=" | graspscope $b"; rule+="|---:"; done
for b in "${backends[@]}"; do header+=" | $b/raw"; rule+="|---:"; done
for b in "${backends[@]}"; do header+=" | $b on a table"; rule+="|---:"; done
echo "$header |"
echo "$rule|"
for name in "${meshes[@]}"; do
  row="| $name | $(cell $name.raw_p) | $(cell $name.raw_dp) | $(cell $name.py_p)"
  for b in "${backends[@]}"; do row+=" | $(cell $name.gs_$b)"; done
  for b in "${backends[@]}"; do row+=" | $(ratio "$(cell $name.gs_$b)" "$(cell $name.raw_p)")"; done
  for b in "${backends[@]}"; do row+=" | $(cell $name.table_$b)"; done
  echo "$row |"
done

# Sourced by the bench/*.sh drivers: their two common arguments, a scratch folder removed on exit,
# medians and key=value fields.
#   source "$(dirname "$0")/common.sh" NAME DEFAULT_REPEATS "$@"
# sets build_dir (first argument or BUILD_DIR=..., default build), repeats (second or
# REPEATS=...), repo, work (a fresh folder) and bench_args (the arguments after those two).
bench_name=$1
default_repeats=$2
shift 2
build_dir=${1:-build}
repeats=${2:-$default_repeats}
build_dir=${build_dir#BUILD_DIR=}
repeats=${repeats#REPEATS=}
bench_args=("${@:3}")
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/graspscope_${bench_name}_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
# The value of key=value in stdin; json_field: of "key": value.
field() { sed -n "s/.*$1=\([0-9.e+-]*\).*/\1/p"; }
json_field() { sed -n "s/.*\"$1\": \([0-9.e+-]*\).*/\1/p"; }

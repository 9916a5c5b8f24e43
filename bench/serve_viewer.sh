#!/usr/bin/env bash
# The viewer's targets (issue: first view of a 6,700-shard dataset < 1 s, a page of 100 crops
# < 100 ms, API p99 < 20 ms, a session view of 1,000 grasps < 200 ms in headless Chromium, memory
# independent of the dataset's size): bench/serve_viewer.py on a server started here, Chromium
# with the tests' flags (--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1: loopback only).
#   bench/serve_viewer.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
source "$(dirname "$0")/common.sh" serve_viewer 5 "$@"
/usr/bin/python3 "$repo/bench/serve_viewer.py" "$build_dir/bin/graspscope" "$work" "$repeats"

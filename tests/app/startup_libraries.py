"""What every graspscope process loads at start-up: not OpenCV's image codecs (GDAL, GDCM,
poppler and their ~125 libraries), not Mesa or LLVM (the OpenGL back ends are modules loaded on a
first render), not VTK. Each of these once added tens of milliseconds and megabytes to every
command, `--help` included.

Usage: startup_libraries.py GRASPSCOPE
"""
import json
import os
import subprocess
import sys
import tempfile
import threading

GRASPSCOPE = sys.argv[1]
# (libopencv_core links glvnd's small dispatch libraries, libGL and libGLX: not Mesa.)
NOT_AT_START = ["libopencv_imgcodecs", "libgdal", "libgdcm", "libpoppler", "libOSMesa", "libLLVM",
                "libgallium", "libEGL", "libvtk"]

# The dynamic loader lists what it would load, as ldd does, without running the program.
listed = subprocess.run([GRASPSCOPE], env=dict(os.environ, LD_TRACE_LOADED_OBJECTS="1"),
                        capture_output=True, text=True, timeout=60, check=True).stdout
names = [line.split()[0] for line in listed.splitlines() if line.strip()]
assert len(names) > 10, f"the loader listed too few libraries to be the real list: {names}"
found = [n for n in names if any(n.startswith(prefix) for prefix in NOT_AT_START)]
assert not found, f"graspscope loads at start-up: {', '.join(found)}"
# And what a running process maps: a server (on 127.0.0.1, stopped by its PID) of an empty folder.
with tempfile.TemporaryDirectory() as folder:
    server = subprocess.Popen([GRASPSCOPE, "serve", folder, "--port", "0", "--json"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = threading.Timer(30, server.kill)  # a server that never says it is ready
    deadline.start()
    try:
        ready = json.loads(server.stdout.readline())
        assert ready["pid"] == server.pid, ready
        with open(f"/proc/{server.pid}/maps") as maps:
            mapped = {os.path.basename(line.split()[-1]) for line in maps if "/" in line}
    finally:
        deadline.cancel()
        server.kill()
        server.wait(timeout=30)
found = sorted(n for n in mapped if any(n.startswith(prefix) for prefix in NOT_AT_START))
assert not found, f"a running graspscope maps: {', '.join(found)}"
print(f"{len(names)} libraries at start-up, none of {', '.join(NOT_AT_START)}")

"""A `run` killed with SIGKILL part-way into a folder that holds an earlier, different run: the
folder never claims a mixed set of files as a run (no manifest.json until the run completes), and
the next run to complete there replaces the earlier runs' files as a whole: its manifest lists
exactly what it wrote, every file listed is there, the earlier runs' files it no longer writes
are gone, the user's unrelated files stay, and no temporary file is left.

Usage: run_killed.py GRASPSCOPE SOURCE_DIR
"""
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

GRASPSCOPE, SOURCE = sys.argv[1], os.path.abspath(sys.argv[2])
TIMEOUT = 120  # seconds for any one run

SESSION = """scene:
  objects:
    - {{mesh: {mesh}}}
scorer:
  analytic: {{samples: 5}}
cem: {{seeds: 40, samples: 20, iterations: 2}}
grasp_function: {{enabled: {grasp_function}, step: 16, angles: 4}}
"""


def write_session(scratch, name, grasp_function):
    path = os.path.join(scratch, name)
    mesh = os.path.join(SOURCE, "assets", "meshes", "mug.obj")
    with open(path, "w") as f:
        f.write(SESSION.format(mesh=mesh, grasp_function="true" if grasp_function else "false"))
    return path


def run(session, out):
    done = subprocess.run([GRASPSCOPE, "run", session, "--out", out], capture_output=True,
                          text=True, timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    return listed(out)


def listed(out):
    with open(os.path.join(out, "manifest.json")) as f:
        return sorted(a["path"] for a in json.load(f)["artifacts"])


def kill_part_way(session, out, rng):
    """Starts the run, waits until it has begun replacing the folder, kills it a moment later.
    Returns whether it had completed (written its manifest) before the kill."""
    process = subprocess.Popen([GRASPSCOPE, "run", session, "--out", out],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + TIMEOUT
    while os.path.exists(os.path.join(out, "manifest.json")) and process.poll() is None:
        assert time.monotonic() < deadline, "the run never began"
        time.sleep(0.002)
    time.sleep(rng.uniform(0, 0.03))  # the folder is written in about 0.1 s
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=10)
    return os.path.exists(os.path.join(out, "manifest.json"))


def main():
    rng = random.Random(21)
    with tempfile.TemporaryDirectory() as scratch:
        with_gf = write_session(scratch, "with_gf.yaml", True)
        without_gf = write_session(scratch, "without_gf.yaml", False)
        # What the second session writes on its own, in a folder of its own.
        alone = run(without_gf, os.path.join(scratch, "alone"))
        out = os.path.join(scratch, "out")
        earlier = run(with_gf, out)
        only_earlier = sorted(set(earlier) - set(alone))
        assert only_earlier, "the sessions should differ in their files"
        with open(os.path.join(out, "notes.txt"), "w") as f:
            f.write("the user's")
        kills = 0
        for trial in range(6):
            if kill_part_way(without_gf, out, rng):
                # Completed before the kill: its manifest lists the set of its own files.
                assert listed(out) == alone, listed(out)
                earlier = run(with_gf, out)  # the earlier run again, for the next trial
            else:
                kills += 1
        assert kills > 0, "every run finished before it could be killed"
        final = run(without_gf, out)
        assert final == alone, (final, alone)
        names = sorted(os.listdir(out))
        for path in final:
            assert os.path.isfile(os.path.join(out, path)), f"{path} is listed but missing"
        stale = [p for p in only_earlier if os.path.exists(os.path.join(out, p))]
        assert not stale, f"the earlier run's files stayed: {stale}"
        with open(os.path.join(out, "notes.txt")) as f:
            assert f.read() == "the user's"
        leftovers = [n for n in names if n.startswith(".")]
        assert not leftovers, f"temporary files left: {leftovers}"
        unlisted = sorted(set(names) - set(final) - {"manifest.json", "notes.txt"})
        assert not unlisted, f"files no manifest lists: {unlisted}"
        print(f"ok: {kills} runs killed part-way; the completed run replaced "
              f"{len(only_earlier)} files of the earlier one and kept the user's")


if __name__ == "__main__":
    main()

"""A batch killed with SIGKILL at random moments and run again ends with the same results as a batch
run once without a kill: every item's files byte-identical (timings aside), nothing lost,
duplicated or half-written, and no item left running after its batch died.

Usage: batch_kill.py GRASPSCOPE SOURCE_DIR
"""
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

from small_batch import write_small_batch

GRASPSCOPE, SOURCE = sys.argv[1], sys.argv[2]
TIMEOUT = 120  # seconds for any one batch

def run_batch(batch, out):
    return subprocess.run([GRASPSCOPE, "batch", batch, "--out", out, "--jobs", "2"],
                          capture_output=True, text=True, timeout=TIMEOUT)


def complete_items(out):
    items = os.path.join(out, "items")
    if not os.path.isdir(items):
        return 0
    return sum(os.path.exists(os.path.join(items, i, "manifest.json")) for i in os.listdir(items))


def items_running(out):
    """Processes whose command line names this batch folder (the batch's children)."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmdline = f.read().split(b"\0")
            with open(f"/proc/{pid}/stat") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and any(out.encode() in part for part in cmdline):
            found.append(int(pid))
    return found


def kill_mid_run(batch, out, seed):
    """Starts the batch, waits for some items to finish, kills it with SIGKILL."""
    rng = random.Random(seed)
    before = complete_items(out)
    process = subprocess.Popen([GRASPSCOPE, "batch", batch, "--out", out, "--jobs", "2"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wanted = before + rng.randint(1, 4)
    deadline = time.monotonic() + TIMEOUT
    while complete_items(out) < wanted and process.poll() is None:
        assert time.monotonic() < deadline, "the batch made no progress"
        time.sleep(0.02)
    time.sleep(rng.uniform(0, 0.3))  # somewhere inside the next items
    finished = process.poll() is not None
    process.kill()
    process.wait(timeout=10)
    # The batch's children die with it (PR_SET_PDEATHSIG); allow the kernel a moment.
    deadline = time.monotonic() + 10
    while items_running(out) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not items_running(out), f"items still running after the batch was killed: {items_running(out)}"
    return finished


def item_files(out):
    """Every file of every item folder, with the batch folder's path taken out of the text."""
    files = {}
    items = os.path.join(out, "items")
    for item in sorted(os.listdir(items)):
        for name in sorted(os.listdir(os.path.join(items, item))):
            if name == "timings.json":
                continue
            with open(os.path.join(items, item, name), "rb") as f:
                files[f"{item}/{name}"] = f.read().replace(out.encode(), b"OUT")
    return files


def summary_without_timings(out):
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    for item in summary["items"]:
        item.pop("seconds")
    return summary


def main():
    with tempfile.TemporaryDirectory() as scratch:
        batch = write_small_batch(scratch, SOURCE)
        once, killed = os.path.join(scratch, "once"), os.path.join(scratch, "killed")
        done = run_batch(batch, once)
        assert done.returncode == 0, done.stderr
        for trial in range(3):
            if kill_mid_run(batch, killed, trial):
                break
        again = run_batch(batch, killed)
        assert again.returncode == 0, again.stderr
        a, b = item_files(once), item_files(killed)
        assert sorted(a) == sorted(b), (sorted(set(a) ^ set(b)))
        different = [name for name in a if a[name] != b[name]]
        assert not different, f"files differ after the kills: {different}"
        assert summary_without_timings(once) == summary_without_timings(killed)
        # Nothing half-written anywhere: no temporary file is left in the batch folder.
        leftovers = [os.path.join(d, n) for d, _, names in os.walk(killed) for n in names
                     if ".tmp" in n]
        assert not leftovers, leftovers
        failures = os.path.join(killed, "failures")
        assert not os.path.isdir(failures) or not os.listdir(failures), os.listdir(failures)
        print(f"ok: {len(a)} item files identical after SIGKILLs of the batch")


if __name__ == "__main__":
    main()

"""A sharded audit as a batch on Slurm against the audit in one task, on a single-node Slurm
started here (tests/support/slurm_cluster.py, 127.0.0.1 only, stopped by PID at the end):

  one task:  audits: [{dataset: DS}]            --slurm --shards 1   (the audit, then the report)
  two tasks: audits: [{dataset: DS, parts: 2}]  --slurm --shards 2   (two parts side by side, then
             the merge job joins them with `audit merge` and writes the report)

each timed from submission until its merge job has ended (squeue polled every 0.2 s), medians of
REPEATS, and the joined audit.json checked against the one task's; then the same with
--samples 0 --bootstraps 0 (no class samples or edge stability: the work the merge does again).
Each task computes on --cpus-per-task 1 thread.

    /usr/bin/python3 bench/batch_slurm.py GRASPSCOPE WORK_DIR DATASET REPEATS
"""
import json
import os
import statistics
import subprocess
import sys
import time

GRASPSCOPE, WORK, DATASET, REPEATS = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "tests", "support"))
import slurm_jobs  # noqa: E402

CLUSTER = os.path.join(WORK, "slurm")


def cluster(action):
    subprocess.run(["/usr/bin/python3", os.path.join(REPO, "tests/support/slurm_cluster.py"), action,
                    CLUSTER], check=True, stdout=subprocess.DEVNULL)


def timed_batch(name, audit, shards):
    batch, out = os.path.join(WORK, name + ".yaml"), os.path.join(WORK, name)
    subprocess.run(["rm", "-rf", out], check=True)
    with open(batch, "w") as f:
        f.write(f"audits:\n  - {audit}\n")
    start = time.perf_counter()
    answer = subprocess.run([GRASPSCOPE, "batch", batch, "--out", out, "--slurm", "--shards", str(shards),
                             "--cpus-per-task", "1", "--json"], capture_output=True, text=True, check=True)
    submission = json.loads(answer.stdout)
    slurm_jobs.wait(submission["array_job"], timeout_s=600)
    states = slurm_jobs.wait(submission["merge_job"], timeout_s=600)
    seconds = time.perf_counter() - start
    assert set(states.values()) == {"COMPLETED"}, states
    with open(os.path.join(out, "summary.json")) as f:
        rows = json.load(f)["items"]
    audit_row = rows[-1]
    assert audit_row["state"] == "done", rows
    with open(os.path.join(out, audit_row["folder"], "audit.json"), "rb") as f:
        return seconds, f.read()


def main():
    cluster("start")
    os.environ["SLURM_CONF"] = os.path.join(CLUSTER, "slurm.conf")
    try:
        # The audit as it comes, and without class samples and edge stability (the work that
        # the merge does again after the parts).
        for label, keys in (("", ""), ("_pass1", ", samples: 0, bootstraps: 0")):
            one, two = [], []
            for r in range(REPEATS):
                t1, whole = timed_batch("one", f"{{dataset: {DATASET}{keys}}}", 1)
                t2, joined = timed_batch("two", f"{{dataset: {DATASET}{keys}, parts: 2}}", 2)
                assert whole == joined, "the joined parts differ from the audit in one task"
                one.append(t1)
                two.append(t2)
                print(f"  run {r + 1}{label}: one task {t1:.2f} s, two parts {t2:.2f} s",
                      file=sys.stderr)
            a, b = statistics.median(one), statistics.median(two)
            print(f"slurm_one_task{label}_s={a:.2f} slurm_two_tasks{label}_s={b:.2f}")
    finally:
        cluster("stop")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The tests' Slurm cluster runs arrays as a cluster does: a 4-task array writes one file per task;
a task that exits 3 ends FAILED with exit code 3; a task cancelled with scancel ends CANCELLED and
one whose batch script is killed (SIGKILL) ends FAILED with signal 9; resubmitting only the
missing indices (--array=1,3) completes the set. Each state is read twice: from squeue and from the
jobcomp file. Needs the ctest fixture `slurm` (SLURM_CONF set).

    /usr/bin/python3 tests/slurm/array_jobs.py
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import slurm_jobs  # noqa: E402

# task.sh OUT FAIL HOLD: task I writes OUT/task_I.txt (whole, by rename) and exits 3 if I is FAIL;
# a task listed in HOLD (a comma list) sleeps instead, as the batch script itself (exec), until
# it is killed.
TASK_SCRIPT = """#!/bin/bash
i=$SLURM_ARRAY_TASK_ID
case ",$3," in *",$i,"*) exec sleep 120 ;; esac
echo "task $i of $SLURM_ARRAY_TASK_COUNT in job $SLURM_ARRAY_JOB_ID" > "$1/task_$i.part"
mv "$1/task_$i.part" "$1/task_$i.txt"
[ "$i" = "$2" ] && exit 3
exit 0
"""

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def submit_array(work, out, indices, fail="", hold=""):
    os.makedirs(out, exist_ok=True)
    return slurm_jobs.submit([f"--array={indices}", f"--chdir={work}",
                              f"--output={work}/slurm-%A_%a.out", f"{work}/task.sh", out, fail,
                              hold])


def written(out):
    return {int(name[5:-4]): open(os.path.join(out, name)).read()
            for name in os.listdir(out) if name.startswith("task_") and name.endswith(".txt")}


def exit_status(record):
    return (record.state, record.exit_code, record.signal)


def main():
    work = tempfile.mkdtemp(prefix="graspscope-slurm-")
    script = os.path.join(work, "task.sh")
    with open(script, "w") as text:
        text.write(TASK_SCRIPT)
    os.chmod(script, 0o755)
    print(subprocess.run(["sinfo"], capture_output=True, text=True).stdout, end="")

    # A 4-task array: every task runs once and writes its own file.
    began = time.monotonic()
    job = submit_array(work, f"{work}/all", "0-3")
    states = slurm_jobs.wait(job)
    print(f"     the 4-task array ran in {time.monotonic() - began:.2f} s")
    check(states == {i: "COMPLETED" for i in range(4)}, f"squeue: every task COMPLETED ({states})")
    ended = slurm_jobs.records(job, tasks=range(4))
    check({i: exit_status(r) for i, r in ended.items()} == {i: ("COMPLETED", 0, 0)
                                                             for i in range(4)},
          f"jobcomp: every task COMPLETED with exit code 0 ({ended})")
    check(len({r.job_id for r in ended.values()}) == 4, "each task has its own job id")
    check(written(f"{work}/all") == {i: f"task {i} of 4 in job {job}\n" for i in range(4)},
          "each task wrote its own file, naming its index, the array's size and its job")
    logs = [open(f"{work}/slurm-{job}_{i}.out").read() for i in range(4)]
    check(logs == [""] * 4, "the tasks' logs are empty (no errors)")

    # A task that fails: FAILED with its exit code, the others unaffected.
    job = submit_array(work, f"{work}/failing", "0-3", fail="2")
    states = slurm_jobs.wait(job)
    check(states == {0: "COMPLETED", 1: "COMPLETED", 2: "FAILED", 3: "COMPLETED"},
          f"squeue: task 2 FAILED, the others COMPLETED ({states})")
    ended = slurm_jobs.records(job, tasks=range(4))
    check(exit_status(ended[2]) == ("FAILED", 3, 0),
          f"jobcomp: task 2 FAILED, exit code 3 ({ended[2]})")
    check(all(exit_status(ended[i]) == ("COMPLETED", 0, 0) for i in (0, 1, 3)),
          "jobcomp: tasks 0, 1, 3 COMPLETED, exit code 0")

    # Tasks killed mid-run, then only the missing indices resubmitted.
    out = f"{work}/killed"
    job = submit_array(work, out, "0-3", hold="1,3")
    slurm_jobs.wait_for_state(job, 1, "RUNNING")
    subprocess.run(["scancel", f"{job}_1"], check=True, timeout=30)
    slurm_jobs.wait_for_state(job, 3, "RUNNING")
    os.kill(slurm_jobs.batch_pid(job, 3), signal.SIGKILL)
    states = slurm_jobs.wait(job)
    check(states == {0: "COMPLETED", 1: "CANCELLED", 2: "COMPLETED", 3: "FAILED"},
          f"squeue: task 1 CANCELLED (scancel), 3 FAILED (killed), 0 and 2 COMPLETED ({states})")
    ended = slurm_jobs.records(job, tasks=range(4))
    check(ended[1].state == "CANCELLED", f"jobcomp: task 1 CANCELLED ({ended[1]})")
    check(exit_status(ended[3]) == ("FAILED", 0, 9),
          f"jobcomp: task 3 FAILED by signal 9 ({ended[3]})")
    missing = sorted(set(range(4)) - set(written(out)))
    check(missing == [1, 3], f"the killed tasks wrote nothing (missing: {missing})")

    began = time.monotonic()
    again = submit_array(work, out, ",".join(map(str, missing)))
    states = slurm_jobs.wait(again)
    print(f"     the 2 missing tasks ran in {time.monotonic() - began:.2f} s")
    check(states == {1: "COMPLETED", 3: "COMPLETED"},
          f"squeue: the resubmitted 1 and 3 COMPLETED ({states})")
    check(set(slurm_jobs.records(again, tasks=missing)) == {1, 3},
          "jobcomp: the resubmission has its own records, for 1 and 3 only")
    texts = written(out)
    check(sorted(texts) == [0, 1, 2, 3] and texts[1] == f"task 1 of 2 in job {again}\n",
          "the set is complete, 1 and 3 from the resubmission")

    if failures:
        print(f"{len(failures)} check(s) failed; the jobs' folder is kept: {work}")
        return 1
    shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())

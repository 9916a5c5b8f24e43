"""Submitting and following jobs on the tests' Slurm cluster (tests/support/slurm_cluster.py).

A test that runs with the ctest fixture `slurm` (FIXTURES_REQUIRED slurm) has SLURM_CONF set to
the cluster's slurm.conf; sbatch, squeue, scontrol and scancel then reach it. Import this with

    sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "support"))
    import slurm_jobs

A task is named by its array index (an int) or, for a job that is not an array, by None. Every
wait is bounded: on timeout it raises SlurmError naming what it saw.

submit(args, env=None) -> str
    Runs `sbatch --parsable ARGS...` (e.g. ["--array=0-3", "--output=D/%A_%a.out", "job.sh"]) and
    returns the job id: the array's id for an array (its tasks are "ID_INDEX" to scancel).
    env: the submitting environment (sbatch passes it to the job); default os.environ.
states(job_id) -> {task: state}
    One `squeue -t all -j ID -o "%i %T"` snapshot of the job's records while they live (MinJobAge
    is 600 s): an array's pending remainder, still one record, is keyed by its index range as a
    string ("[2-3]"). Empty when squeue knows no such job.
wait(job_id, timeout_s=30.0) -> {task: state}
    Polls states() every 0.2 s until every record is in a final state (FINAL_STATES: COMPLETED,
    FAILED, CANCELLED, TIMEOUT, ...), and returns that snapshot.
wait_for_state(job_id, task, state, timeout_s=30.0)
    Polls until TASK's record shows STATE (e.g. "RUNNING", to kill a task mid-run).
batch_pid(job_id, task, timeout_s=30.0) -> int
    The PID of the running task's batch script (`scontrol listpids`, local ID 0), once slurmd has
    started it: os.kill(it, SIGKILL) kills the task as a crash would (it then ends FAILED with
    signal 9; with proctrack/linuxproc the script's children may outlive it).
records(job_id, tasks=None, timeout_s=10.0) -> {task: Record}
    The job's lines in the cluster's jobcomp/filetxt file (JobCompLoc in SLURM_CONF), the
    permanent record of how each task ended; with TASKS, waits until each of them has one. A task
    submitted twice (a resubmission of the same index is a new job id) is not mixed: only JOB_ID's.
Record(job_id, task, state, exit_code, signal)
    job_id: the task's own job id; state as squeue shows it (FAILED, CANCELLED, ...); exit_code and
    signal from ExitCode=CODE:SIGNAL (a script killed by SIGKILL: 0 and 9).
"""
import collections
import os
import re
import subprocess
import time

FINAL_STATES = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT", "REVOKED"}
POLL_PERIOD_S = 0.2

Record = collections.namedtuple("Record", "job_id task state exit_code signal")


class SlurmError(Exception):
    pass


def _run(command, env=None):
    answer = subprocess.run(command, capture_output=True, text=True, env=env, timeout=30)
    if answer.returncode != 0:
        raise SlurmError(f"{' '.join(command)} exited {answer.returncode}: {answer.stderr.strip()}")
    return answer.stdout


def _conf():
    conf = os.environ.get("SLURM_CONF")
    if not conf:
        raise SlurmError("SLURM_CONF is not set: run the test with the ctest fixture `slurm` "
                         "(or export SLURM_CONF=DIR/slurm.conf of tests/support/slurm_cluster.py)")
    return conf


def _task(text):
    """"12_3" -> 3, "12_[2-3]" -> "[2-3]", "12" -> None."""
    if "_" not in text:
        return None
    index = text.split("_", 1)[1]
    return int(index) if index.isdigit() else index


def submit(args, env=None):
    _conf()
    return _run(["sbatch", "--parsable"] + list(args), env=env).strip().split(";")[0]


def states(job_id):
    _conf()
    answer = subprocess.run(["squeue", "-h", "-t", "all", "-j", str(job_id), "-o", "%i %T"],
                            capture_output=True, text=True, timeout=30)
    if answer.returncode != 0:
        if "Invalid job id" in answer.stderr:
            return {}
        raise SlurmError(f"squeue -j {job_id} exited {answer.returncode}: {answer.stderr.strip()}")
    snapshot = {}
    for line in answer.stdout.splitlines():
        job, state = line.split()
        snapshot[_task(job)] = state
    return snapshot


def _poll(job_id, done, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while True:
        snapshot = states(job_id)
        if done(snapshot):
            return snapshot
        if time.monotonic() > deadline:
            raise SlurmError(f"job {job_id}: {what} not reached in {timeout_s:g} s; "
                             f"squeue shows {snapshot or 'no record'}")
        time.sleep(POLL_PERIOD_S)


def wait(job_id, timeout_s=30.0):
    return _poll(job_id, lambda s: s and all(state in FINAL_STATES for state in s.values()),
                 timeout_s, "every task ended")


def wait_for_state(job_id, task, state, timeout_s=30.0):
    _poll(job_id, lambda s: s.get(task) == state, timeout_s, f"task {task} {state}")


def _own_job_id(job_id, task):
    """The job id Slurm gave the task itself (what scontrol listpids takes)."""
    name = f"{job_id}_{task}" if task is not None else str(job_id)
    for line in _run(["squeue", "-h", "-t", "all", "-j", str(job_id), "-o", "%i %A"]).splitlines():
        shown, own = line.split()
        if shown == name:
            return own
    raise SlurmError(f"squeue has no record of {name}")


def batch_pid(job_id, task, timeout_s=30.0):
    _conf()
    own = _own_job_id(job_id, task)
    deadline = time.monotonic() + timeout_s
    while True:  # a task is RUNNING for squeue a moment before slurmd has started its script
        listed = subprocess.run(["scontrol", "listpids", own], capture_output=True, text=True,
                                timeout=30).stdout
        for line in listed.splitlines()[1:]:
            pid, job, step, local_id = line.split()[:4]
            if job == own and step == "batch" and local_id == "0":
                return int(pid)
        if time.monotonic() > deadline:
            raise SlurmError(f"scontrol listpids {own} shows no batch script after {timeout_s:g} s")
        time.sleep(POLL_PERIOD_S / 4)


def _jobcomp_path():
    with open(_conf()) as conf:
        for line in conf:
            key, _, value = line.strip().partition("=")
            if key.lower() == "jobcomploc":
                return value
    raise SlurmError(f"{_conf()} names no JobCompLoc")


def _jobcomp_fields(line):
    """A jobcomp/filetxt line, `Key=value Key=value ...` (a value may hold spaces)."""
    return dict(re.findall(r"(\w+)=(.*?)(?= \w+=|\s*$)", line))


def records(job_id, tasks=None, timeout_s=10.0):
    job_id = str(job_id)
    path = _jobcomp_path()
    deadline = time.monotonic() + timeout_s
    while True:
        found = {}
        if os.path.exists(path):
            with open(path) as jobcomp:
                for line in jobcomp:
                    fields = _jobcomp_fields(line)
                    if fields.get("ArrayJobId") == job_id:
                        task = int(fields["ArrayTaskId"])
                    elif fields.get("JobId") == job_id and "ArrayJobId" not in fields:
                        task = None
                    else:
                        continue
                    code, _, signal = fields["ExitCode"].partition(":")
                    found[task] = Record(fields["JobId"], task, fields["JobState"], int(code),
                                         int(signal or 0))
        if tasks is None or all(task in found for task in tasks):
            return found
        if time.monotonic() > deadline:
            raise SlurmError(f"{path}: job {job_id} has records for {sorted(found, key=str)} "
                             f"after {timeout_s:g} s, not for all of {list(tasks)}")
        time.sleep(POLL_PERIOD_S)

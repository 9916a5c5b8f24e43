"""`graspscope batch --slurm` on the tests' single-node Slurm (the ctest fixture `slurm`):

1. a 4-shard array and its merge job give the same summary.json and item files as the local
   batch (timings aside);
2. a task killed mid-run leaves its shard's unfinished items missing in the merged report; the
   same command again submits only the shards with missing items and completes the batch with
   nothing lost;
3. an audit in parts runs as array tasks and the merge job joins it: the same audit.json as the
   audit in one piece.

Usage: batch_on_slurm.py GRASPSCOPE SOURCE_DIR   (SLURM_CONF set by the fixture)
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

GRASPSCOPE, SOURCE = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SOURCE, "tests", "support"))
sys.path.insert(0, os.path.join(SOURCE, "tests", "batch"))
import slurm_jobs  # noqa: E402
from batch_kill import item_files, summary_without_timings  # noqa: E402
from small_batch import write_small_batch  # noqa: E402

TIMEOUT = 120


def graspscope(*args):
    answer = subprocess.run([GRASPSCOPE, *args], capture_output=True, text=True, timeout=TIMEOUT)
    return answer


def submit(batch, out, *more):
    answer = graspscope("batch", batch, "--out", out, "--slurm", "--shards", "4", "--json", *more)
    assert answer.returncode == 0, answer.stderr
    return json.loads(answer.stdout)


def wait_for(submission):
    states = slurm_jobs.wait(submission["array_job"], timeout_s=TIMEOUT)
    merge = slurm_jobs.wait(submission["merge_job"], timeout_s=TIMEOUT)
    assert set(merge.values()) == {"COMPLETED"}, (merge, logs(submission))
    return states


def logs(submission):
    folder = os.path.dirname(submission["array_script"])
    text = []
    for name in sorted(os.listdir(os.path.join(folder, "logs"))):
        with open(os.path.join(folder, "logs", name)) as f:
            text.append(f"--- {name}\n{f.read()[-2000:]}")
    return "\n".join(text)


def same_item_files(out, reference):
    a, b = item_files(out), item_files(reference)
    assert sorted(a) == sorted(b), sorted(set(a) ^ set(b))
    different = [name for name in a if a[name] != b[name]]
    assert not different, f"{out}: files differ from the local batch's: {different}"


def states_of(out):
    with open(os.path.join(out, "summary.json")) as f:
        return [item["state"] for item in json.load(f)["items"]]


def main():
    assert os.environ.get("SLURM_CONF"), "SLURM_CONF is not set: run this under the ctest fixture"
    with tempfile.TemporaryDirectory() as scratch:
        # 8 seeds: 32 items, 8 a shard, so that a task runs for a second or more and the kill
        # in part 2 lands inside it however fast the items are.
        batch = write_small_batch(scratch, SOURCE, seeds=8)
        local = os.path.join(scratch, "local")
        done = graspscope("batch", batch, "--out", local, "--jobs", "2")
        assert done.returncode == 0, done.stderr

        # 1. The array and the merge give what the local batch gave.
        cluster = os.path.join(scratch, "cluster")
        first = submit(batch, cluster)
        assert first["submitted"] == [0, 1, 2, 3], first
        states = wait_for(first)
        assert set(states.values()) == {"COMPLETED"}, (states, logs(first))
        assert summary_without_timings(cluster) == summary_without_timings(local)
        same_item_files(cluster, local)
        again = submit(batch, cluster)
        assert again["submitted"] == [] and again["array_job"] == "", again

        # 2. A task killed mid-run, then the same command again.
        killed = os.path.join(scratch, "killed")
        second = submit(batch, killed)
        slurm_jobs.wait_for_state(second["array_job"], 1, "RUNNING", timeout_s=TIMEOUT)
        pid = slurm_jobs.batch_pid(second["array_job"], 1, timeout_s=TIMEOUT)
        time.sleep(0.2)  # inside its first items
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            raise AssertionError(f"task 1 ended before it could be killed: {logs(second)}")
        states = wait_for(second)
        assert states[1] == "FAILED", (states, logs(second))
        shard_states = states_of(killed)
        assert "missing" in shard_states, (shard_states, logs(second))
        resubmitted = submit(batch, killed)
        assert 1 in resubmitted["submitted"], resubmitted
        assert all(i in (1,) or states[i] != "COMPLETED" for i in resubmitted["submitted"]), \
            (resubmitted, states)
        states = wait_for(resubmitted)
        assert set(states.values()) == {"COMPLETED"}, (states, logs(resubmitted))
        assert summary_without_timings(killed) == summary_without_timings(local)
        same_item_files(killed, local)

        # 3. An audit in two parts beside the audit in one piece.
        sampled = graspscope("sample", os.path.join(scratch, "meshes", "box.obj"), "--grasps", "40",
                             "--out", os.path.join(scratch, "sampled"), "--dataset",
                             os.path.join(scratch, "ds"))
        assert sampled.returncode == 0, sampled.stderr
        audits = os.path.join(scratch, "audits.yaml")
        with open(audits, "w") as f:
            f.write("audits:\n  - {dataset: ds, bootstraps: 3}\n"
                    "  - {dataset: ds, bootstraps: 3, parts: 2}\n")
        third = submit(audits, os.path.join(scratch, "audited"))
        states = wait_for(third)
        assert set(states.values()) == {"COMPLETED"}, (states, logs(third))
        with open(os.path.join(scratch, "audited", "summary.json")) as f:
            rows = json.load(f)["items"]
        assert [r["kind"] for r in rows] == ["audit", "audit part", "audit part", "audit"], rows
        assert all(r["state"] == "done" for r in rows), rows
        whole, merged = (open(os.path.join(scratch, "audited", r["folder"], "audit.json"), "rb").read()
                         for r in (rows[0], rows[3]))
        assert whole == merged, "the joined parts differ from the audit in one piece"
        print(f"ok: {len(shard_states)} items through Slurm, one task killed and resubmitted; "
              "an audit in parts joined by the merge job")


if __name__ == "__main__":
    main()

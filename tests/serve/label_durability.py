#!/usr/bin/python3
"""Labels the server said it saved survive: a burst of labels from four clients with the server
killed (SIGKILL) in the middle, then restarted: every acknowledged label is in the store and the
store passes SQLite's integrity check. And a store that cannot grow (a file size limit standing in
for a full disk) answers 503 with the reason, says so on stderr, keeps serving, and loses nothing
it acknowledged.

    /usr/bin/python3 tests/serve/label_durability.py GRASPSCOPE
"""
import http.client
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def start(graspscope, root, store, limit_kb=None):
    command = [graspscope, "serve", root, "--port", "0", "--json", "--token", "none", "--store", store]
    if limit_kb:  # SIGXFSZ ignored, so writes past the limit fail with EFBIG instead
        command = ["bash", "-c", f"trap '' XFSZ; ulimit -f {limit_kb}; exec \"$@\"", "bash"] + command
    server = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    port = json.loads(server.stdout.readline())["port"]
    return server, port


def request(conn, method, path, body=None):
    conn.request(method, path, body=json.dumps(body) if body is not None else None,
                 headers={"Content-Type": "application/json"})
    response = conn.getresponse()
    return response.status, json.loads(response.read() or b"{}")


def dataset_id(port):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    runs = request(conn, "GET", "/api/runs")[1]["runs"]
    return next(r["id"] for r in runs if r["kind"] == "dataset")


def labelled(port, run):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    status, answer = request(conn, "GET", f"/api/runs/{run}/labels")
    assert status == 200, answer
    return {item["index"]: item["labels"][-1]["value"] for item in answer["labels"]}


def burst(port, run, seconds, kill=None):
    """Four clients label distinct datapoints as fast as they can; returns what was acknowledged."""
    acked, lock, stop = {}, threading.Lock(), time.time() + seconds
    def client(t):
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        i = t
        while time.time() < stop:
            try:
                status, answer = request(conn, "POST", "/api/labels", {"run": run, "index": i % 8000, "value": str(i % 6)})
            except (OSError, http.client.HTTPException, ValueError):
                return  # the server is gone
            if status == 200 and answer.get("saved"):
                with lock:
                    acked[i % 8000] = str(i % 6)
            elif status == 503:
                with lock:
                    acked.setdefault("refused", answer["error"])
            i += 4
    threads = [threading.Thread(target=client, args=(t,)) for t in range(4)]
    for t in threads:
        t.start()
    if kill:
        time.sleep(kill[0])
        os.kill(kill[1], signal.SIGKILL)
    for t in threads:
        t.join()
    return acked


def main():
    graspscope = sys.argv[1]
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(f"{root}/data/dataset/tensors")
        for s in range(8):
            np.savez_compressed(f"{root}/data/dataset/tensors/robust_ferrari_canny_{s:05d}.npz",
                                np.random.default_rng(s).random(1000).astype(np.float32))
        store = f"{root}/labels.sqlite"
        for trial in range(3):
            server, port = start(graspscope, f"{root}/data", store)
            run = dataset_id(port)
            started = time.time()
            acked = burst(port, run, 3.0, kill=(0.6 + 0.2 * trial, server.pid))
            server.wait()
            rate = len(acked) / (time.time() - started)
            server, port = start(graspscope, f"{root}/data", store)
            found = labelled(port, run)
            lost = [i for i, v in acked.items() if found.get(i) != v]
            check(len(acked) > 100 and not lost,
                  f"trial {trial}: killed mid-burst, all {len(acked)} acknowledged labels are there "
                  f"({len(lost)} lost; {rate:.0f} labels/s before the kill)")
            server.terminate()
            server.wait()
            verdict = sqlite3.connect(store).execute("PRAGMA integrity_check").fetchone()[0]
            check(verdict == "ok", f"trial {trial}: the store passes SQLite's integrity check")

        full = f"{root}/full.sqlite"
        server, port = start(graspscope, f"{root}/data", full, limit_kb=48)
        run = dataset_id(port)
        acked = burst(port, run, 4.0)
        refused = acked.pop("refused", "")
        check("cannot" in refused or "full" in refused or "disk" in refused or "saving" in refused,
              f"a store that cannot grow answers 503 naming it: {refused[:120]}")
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
        check(request(conn, "GET", "/api/runs")[0] == 200, "and the server goes on serving")
        server.terminate()
        err = server.communicate(timeout=10)[1]
        check(full in err, "and says so on stderr: " + err.strip().splitlines()[0][:120] if err.strip() else "(nothing)")
        server, port = start(graspscope, f"{root}/data", full)
        found = labelled(port, run)
        lost = [i for i, v in acked.items() if found.get(i) != v]
        check(len(acked) > 0 and not lost,
              f"every one of the {len(acked)} labels acknowledged before it filled is there")
        server.terminate()
        server.wait()
    print(f"{len(failures)} failed" if failures else "all passed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

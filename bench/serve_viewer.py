#!/usr/bin/python3
"""The viewer's speed targets, on a server started here on a free loopback port:

  - the first view of a folder holding a 6,700-shard Dex-Net dataset (the index answer, and the
    server's resident memory, against a folder with a 10-shard dataset),
  - the dataset's first binning (every shard's metric read once) and a later one,
  - a page of 100 crops (the datapoints answer and 100 datapoint images, 6 connections as a
    browser opens them),
  - API calls on loopback (median and p99 of 2,000 keep-alive requests over the routes),
  - a session view with 1,000 grasps drawn in headless Chromium (route start to drawn),
  - labels: acknowledged writes a second on one keep-alive connection (each its own
    transaction), the label page's round trip (a label, then the run's labels), and 1 M labels
    imported and exported as label shards by `graspscope labels`.

    /usr/bin/python3 bench/serve_viewer.py GRASPSCOPE WORK_DIR REPEATS

Prints key=value lines, each a median over REPEATS.
"""
import concurrent.futures
import http.client
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "serve"))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "support"))
import headless_chromium  # noqa: E402
import viewer_in_chromium as browser  # noqa: E402

# Chromium talks to the loopback server only: the tests' flags map every other host to nothing.
assert "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1" in headless_chromium.FLAGS


def dataset(folder, shards, rows):
    os.makedirs(f"{folder}/tensors")
    rng = np.random.default_rng(1)
    for s in range(shards):
        free = (rng.random(rows) < 0.8).astype(np.uint32)
        metric = (rng.gamma(1.5, 0.001, rows) * free).astype(np.float32)
        images = (0.6 + 0.05 * rng.random((rows, 32, 32, 1))).astype(np.float32)
        for name, array in (("robust_ferrari_canny", metric), ("collision_free", free),
                            ("depth_ims_tf_table", images)):
            np.savez_compressed(f"{folder}/tensors/{name}_{s:05d}.npz", array)


def start(graspscope, root):
    server = subprocess.Popen([graspscope, "serve", root, "--port", "0", "--json", "--token", "none"],
                              stdout=subprocess.PIPE, text=True)
    started = json.loads(server.stdout.readline())
    return server, started["port"]


def get(conn, path):
    conn.request("GET", path)
    response = conn.getresponse()
    body = response.read()
    assert response.status == 200, (path, response.status, body[:200])
    return body


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024


def timed(action):
    t = time.perf_counter()
    result = action()
    return time.perf_counter() - t, result


def main():
    graspscope, work, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3])
    dataset(f"{work}/large/dataset", 6700, 50)
    dataset(f"{work}/small/dataset", 10, 1000)
    subprocess.run([graspscope, "demo", "--out", f"{work}/small/demo"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # A session whose final iteration holds 1,000 candidates.
    demo = open(os.path.join(os.path.dirname(__file__), "..", "assets", "sessions", "demo.yaml")).read()
    big = demo.replace("samples: 50", "samples: 1000")
    assert big != demo, "demo.yaml sets cem samples"
    with open(f"{work}/big.yaml", "w") as f:
        f.write(big.replace("../meshes/", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "assets", "meshes")) + "/"))
    subprocess.run([graspscope, "run", f"{work}/big.yaml", "--out", f"{work}/small/big"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    results = {}
    for size in ("large", "small"):
        index, memory = [], []
        for _ in range(repeats):
            server, port = start(graspscope, f"{work}/{size}")
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
            index.append(timed(lambda: get(conn, "/api/runs"))[0])
            memory.append(rss_mb(server.pid))
            if size == "large":
                runs = json.loads(get(conn, "/api/runs"))["runs"]
                ds = next(r["id"] for r in runs if r["kind"] == "dataset")
                first, _ = timed(lambda: get(conn, f"/api/runs/{ds}/bins"))
                later, _ = timed(lambda: get(conn, f"/api/runs/{ds}/bins?method=percentile"))
                results.setdefault("large_first_bins_s", []).append(first)
                results.setdefault("large_later_bins_s", []).append(later)
                results.setdefault("large_rss_after_bins_mb", []).append(rss_mb(server.pid))
            server.terminate()
            server.wait()
        results[f"{size}_index_s"] = index
        results[f"{size}_rss_mb"] = memory

    server, port = start(graspscope, f"{work}/small")
    try:
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        runs = {r["kind"] + r["name"]: r["id"] for r in json.loads(get(conn, "/api/runs"))["runs"]}
        ds = next(v for k, v in runs.items() if k.startswith("dataset"))
        session = next(v for k, v in runs.items() if k.endswith("small/demo"))
        get(conn, f"/api/runs/{ds}/bins")  # the columns read once

        def crops_page(page):
            items = json.loads(get(conn, f"/api/runs/{ds}/datapoints?class=2&per_page=100&page={page}"))["items"]
            def fetch(chunk):
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
                for d in chunk:
                    get(c, f"/api/runs/{ds}/datapoint.png?index={d['index']}")
            chunks = [items[i::6] for i in range(6)]
            with concurrent.futures.ThreadPoolExecutor(6) as pool:
                list(pool.map(fetch, chunks))
        results["crops_page_100_s"] = [timed(lambda p=p: crops_page(p))[0] for p in range(repeats)]

        routes = ["/api/runs", f"/api/runs/{session}", f"/api/runs/{session}/session",
                  f"/api/runs/{ds}/bins?method=jenks", f"/api/runs/{ds}/datapoints?class=3",
                  f"/api/runs/{session}/crop.png?iteration=3&grasp=335"]
        for r in routes:
            get(conn, r)
        latencies = []
        for i in range(2000):
            latencies.append(timed(lambda: get(conn, routes[i % len(routes)]))[0])
        latencies.sort()
        print(f"api_median_ms={1000 * latencies[len(latencies) // 2]:.3f}")
        print(f"api_p99_ms={1000 * latencies[int(len(latencies) * 0.99)]:.3f}")
        for r in routes:  # per route, p99 of 200 each
            one = sorted(timed(lambda: get(conn, r))[0] for _ in range(200))
            print(f"api_p99_ms[{r.split('/')[-1].split('?')[0] or 'runs'}]={1000 * one[198]:.3f}")

        # Labels: one keep-alive connection writing as fast as the answers come.
        def post(body):
            conn.request("POST", "/api/labels", body=json.dumps(body), headers={"Content-Type": "application/json"})
            r = conn.getresponse()
            r.read()
            assert r.status == 200, r.status
        writes = []
        for rep in range(repeats):
            t = time.perf_counter()
            for i in range(1000):
                post({"run": ds, "index": (rep * 1000 + i) % 10000, "value": str(i % 6)})
            writes.append(1000 / (time.perf_counter() - t))
        results["label_writes_per_s"] = writes
        trips = []
        for i in range(500):
            t = time.perf_counter()
            post({"run": session, "part": 0, "grasp": 335, "value": str(i % 6)})
            get(conn, f"/api/runs/{session}/labels")
            trips.append(time.perf_counter() - t)
        trips.sort()
        print(f"label_round_trip_p99_ms={1000 * trips[int(len(trips) * 0.99)]:.3f}")

        big_id = next(v for k, v in runs.items() if k.endswith("small/big"))
        driver = headless_chromium.start_driver()
        try:
            drawn = []
            for _ in range(repeats):
                driver.get(f"http://127.0.0.1:{port}/#/session/{big_id}")
                browser.wait_ready(driver, f"session/{big_id}")
                count = driver.execute_script("return document.querySelectorAll('#panel-0 .grasp').length")
                assert count == 1000, count
                # The slider to the seeds and back: each redraw of both panels, timed in the page.
                ms = driver.execute_script("""
                    const s = document.getElementById('iteration'); const t = performance.now();
                    s.value = 0; s.dispatchEvent(new Event('input'));
                    s.value = s.max; s.dispatchEvent(new Event('input'));
                    return new Promise(r => requestAnimationFrame(() => setTimeout(() => r((performance.now() - t) / 2), 0)));""")
                drawn.append(ms / 1000)
                view = driver.execute_script("""
                    const t = performance.now();
                    return new Promise(resolve => { window.addEventListener('hashchange', () => {}, {once: true});
                      location.hash = '#/'; setTimeout(() => { const t0 = performance.now();
                      location.hash = '#/session/%s';
                      const poll = () => document.body.dataset.ready === 'session/%s' ?
                        requestAnimationFrame(() => setTimeout(() => resolve(performance.now() - t0), 0)) : setTimeout(poll, 2);
                      setTimeout(poll, 2); }, 300); });""" % (big_id, big_id))
                results.setdefault("session_1000_view_s", []).append(view / 1000)
            results["session_1000_redraw_s"] = drawn
        finally:
            driver.quit()
    finally:
        server.terminate()
        server.wait()
    # 1 M labels: a dataset of 1,000 shards of 1,000 (the metric only), its labels imported from
    # a CSV and exported as label shards.
    os.makedirs(f"{work}/million/tensors")
    for s in range(1000):
        np.savez_compressed(f"{work}/million/tensors/robust_ferrari_canny_{s:05d}.npz", np.zeros(1000, np.float32))
    with open(f"{work}/million.csv", "w") as f:
        f.write("id,label\n")
        f.writelines(f"{i},{i % 6}\n" for i in range(1000000))
    imported, exported = [], []
    for rep in range(min(repeats, 3)):
        store = f"{work}/million_{rep}.sqlite"
        imported.append(timed(lambda: subprocess.run([graspscope, "labels", "import", f"{work}/million.csv", "--store", store,
                                                      "--dataset", f"{work}/million", "--user", "bench"], check=True,
                                                     stdout=subprocess.DEVNULL))[0])
        exported.append(timed(lambda: subprocess.run([graspscope, "labels", "export", store, "--format", "tensor", "--out", work],
                                                     check=True, stdout=subprocess.DEVNULL))[0])
    shard = np.load(f"{work}/million/tensors/human_bench_00007.npz")["arr_0"]
    assert shard.tolist() == [(7000 + i) % 6 for i in range(1000)], shard[:10]
    results["import_1M_labels_s"] = imported
    results["export_1M_labels_tensor_s"] = exported
    for key, values in results.items():
        print(f"{key}={statistics.median(values):.4f}")


if __name__ == "__main__":
    main()

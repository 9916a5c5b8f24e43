#!/usr/bin/python3
"""The viewer's page in a real browser: Debian's headless Chromium driven by chromium-driver and
python3-selenium. Makes a demo session, a small Dex-Net dataset, its audit and a confusion with
graspscope itself, serves them on a free loopback port and checks, through the page as a user
sees it, what each view shows; then opens a session's report.html from file:// with no server.

    /usr/bin/python3 tests/serve/viewer_in_chromium.py GRASPSCOPE [--screenshots DIR]

The browser starts through tests/support/headless_chromium.py, with
--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1 among its flags. Every process it starts
(the server, the driver, the browser) talks to 127.0.0.1 only and is stopped by its PID at the
end; the whole run is bounded by a watchdog.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import check, failures, stop_after  # noqa: E402
from headless_chromium import start_driver  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.support.ui import Select, WebDriverWait



def make_outputs(graspscope, root):
    """A demo session, a 3-shard dataset with its audit, and a confusion of two models on it."""
    subprocess.run([graspscope, "demo", "--out", f"{root}/demo"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rng = np.random.default_rng(7)
    os.makedirs(f"{root}/dataset/tensors")
    for s in range(3):
        free = (rng.random(400) < 0.8).astype(np.uint32)
        metric = (rng.gamma(1.5, 0.001, 400) * free).astype(np.float32)
        images = (0.6 + 0.05 * rng.random((400, 32, 32, 1))).astype(np.float32)
        for name, array in (("robust_ferrari_canny", metric), ("collision_free", free),
                            ("depth_ims_tf_table", images)):
            np.savez_compressed(f"{root}/dataset/tensors/{name}_{s:05d}.npz", array)
    subprocess.run([graspscope, "audit", f"{root}/dataset", "--out", f"{root}/audit"], check=True,
                   stdout=subprocess.DEVNULL)
    truth = rng.integers(0, 6, 300)
    np.save(f"{root}/truth.npy", truth)
    p = rng.random((300, 6))
    p[np.arange(300), truth] += 1.5
    np.save(f"{root}/model_a.npy", p / p.sum(1, keepdims=True))
    np.save(f"{root}/model_b.npy", rng.integers(0, 6, 300))
    np.save(f"{root}/ids.npy", np.arange(300) * 3)
    subprocess.run([graspscope, "confusion", "--truth", f"{root}/truth.npy", "--pred",
                    f"{root}/model_a.npy", "--pred2", f"{root}/model_b.npy", "--names", "A,B",
                    "--ids", f"{root}/ids.npy", "--dataset", f"{root}/dataset", "--out",
                    f"{root}/confusion"], check=True, stdout=subprocess.DEVNULL)


def api(base, token, path):
    request = urllib.request.Request(f"{base}/api/{path}", headers={"X-Graspscope-Token": token})
    with urllib.request.urlopen(request, timeout=10) as response:
        return json.load(response)


def waiting(driver, seconds):
    """A WebDriverWait that looks again where the page redrew an element between two calls."""
    return WebDriverWait(driver, seconds, ignored_exceptions=(StaleElementReferenceException,))


def crops_captioned(driver, text):
    """The data-index of each crop whose caption holds text, read in one script: the page redraws
    its crops as labels arrive, so elements found in one WebDriver call may be gone in the next."""
    return driver.execute_script(
        "return [...document.querySelectorAll('#crops figure')]"
        ".filter(f => f.innerText.includes(arguments[0])).map(f => f.dataset.index)", text)


def wait_ready(driver, view):
    waiting(driver, 15).until(
        lambda d: d.execute_script("return document.body.dataset.ready") == view)


def shot(driver, folder, name):
    if folder:
        driver.save_screenshot(os.path.join(folder, name + ".png"))


def drawn_ids(driver, panel=0):
    return driver.execute_script(
        "return [...document.querySelectorAll('#panel-%d .grasp')].map(g => g.dataset.id)" % panel)


def test_index(driver, url, runs):
    driver.get(url)
    wait_ready(driver, "index")
    rows = driver.find_elements(By.CSS_SELECTOR, "#runs tr[data-id]")
    check(len(rows) == len(runs), f"the index lists every run ({len(rows)} of {len(runs)})")
    kinds = sorted(r.get_attribute("data-kind") for r in rows)
    check(kinds == sorted(r["kind"] for r in runs), f"with their kinds {kinds}")
    box = driver.find_element(By.ID, "filter")
    box.send_keys("confusion")
    rows = driver.find_elements(By.CSS_SELECTOR, "#runs tr[data-id]")
    check(len(rows) == 1 and rows[0].get_attribute("data-kind") == "confusion",
          "the filter box keeps the matching runs only")
    box.clear()
    box.send_keys(Keys.BACKSPACE)
    driver.find_element(By.TAG_NAME, "body").click()
    check("token=" not in driver.current_url, "the token leaves the address bar (a cookie holds it)")


def test_session(driver, base, token, session_id, shots):
    driver.get(f"{base}/#/session/{session_id}")
    wait_ready(driver, f"session/{session_id}")
    view = api(base, token, f"runs/{session_id}/session")
    last = len(view["runs"][0]["iterations"]) - 1
    final = drawn_ids(driver)
    expected_final = sorted(str(c["id"]) for c in view["runs"][0]["iterations"][last]["candidates"])
    check(sorted(final) == expected_final, f"the final iteration's {len(final)} candidates are drawn")
    check(len(driver.find_elements(By.CSS_SELECTOR, "#panel-1 .grasp")) > 0,
          "the compared scorer is drawn beside it")
    shot(driver, shots, "session_final")
    slider = driver.find_element(By.ID, "iteration")
    driver.execute_script(
        "arguments[0].value = 0; arguments[0].dispatchEvent(new Event('input'))", slider)
    seeds = drawn_ids(driver)
    expected_seeds = sorted(str(c["id"]) for c in view["runs"][0]["iterations"][0]["candidates"])
    check(sorted(seeds) == expected_seeds and sorted(seeds) != sorted(final),
          f"moving the slider to the seeds draws the {len(seeds)} seeds instead")
    check(driver.find_element(By.ID, "iteration-label").text.startswith("0"), "the label says so")
    driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ARROW_RIGHT)
    check(sorted(drawn_ids(driver)) == sorted(
        str(c["id"]) for c in view["runs"][0]["iterations"][1]["candidates"]),
        "the right arrow steps to iteration 1")
    # Hover the best grasp of the last iteration: the tooltip names its id and E.
    best = view["runs"][0]["best"]
    best_candidate = next(c for c in view["runs"][0]["iterations"][best["iteration"]]["candidates"]
                          if c["id"] == best["id"])
    driver.execute_script(
        "arguments[0].value = %d; arguments[0].dispatchEvent(new Event('input'))"
        % best["iteration"], slider)
    glyph = driver.find_element(By.CSS_SELECTOR, f"#panel-0 .grasp[data-id='{best['id']}'] circle")
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", glyph)
    ActionChains(driver).move_to_element(glyph).perform()
    waiting(driver, 5).until(lambda d: d.find_element(By.ID, "tooltip").is_displayed())
    tip_id = driver.find_element(By.ID, "tooltip-id").text
    tip_e = driver.find_element(By.ID, "tooltip-e").text
    check(f"#{best['id']}" in tip_id, f"hovering the best grasp shows its id ({tip_id})")
    check(f"E = {best_candidate['E']:.3f}" in tip_e, f"and its E ({tip_e})")
    crop = driver.find_elements(By.CSS_SELECTOR, "#tooltip img")
    waiting(driver, 5).until(
        lambda d: crop and d.execute_script("return arguments[0].naturalWidth", crop[0]) == 32)
    check(True, "and its aligned crop (32 x 32) from the server")
    shot(driver, shots, "session_hover")
    glyph.click()
    pinned = driver.find_element(By.ID, "pinned").text
    check(f"#{best['id']}" in pinned, "a click pins it in the side panel")
    heat = driver.find_element(By.CSS_SELECTOR, "#panel-0 image.heat")
    check(heat.get_attribute("visibility") == "hidden", "the heatmap layer starts hidden")
    driver.find_element(By.ID, "heatmap").click()
    check(heat.get_attribute("visibility") == "visible" and
          heat.get_attribute("href").startswith("data:image/png"),
          "the heatmap box shows the grasp function as a layer")
    ActionChains(driver).move_by_offset(0, 300).perform()
    shot(driver, shots, "session_heatmap")


def test_dataset(driver, base, token, audit_id, shots):
    driver.get(f"{base}/#/audit/{audit_id}")
    wait_ready(driver, f"audit/{audit_id}")
    methods = driver.find_elements(By.CSS_SELECTOR, "#methods tr")
    check(len(methods) == 1 + 5, f"the audit lists its five binning methods ({len(methods) - 1})")
    driver.find_element(By.ID, "open-dataset").click()
    waiting(driver, 15).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#histogram .edge"))
    dataset_id = driver.current_url.rsplit("/", 1)[1]
    before = [e.get_attribute("x1") for e in driver.find_elements(By.CSS_SELECTOR, "#histogram .edge")]
    check(len(before) == 4, f"its histogram shows the 4 edges of 6 classes ({len(before)})")
    shot(driver, shots, "dataset_jenks_normalised")
    Select(driver.find_element(By.ID, "method")).select_by_value("percentile")
    waiting(driver, 15).until(lambda d: [e.get_attribute("x1") for e in d.find_elements(
        By.CSS_SELECTOR, "#histogram .edge")] != before)
    answer = api(base, token, f"runs/{dataset_id}/bins?method=percentile")
    counts = [int(td.text) for td in driver.find_elements(By.CSS_SELECTOR, "#bins-table tr:nth-child(2) td")[1:]]
    check(counts == answer["binning"]["counts"], f"choosing percentile redraws its counts {counts}")
    driver.find_element(By.CSS_SELECTOR, "#classes-chips button[data-class='3']").click()
    waiting(driver, 10).until(lambda d: "class 3" in d.find_element(By.ID, "crops").text)
    captions = driver.find_elements(By.CSS_SELECTOR, "#crops figcaption")
    check(captions and all("class 3" in c.text for c in captions),
          f"class 3's page shows {len(captions)} crops of class 3")
    image = driver.find_element(By.CSS_SELECTOR, "#crops img")
    waiting(driver, 10).until(lambda d: d.execute_script("return arguments[0].naturalWidth", image) == 32)
    check(True, "each crop is the datapoint's 32 x 32 image")
    shot(driver, shots, "dataset_class_page")
    box = driver.find_element(By.ID, "filter-expression")
    box.send_keys("robust_ferrari_canny > 0.004 and collision_free == 1")
    driver.find_element(By.ID, "apply-filter").click()
    metric = np.concatenate([np.load(f"{ROOT}/dataset/tensors/robust_ferrari_canny_{s:05d}.npz")["arr_0"] for s in range(3)])
    want = api(base, token, f"runs/{dataset_id}/datapoints?method=percentile&class=3&"
               "filter=robust_ferrari_canny%20%3E%200.004%20and%20collision_free%20%3D%3D%201")["total"]
    waiting(driver, 10).until(lambda d: f"({want} datapoints)" in d.find_element(By.ID, "page-label").text)
    values = [float(c.text.split("\n")[1]) for c in driver.find_elements(By.CSS_SELECTOR, "#crops figcaption")]
    check(all(v > 0.004 for v in values) and want <= int(np.sum(metric > 0.004)),
          f"a filter keeps the {want} datapoints of class 3 with metric > 0.004")
    box.clear()
    box.send_keys("robust_ferrari_canny >")
    driver.find_element(By.ID, "apply-filter").click()
    waiting(driver, 10).until(lambda d: d.find_elements(By.ID, "datapoints-error"))
    check("expected a finite number" in driver.find_element(By.ID, "datapoints-error").text,
          "a bad filter shows the server's message")


def test_confusion(driver, base, confusion_id, shots):
    driver.get(f"{base}/#/confusion/{confusion_id}")
    wait_ready(driver, f"confusion/{confusion_id}")
    tables = driver.find_elements(By.CSS_SELECTOR, "table.matrix")
    check(len(tables) == 2, "both models' matrices side by side")
    truth = np.load(f"{ROOT}/truth.npy")
    pred = np.load(f"{ROOT}/model_a.npy").argmax(1)
    cell = driver.find_element(By.CSS_SELECTOR, "table.matrix[data-model='0'] td[data-truth='2'][data-pred='2']")
    check(int(cell.text) == int(np.sum((truth == 2) & (pred == 2))), f"cell (2, 2) counts {cell.text}")
    cell.click()
    waiting(driver, 10).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#cell-samples figure"))
    samples = sorted(int(f.get_attribute("data-sample")) for f in
                     driver.find_elements(By.CSS_SELECTOR, "#cell-samples figure"))
    check(samples == sorted(np.flatnonzero((truth == 2) & (pred == 2)).tolist()[:60]),
          f"clicking it lists its {len(samples)} samples")
    check(len(driver.find_elements(By.CSS_SELECTOR, "#cell-samples img")) == len(samples),
          "each with its datapoint's crop")
    shot(driver, shots, "confusion_cell")


def test_labelling(driver, base, token, session_id, dataset_id, shots):
    """Three grasps and five datapoints labelled with the keyboard, seen again after a reload, one
    of each undone; the store holds what the page showed."""
    driver.get(f"{base}/#/session/{session_id}")
    wait_ready(driver, f"session/{session_id}")
    view = api(base, token, f"runs/{session_id}/session")
    best_first = sorted(view["runs"][0]["iterations"][-1]["candidates"], key=lambda c: -c["E"])
    chosen = [str(c["id"]) for c in best_first[:3]]
    ActionChains(driver).move_to_element(driver.find_element(By.TAG_NAME, "h2")).perform()
    body = driver.find_element(By.TAG_NAME, "body")
    # The queue: n pins the next candidate, best first; one key labels it.
    for grasp, key in zip(chosen, ["4", "g", "b"]):
        body.send_keys("n")
        waiting(driver, 5).until(lambda d: f"#{grasp}" in d.find_element(By.ID, "pinned").text)
        body.send_keys(key)
        waiting(driver, 5).until(lambda d: d.find_elements(
            By.CSS_SELECTOR, f"#panel-0 .grasp.labelled[data-id='{grasp}']"))
    stored = {str(l["grasp"]): l["labels"][-1]["value"] for l in api(base, token, f"runs/{session_id}/labels")["labels"]}
    check(stored == dict(zip(chosen, ["4", "good", "bad"])), f"the three best grasps labelled with n 4 n g n b: {stored}")
    shot(driver, shots, "labels_session")
    driver.refresh()
    wait_ready(driver, f"session/{session_id}")
    marked = sorted(g.get_attribute("data-id") for g in driver.find_elements(By.CSS_SELECTOR, "#panel-0 .grasp.labelled"))
    check(marked == sorted(chosen), "after a reload the three are marked")
    body = driver.find_element(By.TAG_NAME, "body")
    for _ in range(3):
        body.send_keys("n")
    waiting(driver, 5).until(lambda d: f"#{chosen[2]}" in d.find_element(By.ID, "pinned").text)
    body.send_keys("z")
    waiting(driver, 5).until(lambda d: not d.find_elements(
        By.CSS_SELECTOR, f"#panel-0 .grasp.labelled[data-id='{chosen[2]}']"))
    check(sorted(str(l["grasp"]) for l in api(base, token, f"runs/{session_id}/labels")["labels"]) == sorted(chosen[:2]),
          "z undoes the pinned one's")

    driver.get(f"{base}/#/dataset/{dataset_id}")
    wait_ready(driver, f"dataset/{dataset_id}")
    waiting(driver, 10).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#crops figure.cursor"))
    first = crops_captioned(driver, "")[:5]
    body = driver.find_element(By.TAG_NAME, "body")
    for _ in range(5):
        body.send_keys("2")
        time.sleep(0.15)
    waiting(driver, 10).until(lambda d: len(crops_captioned(d, "you: 2")) == 5)
    stored = sorted(str(l["index"]) for l in api(base, token, f"runs/{dataset_id}/labels")["labels"])
    check(stored == sorted(first), f"five datapoints labelled with one key each, the cursor moving on: {stored}")
    shot(driver, shots, "labels_dataset")
    body.send_keys("z")
    waiting(driver, 10).until(lambda d: len(crops_captioned(d, "you: 2")) == 4)
    driver.refresh()
    wait_ready(driver, f"dataset/{dataset_id}")
    waiting(driver, 10).until(lambda d: len(crops_captioned(d, "you: 2")) >= 4)
    shown = sorted(crops_captioned(driver, "you: 2"))
    check(shown == sorted(first[:4]), f"after undoing the last and a reload, four remain: {shown}")


def test_report(driver, shots):
    report = f"file://{ROOT}/demo/report.html"
    driver.get(report)
    waiting(driver, 15).until(lambda d: d.execute_script("return document.body.dataset.ready"))
    results = json.load(open(f"{ROOT}/demo/results.json"))
    last = results["iterations"][-1]["candidates"]
    check(sorted(drawn_ids(driver)) == sorted(str(c["id"]) for c in last),
          "report.html from file:// draws the final candidates with no server")
    check("offline" in driver.find_element(By.ID, "mode").text, "and says it is a read-only report")
    slider = driver.find_element(By.ID, "iteration")
    driver.execute_script("arguments[0].value = 0; arguments[0].dispatchEvent(new Event('input'))", slider)
    check(sorted(drawn_ids(driver)) == sorted(str(c["id"]) for c in results["iterations"][0]["candidates"]),
          "its slider moves to the seeds")
    glyph = driver.find_element(By.CSS_SELECTOR, "#panel-0 .grasp circle")
    ActionChains(driver).move_to_element(glyph).perform()
    waiting(driver, 5).until(lambda d: d.find_element(By.ID, "tooltip").is_displayed())
    check("E = " in driver.find_element(By.ID, "tooltip-e").text, "hovering shows a grasp's E")
    driver.find_element(By.ID, "heatmap").click()
    check(driver.find_element(By.CSS_SELECTOR, "#panel-0 image.heat").get_attribute("visibility") == "visible",
          "and the heatmap layer works offline")
    shot(driver, shots, "report_offline")
    driver.get(f"file://{ROOT}/audit/report.html")
    waiting(driver, 15).until(lambda d: d.execute_script("return document.body.dataset.ready"))
    rows = len(driver.find_elements(By.CSS_SELECTOR, "#methods tr"))
    figures = len(driver.find_elements(By.CSS_SELECTOR, "figure.artifacts img"))
    check(rows == 6 and figures >= 3,
          f"the audit's report.html shows its methods ({rows - 1}) and figures ({figures}) offline")
    driver.get(f"file://{ROOT}/confusion/report.html")
    waiting(driver, 15).until(lambda d: d.execute_script("return document.body.dataset.ready"))
    truth = np.load(f"{ROOT}/truth.npy")
    pred = np.load(f"{ROOT}/model_a.npy").argmax(1)
    driver.find_element(By.CSS_SELECTOR, "table.matrix[data-model='0'] td[data-truth='1'][data-pred='1']").click()
    waiting(driver, 10).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#cell-samples figure"))
    samples = sorted(int(f.get_attribute("data-sample")) for f in driver.find_elements(By.CSS_SELECTOR, "#cell-samples figure"))
    check(samples == sorted(np.flatnonzero((truth == 1) & (pred == 1)).tolist()[:60]) and
          driver.find_elements(By.ID, "cell-montage"),
          f"the confusion's report.html lists a cell's {len(samples)} samples and its montage offline")
    shot(driver, shots, "report_confusion_offline")


def main():
    global ROOT
    parser = argparse.ArgumentParser()
    parser.add_argument("graspscope")
    parser.add_argument("--screenshots")
    args = parser.parse_args()
    # A watchdog: whatever hangs, the test ends within its budget.
    stop_after(240)
    with tempfile.TemporaryDirectory() as root:
        ROOT = root
        make_outputs(args.graspscope, root)
        server = subprocess.Popen([args.graspscope, "serve", root, "--port", "0", "--json"],
                                  stdout=subprocess.PIPE, text=True)
        driver = None
        try:
            started = json.loads(server.stdout.readline())
            url = started["url"]
            base, token = url.split("/?token=")
            runs = api(base, token, "runs")["runs"]
            by_kind = {r["kind"]: r["id"] for r in runs}
            driver = start_driver()
            for name, test in (
                    ("index", lambda: test_index(driver, url, runs)),
                    ("session", lambda: test_session(driver, base, token, by_kind["session"], args.screenshots)),
                    ("dataset", lambda: test_dataset(driver, base, token, by_kind["audit"], args.screenshots)),
                    ("confusion", lambda: test_confusion(driver, base, by_kind["confusion"], args.screenshots)),
                    ("labelling", lambda: test_labelling(driver, base, token, by_kind["session"], by_kind["dataset"], args.screenshots)),
                    ("report", lambda: test_report(driver, args.screenshots))):
                try:
                    test()
                except Exception as error:  # a step that timed out or found no element
                    check(False, f"the {name} view: {type(error).__name__} {error}".strip())
                    shot(driver, args.screenshots, f"failed_{name}")
            check(server.poll() is None, "the server is still serving")
        finally:
            if driver:
                driver.quit()
            server.send_signal(signal.SIGTERM)
            try:
                code = server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                server.kill()
                code = None
            check(code == 0, f"SIGTERM stops the server with exit 0 ({code})")
    print(f"{len(failures)} failed" if failures else "all passed")
    os._exit(1 if failures else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The session report (report.html of `demo`) in Debian's headless Chromium, opened from file://
with no server, checked against results.json and the figure files read here independently:

- the table of contents links every section, and a link scrolls to its section;
- every grasp of each run's final iteration is in its table with its id, E, class and
  distribution, and a note marks exactly the grasps whose class nearest E lies two or more
  classes from the most likely one;
- each figure is shown at its page size (the PNG's pixels over its pHYs DPI, in CSS inches, as
  far as the page is wide) and a click enlarges it to its full resolution; Esc closes it;
- two demos of the same seed give the same report bytes, and no timing is in it.

    /usr/bin/python3 tests/export/session_report_in_chromium.py GRASPSCOPE [--screenshots DIR]

The browser starts through tests/support/headless_chromium.py (its flags include
--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1: it reaches no host); the run is bounded
by a watchdog.
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import check, failures, stop_after  # noqa: E402
from headless_chromium import start_driver  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402


def png_inches(path):
    """(width, height) in inches from IHDR and pHYs (pixels per metre)."""
    data = open(path, "rb").read()
    width, height = struct.unpack(">II", data[16:24])
    i = 8
    while i < len(data):
        n, = struct.unpack(">I", data[i:i + 4])
        if data[i + 4:i + 8] == b"pHYs":
            x, y, unit = struct.unpack(">IIB", data[i + 8:i + 17])
            assert unit == 1
            return width / (x * 0.0254), height / (y * 0.0254)
        i += 12 + n
    raise AssertionError(path + ": no pHYs")


def noted(candidate, values):
    """Whether the class nearest E lies two or more classes from the most likely one."""
    nearest = min(range(len(values)), key=lambda k: (abs(values[k] - candidate["expected"]), k))
    return abs(nearest - candidate["class"]) >= 2


def embedded_data(page):
    start = page.index('<script type="application/json" id="graspscope-data">')
    start = page.index(">", start) + 1
    return json.loads(page[start:page.index("</script>", start)])


def keys_of(value):
    if isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from keys_of(v)
    elif isinstance(value, list):
        for v in value:
            yield from keys_of(v)


def test_report(driver, folder, figures, shots):
    results = json.load(open(f"{folder}/results.json"))
    driver.get(f"file://{folder}/report.html")
    WebDriverWait(driver, 15).until(lambda d: d.execute_script("return document.body.dataset.ready"))

    links = driver.find_elements(By.CSS_SELECTOR, "#toc a[data-target]")
    targets = [a.get_attribute("data-target") for a in links]
    missing = [t for t in targets if not driver.find_elements(By.ID, t)]
    check(len(targets) >= 8 and not missing, f"the contents link {len(targets)} sections, each there ({missing} missing)")
    for wanted in ("final-grasps", "final-0", "final-1", "cem", "diagnostics", "figures", "session-as-run"):
        check(wanted in targets, f"the contents link {wanted}")
    figures_link = next(a for a in links if a.get_attribute("data-target") == "figures")
    driver.execute_script("window.scrollTo(0, 0)")
    hash_before = driver.execute_script("return location.hash")
    figures_link.click()
    top = driver.execute_script("return document.getElementById('figures').getBoundingClientRect().top")
    check(abs(top) < 2 and driver.execute_script("return window.scrollY") > 0,
          f"a link scrolls to its section (its top at {top:.1f} px)")
    check(driver.execute_script("return location.hash") == hash_before and
          driver.execute_script("return document.body.dataset.ready"), "and the view stays, its address unchanged")

    runs = [results["iterations"]] + ([results["comparison"]["iterations"]] if results.get("comparison") else [])
    scorers = [results["scorer"]] + ([results["comparison"]["scorer"]] if results.get("comparison") else [])
    check(len(runs) == 2, "the demo compares two scorers")
    for r, (iterations, scorer) in enumerate(zip(runs, scorers)):
        last = iterations[-1]["candidates"]
        rows = driver.find_elements(By.CSS_SELECTOR, f"table.grasps-table[data-run='{r}'] tr[data-id]")
        shown = {}
        for row in rows:
            cells = [c.text for c in row.find_elements(By.TAG_NAME, "td")]
            shown[int(row.get_attribute("data-id"))] = (cells, "disagree" in (row.get_attribute("class") or ""))
        check(sorted(shown) == sorted(c["id"] for c in last),
              f"run {r}: its table lists every grasp of the final iteration ({len(shown)} of {len(last)})")
        wrong, notes, expected_notes = [], 0, 0
        values = scorer["class_values"]
        for c in last:
            if c["id"] not in shown:
                continue
            cells, disagree = shown[c["id"]]
            if cells[0].split()[0] != f"#{c['id']}" or cells[1] != f"{c['expected']:.3f}" or \
                    cells[2].split()[0] != str(c["class"]) or \
                    cells[3].split() != [f"{p:.2f}" for p in c["distribution"]]:
                wrong.append((c["id"], cells[:4]))
            want = noted(c, values)
            expected_notes += want
            notes += disagree
            if want != disagree or want != bool(cells[4]):
                wrong.append((c["id"], "note", want, cells[4]))
            if want and (f"E {c['expected']:.3f}" not in cells[4] or f"class {c['class']}" not in cells[4]):
                wrong.append((c["id"], cells[4]))
        check(not wrong, f"run {r}: ids, E, class, distribution and notes as results.json says ({wrong[:3]})")
        if r == 0:
            check(expected_notes > 0, f"run 0: the demo has grasps whose class and E disagree ({notes} noted)")
    best = results["best"]
    check(driver.find_element(By.CSS_SELECTOR, f"table.grasps-table[data-run='0'] tr[data-id='{best['id']}']").text
          .startswith(f"#{best['id']} (best)"), "the best grasp is marked")
    explain = driver.find_element(By.ID, "e-and-class").text
    check("expected quality" in explain and "most likely" in explain, "the page says what E and the class each mean")
    shot(driver, shots, "report_grasps", "final-grasps")

    images = driver.find_elements(By.CSS_SELECTOR, "#details figure.artifacts img")
    check(len(images) == len(figures) > 0, f"every figure is there ({len(images)} of {len(figures)})")
    sizes_wrong = []
    for img in images:
        driver.execute_script("arguments[0].scrollIntoView(); arguments[0].loading = 'eager'", img)
        WebDriverWait(driver, 10).until(lambda d: d.execute_script("return arguments[0].complete && arguments[0].naturalWidth > 0", img))
        name = img.find_element(By.XPATH, "..").find_element(By.TAG_NAME, "figcaption").text.rsplit("(", 1)[1].rstrip(")")
        width_in, _ = png_inches(f"{folder}/{name}")
        shown_width, room = driver.execute_script(
            "const i = arguments[0]; return [i.getBoundingClientRect().width, i.parentElement.clientWidth]", img)
        expected = min(width_in * 96, room)
        if abs(shown_width - expected) > 2:
            sizes_wrong.append((name, round(shown_width), round(expected)))
    check(not sizes_wrong, f"each figure at its page size in CSS inches, as far as the page is wide ({sizes_wrong})")
    cem = next(img for img in images if "cem.png" in img.find_element(By.XPATH, "..").text)
    driver.execute_script("arguments[0].scrollIntoView()", cem)
    cem.click()
    box = driver.find_element(By.ID, "lightbox")
    check(box.is_displayed(), "a click on a figure enlarges it")
    big = box.find_element(By.TAG_NAME, "img")
    natural, width = driver.execute_script(
        "const i = arguments[0]; return [i.naturalWidth, i.getBoundingClientRect().width]", big)
    check(natural > 0 and abs(width - natural) < 1, f"to its full resolution ({width:.0f} of {natural} px)")
    shot(driver, shots, "report_enlarged")
    driver.find_element(By.TAG_NAME, "body").send_keys(Keys.ESCAPE)
    check(not box.is_displayed(), "Esc closes it")


def shot(driver, folder, name, element=None):
    if not folder:
        return
    if element:
        driver.execute_script("document.getElementById(arguments[0]).scrollIntoView()", element)
    driver.save_screenshot(os.path.join(folder, name + ".png"))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("graspscope")
    parser.add_argument("--screenshots")
    args = parser.parse_args()
    stop_after(150)
    with tempfile.TemporaryDirectory() as root:
        for name in ("a", "b"):
            subprocess.run([args.graspscope, "demo", "--out", f"{root}/{name}"], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        a, b = (open(f"{root}/{n}/report.html", "rb").read() for n in ("a", "b"))
        check(a == b, "two demos of the same seed give the same report.html bytes")
        data = embedded_data(a.decode())
        timed = {"timings", "seconds", "stages"} & set(keys_of(data))
        check(not timed, f"no timing is in the report ({timed}); they are in timings.json")
        driver = start_driver(1280, 900)
        try:
            figures = [f for view in data["answers"].values() for f in view["figures"]]
            test_report(driver, f"{root}/a", figures, args.screenshots)
        except Exception as error:  # a step that timed out or found no element
            check(False, f"the report: {type(error).__name__} {error}".strip())
        finally:
            driver.quit()
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

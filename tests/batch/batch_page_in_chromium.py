#!/usr/bin/python3
"""A batch's index.html in a real browser (tests/support/headless_chromium.py: Debian's headless
Chromium with --host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1 among its flags), opened
from file:// with no server: every item a row, sorting by a column, filtering by text and by
state, thumbnails and figures that load, the failures table with each reason.

    /usr/bin/python3 tests/batch/batch_page_in_chromium.py GRASPSCOPE SOURCE_DIR [--screenshot F]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import check, failures, stop_after  # noqa: E402
from headless_chromium import start_driver  # noqa: E402
from small_batch import write_small_batch  # noqa: E402



def rows(driver):
    return driver.find_elements(By.CSS_SELECTOR, "#items-table tbody tr")


def column(driver, heading):
    headings = [th.text.strip() for th in driver.find_elements(By.CSS_SELECTOR, "#items-table th")]
    index = headings.index(heading)
    return [r.find_elements(By.TAG_NAME, "td")[index].text for r in rows(driver)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("graspscope")
    parser.add_argument("source")
    parser.add_argument("--screenshot")
    args = parser.parse_args()
    stop_after(240)
    with tempfile.TemporaryDirectory() as root:
        batch = write_small_batch(root, args.source, with_plate=True)  # the plate fails to sample
        run = subprocess.run([args.graspscope, "batch", batch, "--out", f"{root}/out"],
                             capture_output=True, text=True, timeout=180)
        check(run.returncode == 1, f"the batch with a failing object exits 1 ({run.returncode})")
        with open(f"{root}/out/summary.json") as f:
            items = json.load(f)["items"]
        driver = start_driver(1400, 900)
        try:
            driver.get(f"file://{root}/out/index.html")
            check(len(rows(driver)) == len(items) == 18, f"a row per item ({len(rows(driver))})")
            ids = [r.get_attribute("data-id") for r in rows(driver)]
            check(ids == [i["id"] for i in items], "rows in the plan's order")

            done = [i for i in items if i["state"] == "done"]
            images = driver.find_elements(By.CSS_SELECTOR, "img.thumbnail")
            check(len(images) == len(done), f"a thumbnail per finished item ({len(images)})")
            check(all(driver.execute_script("return arguments[0].naturalWidth", i) > 0 for i in images),
                  "every thumbnail loads")
            links = [a.get_attribute("href") for a in driver.find_elements(By.CSS_SELECTOR, "#items-table a")]
            check(all(link.endswith("/report.html") for link in links) and links, "thumbnails link to item reports")
            figures = driver.find_elements(By.CSS_SELECTOR, "#figures img")
            check(len(figures) == 2 and all(
                driver.execute_script("return arguments[0].naturalWidth", f) > 0 for f in figures),
                "the two figures across items load")

            heading = next(th for th in driver.find_elements(By.CSS_SELECTOR, "#items-table th")
                           if th.text.strip() == "best E")
            heading.click()
            shown = [float(v) if v else None for v in column(driver, "best E")]
            numbers = [v for v in shown if v is not None]
            check(numbers == sorted(numbers) and shown[len(numbers):] == [None] * (len(shown) - len(numbers)),
                  "sorted by best E, ascending, items without one last")
            heading.click()
            shown = [float(v) if v else None for v in column(driver, "best E")]
            numbers = [v for v in shown if v is not None]
            check(numbers == sorted(numbers, reverse=True) and shown[:len(numbers)] == numbers,
                  "a second click sorts descending, items without one still last")

            search = driver.find_element(By.CSS_SELECTOR, "input[type=search]")
            search.send_keys("cylinder nominal")
            objects = column(driver, "object")
            check(len(objects) == 3 and set(objects) == {"cylinder"} and set(column(driver, "scorer")) == {"nominal"},
                  f"the text filter keeps the cylinder's nominal items ({objects})")
            search.clear()
            search.send_keys(" ")
            Select(driver.find_element(By.CSS_SELECTOR, "select[aria-label=state]")).select_by_value("failed")
            failed = [i for i in items if i["state"] == "failed"]
            check(len(rows(driver)) == len(failed) == 6, f"the state filter keeps the failed ({len(rows(driver))})")
            check(set(column(driver, "object")) == {"plate"}, "the failed items are the plate's")

            reasons = [r.text for r in driver.find_elements(By.CSS_SELECTOR, "#failures-table tbody tr")]
            check(len(reasons) == 6 and all("no antipodal grasps" in r for r in reasons),
                  "the failures table gives each reason")
            contents = [a.text for a in driver.find_elements(By.CSS_SELECTOR, "#contents a")]
            check(contents == ["Items", "Across items", "Failures"], f"the contents ({contents})")
            if args.screenshot:
                Select(driver.find_element(By.CSS_SELECTOR, "select[aria-label=state]")).select_by_value("all")
                driver.save_screenshot(args.screenshot)
        finally:
            driver.quit()
    if failures:
        print(f"{len(failures)} checks failed")
        sys.exit(1)


if __name__ == "__main__":
    main()

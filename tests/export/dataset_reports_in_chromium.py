#!/usr/bin/python3
"""The audit's and the confusion's report.html are self-contained: each copied alone into an empty
folder links no file beside it (no src or href but data: URIs and the page's own #anchors), and
opened there from file:// in Debian's headless Chromium (tests/support/headless_chromium.py, its
flags keep it off the network: --host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1) shows
every figure (each <img> decoded, naturalWidth > 0). The
same input gives the same report bytes.

    /usr/bin/python3 tests/export/dataset_reports_in_chromium.py GRASPSCOPE SOURCE_DIR
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from selenium.webdriver.support.ui import WebDriverWait

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checklist import check, failures, stop_after  # noqa: E402
from headless_chromium import start_driver  # noqa: E402

# Attribute values that name a file: anything but a data: URI, an #anchor or javascript.
LINK = re.compile(r"""\b(?:src|href)\s*=\s*["']?(?!data:|#|["'])([^"'\s>]+)""", re.I)


def write_dataset(root):
    """A small Dex-Net-style dataset: two shards of metric, collision flags and depth images."""
    rng = np.random.default_rng(5)
    os.makedirs(f"{root}/ds/tensors")
    for shard, rows in enumerate((700, 500)):
        metric = rng.gamma(2.0, 0.001, rows).astype(np.float32)
        free = (rng.random(rows) > 0.3).astype(np.uint8)
        metric[free == 0] = 0
        images = rng.random((rows, 32, 32, 1)).astype(np.float32) * 0.1 + 0.6
        for field, array in (("robust_ferrari_canny", metric), ("collision_free", free),
                             ("depth_ims_tf_table", images)):
            np.savez_compressed(f"{root}/ds/tensors/{field}_{shard:05d}.npz", array)
    truth = rng.integers(0, 6, 600)
    np.save(f"{root}/truth.npy", truth)
    np.save(f"{root}/pred.npy", np.clip(truth + rng.integers(-1, 2, truth.size), 0, 5))
    np.save(f"{root}/ids.npy", rng.permutation(1200)[:600])


def run(graspscope, *args):
    done = subprocess.run([graspscope, *args], capture_output=True, text=True, timeout=120)
    check(done.returncode == 0, " ".join(args[:1]) + " exits 0" + (": " + done.stderr if done.returncode else ""))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("graspscope")
    parser.add_argument("source")
    args = parser.parse_args()
    stop_after(240)
    with tempfile.TemporaryDirectory() as root:
        write_dataset(root)
        for out in ("audit", "audit_again"):
            run(args.graspscope, "audit", f"{root}/ds", "--out", f"{root}/{out}")
        for out in ("confusion", "confusion_again"):
            run(args.graspscope, "confusion", "--truth", f"{root}/truth.npy", "--pred",
                f"{root}/pred.npy", "--ids", f"{root}/ids.npy", "--dataset", f"{root}/ds",
                "--out", f"{root}/{out}")
        driver = start_driver(1280, 900)
        try:
            for kind, figures in (("audit", 4), ("confusion", 2)):
                with open(f"{root}/{kind}/report.html", "rb") as a, \
                        open(f"{root}/{kind}_again/report.html", "rb") as b:
                    check(a.read() == b.read(), f"{kind}: the same input gives the same report bytes")
                alone = f"{root}/{kind}_copied"
                os.makedirs(alone)
                shutil.copy(f"{root}/{kind}/report.html", alone)
                page = open(f"{alone}/report.html").read()
                links = LINK.findall(page)
                check(not links, f"{kind}: the report links no file beside it {links[:5]}")
                driver.get(f"file://{alone}/report.html")
                WebDriverWait(driver, 15).until(
                    lambda d: d.execute_script("return document.body.dataset.ready"))
                # Every image, lazy ones too, brought into view and decoded.
                shown = driver.execute_async_script("""
                    const done = arguments[arguments.length - 1];
                    const images = [...document.images];
                    images.forEach((img) => { img.loading = "eager"; img.scrollIntoView(); });
                    Promise.all(images.map((img) => img.decode().catch(() => null)))
                      .then(() => done(images.map((img) => [img.alt, img.naturalWidth])));
                """)
                check(len(shown) >= figures, f"{kind}: {len(shown)} images, {figures} figures at least")
                broken = [alt for alt, width in shown if not width > 0]
                check(not broken, f"{kind}: every image shows in the copied report {broken}")
        finally:
            driver.quit()
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

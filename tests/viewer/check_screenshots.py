#!/usr/bin/python3
"""Checks the screenshots of window_script.txt: what a user would see, told apart by numbers.

usage: check_screenshots.py OUT_DIR (the folder view_window_test.sh ran the script in)
"""
import json
import sys

import numpy as np
from PIL import Image

PANEL_WIDTH = 330  # apps/viewer/viewer_app.h: kPanelWidth; the image lies right of it
RENDER_SIZE = (256, 256)  # view_window_test.sh: --res


def image_part(path):
    """The rendered image's pixels in the window (ViewerApp::imageRect), as floats 0..255."""
    window = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)
    area_w, area_h = window.shape[1] - PANEL_WIDTH, window.shape[0]
    scale = min(area_w / RENDER_SIZE[0], area_h / RENDER_SIZE[1])
    w, h = int(scale * RENDER_SIZE[0]), int(scale * RENDER_SIZE[1])
    x0 = PANEL_WIDTH + (area_w - w) // 2
    y0 = (area_h - h) // 2
    return window[y0:y0 + h, x0:x0 + w, :]


def blocks(img, size=16):
    """Means over size x size blocks: noise averages away, the picture stays."""
    h, w = (img.shape[0] // size) * size, (img.shape[1] // size) * size
    return img[:h, :w].reshape(h // size, size, w // size, size, 3).mean(axis=(1, 3))


def diff(a, b):
    return float(np.abs(a - b).mean())


def main(out):
    shots = {n: image_part(f"{out}/{n}.png")
             for n in ["plain", "overlay", "moved-1", "moved-4", "moved-16", "cache-path", "ir"]}
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    for name, img in shots.items():
        check(img.std() > 8 and img.mean() > 8, f"{name}: not blank (mean {img.mean():.1f}, std {img.std():.1f})")
    # Noise between two images of one view (4 and 16 passes) against what a change does.
    noise = diff(blocks(shots["moved-4"]), blocks(shots["moved-16"]))
    overlay = diff(shots["overlay"], shots["plain"])
    check(overlay > 20, f"the overlay changes the picture (mean difference {overlay:.1f})")
    moved = diff(blocks(shots["moved-16"]), blocks(shots["plain"]))
    check(moved > 3 * noise and moved > 2,
          f"a camera move changes it (blocks {moved:.2f} against noise {noise:.2f})")
    early = diff(shots["moved-1"], shots["moved-4"])
    late = diff(shots["moved-4"], shots["moved-16"])
    check(late < 0.8 * early, f"the image converges (1->4 passes {early:.2f}, 4->16 {late:.2f})")
    log = json.load(open(f"{out}/log.json"))
    check(log["frames"] > 10 and len(log["moves"]) >= 1,
          f"the log has frame times and move latencies ({log['frames']} frames)")
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    main(sys.argv[1])

#!/usr/bin/env python3
"""Opens pages of `ndbg view` in headless Chromium and checks what it drew.

For every INPUT: the page written by `ndbg view INPUT` loads with WebGL ("ready");
its screenshot is not blank; with flat probe colours and every step done, each part
is drawn; the first step's sphere of directions is shown; moving the slider from 0
to 1 moves the first step's moving parts on the screen and no other part, and
changes the picture; where the first step is a two-step motion, its first half
goes another way than its second; where it turns, its moving parts (and no others)
are turned by its angle at its half. Screenshots are kept in OUTDIR.

Usage: view_check.py NDBG_BINARY OUTDIR INPUT... [--view-option=OPT ...]
(each OPT passed to `ndbg view`, e.g. --view-option=--two-step)
Prints one line per model, then 'N passed, M failed'.
"""

import html
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

SIZE = (1000, 700)
BACKGROUND = np.array([0xF4, 0xF5, 0xF7])


def chromium(url, *args):
    """Headless Chromium's output for `url`; a run that exits with an error is tried
    once more (a browser that crashes on start, as it now and then does in a
    container without a system bus, says nothing about the page)."""
    for _ in range(2):
        out = chromium_once(url, *args)
        if out.returncode == 0:
            return out.stdout
    raise RuntimeError(f"chromium {url}: {out.stderr.strip()[-500:]}")


def chromium_once(url, *args):
    with tempfile.TemporaryDirectory() as profile:
        out = subprocess.run(
            [os.environ.get("CHROMIUM", "chromium"), "--headless", "--no-sandbox", "--disable-gpu",
             "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={profile}", f"--window-size={SIZE[0]},{SIZE[1]}",
             "--virtual-time-budget=10000", *args, url],
            capture_output=True, text=True, timeout=120)
    return out


def status(page, fragment):
    """The page's #status element: its text and data attributes."""
    dom = chromium(f"file://{page}#{fragment}", "--dump-dom")
    m = re.search(r'<span id="status"([^>]*)>([^<]*)</span>', dom)
    if not m:
        raise RuntimeError("no #status element in the page")
    attrs = {k: html.unescape(v) for k, v in re.findall(r'data-([a-z]+)="([^"]*)"', m.group(1))}
    attrs["sphere"] = bool(re.search(r'<aside id="sphere"[^>]*><svg', dom))
    return m.group(2), attrs


def screenshot(page, fragment, path):
    chromium(f"file://{page}#{fragment}", f"--screenshot={path}")
    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def check(binary, outdir, path, options):
    stem = re.sub(r"[^A-Za-z0-9]+", "_", path).strip("_")
    page = os.path.abspath(os.path.join(outdir, f"{stem}.html"))
    run = subprocess.run([binary, "view", path, "--out", page, "--quiet", *options], capture_output=True, text=True)
    if run.returncode != 0:
        return [f"ndbg view: exit {run.returncode}: {run.stderr.strip()}"]
    model = json.loads(re.search(r'<script type="application/json" id="model">(.*?)</script>', open(page).read(), re.S).group(1))
    steps = model["steps"]
    failures = []
    text, first = status(page, "t=0")
    if first.get("state") != "ready":
        return [f"page not ready: {text}"]
    shot0 = screenshot(page, "t=0", os.path.join(outdir, f"{stem}-t0.png"))
    # The 3D view lies between the header and the footer.
    view = slice(70, SIZE[1] - 50)
    drawn = np.any(np.abs(shot0[view] - BACKGROUND) > 8, axis=2).mean()
    if drawn < 0.005:
        failures.append(f"screenshot blank: {drawn:.2%} of the view drawn")
    _, probe = status(page, f"t={len(steps)}&probe")
    shot = screenshot(page, f"t={len(steps)}&probe", os.path.join(outdir, f"{stem}-probe.png"))
    for name, hexcolour in json.loads(probe["colors"]).items():
        rgb = np.array([int(hexcolour[i:i + 2], 16) for i in (0, 2, 4)])
        seen = int(np.all(np.abs(shot[view] - rgb) <= 2, axis=2).sum())
        if seen < 20:
            failures.append(f"part {name} not drawn ({seen} pixels of #{hexcolour})")
    if steps and not first["sphere"]:
        failures.append("no sphere of directions shown for step 1")
    if steps:
        _, after = status(page, "t=1")
        shot1 = screenshot(page, "t=1", os.path.join(outdir, f"{stem}-t1.png"))
        before, after = json.loads(first["parts"]), json.loads(after["parts"])
        for name in before:
            moved = float(np.hypot(*np.subtract(after[name], before[name])))
            if name in steps[0]["moving"] and moved < 20:
                failures.append(f"slider: {name} moves in step 1 but moved {moved:.1f} px")
            if name not in steps[0]["moving"] and moved > 0.5:
                failures.append(f"slider: {name} stays in step 1 but moved {moved:.1f} px")
        if steps[0].get("first"):
            # A two-step motion turns a corner: its first half goes another way.
            _, half = status(page, "t=0.5")
            half = json.loads(half["parts"])
            for name in steps[0]["moving"]:
                a = np.subtract(half[name], before[name])
                b = np.subtract(after[name], half[name])
                turn = math.degrees(math.acos(np.clip(np.dot(a, b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-9), -1, 1)))
                if np.linalg.norm(a) < 5 or turn < 10:
                    failures.append(f"slider: {name}'s two-step motion does not turn ({np.linalg.norm(a):.1f} px first, {turn:.0f} degrees)")
        turn = steps[0].get("rotation")
        if turn:
            # A turning motion turns its side by the step's angle in the first half,
            # and nothing else.
            _, half = status(page, "t=0.5")
            turned = json.loads(half["turns"])
            for name, angle in turned.items():
                # A pose's turn is the angle folded into half a revolution.
                folded = abs(math.degrees(turn["angle"])) % 360
                want = min(folded, 360 - folded) if name in steps[0]["moving"] else 0.0
                if abs(angle - want) > 0.5:
                    failures.append(f"slider: {name} is turned {angle:.1f} degrees at t=0.5, not {want:.1f}")
        changed = np.any(shot1 != shot0, axis=2).mean()
        if changed < 0.001:
            failures.append(f"slider: the picture did not change ({changed:.3%} of pixels)")
    return failures


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    binary, outdir = sys.argv[1], sys.argv[2]
    inputs = [a for a in sys.argv[3:] if not a.startswith("--view-option=")]
    options = [a.split("=", 1)[1] for a in sys.argv[3:] if a.startswith("--view-option=")]
    os.makedirs(outdir, exist_ok=True)
    passed = failed = 0
    for path in inputs:
        try:
            failures = check(binary, outdir, path, options)
        except Exception as e:  # a crash of the browser or the page is a failure
            failures = [f"{type(e).__name__}: {e}"]
        print(("ok  " if not failures else "FAIL") + f" {path}")
        for f in failures:
            print(f"     {f}")
        passed += not failures
        failed += bool(failures)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

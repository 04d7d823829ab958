#!/usr/bin/env python3
"""The planner a user would write without ndbg, measured beside ndbg.

Baseline: sample K directions (a Fibonacci sphere, plus the axes and every piece's
face normals); for each, build the blocking graph from pairwise coal sweep tests
(coal_check.Model.depth) and take each part's closure under "blocked by" as a moving
set; keep the inclusion-minimal ones per part, each split once. ndbg: `ndbg
partitions`. Prints one table: model, parts, pieces, triangles, ndbg time, baseline
time, speed ratio, and the partitions each found (and which only ndbg found: exact
fits the samples miss).

Usage: baseline.py NDBG_BINARY INPUT... [--directions K]
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np
import trimesh

from coal_check import Model, fibonacci, ndbg


def closures(n, arcs):
    out = []
    for p in range(n):
        seen, todo = {p}, [p]
        while todo:
            x = todo.pop()
            for y in arcs.get(x, ()):
                if y not in seen:
                    seen.add(y)
                    todo.append(y)
        out.append(frozenset(seen))
    return out


def splits(n, per_direction, weights):
    """Minimal closures per part over all directions, as moving sets (the side without
    the heaviest part), the same rule as ndbg partitions."""
    everything = frozenset(range(n))
    heaviest = max(range(n), key=lambda p: (weights[p], -p))
    found = set()
    for p in range(n):
        mine = {c for cl in per_direction for c in [cl[p]] if c != everything}
        for c in mine:
            if not any(o < c for o in mine):
                found.add(everything - c if heaviest in c else c)
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("inputs", nargs="+")
    ap.add_argument("--directions", type=int, default=2000)
    args = ap.parse_args()
    print(f"{'model':<28} {'parts':>5} {'pieces':>6} {'tris':>7} {'ndbg s':>8} {'base s':>9} {'ratio':>7}  partitions (ndbg / baseline / only ndbg)")
    for path in args.inputs:
        t = time.perf_counter()
        out = subprocess.run([args.binary, "partitions", path, "--json", "--quiet"], capture_output=True, text=True)
        ndbg_s = time.perf_counter() - t
        if out.returncode != 0:
            print(f"{path}: ndbg failed: {out.stderr.strip()}")
            continue
        ours = json.loads(out.stdout)
        info = ndbg(args.binary, ["info", path, "--json"])
        model = Model(ndbg(args.binary, ["pieces", path]))
        n = len(model.names)
        hulls = [[trimesh.convex.convex_hull(q) for q in part] for part in model.pieces]
        weights = [sum(h.volume for h in part) for part in hulls]
        t = time.perf_counter()
        normals = [nrm for part in hulls for h in part for nrm in h.face_normals]
        dirs = np.vstack([fibonacci(args.directions), np.asarray(normals)])
        dirs = np.unique(np.round(dirs, 12), axis=0)
        reach = 3.0 * model.diagonal
        per_direction = []
        for d in dirs:
            arcs = {}
            for i in range(n):
                for j in range(n):
                    if i != j and model.depth(i, d * reach, j) > 2 * model.tol:
                        arcs.setdefault(i, []).append(j)
            per_direction.append(closures(n, arcs))
        base_s = time.perf_counter() - t
        name = {i: nm for i, nm in enumerate(model.names)}
        theirs = {frozenset(name[i] for i in s) for s in splits(n, per_direction, weights)}
        mine = {frozenset(p["moving"]) for p in ours["partitions"]}
        # The same split may be named by either side: compare as splits.
        everything = frozenset(model.names)
        as_split = lambda s: frozenset([s, everything - s])
        mine_s, theirs_s = {as_split(s) for s in mine}, {as_split(s) for s in theirs}
        only = mine_s - theirs_s
        missing = theirs_s - mine_s
        print(f"{info['name']:<28} {n:>5} {info['pieces']:>6} {info['triangles']:>7} {ndbg_s:>8.3f} {base_s:>9.2f} {base_s / ndbg_s:>7.0f}x  "
              f"{len(mine_s)} / {len(theirs_s)} / {len(only)}" + (f"  BASELINE-ONLY: {len(missing)}" if missing else ""))
    sys.stdout.flush()


if __name__ == "__main__":
    main()

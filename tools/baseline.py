#!/usr/bin/env python3
"""The planner a user would write without ndbg, measured beside ndbg.

Partitions (the default): sample K directions (a Fibonacci sphere, plus the axes and every piece's
face normals); for each, build the blocking graph from pairwise coal sweep tests
(coal_check.Model.depth) and take each part's closure under "blocked by" as a moving
set; keep the inclusion-minimal ones per part, each split once. ndbg: `ndbg
partitions`. Prints one table: model, parts, pieces, triangles, ndbg time, baseline
time, speed ratio, and the partitions each found (and which only ndbg found: exact
fits the samples miss).

With --budget S, the baseline stops after S seconds per model (checked after each
part's row of sweep tests) and its time is extrapolated from the fraction of the work
done: shown as `~T`, with the partitions of the directions it finished (marked
`partial`; the axes and face normals come first). A partial sample can take a part's
closure for minimal when the smaller one lies in a direction it did not reach, so
only complete runs report splits the baseline found and ndbg did not. This is how the table reaches the big grids, where the full baseline would
take hours.

Plans (`--mode plan`): a greedy sampled planner, one part at a time: at each step
the first remaining part (in the input's order) that some sampled direction (the
same sample) frees from every other remaining part, found by coal sweep tests behind
a box broad phase; ndbg: `ndbg plan`. Prints model, parts, ndbg time, baseline time,
ratio, and the steps each took (`stuck` where the baseline found no free part). With
--budget, the baseline's time is extrapolated from the steps done (`~T`).

Usage: baseline.py NDBG_BINARY INPUT... [--mode partitions|plan] [--directions K] [--budget S]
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


def directions(hulls, k):
    """The axes and face normals first (where a practitioner looks first: exact fits
    and sliding faces), then the Fibonacci sphere in a spread-out order, so that a
    budget cut keeps a fair sample."""
    normals = [nrm for part in hulls for h in part for nrm in h.face_normals]
    sampled = fibonacci(k)
    first = np.unique(np.round(np.vstack([sampled[-6:], np.asarray(normals)]), 12), axis=0)
    rest = np.unique(np.round(sampled[:-6], 12), axis=0)
    rest = rest[np.random.default_rng(0).permutation(len(rest))]
    return np.vstack([first, rest])


def sampled_plan(model, dirs, budget):
    """The greedy sampled planner: (steps done, whether it got stuck, seconds, and
    whether the budget cut it short)."""
    n = len(model.names)
    reach = 3.0 * model.size
    lo = np.array([part.min(0) for part in model.lo])
    hi = np.array([part.max(0) for part in model.hi])
    remaining = list(range(n))
    t = time.perf_counter()
    steps = 0
    while len(remaining) > 1:
        if budget is not None and time.perf_counter() - t > budget:
            return steps, False, time.perf_counter() - t, True
        freed = None
        for p in remaining:
            others = np.array([q for q in remaining if q != p])
            for d in dirs:
                v = d * reach * model.unit
                slo, shi = np.minimum(lo[p], lo[p] + v), np.maximum(hi[p], hi[p] + v)
                near = others[~(np.any(lo[others] > shi, axis=1) | np.any(hi[others] < slo, axis=1))]
                if all(model.depth(p, d * reach, q) <= 2 * model.tol for q in near):
                    freed = p
                    break
            if freed is not None:
                break
        if freed is None:
            return steps, True, time.perf_counter() - t, False
        remaining.remove(freed)
        steps += 1
    return steps, False, time.perf_counter() - t, False


def timed(args, command, path):
    """ndbg's answer to `command` on `path`, its seconds, the model's info, the model
    (ndbg's pieces, for coal) and the pieces' hulls; None where ndbg fails (said)."""
    t = time.perf_counter()
    out = subprocess.run([args.binary, command, path, "--json", "--quiet"], capture_output=True, text=True)
    ndbg_s = time.perf_counter() - t
    if out.returncode not in (0, 2):
        print(f"{path}: ndbg failed: {out.stderr.strip()}")
        return None
    info = ndbg(args.binary, ["info", path, "--json"])
    model = Model(ndbg(args.binary, ["pieces", path]))
    hulls = [[trimesh.convex.convex_hull(q) for q in part] for part in model.pieces]
    return json.loads(out.stdout), ndbg_s, info, model, hulls


def compare_plans(args, path):
    found = timed(args, "plan", path)
    if found is None:
        return
    ours, ndbg_s, info, model, hulls = found
    n = len(model.names)
    steps, stuck, base_s, cut = sampled_plan(model, directions(hulls, args.directions), args.budget)
    if cut:
        base_s *= (n - 1) / max(steps, 1)
    base = f"~{base_s:.0f}" if cut else f"{base_s:.2f}"
    mine = len(ours["steps"]) if ours["feasible"] else "stuck"
    theirs = "stuck" if stuck else (f"{steps} of {n - 1} done" if cut else steps)
    print(f"{info['name']:<28} {n:>5} {ndbg_s:>8.3f} {base:>9} {base_s / ndbg_s:>7.0f}x  {mine} / {theirs}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("inputs", nargs="+")
    ap.add_argument("--mode", choices=["partitions", "plan"], default="partitions")
    ap.add_argument("--directions", type=int, default=2000)
    ap.add_argument("--budget", type=float, default=None, help="seconds per model, then extrapolate")
    args = ap.parse_args()
    if args.mode == "plan":
        print(f"{'model':<28} {'parts':>5} {'ndbg s':>8} {'base s':>9} {'ratio':>7}  steps (ndbg / baseline)")
        for path in args.inputs:
            compare_plans(args, path)
        return
    print(f"{'model':<28} {'parts':>5} {'pieces':>6} {'tris':>7} {'ndbg s':>8} {'base s':>9} {'ratio':>7}  partitions (ndbg / baseline / only ndbg)")
    for path in args.inputs:
        found = timed(args, "partitions", path)
        if found is None:
            continue
        ours, ndbg_s, info, model, hulls = found
        n = len(model.names)
        weights = [sum(h.volume for h in part) for part in hulls]
        dirs = directions(hulls, args.directions)
        t = time.perf_counter()
        reach = 3.0 * model.size
        per_direction, rows = [], 0
        for d in dirs:
            arcs = {}
            for i in range(n):
                for j in range(n):
                    if i != j and model.depth(i, d * reach, j) > 2 * model.tol:
                        arcs.setdefault(i, []).append(j)
                rows += 1
                if args.budget is not None and time.perf_counter() - t > args.budget:
                    break
            else:
                per_direction.append(closures(n, arcs))
                continue
            break
        base_s = time.perf_counter() - t
        done = rows / (len(dirs) * n)
        estimated = done < 1.0
        if estimated:
            base_s /= done
        name = {i: nm for i, nm in enumerate(model.names)}
        theirs = {frozenset(name[i] for i in s) for s in splits(n, per_direction, weights)}
        mine = {frozenset(p["moving"]) for p in ours["partitions"]}
        # The same split may be named by either side: compare as splits.
        everything = frozenset(model.names)
        as_split = lambda s: frozenset([s, everything - s])
        mine_s, theirs_s = {as_split(s) for s in mine}, {as_split(s) for s in theirs}
        only = mine_s - theirs_s
        missing = theirs_s - mine_s
        base = f"~{base_s:.0f}" if estimated else f"{base_s:.2f}"
        partial = f" (partial: {len(per_direction)} of {len(dirs)} directions)" if estimated else ""
        # A partial sample misses a part's smallest closures, so what it takes for
        # minimal need not be: only a complete run can fault ndbg for a split.
        against = f"  BASELINE-ONLY: {len(missing)}" if missing and not estimated else ""
        print(f"{info['name']:<28} {n:>5} {info['pieces']:>6} {info['triangles']:>7} {ndbg_s:>8.3f} {base:>9} {base_s / ndbg_s:>7.0f}x  "
              f"{len(mine_s)} / {len(theirs_s)} / {len(only)}{partial}{against}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()

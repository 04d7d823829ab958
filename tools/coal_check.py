#!/usr/bin/env python3
"""Cross-check ndbg with coal, an independent collision library.

For every INPUT (any form ndbg loads) and each orientation (as given, then rotated):
  * replay: every step of `ndbg plan` is replayed; each moving convex piece is swept
    (the hull of the piece and its translate by 3x the model size along the
    step's direction; for a two-step motion, first the hull of the piece and its
    translate by the first leg, then from there; for a turning one, the turn in
    steps of chord error at most half the tolerance, each the hull of its two poses,
    then from there) against every staying piece with coal's signed distance;
    penetration deeper than the tolerance fails, naming the step, parts and depth;
  * agreement: at sampled directions (a Fibonacci sphere, the axes) at least 1e-3 rad
    from every cone boundary, ndbg's blocking relation must equal coal's sweep test
    for every ordered pair of parts.
coal's signed distance can return garbage for sliding contacts (depths beyond the
model size); such answers are re-decided by an exact separating-axis test, which also
decides every pair with a flat piece (a face of a part planned as a surface), for
which coal has no convex hull.

With --original, a folder input's plan is also replayed against its mesh files' own
triangles as trimesh reads them (no welding, no repair, one flat piece per triangle).

With --plan FILE, that plan (e.g. a toleranced product's guaranteed one) is replayed
on every input (e.g. instances written by `ndbg instance`) instead of each input's own.

Usage: coal_check.py NDBG_BINARY INPUT... [--rotations N] [--directions K] [--ndbg-option OPT] [--plan-option OPT] [--original] [--plan FILE]
Prints one line per model and orientation, then 'N passed, M failed'.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import coal
import numpy as np
import trimesh
from scipy.spatial import ConvexHull, QhullError


def ndbg(binary, args):
    out = subprocess.run([binary, *args, "--quiet"], capture_output=True, text=True)
    if out.returncode not in (0, 2):
        raise RuntimeError(f"ndbg {' '.join(args)}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def coal_hull(points):
    v = coal.StdVec_Vec3s()
    for p in points:
        v.append(np.asarray(p, dtype=float))
    return coal.Convex.convexHull(v, False, "")


def flat_normal(pts, thickness=0.0):
    """The unit normal of a flat point set (a surface's face, flat within `thickness`,
    ndbg's tolerance: qhull fails on what is flat but for rounding), or None for a
    solid."""
    centred = pts - pts.mean(0)
    _, sv, vt = np.linalg.svd(centred)
    return vt[2] if sv[2] <= max(1e-9 * sv[0], thickness, 1e-300) else None


def axes_of(pts, extra_edge=None, thickness=0.0):
    """Facet normals and edge directions of the convex hull of pts (flat sets too:
    their plane's normal, the in-plane normals of their sides, and the sides)."""
    n = flat_normal(pts, thickness)
    if n is None:
        hull = trimesh.convex.convex_hull(pts)
        e = hull.vertices[hull.edges_unique[:, 1]] - hull.vertices[hull.edges_unique[:, 0]]
        normals, edges = list(hull.face_normals), list(e)
    else:
        centred = pts - pts.mean(0)
        u = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        w = np.cross(n, u)
        order = np.argsort(np.arctan2(centred @ w, centred @ u))
        ring = pts[order]
        edges = list(np.roll(ring, -1, axis=0) - ring)
        normals = [n] + [np.cross(n, e) for e in edges]
    if extra_edge is not None:
        edges.append(extra_edge)
        normals += [np.cross(e, extra_edge) for e in edges[:-1]]
    unit = lambda v: [x / np.linalg.norm(x) for x in v if np.linalg.norm(x) > 1e-12]
    return unit(normals), unit(edges)


def sat_depth(a, b, sweep=None, thickness=0.0):
    """Exact-enough penetration depth of two convex point sets by separating axes
    (a swept by the vector sweep, when given; flat within `thickness` is flat)."""
    if sweep is not None:
        a_axes = axes_of(a, sweep, thickness)
        a = np.vstack([a, a + sweep])
    else:
        a_axes = axes_of(a, thickness=thickness)
    b_axes = axes_of(b, thickness=thickness)
    edges = [np.asarray(a_axes[1]), np.asarray(b_axes[1])]
    cross = np.cross(edges[0][:, None, :], edges[1][None, :, :]).reshape(-1, 3)
    norms = np.linalg.norm(cross, axis=1)
    axes = np.vstack([np.asarray(a_axes[0] + b_axes[0]), cross[norms > 1e-9] / norms[norms > 1e-9, None]])
    pa, pb = a @ axes.T, b @ axes.T
    overlap = np.minimum(pa.max(0) - pb.min(0), pb.max(0) - pa.min(0))
    return max(0.0, float(overlap.min()))


def original_parts(folder):
    """The parts of a folder input as its mesh files hold them, read by trimesh (not
    by ndbg): one flat piece per triangle, so a replay tests the original surfaces.
    Triangles of no area (three points on a line, to rounding) bound nothing and are
    left out, as ndbg leaves them out: a stray line no face holds is no material."""
    parts = []
    for f in sorted(os.listdir(folder)):
        if os.path.splitext(f)[1].lower() not in (".stl", ".obj"):
            continue
        mesh = trimesh.load(os.path.join(folder, f), force="mesh", process=False, skip_materials=True)
        triangles = np.asarray(mesh.vertices, dtype=float)[np.asarray(mesh.faces)]
        e1, e2 = triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
        area = np.linalg.norm(np.cross(e1, e2), axis=1)
        sides = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
        kept = triangles[area > 1e-12 * sides]
        parts.append({"name": os.path.splitext(f)[0], "pieces": list(kept)})
    return parts


class Model:
    def __init__(self, data, parts=None):
        """The pieces ndbg reports, or `parts` (name and pieces each) instead."""
        parts = data["parts"] if parts is None else parts
        self.names = [p["name"] for p in parts]
        self.size = data["size"]
        self.tol = data["tolerance"]["length"]
        # coal's solvers stop at absolute epsilons: it works on the model scaled by the
        # power of two nearest 1/size (exactly, so no rounding changes), so that the
        # check means the same at every scale.
        self.unit = 2.0 ** -round(math.log2(self.size))
        self.pieces = [[np.asarray(q, dtype=float) * self.unit for q in p["pieces"]] for p in parts]
        self.lo = [np.array([q.min(0) for q in part]).reshape(-1, 3) for part in self.pieces]
        self.hi = [np.array([q.max(0) for q in part]).reshape(-1, 3) for part in self.pieces]
        # Flat pieces (faces of a surface) have no hull for coal: separating axes.
        thickness = self.tol * self.unit
        self.hulls = [[None if flat_normal(q, thickness) is not None else coal_hull(q) for q in part] for part in self.pieces]
        self.request = coal.DistanceRequest()
        self.request.enable_signed_distance = True
        self.identity = coal.Transform3s()

    def depth(self, moving, d, staying, start=None):
        """Deepest penetration of part `moving`, moved by the rigid motion `start`
        (a rotation matrix and a translation, user units; none: where it is), swept
        by vector d into part `staying`."""
        d = np.asarray(d, dtype=float) * self.unit
        thickness = self.tol * self.unit
        worst = 0.0
        for a, ha in zip(self.pieces[moving], self.hulls[moving]):
            if start is not None:
                a = a @ start[0].T + np.asarray(start[1], dtype=float) * self.unit
                ha = None if ha is None else coal_hull(a)
            swept = np.vstack([a, a + d])
            lo, hi = swept.min(0), swept.max(0)
            sweep_hull = None
            near = ~(np.any(self.lo[staying] > hi, axis=1) | np.any(self.hi[staying] < lo, axis=1))
            for k in np.flatnonzero(near):
                b, hb = self.pieces[staying][k], self.hulls[staying][k]
                if ha is None or hb is None:
                    worst = max(worst, sat_depth(a, b, d, thickness))
                    continue
                if sweep_hull is None:
                    sweep_hull = coal_hull(swept)
                res = coal.DistanceResult()
                dist = coal.distance(sweep_hull, self.identity, hb, self.identity, self.request, res)
                depth = -dist
                if depth > self.size * self.unit or not math.isfinite(depth):
                    depth = sat_depth(a, b, d, thickness)  # a solver failure: decide exactly
                worst = max(worst, depth)
        return worst / self.unit

    def turn_depth(self, moving, staying, point, axis, angle, pitch):
        """Deepest penetration of part `moving` turning by `angle` about the line
        through `point` along `axis` (advancing along it by `pitch` a revolution, for
        a screw) into part `staying`, replayed in spans of at most 3 degrees: a span's
        sweep lies within the hull of its two poses grown by its chord error s (each
        point moves on an arc, or a helix, whose advance is linear as the chord's),
        so its depth is at most that hull's plus s. Where that bound is deeper than
        the tolerance, the span is halved, down to spans whose s is half the
        tolerance."""
        point = np.asarray(point, dtype=float) * self.unit
        lead = pitch * self.unit / (2 * math.pi)
        tol = self.tol * self.unit
        thickness = tol

        rotations = {}

        def posed(a, t):
            if t not in rotations:
                rotations[t] = turning(axis, t)
            return (a - point) @ rotations[t].T + point + lead * t * axis

        u = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        w = np.cross(axis, u)

        def cylinder(q):
            """The radii and heights along the axis the hull of a point set spans: the
            least radius is the distance from the axis to the hull's shadow across it
            (a chord comes nearer than its ends), 0 where that covers the axis."""
            rel = q - point
            h = rel @ axis
            flat = np.stack([rel @ u, rel @ w], axis=1)
            try:
                ring = flat[ConvexHull(flat).vertices]
            except QhullError:
                return 0.0, np.linalg.norm(flat, axis=1).max(), h.min(), h.max()
            ends = np.roll(ring, -1, axis=0) - ring
            inside = np.all(ring[:, 0] * ends[:, 1] - ring[:, 1] * ends[:, 0] >= 0)
            t = np.clip(-(ring * ends).sum(1) / np.maximum((ends * ends).sum(1), 1e-300), 0, 1)
            nearest = 0.0 if inside else np.linalg.norm(ring + t[:, None] * ends, axis=1).min()
            return nearest, np.linalg.norm(flat, axis=1).max(), h.min(), h.max()

        def bound(a, b, hb, t0, t1, radius):
            two = np.vstack([posed(a, t0), posed(a, t1)])
            sagitta = radius * (1.0 - math.cos(abs(t1 - t0) / 2.0))
            lo, hi = two.min(0) - sagitta, two.max(0) + sagitta
            if np.any(b.min(0) > hi) or np.any(b.max(0) < lo):
                return -math.inf, sagitta
            if hb is None or flat_normal(two, thickness) is not None:
                depth = sat_depth(two, b, thickness=thickness)
            else:
                res = coal.DistanceResult()
                depth = -coal.distance(coal_hull(two), self.identity, hb, self.identity, self.request, res)
                if depth > self.size * self.unit or not math.isfinite(depth):
                    depth = sat_depth(two, b, thickness=thickness)
            return depth + sagitta, sagitta

        def deepest(a, b, hb, t0, t1, radius):
            depth, sagitta = bound(a, b, hb, t0, t1, radius)
            if depth <= tol or sagitta <= tol / 2:
                return depth
            # The pose at the span's end is swept through: deeper than the tolerance
            # there, the motion collides at least that deep.
            end = posed(a, t1)
            at_end = sat_depth(end, b, thickness=thickness)
            if at_end > tol:
                return at_end
            mid = (t0 + t1) / 2
            return max(deepest(a, b, hb, t0, mid, radius), deepest(a, b, hb, mid, t1, radius))

        spans = max(1, math.ceil(abs(angle) / math.radians(3)))
        advance = lead * angle
        worst = 0.0
        others = [(b, hb, cylinder(b)) for b, hb in zip(self.pieces[staying], self.hulls[staying])]
        for a in self.pieces[moving]:
            r0, radius, h0, h1 = cylinder(a)
            h0, h1 = h0 + min(0.0, advance), h1 + max(0.0, advance)
            for b, hb, (s0, s1, g0, g1) in others:
                # Turning keeps each point's radius; a screw moves its height by the
                # advance at most: pieces whose radii or heights never meet stay apart.
                if s0 > radius + tol or s1 < r0 - tol or g0 > h1 + tol or g1 < h0 - tol:
                    continue
                for k in range(spans):
                    t0, t1 = angle * k / spans, angle * (k + 1) / spans
                    worst = max(worst, deepest(a, b, hb, t0, t1, radius))
        return worst / self.unit


def turning(axis, angle):
    """The rotation matrix of `angle` radians about the unit `axis` (Rodrigues)."""
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def legs(step, reach):
    """The legs of a step's motion: ("slide", start, translation), the start a rigid
    motion (rotation, translation) or none, or ("turn", point, axis, angle); a
    two-step motion goes its first leg, then from there to infinity, and a turning
    one turns (or screws), then goes from there to infinity."""
    d = np.asarray(step["direction"], dtype=float)
    last = d / np.linalg.norm(d) * reach
    motion = step.get("motion", "translate")
    if motion == "translate":
        return [("slide", None, last)]
    if motion in ("rotate-translate", "screw-translate"):
        r = step["rotation"]
        point, axis = np.asarray(r["point"], dtype=float), np.asarray(r["axis"], dtype=float)
        axis = axis / np.linalg.norm(axis)
        pitch = r.get("pitch", 0.0)
        turn = turning(axis, r["angle"])
        advance = axis * pitch * r["angle"] / (2 * math.pi)
        return [("turn", point, axis, r["angle"], pitch),
                ("slide", (turn, point - turn @ point + advance), last)]
    first = step["first"]
    f = np.asarray(first["direction"], dtype=float)
    shift = f / np.linalg.norm(f) * first["distance"]
    return [("slide", None, shift), ("slide", (np.eye(3), shift), last)]


def replay(model, plan):
    """Every step of the plan swept against what stays: the failures."""
    index = {n: i for i, n in enumerate(model.names)}
    reach = 3.0 * model.size
    failures = []
    for s, step in enumerate(plan["steps"]):
        moving = [index[n] for n in step["moving"]]
        staying = [index[n] for n in step["from"] if n not in step["moving"]]
        for leg in legs(step, reach):
            for m in moving:
                for st in staying:
                    if leg[0] == "turn":
                        depth = model.turn_depth(m, st, *leg[1:])
                    else:
                        depth = model.depth(m, leg[2], st, leg[1])
                    if depth > model.tol:
                        failures.append(f"step {s + 1}: {model.names[m]} penetrates {model.names[st]} by {depth:.3e}")
    return failures


def fibonacci(k):
    i = np.arange(k) + 0.5
    phi = np.arccos(1 - 2 * i / k)
    theta = math.pi * (1 + 5**0.5) * i
    dirs = np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], axis=1)
    axes = np.vstack([np.eye(3), -np.eye(3)])
    return np.vstack([dirs, axes])


def check(binary, path, rotate, k, options, plan_options, original, given):
    extra = (["--rotate", ",".join(map(str, rotate))] if rotate else []) + options
    model = Model(ndbg(binary, ["pieces", path, *extra]))
    plan = given if given is not None else ndbg(binary, ["plan", path, "--json", *extra, *plan_options])
    failures = []
    if original:
        # The same plan against the files' own triangles (as given: no welding or
        # repair), at the tolerance and accepted interference ndbg reports.
        raw = Model(ndbg(binary, ["pieces", path, *extra]), original_parts(path))
        failures += [f"original meshes: {f}" for f in replay(raw, plan)]
    failures += replay(model, plan)
    if k == 0:
        return plan, 0, 0, failures
    index = {n: i for i, n in enumerate(model.names)}
    reach = 3.0 * model.size
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(fibonacci(k).tolist(), f)
    try:
        blocking = ndbg(binary, ["blocking", path, f.name, *extra])
    finally:
        os.unlink(f.name)
    compared = agreed = 0
    n = len(model.names)
    for entry in blocking:
        if entry["boundary_distance"] < 1e-3:
            continue
        arcs = {(index[a], index[b]) for a, b in entry["blocked_by"]}
        d = np.asarray(entry["direction"]) * reach
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                coal_blocked = model.depth(i, d, j) > 2 * model.tol
                compared += 1
                if coal_blocked == ((i, j) in arcs):
                    agreed += 1
                elif len(failures) < 20:
                    failures.append(f"direction {entry['direction']}: {model.names[i]} by {model.names[j]}: "
                                    f"ndbg {'blocked' if (i, j) in arcs else 'free'}, coal {'blocked' if coal_blocked else 'free'}")
    return plan, compared, agreed, failures


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("inputs", nargs="+")
    ap.add_argument("--rotations", type=int, default=2, help="random rotations per input besides the original")
    ap.add_argument("--directions", type=int, default=48, help="sampled directions for the agreement check; 0: replay only")
    ap.add_argument("--ndbg-option", action="append", default=[], help="passed to every ndbg command, e.g. --ndbg-option=--tolerance=3e-6")
    ap.add_argument("--plan-option", action="append", default=[], help="passed to ndbg plan only, e.g. --plan-option=--two-step")
    ap.add_argument("--original", action="store_true", help="folder inputs: also replay against the mesh files' own triangles, read by trimesh")
    ap.add_argument("--plan", help="replay this plan (JSON from ndbg plan) on every input instead of planning each")
    args = ap.parse_args()
    given = None
    if args.plan:
        if args.rotations:
            ap.error("--plan replays one plan as it is: give --rotations 0")
        with open(args.plan) as f:
            given = json.load(f)
    rng = np.random.default_rng(7)
    passed = failed = 0
    for path in args.inputs:
        orientations = [None] + [tuple(np.round(rng.uniform(-180, 180, 3), 3)) for _ in range(args.rotations)]
        for rot in orientations:
            label = f"{path}" + (f" rotated {rot}" if rot else "")
            try:
                original = args.original and rot is None and os.path.isdir(path)
                plan, compared, agreed, failures = check(args.binary, path, rot, args.directions, args.ndbg_option, args.plan_option, original, given)
            except Exception as e:  # a crash of ndbg or coal is a failure of this model
                plan, compared, agreed, failures = None, 0, 0, [f"error: {e}"]
            if failures:
                failed += 1
                print(f"FAIL {label}")
                for f in failures:
                    print(f"     {f}")
            else:
                passed += 1
                steps = len(plan["steps"])
                print(f"ok   {label}: {steps} steps replay clean, {'feasible' if plan['feasible'] else 'stuck ' + str(plan['stuck'])}; "
                      f"blocking agrees on {agreed}/{compared} pairs")
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

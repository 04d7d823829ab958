#!/usr/bin/env python3
"""Checks the summary of `ndbg bench --json` against what CI asks of a dataset.

Usage: bench_check.py BENCH_JSON [--min-intake F] [--max-median S] [--planned-list FILE]
Fails (exit 1) unless at least F of the assemblies got through intake, every plan
replayed clean (ndbg's own replay) and the median run took at most S seconds. With
--planned-list, writes the inputs that planned (one per line) for an independent
replay (tools/coal_check.py).
"""

import argparse
import json
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench")
    ap.add_argument("--min-intake", type=float, default=0.95)
    ap.add_argument("--max-median", type=float, default=2.0)
    ap.add_argument("--planned-list")
    args = ap.parse_args()
    with open(args.bench) as f:
        report = json.load(f)
    s = report["summary"]
    runs = report["assemblies"]
    with_plan = [r for r in runs if r["outcome"] in ("planned", "stuck")]
    problems = []
    share = s["intake_passed"] / s["assemblies"]
    if share < args.min_intake:
        problems.append(f"{share:.0%} through intake, fewer than {args.min_intake:.0%}")
    for r in with_plan:
        if not r["info"]["replayed"]:
            problems.append(f"{r['name']}: its plan does not replay")
    if s["median_seconds"] > args.max_median:
        problems.append(f"median {s['median_seconds']:.2f} s, more than {args.max_median} s")
    print(f"{s['assemblies']} assemblies, {s['intake_passed']} through intake ({share:.0%}), "
          f"outcomes {s['outcomes']}, {s['replayed']}/{len(with_plan)} plans replay, "
          f"median {s['median_seconds']:.2f} s")
    if args.planned_list:
        with open(args.planned_list, "w") as f:
            f.writelines(r["input"] + "\n" for r in with_plan)
    for p in problems:
        print(f"FAIL {p}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()

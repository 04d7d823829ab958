"""Batch runs of ndbg over benchmark suites, on Ray.

    python -m ndbg.batch INPUT... --out FILE [--ray [ADDRESS]] [--time-limit S]
                         [--ndbg BINARY] [--json] [--quiet] [-- OPTIONS]

INPUT and OPTIONS are those of `ndbg batch`: a folder holding no mesh file stands for
the assemblies in it (each sub-folder, .urdf and .json file). Each assembly is one Ray
task (one CPU) running `ndbg batch` on it alone, in a process of its own stopped by
its time limit, and returning its record. The driver alone writes FILE, one JSON line
per assembly as its task ends: the format `ndbg batch --out` writes and resumes, so

* assemblies already recorded in FILE are not run again (a stopped run resumes);
* a task whose worker dies is retried by Ray, and its record is written once, when a
  try of it ends; a task that fails every try is not recorded (run again to retry);
* at the end, `ndbg batch INPUT... --out FILE` prints the table and the summary over
  every assembly, running nothing.

Without --ray the runs stay on this machine, through `ndbg batch --jobs` (one per
core). --ray without an address starts a Ray instance here; with one (`auto`, or
`ray://HOST:PORT`) it joins that cluster, whose workers must have BINARY at the same
path.
"""

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile


def parse(argv):
    """The arguments, and the options after `--` (for every run of ndbg)."""
    if "--" in argv:
        k = argv.index("--")
        argv, options = argv[:k], argv[k + 1:]
    else:
        options = []
    p = argparse.ArgumentParser(prog="python -m ndbg.batch", description=__doc__.split("\n\n")[0])
    p.add_argument("inputs", nargs="+", help="assemblies, or folders of them")
    p.add_argument("--out", required=True, help="JSON lines, one record per assembly (resumed)")
    p.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                   help="run on Ray: a local instance, or the cluster at ADDRESS")
    p.add_argument("--time-limit", type=float, default=60.0, help="seconds per assembly (default 60)")
    p.add_argument("--ndbg", default=os.environ.get("NDBG_BINARY", "ndbg"), help="the ndbg binary")
    p.add_argument("--json", action="store_true", help="the final report as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = p.parse_args(argv)
    binary = shutil.which(args.ndbg)
    if binary is None:
        p.error(f"no ndbg binary at '{args.ndbg}' (build it with `cargo build --release`, then --ndbg PATH)")
    args.ndbg = os.path.abspath(binary)
    return args, options


def todo(args):
    """The assemblies the run would run: those of the inputs not yet in the file."""
    out = subprocess.run([args.ndbg, "batch", *args.inputs, "--out", args.out, "--list", "--json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stderr.strip() or f"ndbg batch --list: exit {out.returncode}")
    return [json.loads(line) for line in out.stdout.splitlines() if line.strip()]


def record(binary, path, time_limit, options):
    """One assembly's record, as `ndbg batch --out` writes it."""
    with tempfile.TemporaryDirectory() as d:
        lines = os.path.join(d, "record.jsonl")
        run = subprocess.run([binary, "batch", path, "--out", lines, "--time-limit", str(time_limit),
                              "--", *options], capture_output=True, text=True)
        if not os.path.exists(lines):
            raise RuntimeError(f"ndbg batch {path}: exit {run.returncode}: {run.stderr.strip()}")
        with open(lines) as f:
            return json.loads(f.readline())


def on_ray(args, options, items, write):
    """Every item as a Ray task; `write` each record as its task ends. Returns the
    items whose every try failed."""
    import ray

    if args.ray == "local":
        ray.init(include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    else:
        ray.init(address=args.ray, logging_level="ERROR", log_to_driver=False)
    task = ray.remote(num_cpus=1, max_retries=3)(record)
    # Workers need not share the driver's folder: they get absolute paths.
    pending = {task.remote(args.ndbg, os.path.abspath(i["input"]), args.time_limit, options): i for i in items}
    failed = []
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            item = pending.pop(ref)
            try:
                # Named as the dataset names it, its input as listed (for resuming).
                write({**ray.get(ref), "name": item["name"], "input": item["input"]})
            except ray.exceptions.RayError as e:
                failed.append((item, str(e).strip().splitlines()[-1]))
    ray.shutdown()
    return failed


def main(argv=None):
    args, options = parse(sys.argv[1:] if argv is None else argv)
    if args.ray is None:
        jobs = str(os.cpu_count() or 1)
        command = [args.ndbg, "batch", *args.inputs, "--out", args.out, "--jobs", jobs,
                   "--time-limit", str(args.time_limit), *(["--json"] if args.json else []), "--", *options]
        sys.exit(subprocess.run(command).returncode)
    items = todo(args)
    done = 0

    def write(r):
        nonlocal done
        with open(args.out, "a") as f:
            f.write(json.dumps(r) + "\n")
        done += 1
        if not args.quiet:
            print(f"{done}/{len(items)} {r['name']}: {r['outcome']} in {r['seconds']:.2f} s", file=sys.stderr)

    # What Ray prints (a worker's death, say) goes to stderr: stdout is the report's.
    with contextlib.redirect_stdout(sys.stderr):
        failed = on_ray(args, options, items, write) if items else []
    for item, why in failed:
        print(f"error: {item['name']} ({item['input']}): every try failed on Ray: {why}", file=sys.stderr)
    if failed:
        sys.exit(f"{len(failed)} of {len(items)} assemblies have no record; run again to retry them")
    report = [args.ndbg, "batch", *args.inputs, "--out", args.out, *(["--json"] if args.json else []),
              "--", *options]
    sys.exit(subprocess.run(report).returncode)


if __name__ == "__main__":
    main()

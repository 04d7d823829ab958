"""`python -m ndbg.batch --ray`: every assembly recorded once, the same records as
`ndbg batch`, a resumed run running nothing twice, and a worker killed mid-task
retried by Ray with nothing lost or duplicated."""

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BINARY = Path(os.environ.get("NDBG_BINARY", REPO / "target" / "release" / "ndbg"))
INPUTS = [str(REPO / f"urdf/{m}.urdf") for m in ["flashlight", "pen", "peg_in_hole", "t_peg", "stack"]]


def batch(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "ndbg.batch", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def records(out):
    return [json.loads(line) for line in Path(out).read_text().splitlines()]


@pytest.fixture
def binary():
    if not BINARY.exists():
        pytest.fail(f"{BINARY} is missing: run `cargo build --release` first")
    return str(BINARY)


def test_ray_batch_records_every_assembly_once_and_resumes(tmp_path, binary):
    out = tmp_path / "runs.jsonl"
    p = batch(*INPUTS[:3], "--out", str(out), "--ray", "--ndbg", binary, "--json", "--quiet")
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    assert sorted(r["input"] for r in records(out)) == sorted(INPUTS[:3])
    # Resumed over all five: two more records, and the report covers all five.
    p = batch(*INPUTS, "--out", str(out), "--ray", "--ndbg", binary, "--json")
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    assert stderr.count("planned in") == 2, stderr
    runs = records(out)
    assert sorted(r["input"] for r in runs) == sorted(INPUTS)
    report = json.loads(stdout)
    assert [r["input"] for r in report["assemblies"]] == INPUTS
    assert report["summary"]["outcomes"] == {"planned": 5}
    # The same records as `ndbg batch` gives, timings aside.
    local = tmp_path / "local.jsonl"
    subprocess.run([binary, "batch", *INPUTS, "--out", str(local), "--json"], check=True, capture_output=True)
    strip = lambda r: (r["input"], r["outcome"], r["intake_passed"], r["info"]["parts"], r["info"]["cells"])
    assert sorted(map(strip, runs)) == sorted(map(strip, records(local)))


def test_a_worker_killed_mid_task_is_retried_and_recorded_once(tmp_path, binary):
    # Each run waits a moment first (a wrapper of the binary), so that one can be
    # caught while it runs.
    slow = tmp_path / "ndbg-slow"
    slow.write_text(f'#!/bin/sh\nsleep 2\nexec "{binary}" "$@"\n')
    slow.chmod(slow.stat().st_mode | stat.S_IEXEC)
    out = tmp_path / "runs.jsonl"
    p = batch(*INPUTS, "--out", str(out), "--ray", "--ndbg", str(slow), "--json", "--quiet")
    killed = None
    deadline = time.time() + 300
    while killed is None and time.time() < deadline and p.poll() is None:
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
                parent = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1]
                worker = Path(f"/proc/{parent}/cmdline").read_bytes()
            except OSError:
                continue
            # A task's run (`ndbg-slow batch ... record.jsonl`), in a Ray worker.
            if any(c.endswith(b"ndbg-slow") for c in cmd) and b"record.jsonl" in b" ".join(cmd) and worker.startswith(b"ray::"):
                os.kill(int(parent), signal.SIGKILL)
                killed = int(parent)
                break
        time.sleep(0.05)
    stdout, stderr = p.communicate(timeout=600)
    assert killed is not None, "no task was caught running"
    assert p.returncode == 0, stderr
    runs = records(out)
    assert len(runs) == len(INPUTS), [r["input"] for r in runs]
    assert sorted(r["input"] for r in runs) == sorted(INPUTS)
    assert json.loads(stdout)["summary"]["outcomes"] == {"planned": 5}

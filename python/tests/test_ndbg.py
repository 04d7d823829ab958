"""The Python package against the command line, and on assemblies made with trimesh,
whose plans are replayed with coal (tools/coal_check.py) in the same test.

The command line is target/release/ndbg (or $NDBG_BINARY): build it first.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

import ndbg

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools"))
import coal_check  # noqa: E402

BINARY = Path(os.environ.get("NDBG_BINARY", REPO / "target" / "release" / "ndbg"))
BUNDLED = [
    "urdf/flashlight.urdf",
    "urdf/pen.urdf",
    "urdf/peg_in_hole.urdf",
    "urdf/t_peg.urdf",
    "urdf/stack.urdf",
    "meshes/gearbox/assembly.json",
    "meshes/rings",
    "meshes/puzzle2d.json",
]


def cli(*args):
    """The command line's JSON answer."""
    if not BINARY.exists():
        pytest.fail(f"{BINARY} is missing: run `cargo build --release` first")
    out = subprocess.run([str(BINARY), *args, "--quiet"], capture_output=True, text=True)
    assert out.returncode in (0, 2), out.stderr
    return json.loads(out.stdout)


def coal_failures(assembly, plan):
    """The plan replayed with coal against the assembly's pieces: the failures."""
    return coal_check.replay(coal_check.Model(assembly.pieces()), plan)


def directions(k=40, seed=7):
    d = np.random.default_rng(seed).normal(size=(k, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("model", BUNDLED)
def test_bundled_models_answer_as_the_command_line_does(model):
    path = str(REPO / model)
    a = ndbg.load(path)
    assert a.plan() == cli("plan", path, "--json")
    assert a.partitions() == cli("partitions", path, "--json")
    assert a.connections() == cli("connections", path, "--json")
    assert a.pieces() == cli("pieces", path)
    d = directions()
    if a.planar:
        d[:, 2] = 0.0
    dirs = REPO / "target" / f"pytest-directions-{Path(model).stem}.json"
    dirs.write_text(json.dumps(d.tolist()))
    assert a.blocking(d) == cli("blocking", path, str(dirs))


@pytest.mark.parametrize("model", ["urdf/flashlight.urdf", "urdf/pen.urdf", "urdf/stack.urdf"])
def test_and_or_graphs_and_local_partitions_match_the_command_line(model):
    path = str(REPO / model)
    a = ndbg.load(path)
    assert a.andor() == cli("andor", path, "--json")
    assert a.andor(weights=(0.0, 2.0)) == cli("andor", path, "--json", "--weights", "0,2")
    assert a.partitions(motion="local") == cli("partitions", path, "--json", "--motion", "local")
    assert a.andor(motion="local") == cli("andor", path, "--json", "--motion", "local")
    assert a.grasp() == cli("grasp", path, "--json")


def test_options_reach_the_loader_as_on_the_command_line():
    path = str(REPO / "urdf/pen.urdf")
    a = ndbg.load(path, scale=1e-3, rotate=(10, 20, 30), tolerance=1e-5)
    b = cli("plan", path, "--json", "--scale", "0.001", "--rotate", "10,20,30", "--tolerance", "1e-5")
    assert a.plan() == b
    assert a.validate(b) == {"steps": len(b["steps"]), "failures": []}


def test_two_step_plans_are_the_command_line_s_and_replay_clean():
    path = str(REPO / "urdf/drawer.urdf")
    a = ndbg.load(path)
    assert not a.plan()["feasible"]
    plan = a.plan(two_step=True)
    assert plan == cli("plan", path, "--json", "--two-step")
    assert plan["feasible"] and plan["steps"][0]["motion"] == "translate-translate"
    assert a.validate(plan) == {"steps": 1, "failures": []}


def test_turning_plans_are_the_command_line_s_and_replay_clean():
    path = str(REPO / "urdf/bayonet.urdf")
    a = ndbg.load(path)
    assert not a.plan(two_step=True)["feasible"]
    plan = a.plan(turn=True)
    assert plan == cli("plan", path, "--json", "--turn")
    step = plan["steps"][0]
    assert plan["feasible"] and step["motion"] == "rotate-translate"
    assert a.validate(plan) == {"steps": 1, "failures": []}
    # Half the turn leaves the lip under the lugs.
    step["rotation"]["angle"] /= 2
    assert a.validate(plan)["failures"]


def test_a_plan_that_moves_through_a_part_fails_validation():
    a = ndbg.load(str(REPO / "urdf/peg_in_hole.urdf"))
    plan = a.plan()
    assert plan["feasible"]
    bad = json.loads(json.dumps(plan))
    first = bad["steps"][0]
    first["direction"] = [-x for x in first["direction"]]
    # The same step backwards drives the moving part through what it rests on.
    report = a.validate(bad)
    assert report["failures"], report
    assert a.validate(json.dumps(plan))["failures"] == []


def peg_in_hole(clearance):
    """A cylinder peg in a ring (trimesh's annulus), the peg longer than the ring."""
    ring = trimesh.creation.annulus(r_min=1.0, r_max=2.0, height=1.0, sections=24)
    peg = trimesh.creation.cylinder(radius=1.0 - clearance, height=2.0, sections=24)
    peg.apply_translation((0, 0, 0.5))
    return {"ring": ring, "peg": peg}


def box_stack():
    """Three boxes on a base and a cylinder on top, touching face to face."""
    meshes = {"base": trimesh.creation.box((4, 4, 1))}
    for k in range(3):
        b = trimesh.creation.box((1, 1, 1))
        b.apply_translation((k - 1.0, 0, 1.0))
        meshes[f"box{k + 1}"] = b
    top = trimesh.creation.cylinder(radius=0.5, height=1.0, sections=16)
    top.apply_translation((0, 0, 2.0))
    meshes["top"] = top
    return meshes


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_trimesh_assemblies_plan_and_replay_clean_with_coal(scale):
    for meshes in [peg_in_hole(0.05), peg_in_hole(0.0), box_stack()]:
        for m in meshes.values():
            m.apply_scale(scale)
        a = ndbg.from_meshes(meshes)
        plan = a.plan()
        assert plan["feasible"], (a, plan)
        assert a.validate(plan)["failures"] == []
        assert coal_failures(a, plan) == [], (a, plan)
    # The peg leaves along the ring's axis: exactly so from the tight fit (a vertex
    # cell), within the gap's angle (0.05 over the ring's height 1) with clearance.
    for clearance, cell, spread in [(0.0, "vertex", 1e-12), (0.05, "face", 0.1)]:
        a = ndbg.Assembly.from_meshes(peg_in_hole(clearance))
        leaving = [p for p in a.partitions()["partitions"] if p["moving"] == ["peg"]]
        assert leaving, a.partitions()
        for p in leaving:
            assert p["cell"] == cell and np.arccos(abs(p["direction"][2])) < spread, p


def test_meshes_come_back_as_numpy_arrays_in_the_inputs_coordinates():
    meshes = box_stack()
    for m in meshes.values():
        m.apply_translation((1e3, -2e3, 5.0))
    a = ndbg.from_meshes(meshes)
    back = a.meshes()
    assert list(back) == list(meshes)
    for name, (v, f) in back.items():
        assert v.dtype == np.float64 and f.dtype == np.int64 and v.shape[1] == f.shape[1] == 3
        got = trimesh.Trimesh(v, f, process=False)
        assert np.isclose(got.volume, meshes[name].volume, rtol=1e-9)
        assert np.allclose(got.bounds, meshes[name].bounds, rtol=0, atol=1e-9)


def test_meshes_may_be_arrays_and_the_ring_blocks_sideways():
    meshes = {n: (m.vertices, m.faces.astype(np.int32)) for n, m in peg_in_hole(0.05).items()}
    a = ndbg.from_meshes(meshes, name="peg in ring")
    assert a.names == ["ring", "peg"]
    [up, side] = a.blocking(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]))
    assert up["blocked_by"] == []
    assert ["peg", "ring"] in side["blocked_by"]


def test_bad_input_raises_with_the_command_lines_message():
    with pytest.raises(ndbg.Error, match="no such file or folder") as e:
        ndbg.load(str(REPO / "no-such.urdf"))
    assert e.value.kind == "input"
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    with pytest.raises(ndbg.Error, match="part 'tri': face 2 names vertex 3") as e:
        ndbg.from_meshes({"tri": (v, np.array([[0, 1, 2], [0, 2, 3]]))})
    with pytest.raises(ndbg.Error, match=r"part 'flat': vertices must be an \(n, 3\) array"):
        ndbg.from_meshes({"flat": (v[:, :2], np.array([[0, 1, 2]]))})
    with pytest.raises(ndbg.Error, match=r"part 'nan': vertex 0 is not finite in meshes\['nan'\]"):
        ndbg.from_meshes({"nan": (np.array([[np.nan, 0, 0], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]])})
    with pytest.raises(ndbg.Error, match="expected a mesh with .vertices and .faces"):
        ndbg.from_meshes({"x": 3})
    with pytest.raises(ndbg.Error, match=r"tolerance must be in \(0, 1\)") as e:
        ndbg.load(str(REPO / "urdf/pen.urdf"), tolerance=2.0)
    assert e.value.kind == "usage"
    with pytest.raises(ndbg.Error, match="strategy must be"):
        ndbg.load(str(REPO / "urdf/pen.urdf")).plan(strategy="fastest")
    with pytest.raises(ndbg.Error, match="direction 2 .* is not a finite non-zero vector"):
        ndbg.load(str(REPO / "urdf/pen.urdf")).blocking(np.array([[0.0, 0, 1], [0, 0, 0]]))
    with pytest.raises(ndbg.Error, match="not a plan"):
        ndbg.load(str(REPO / "urdf/pen.urdf")).validate({"steps": 3})


def test_overlapping_meshes_raise_an_overlap_naming_both_parts():
    a = trimesh.creation.box((1, 1, 1))
    b = trimesh.creation.box((1, 1, 1))
    b.apply_translation((0.5, 0, 0))
    with pytest.raises(ndbg.Error) as e:
        ndbg.from_meshes({"a": a, "b": b}).plan()
    assert e.value.kind == "overlap"
    assert "'a'" in str(e.value) and "'b'" in str(e.value)
    # The assembly is kept: accepting the interference answers.
    assert ndbg.from_meshes({"a": a, "b": b}, interference=0.6).plan()["interference"]


def test_pictures_of_a_plan_are_written_and_read_back(tmp_path):
    a = ndbg.load(str(REPO / "urdf/flashlight.urdf"))
    plan = a.plan()
    assert a.view(tmp_path / "plan.html") == {"steps": 3, "failures": []}
    assert "three" in (tmp_path / "plan.html").read_text()
    assert a.export_gltf(tmp_path / "plan.glb", plan) == {"steps": 3, "failures": []}
    # trimesh reads the glTF independently: every part, with its mesh as ndbg has it.
    scene = trimesh.load(tmp_path / "plan.glb")
    assert sorted(scene.geometry) == sorted(a.names)
    for name, part in zip(a.names, a.pieces()["parts"]):
        lo = np.min([np.min(q, axis=0) for q in part["pieces"]], axis=0)
        hi = np.max([np.max(q, axis=0) for q in part["pieces"]], axis=0)
        assert np.allclose(np.ptp(scene.geometry[name].vertices, axis=0), hi - lo, atol=1e-5)
    # A plan through a part is drawn, and its replay says so.
    bad = json.loads(json.dumps(plan))
    bad["steps"][0]["direction"] = [-x for x in bad["steps"][0]["direction"]]
    assert a.view(tmp_path / "bad.html", bad)["failures"]


@pytest.mark.parametrize("model", ["meshes/slot2d.json", "meshes/slot2d_tight.json", "meshes/shut2d.json"])
def test_toleranced_products_answer_as_the_command_line_does(model):
    path = str(REPO / model)
    ours = ndbg.load(path).guarantee(samples=20, seed=4)
    theirs = cli("plan", path, "--json", "--samples", "20", "--seed", "4")
    assert ours == theirs
    assert ours["guarantee"] in ("guaranteed", "possible", "never")
    assert ours["sampled"]["instances"] == (0 if ours["guarantee"] == "never" else 20)


def test_a_product_without_tolerances_has_no_guarantee_to_give():
    with pytest.raises(ndbg.Error) as e:
        ndbg.load(str(REPO / "meshes/puzzle2d.json")).guarantee()
    assert e.value.kind == "usage"
    assert "no tolerances" in str(e.value)

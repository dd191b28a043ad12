"""Snapshots for viewers: the .vtu series (with its .pvd) read by VTK's own XML reader (the reader
ParaView uses), and extended XYZ read by ASE's extxyz reader and checked against OVITO's documented
header rules; both hold exactly the CSV snapshot's numbers, the wall disks, the box and the
contact counts of the simulation.  The new keys are range-checked like every count."""
import json
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import granshear
from conftest import run_cli

vtk = pytest.importorskip("vtkmodules.vtkIOXML")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

ase_io = pytest.importorskip("ase.io")

SETS = ["system.n_particles=600", "system.channel_width=60", "run.t_end=2", "run.threads=1",
        "output.snapshot_times=[0.25]", "output.snapshot_interval=0.5",
        'output.snapshot_format=["csv","vtu","xyz"]', "fields.enabled=false"]
TIMES = [0.0, 0.25, 0.5, 1.0, 1.5, 2.0]


def label(t):
    return f"{t:g}"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, paper_toml_path=None):
    from conftest import SOURCE
    d = tmp_path_factory.mktemp("snap") / "run"
    run_cli("dem", SOURCE / "configs" / "paper.toml", *[a for s in SETS for a in ("--set", s)],
            "--out", d, "-q")
    return d


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0
    return r.GetOutput()


def test_pvd_series_opens_with_vtk(run_dir):
    summary = json.loads((run_dir / "summary.json").read_text())
    nw = summary["wall_disks"]
    pvd = ET.parse(run_dir / "snapshots" / "snapshots.pvd").getroot()
    assert pvd.get("type") == "Collection"
    sets = pvd.find("Collection").findall("DataSet")
    assert [float(s.get("timestep")) for s in sets] == TIMES
    for s in sets:
        t = float(s.get("timestep"))
        g = read_vtu(run_dir / "snapshots" / s.get("file"))
        assert g.GetNumberOfPoints() == 600 + 2 * nw
        assert g.GetNumberOfCells() == 600 + 2 * nw
        pd = g.GetPointData()
        arrays = {pd.GetArrayName(k): pd.GetArray(k) for k in range(pd.GetNumberOfArrays())}
        assert {k: a.GetNumberOfComponents() for k, a in arrays.items()} == {
            "id": 1, "velocity": 3, "spin": 1, "radius": 1, "contacts": 1, "wall": 1}
        assert vtk_to_numpy(g.GetFieldData().GetArray("TimeValue"))[0] == t
        pts = vtk_to_numpy(g.GetPoints().GetData())
        vel = vtk_to_numpy(arrays["velocity"])
        wall = vtk_to_numpy(arrays["wall"])
        csv = np.loadtxt(run_dir / "snapshots" / f"t={label(t)}.csv", delimiter=",", skiprows=1)
        gas = wall == 0
        assert gas.sum() == 600 and (wall == 1).sum() == nw and (wall == 2).sum() == nw
        assert np.array_equal(vtk_to_numpy(arrays["id"])[gas], csv[:, 0].astype(np.int64))
        assert np.array_equal(pts[gas, 0], csv[:, 1]) and np.array_equal(pts[gas, 1], csv[:, 2])
        assert np.array_equal(vel[gas, 0], csv[:, 3]) and np.array_equal(vel[gas, 1], csv[:, 4])
        assert np.array_equal(vtk_to_numpy(arrays["spin"])[gas], csv[:, 5])
        assert np.allclose(pts[wall == 1, 1], -30.0) and np.allclose(pts[wall == 2, 1], 30.0)
        assert (np.abs(vel[wall == 2, 0] - 1.0) < 0.01).all()  # the top wall moves at +U/2
        assert (vtk_to_numpy(arrays["radius"]) == 0.5).all()
        assert vtk_to_numpy(arrays["contacts"]).sum() % 2 == 0  # each contact counted twice


XYZ_TYPES = {"S": str, "R": float, "I": int, "L": str}


def check_ovito_header(path):
    """OVITO's extended XYZ rules: line 1 the particle count, line 2 key=value pairs with
    Lattice (nine numbers: the three cell vectors) and Properties (name:type:columns triples,
    types S, R, I, L) whose columns add up to the columns of every particle line."""
    lines = path.read_text().splitlines()
    n = int(lines[0])
    assert len(lines) == n + 2
    pairs = dict(re.findall(r'(\w+)=("[^"]*"|\S+)', lines[1]))
    lattice = [float(v) for v in pairs["Lattice"].strip('"').split()]
    assert len(lattice) == 9
    props = pairs["Properties"].split(":")
    assert len(props) % 3 == 0
    spec = [(props[k], props[k + 1], int(props[k + 2])) for k in range(0, len(props), 3)]
    assert all(t in XYZ_TYPES for _, t, _ in spec)
    columns = sum(c for _, _, c in spec)
    for line in lines[2:]:
        tok = line.split()
        assert len(tok) == columns
        k = 0
        for _, t, c in spec:
            for v in tok[k:k + c]:
                XYZ_TYPES[t](v)
            k += c
    return n, pairs, lattice, [s[0] for s in spec]


def test_extended_xyz_reads_with_ase_and_follows_ovito_rules(run_dir):
    nw = json.loads((run_dir / "summary.json").read_text())["wall_disks"]
    for t in TIMES:
        path = run_dir / "snapshots" / f"t={label(t)}.xyz"
        n, pairs, lattice, names = check_ovito_header(path)
        assert n == 600 + 2 * nw
        assert names == ["id", "pos", "velo", "spin", "radius", "contacts", "wall"]
        assert pairs["pbc"] == '"T F F"' and float(pairs["Time"]) == t
        atoms = ase_io.read(path, format="extxyz")
        assert len(atoms) == n
        assert list(atoms.pbc) == [True, False, False]
        lx = atoms.cell[0][0]
        assert atoms.cell[1][1] == 60.0 and lattice[0] == lx
        csv = np.loadtxt(run_dir / "snapshots" / f"t={label(t)}.csv", delimiter=",", skiprows=1)
        gas = atoms.arrays["wall"] == 0
        assert np.array_equal(atoms.positions[gas, 0], csv[:, 1])
        assert np.array_equal(atoms.positions[gas, 1], csv[:, 2])
        assert np.array_equal(atoms.arrays["velo"][gas, 0], csv[:, 3])
        assert np.array_equal(atoms.arrays["spin"][gas], csv[:, 5])
        assert np.array_equal(atoms.arrays["id"][gas], csv[:, 0].astype(int))


def test_contact_counts_are_the_simulations(paper_toml, tmp_path):
    sets = ["system.n_particles=1500", "system.channel_width=40", "run.t_end=1", "run.threads=1",
            "output.snapshot_times=[1]", 'output.snapshot_format="vtu"', "fields.enabled=false"]
    run = granshear.Run(granshear.Config.load(str(paper_toml), sets=sets), str(tmp_path))
    run.run()
    sim = run.simulation
    c = sim.contacts()
    counts = np.bincount(np.concatenate([c["i"], c["j"][c["j"] >= 0]]), minlength=1500)
    assert counts.sum() > 0  # a dense enough gas to have contacts
    g = read_vtu(tmp_path / "snapshots" / "t=1.vtu")
    pd = g.GetPointData()
    got = vtk_to_numpy(pd.GetArray("contacts"))
    wall = vtk_to_numpy(pd.GetArray("wall"))
    assert np.array_equal(got[wall == 0], counts)
    assert got[wall > 0].sum() == (c["j"] < 0).sum()
    assert not (tmp_path / "snapshots" / "t=1.csv").exists()  # only the format asked for


def test_lees_edwards_box_has_the_sheared_cell(tmp_path):
    cfg = {"system": {"boundary": "lees_edwards", "n_particles": 500, "area_fraction": 0.2,
                      "shear_rate": 0.1},
           "run": {"t_end": 3.0, "threads": 1},
           "output": {"snapshot_times": [3.0], "snapshot_format": "xyz"},
           "fields": {"enabled": False}}
    run = granshear.Run(cfg, str(tmp_path))
    run.run()
    n, pairs, lattice, _ = check_ovito_header(tmp_path / "snapshots" / "t=3.xyz")
    assert n == 500 and pairs["pbc"] == '"T T F"'
    lx, ly = run.simulation.box
    offset = run.summary()["image_offset"]
    assert lattice[:5] == [lx, 0.0, 0.0, offset, ly] and offset > 0
    atoms = ase_io.read(tmp_path / "snapshots" / "t=3.xyz", format="extxyz")
    box = run.simulation.state_in_box()
    assert np.array_equal(atoms.positions[:, 0], box["x"])
    assert np.array_equal(atoms.arrays["velo"][:, 0], box["vx"])


@pytest.mark.parametrize("key,value,needle", [
    ("output.snapshot_interval", "-1", "output.snapshot_interval"),
    ("output.snapshot_interval", "1e-3", "snapshots to run.t_end"),  # 1e6 snapshots
    ("output.snapshot_format", '"png"', "is not one of"),
    ("output.snapshot_format", "[]", "at least one"),
    ("output.snapshot_format", "[1]", "expected a string"),
])
def test_bad_snapshot_keys_exit_2_and_write_nothing(paper_toml, tmp_path, key, value, needle):
    out = tmp_path / "out"
    r = run_cli("dem", paper_toml, "--set", "run.t_end=1000", "--set", f"{key}={value}",
                "--out", out, check=False)
    assert r.returncode == 2, r.stderr
    assert key in r.stderr and needle in r.stderr
    assert not out.exists()

"""The paper's 5000-disk run to t = 20 from Python gives the same bits as `granshear dem` (same
configuration, seed and thread count): Simulation.run's state equals the CLI's snapshot, and
granshear.Run writes the CLI's files byte for byte (summary.json up to its timings)."""
import hashlib
import json

import numpy as np

import granshear
from conftest import run_cli

SETS = ["run.t_end=20", "run.threads=1", "run.checkpoint_interval=0",
        "output.snapshot_times=[0,20]"]
TIMINGS = {"wall_seconds", "advance_seconds", "ns_per_particle_step"}


def state_hash(cols):
    h = hashlib.sha256()
    for c in cols:
        h.update(np.ascontiguousarray(c, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def test_simulation_and_run_match_granshear_dem(paper_toml, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    args = [a for s in SETS for a in ("--set", s)]
    run_cli("dem", paper_toml, *args, "--out", cli_dir, "-q")
    snap = np.loadtxt(cli_dir / "snapshots" / "t=20.csv", delimiter=",", skiprows=1)

    cfg = granshear.Config.load(str(paper_toml), sets=SETS)
    sim = granshear.Simulation(cfg)
    assert sim.n_particles == 5000
    sim.run(until=20.0)
    lx = sim.box[0]
    x = np.fmod(sim.x, lx)
    x[x < 0] += lx
    ours = [sim.ids.astype(np.float64), x, sim.y, sim.vx, sim.vy, sim.omega]
    theirs = [snap[:, k] for k in range(6)]
    for k, (a, b) in enumerate(zip(ours, theirs)):
        assert np.array_equal(a, b), f"column {k} differs"
    print(f"state hash at t = 20 (id, x, y, vx, vy, omega): python {state_hash(ours)} "
          f"cli {state_hash(theirs)}")

    run = granshear.Run(cfg, str(py_dir))
    assert run.run() == "finished" and run.finished
    cli_files = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file())
    py_files = sorted(p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file())
    assert cli_files == py_files
    for rel in cli_files:
        a, b = (cli_dir / rel).read_bytes(), (py_dir / rel).read_bytes()
        if rel.name == "summary.json":
            ja, jb = json.loads(a), json.loads(b)
            for k in TIMINGS:
                ja.pop(k), jb.pop(k)
            assert ja == jb
        else:
            assert a == b, f"{rel} differs"
    digest = hashlib.sha256((py_dir / "snapshots" / "t=20.csv").read_bytes()).hexdigest()[:16]
    print(f"{len(cli_files)} files identical; sha256 of snapshots/t=20.csv: {digest}")


def test_run_refuses_a_directory_of_another_configuration(paper_toml, tmp_path):
    small = ["system.n_particles=300", "system.channel_width=40", "run.t_end=0.2",
             "run.threads=1", "fields.enabled=false"]
    granshear.Run(granshear.Config.load(str(paper_toml), sets=small), str(tmp_path)).run()
    other = granshear.Config.load(str(paper_toml), sets=small + ["run.seed=7"])
    try:
        granshear.Run(other, str(tmp_path))
    except granshear.ConfigError as e:
        assert "another run" in str(e)
    else:
        raise AssertionError("a directory of another configuration was overwritten")
    r = granshear.Run(other, str(tmp_path), force=True)
    assert r.run(until=0.1) == "paused" and not r.finished
    assert r.run() == "finished"
    assert (tmp_path / "summary.json").exists()

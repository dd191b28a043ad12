"""granshear.steady and granshear.hydro: the solvers of the library, returning numpy arrays; the
same numbers as `granshear steady` and `granshear hydro` write; the hydro callback is called at
each output time with the profile as it exists."""
import numpy as np
import pytest

import granshear
from granshear import fields, hydro, kinetic, steady
from conftest import run_cli


def test_steady_solve_is_the_cli_profile(tmp_path):
    r = steady.solve(grid_points=181)
    for k in ("y", "nu", "theta", "u_x"):
        assert r[k].shape == (181,)
    s = r["summary"]
    assert s["nu_center"] > s["nu_wall"]  # the dense centre of the paper
    assert s["p"] == 0.1 and s["tau"] == -0.0017
    # configs/paper.toml (the CLI's default) has the p fitted with tangential forces
    run_cli("steady", "--out", tmp_path, "--points", "181", "-q")
    t = fields.read_csv(str(tmp_path / "steady.csv"))
    r = steady.solve(p=0.06, grid_points=181)
    for k, col in (("y", "y"), ("nu", "nu"), ("theta", "theta"), ("u_x", "u_x"), ("q_y", "q_y")):
        assert np.array_equal(r[k], t[col]), k
    printed = steady.solve(grid_points=181, closures=kinetic.Closures(dissipation="printed"))
    assert printed["summary"]["closures"].dissipation == "printed"
    assert not np.array_equal(printed["nu"], r["nu"])
    with pytest.raises(granshear.ConfigError):
        steady.solve(p=-1.0)
    with pytest.raises(granshear.ConfigError, match="method"):
        steady.solve(method="guess")


def test_steady_fit_recovers_the_stresses_of_a_model_profile():
    model = steady.solve(p=0.12, tau=-0.002, grid_points=361)
    y = model["y"][::6]
    f = steady.fit(y, model["nu"][::6], model["theta"][::6], model["u_x"][::6], p=0.1,
                   tau=-0.0017)
    assert f["converged"]
    assert f["p"] == pytest.approx(0.12, rel=1e-4)
    assert f["tau"] == pytest.approx(-0.002, rel=1e-4)


def test_hydro_runs_with_a_callback_per_output_time():
    init = hydro.analytic_initial_profile(channel_width=60.0, intervals=30, nu_bar=0.121)
    seen = []
    r = hydro.run(init, channel_width=60.0, intervals=30, start_time=0.0,
                  output_times=[0.0, 0.5, 1.0], callback=lambda t, p: seen.append((t, p)))
    assert [t for t, _ in seen] == [0.0, 0.5, 1.0]
    assert [t for t, _ in r["profiles"]] == [0.0, 0.5, 1.0]
    for (t1, p1), (t2, p2) in zip(seen, r["profiles"]):
        assert np.array_equal(p1["nu"], p2["nu"]) and p1["nu"].shape == (31,)
    s = r["summary"]
    assert s["status"] == "completed" and abs(s["mass_drift"]) < 1e-12
    np.testing.assert_array_equal(seen[0][1]["nu"], init["nu"])
    with pytest.raises(granshear.ConfigError, match="model"):
        hydro.run(init, model="exact", channel_width=60.0, intervals=30)
    with pytest.raises(granshear.ConfigError, match="integrator: 'euler'"):
        hydro.run(init, integrator="euler", channel_width=60.0, intervals=30)
    with pytest.raises(RuntimeError, match="stop here"):
        def boom(t, p):
            raise RuntimeError("stop here")
        hydro.run(init, channel_width=60.0, intervals=30, start_time=0.0, output_times=[0.0, 1.0],
                  callback=boom)

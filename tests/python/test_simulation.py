"""granshear.Simulation: the state as read-only numpy views of the C++ arrays (no copy), energies,
stresses, contacts, checkpoints that continue bit for bit."""
import numpy as np
import pytest

import granshear

SMALL = {"system": {"n_particles": 400, "channel_width": 50.0}, "run": {"threads": 1}}
BOX = {"system": {"boundary": "lees_edwards", "n_particles": 400, "area_fraction": 0.3,
                  "shear_rate": 0.05}, "run": {"threads": 1}}


def test_state_views_do_not_copy():
    sim = granshear.Simulation(SMALL)
    for name in ("x", "y", "vx", "vy", "omega"):
        v = getattr(sim, name)
        assert v.dtype == np.float64 and v.shape == (400,)
        # the view's memory is the C++ vector's, and the view keeps the simulation alive
        assert v.__array_interface__["data"][0] == sim.data_address(name)
        assert v.base is sim
        assert not v.flags.writeable and not v.flags.owndata
        with pytest.raises(ValueError):
            v[0] = 1.0
    assert np.shares_memory(sim.x, sim.x)
    assert sim.ids.dtype == np.int64 and np.array_equal(sim.ids, np.arange(400))


def test_views_follow_the_state_and_outlive_their_name():
    sim = granshear.Simulation(SMALL)
    v0 = np.array(sim.vx)  # a copy, for comparison
    sim.run(until=0.5)
    assert sim.step_count == round(0.5 / sim.dt) and abs(sim.time - 0.5) < 1e-12
    vx = sim.vx
    assert vx.__array_interface__["data"][0] == sim.data_address("vx")
    assert not np.array_equal(vx, v0)  # the gas moved
    del sim  # the view keeps the simulation (and so its memory) alive
    assert np.isfinite(vx).all()


def test_energies_and_wall_stress():
    sim = granshear.Simulation(SMALL)
    k0 = sim.kinetic_energy()
    assert k0["total"] == pytest.approx(k0["translational"] + k0["rotational"])
    assert k0["translational"] == pytest.approx(400 * 2.0 / 2, rel=1e-12)  # theta = 2 per disk
    sim.run(until=2.0)
    e = sim.energetics()
    assert e["dissipated_normal"] > 0
    w = sim.wall_stress()
    assert set(w) >= {"tau_bottom", "tau_top", "p_bottom", "p_top"}
    assert w["wall_velocity_top"] > 0 > w["wall_velocity_bottom"]
    c = sim.contacts()
    assert len(c["i"]) == len(c["fn"]) and (c["fn"] >= 0).all()
    with pytest.raises(granshear.ConfigError):
        granshear.Simulation(BOX).wall_stress()


def test_box_stress_is_the_box_csv_tensor():
    sim = granshear.Simulation(BOX)
    sim.run(until=1.0)
    b = sim.box_stress()
    P, K, C = b["P"], b["kinetic"], b["contact"]
    for k in ("xx", "xy", "yy"):
        assert P[k] == pytest.approx(K[k] + C[k], rel=1e-12, abs=1e-15)
    assert P["xx"] > 0 and P["yy"] > 0
    s = sim.state_in_box()
    lx, ly = sim.box
    assert (s["x"] >= 0).all() and (s["x"] < lx).all()
    assert (np.abs(s["y"]) <= ly / 2).all()


def test_checkpoint_restores_bit_for_bit():
    a = granshear.Simulation(SMALL)
    a.run(until=0.7)
    blob = a.checkpoint()
    assert isinstance(blob, bytes) and len(blob) > 1000
    b = granshear.Simulation.restore(SMALL, blob)
    a.run(until=1.5)
    b.run(until=1.5)
    for name in ("x", "y", "vx", "vy", "omega"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    with pytest.raises(granshear.ConfigError, match="checkpoint"):
        granshear.Simulation.restore(SMALL, blob[:100])
    with pytest.raises(granshear.ConfigError):
        granshear.Simulation.restore({"system": {"n_particles": 300, "channel_width": 50.0}}, blob)


def test_until_in_the_past_is_refused():
    sim = granshear.Simulation(SMALL)
    sim.step(10)
    with pytest.raises(granshear.ConfigError, match="until"):
        sim.run(until=0.0)

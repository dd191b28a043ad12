"""granshear.Config: configurations from a dict or a TOML file, checked by the CLI's own code:
the same exceptions (granshear.ConfigError, a ValueError) with the same messages naming the key
as `granshear dem` prints with exit code 2."""
import pytest

import granshear
from conftest import run_cli

BAD = [
    ("system.n_particle", "500", "unknown key"),            # misspelled
    ("system.n_particles", '"many"', "expected an integer"),  # wrong type
    ("run.t_end", "-1", "run.t_end"),                        # impossible value
    ("output.snapshot_interval", "1e-9", "output.snapshot_interval"),  # less than one step
    ("output.snapshot_format", '"png"', "output.snapshot_format"),
    ("contact.e_bar", "1.5", "contact.e_bar"),
]


def test_the_readmes_import_line_works():
    """The one line the README documents (its "Python" section) imports the module built here."""
    import os
    import subprocess
    from conftest import BUILD, SOURCE
    readme = (SOURCE / "README.md").read_text()
    section = readme[readme.index("## Python"):]
    line = next(l for l in section.splitlines() if l.startswith("PYTHONPATH="))
    assert 'import granshear"' in line
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    cmd = line.replace("PYTHONPATH=build/release/python", f"PYTHONPATH={BUILD / 'python'}")
    r = subprocess.run(["bash", "-c", cmd + " && echo imported"], cwd=SOURCE, env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "imported", r.stderr


def test_import_and_version():
    assert granshear.__version__
    assert issubclass(granshear.ConfigError, ValueError)
    for sub in ("kinetic", "fields", "steady", "hydro"):
        assert hasattr(granshear, sub)


def test_dict_and_file_give_the_same_configuration(paper_toml):
    c = granshear.Config.load(str(paper_toml), sets=["run.t_end=3"])
    d = granshear.DemConfiguration(c)
    assert d.t_end == 3.0 and d.n_particles == 5000 and d.boundary == "walls"
    # the same keys as a dict: the same canonical text
    import tomllib
    as_dict = tomllib.loads(c.text)
    assert granshear.Config.from_dict(as_dict).text == c.text
    assert granshear.DemConfiguration(as_dict).text == d.text


@pytest.mark.parametrize("key,value,needle", BAD)
def test_bad_keys_raise_the_cli_message(paper_toml, tmp_path, key, value, needle):
    with pytest.raises(granshear.ConfigError) as e:
        granshear.DemConfiguration(granshear.Config.load(str(paper_toml), sets=[f"{key}={value}"]))
    msg = str(e.value)
    assert needle in msg and key.split(".")[0] in msg
    # the CLI: exit 2, the same message, nothing written
    out = tmp_path / "out"
    r = run_cli("dem", paper_toml, "--set", f"{key}={value}", "--out", out, check=False)
    assert r.returncode == 2
    assert msg in r.stderr
    assert not out.exists()


def test_bad_keys_in_a_dict_name_the_key():
    with pytest.raises(granshear.ConfigError, match="system.n_particle'.*unknown key"):
        granshear.Simulation({"system": {"n_particle": 10}})
    with pytest.raises(granshear.ConfigError, match="run.dt"):
        granshear.Simulation({"run": {"dt": -1.0}})
    with pytest.raises(granshear.ConfigError, match="cannot be a configuration value"):
        granshear.Config.from_dict({"run": {"t_end": object()}})


def test_missing_file_names_it(tmp_path):
    with pytest.raises(granshear.ConfigError, match="nothere.toml"):
        granshear.Config.load(str(tmp_path / "nothere.toml"))


def test_set_overrides_as_the_cli():
    c = granshear.Config.from_dict({"system": {"n_particles": 100, "channel_width": 20.0}})
    c.set("run.t_end", 5).set("output.snapshot_format", ["csv", "vtu"])
    d = granshear.DemConfiguration(c)
    assert d.t_end == 5.0 and d.snapshot_formats == ["csv", "vtu"]
    with pytest.raises(granshear.ConfigError):
        c.set_override("no equals sign")

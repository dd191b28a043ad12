"""Shared fixtures of the Python module's tests: where the module, the binary and the source tree
are (CTest sets GRANSHEAR_BINARY, GRANSHEAR_SOURCE_DIR and PYTHONPATH; tests/python/CMakeLists.txt),
and a helper that runs the granshear CLI."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("GRANSHEAR_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD = Path(os.environ.get("GRANSHEAR_BUILD_DIR", SOURCE / "build" / "release"))
BINARY = Path(os.environ.get("GRANSHEAR_BINARY", BUILD / "src" / "granshear"))
if str(BUILD / "python") not in sys.path:
    sys.path.insert(0, str(BUILD / "python"))


def run_cli(*args, check=True, env=None):
    """Runs `granshear ARGS...`; returns the CompletedProcess (stdout and stderr as text)."""
    r = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                       env={**os.environ, **(env or {})})
    if check and r.returncode != 0:
        raise AssertionError(f"granshear {' '.join(map(str, args))} exited {r.returncode}:\n"
                             f"{r.stdout}\n{r.stderr}")
    return r


@pytest.fixture
def cli():
    return run_cli


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def paper_toml():
    return SOURCE / "configs" / "paper.toml"


# A small channel run: 600 disks at the paper's area fraction in a narrower channel, dilute and
# fast (a fraction of a second to t = 2).
SMALL = {
    "system": {"n_particles": 600, "channel_width": 60.0},
    "run": {"t_end": 2.0, "threads": 1, "checkpoint_interval": 0},
    "output": {"energy_interval": 0.5, "snapshot_times": [0.0, 1.0, 2.0]},
    "fields": {"times": [1.0, 2.0], "window": 0.4},
}


def small_sets(extra=()):
    """SMALL as --set arguments of the CLI (on top of configs/paper.toml)."""
    out = []
    for section, keys in SMALL.items():
        for k, v in keys.items():
            val = str(v).replace(" ", "") if isinstance(v, list) else v
            out += ["--set", f"{section}.{k}={val}"]
    for e in extra:
        out += ["--set", e]
    return out

"""granshear.kinetic: each vectorised function equals the C++ library's value on an array of nu
(tests/python/kinetic_reference.cpp prints them with 17 digits, which round-trip exactly), for
every closure family and both forms of the dissipation."""
import json
import os
import subprocess

import numpy as np
import pytest

import granshear
from granshear import kinetic
from conftest import BUILD

REFERENCE = os.environ.get("GRANSHEAR_KINETIC_REFERENCE",
                           str(BUILD / "tests" / "python" / "kinetic_reference"))


@pytest.fixture(scope="module")
def ref():
    return json.loads(subprocess.run([REFERENCE], capture_output=True, text=True,
                                     check=True).stdout)


def python_values(name, nu, r, c):
    e = r["e"]
    if name == "dissipation":
        return kinetic.dissipation(nu, r["theta"], r["div_u"], e, c)
    if name == "uss_theta":
        return kinetic.uniform_shear_state(nu, e, c)["theta"]
    if name == "uss_p_xy":
        return kinetic.uniform_shear_state(nu, e, c)["p_xy"]
    if name == "haff_time":
        return kinetic.haff_time(nu, e, r["theta0"], c)
    return getattr(kinetic, name)(nu, e, c)


def test_every_function_equals_the_cpp_value(ref):
    nu = np.array(ref["nu"])
    checked = 0
    for entry in ref["closures"]:
        c = kinetic.Closures(entry["g_model"], entry["chi_model"])
        for name, expected in entry.items():
            if name in ("g_model", "chi_model"):
                continue
            got = python_values(name, nu, ref, c)
            assert isinstance(got, np.ndarray) and got.shape == nu.shape
            # to round-off: here exactly, since the module calls the same function
            np.testing.assert_array_max_ulp(got, np.array(expected), maxulp=0)
            checked += 1
    assert checked == 6 * 17
    for e_bar, mu, e in ref["yoon_jenkins"]:
        assert kinetic.yoon_jenkins(e_bar, mu) == e


def test_the_two_forms_of_the_dissipation_differ_by_two():
    nu = np.linspace(0.05, 0.7, 14)
    jr = kinetic.dissipation(nu, 1.0, 0.0, closures=kinetic.Closures("volfson", "jenkins_richman"))
    pr = kinetic.dissipation(nu, 1.0, 0.0, closures=kinetic.Closures("volfson", "printed"))
    np.testing.assert_allclose(jr, 2 * pr, rtol=1e-14)


def test_broadcasting_and_scalars():
    nu = np.linspace(0.1, 0.5, 5)
    e = np.array([[0.7], [0.9]])
    assert kinetic.g(nu, e).shape == (2, 5)
    assert isinstance(kinetic.p(0.2), float)
    assert kinetic.yoon_jenkins(0.85, 0.2) == pytest.approx(0.798, abs=1e-12)


def test_domain_errors_are_exceptions():
    with pytest.raises(ValueError):
        kinetic.g(np.array([0.1, 0.9]))  # beyond the Volfson g's nu_c = 0.82
    with pytest.raises(ValueError):
        kinetic.p(0.2, e=1.5)
    with pytest.raises(granshear.ConfigError, match="radial"):
        kinetic.Closures("carnahan")
    c = kinetic.Closures.from_config({"kinetic": {"radial_distribution": "henderson",
                                                  "dissipation": "printed"}})
    assert c.radial_distribution == "henderson" and c.dissipation == "printed"
    assert c.singular_fraction == 1.0
    with pytest.raises(granshear.ConfigError, match="kinetic.dissipation"):
        kinetic.Closures.from_config({"kinetic": {"dissipation": "half"}})

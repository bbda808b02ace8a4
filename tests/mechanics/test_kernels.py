"""The compiled kernels against their numpy references (jawopt.mechanics.kernels).

A kernel does the reference's arithmetic in the reference's order, so the answers must be
equal, not close: on random systems, on the degenerate ones the engine meets (repeated
columns, zero loads, loads on a column, rank-deficient rows, integer data with exact
ties), and on whole designs.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import jawopt
from jawopt.generate import random_instance
from jawopt.mechanics import cones, kernels

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("numba") is None or kernels.MODE == "numpy",
    reason="numba kernels are switched off (JAWOPT_KERNELS=numpy) or numba is missing",
)


@pytest.fixture(autouse=True)
def _kernels_on():
    # on here (elsewhere the suite runs as a process does: the references until the
    # process's second design)
    assert kernels.activate()


def _systems(rng: np.random.Generator, d: int, k: int, kind: int, rows: int):
    b = rng.standard_normal((rows, d))
    g = rng.standard_normal((rows, d, k))
    if kind == 1:  # a repeated column
        g[:, :, -1] = g[:, :, 0]
    elif kind == 2:  # zero loads
        b[::3] = 0.0
    elif kind == 3:  # rank-deficient: two proportional rows
        g[:, -1, :] = 2.0 * g[:, 0, :]
    elif kind == 4:  # the load on a column or a face
        b = 3.0 * g[:, :, 0] + (g[:, :, 1] if k > 1 else 0.0)
    elif kind == 5:  # small integers: exact ties and singular subsets
        g = rng.integers(-2, 3, size=g.shape).astype(float)
        b = rng.integers(-2, 3, size=b.shape).astype(float)
    elif kind == 6:  # columns scaled over many orders of magnitude
        g = g * np.exp(rng.uniform(-20, 20, size=(rows, 1, k)))
    return b, g


@pytest.mark.parametrize("d", [2, 3, 4])
@pytest.mark.parametrize("k", [1, 2, 3, 4, 6, 9])
def test_in_cone_kernel_equals_the_reference(d, k):
    rng = np.random.default_rng(100 * d + k)
    for kind in range(7):
        b, g = _systems(rng, d, k, kind, rows=120)
        got = cones.in_cone(b, g)
        want = cones.in_cone_reference(b, g)
        assert np.array_equal(got, want), (d, k, kind, np.flatnonzero(got != want))


@settings(max_examples=300, deadline=None)
@given(
    d=st.integers(2, 4),
    k=st.integers(1, 8),
    seed=st.integers(0, 2**32 - 1),
    tol=st.sampled_from([1e-10, 0.0, 1e-6]),
)
def test_in_cone_kernel_equals_the_reference_on_drawn_systems(d, k, seed, tol):
    rng = np.random.default_rng(seed)
    b, g = _systems(rng, d, k, seed % 7, rows=int(rng.integers(1, 40)))
    assert np.array_equal(cones.in_cone(b, g, tol=tol), cones.in_cone_reference(b, g, tol=tol))


def test_in_cone_kernel_on_an_empty_batch_and_known_cases():
    assert cones.in_cone(np.zeros((0, 3)), np.zeros((0, 3, 4))).shape == (0,)
    eye = np.eye(3)[None]
    assert cones.in_cone(np.array([[1.0, 2.0, 3.0]]), eye).tolist() == [True]
    assert cones.in_cone(np.array([[1.0, -2.0, 3.0]]), eye).tolist() == [False]
    # a zero load is in every cone; two columns in 3-d: the face fallback decides
    assert cones.in_cone(np.zeros((1, 3)), eye).tolist() == [True]
    two = np.array([[[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]])
    assert cones.in_cone(np.array([[1.0, 1.0, 0.0]]), two).tolist() == [True]
    assert cones.in_cone(np.array([[1.0, 1.0, 1e-3]]), two).tolist() == [False]


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_designs_are_the_same_with_and_without_the_kernels(monkeypatch, seed):
    inst = random_instance(8, seed=seed)
    with_kernels = jawopt.design_jaws(inst)
    assert kernels.ACTIVE
    monkeypatch.setattr(kernels, "ACTIVE", False)
    monkeypatch.setattr(kernels, "MODE", "numpy")  # the references, as JAWOPT_KERNELS=numpy
    reference = jawopt.design_jaws(inst)
    assert with_kernels.found == reference.found
    assert [d.objective for d in with_kernels.designs] == [d.objective for d in reference.designs]
    assert with_kernels.why_not() == reference.why_not()


def _sampled(rng: np.random.Generator, d: int, k: int, npts: int, kind: int, rows: int):
    cols = rng.standard_normal((rows, npts, d, k))
    b = rng.standard_normal((rows, d))
    if kind == 1:  # small integers: exact zeros among the coefficients, double roots
        cols, b = np.round(cols), np.round(b)
    elif kind == 2:  # a determinant constant in the parameter
        cols[:, 1:] = cols[:, :1]
    elif kind == 3:  # a repeated column: singular subsets
        cols[..., -1] = cols[..., 0]
    elif kind == 4:  # columns over many orders of magnitude
        cols = cols * np.exp(rng.uniform(-15, 15, size=(rows, 1, 1, k)))
    lo = rng.uniform(-1.0, 0.0, rows)
    return cols, b, lo, lo + rng.uniform(0.1, 3.0, rows)


@pytest.mark.parametrize("d", [2, 3, 4])
@pytest.mark.parametrize("k", [1, 2, 3, 4, 6])
@pytest.mark.parametrize("npts", [2, 3])
def test_critical_values_kernel_equals_the_reference(d, k, npts):
    rng = np.random.default_rng(1000 * d + 10 * k + npts)
    for kind in range(5):
        for rows in (1, 3, 57):
            cols, b, lo, hi = _sampled(rng, d, k, npts, kind, rows)
            got = cones.critical_values(cols, b, lo, hi)
            want = cones.critical_values_reference(cols, b, lo, hi)
            assert got.shape == want.shape
            assert np.array_equal(got, want, equal_nan=True), (d, k, npts, kind, rows)


@settings(max_examples=300, deadline=None)
@given(
    d=st.integers(2, 4),
    k=st.integers(2, 7),
    npts=st.sampled_from([2, 3]),
    seed=st.integers(0, 2**32 - 1),
)
def test_critical_values_kernel_equals_the_reference_on_drawn_systems(d, k, npts, seed):
    rng = np.random.default_rng(seed)
    cols, b, lo, hi = _sampled(rng, d, k, npts, seed % 5, int(rng.integers(1, 120)))
    got = cones.critical_values(cols, b, lo, hi)
    assert np.array_equal(got, cones.critical_values_reference(cols, b, lo, hi), equal_nan=True)


def test_critical_values_kernel_finds_a_known_root():
    # one column moving affinely, x(s) = (s, 1, 0), b = (0.25, 1, 0): the 2 × 2 minors of
    # [x(s) | b] vanish at s = 0.25
    ss = np.linspace(0.0, 1.0, 2)
    cols = np.stack([np.array([[s, 0.0], [1.0, 1.0], [0.0, 1.0]]) for s in ss])[None]
    roots = cones.critical_values(cols, np.array([[0.25, 1.0, 0.0]]), np.zeros(1), np.ones(1))
    assert np.isclose(np.nanmin(roots), 0.25)


def test_a_process_switches_the_kernels_on_at_its_second_design():
    # a fresh interpreter: one design runs the numpy references (numba not even imported),
    # the second switches the kernels on; JAWOPT_KERNELS=numpy keeps them off
    import subprocess
    import sys

    code = (
        "import sys, jawopt\n"
        "from jawopt.mechanics import kernels\n"
        "inst = jawopt.load_instance('instances/square.json')\n"
        "jawopt.design_jaws(inst, top=1)\n"
        "print(kernels.ACTIVE, 'numba' in sys.modules)\n"
        "jawopt.design_jaws(inst, top=1)\n"
        "print(kernels.ACTIVE)\n"
    )
    from ..conftest import ROOT

    def run(mode: str) -> list[str]:
        env = {**__import__("os").environ, "JAWOPT_KERNELS": mode}
        out = subprocess.run(
            [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True
        )
        assert out.returncode == 0, out.stderr
        return out.stdout.split()

    assert run("auto") == ["False", "False", "True"]
    assert run("numpy") == ["False", "False", "False"]
    assert run("numba") == ["True", "True", "True"]
    # a value it does not know: said so (a warning naming the three), and taken as auto
    env = {**__import__("os").environ, "JAWOPT_KERNELS": "off"}
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert out.returncode == 0 and out.stdout.split() == ["False", "False", "True"]
    assert "JAWOPT_KERNELS: expected one of auto, numba, numpy, got 'off'" in out.stderr


def test_without_a_way_to_cache_them_the_kernels_stay_off_and_designs_go_on():
    # numba that cannot compile and cache (no writable cache directory, a full disk): the
    # numpy references run, with the same answers
    import subprocess
    import sys

    from ..conftest import ROOT

    code = (
        "import numba\n"
        "def broken(*a, **k):\n"
        "    raise RuntimeError('cannot cache function: no locator available')\n"
        "numba.njit = broken\n"
        "import jawopt\n"
        "from jawopt.mechanics import kernels\n"
        "inst = jawopt.load_instance('instances/hexagon-regular.json')\n"
        "a = jawopt.design_jaws(inst, top=2)\n"
        "b = jawopt.design_jaws(inst, top=2)\n"
        "print(kernels.ACTIVE, kernels.activate(), a.found, "
        "[d.objective for d in a.designs] == [d.objective for d in b.designs])\n"
    )
    env = {**__import__("os").environ, "JAWOPT_KERNELS": "auto"}
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "False", "True", "True"]


@pytest.mark.parametrize("seed", [1, 4])
def test_wrench_columns_kernel_equals_the_reference_on_a_design(monkeypatch, seed):
    # every column set a design builds, compared byte for byte (−0.0 and 0.0 apart)
    from jawopt.mechanics import functions

    compared = []
    kernel = functions._columns

    def both(pair, f, v, z, sig_p, sig_a, sig_ap, *, table=True):
        got = kernel(pair, f, v, z, sig_p, sig_a, sig_ap, table=table)
        want = functions._columns_reference(pair, f, v, z, sig_p, sig_a, sig_ap, table=table)
        compared.append(got.shape == want.shape and got.tobytes() == want.tobytes())
        return got

    monkeypatch.setattr(functions, "_columns", both)
    jawopt.design_jaws(random_instance(9, seed=seed))
    assert compared and all(compared), f"{compared.count(False)} of {len(compared)} differ"

"""The compiled kernels of persson.separation_numba against the numpy reference of persson.separation.

With ``USE_COMPILED`` False the mean field runs its numpy kernels; every quantity built on the two
compiled loops (the folded Gaussian kernel of the separation density's quadrature, the sums of the
separation rows) must agree with them to rounding, below the table of the kernel too, and a whole
solve and sweep with electroadhesion to 1e-10 (issue 16, item 3).
"""
from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("numba")

from persson import presets, separation  # noqa: E402
from persson.meanfield import MeanField  # noqa: E402
from persson.solids import HalfSpace, Layer, LayeredSolid  # noqa: E402
from persson.spectrum import SelfAffinePSD  # noqa: E402

SMOOTH = SelfAffinePSD(hurst=0.8, q_rolloff=2 * np.pi / 100e-6, q_cutoff=1e7, h_rms=1e-6)
LAYERED = LayeredSolid([Layer(40e6, 0.49, 20e-6)], HalfSpace(0.1e6, 0.49))


def _both(function, monkeypatch):
    """``function()`` with the compiled kernels, then with the numpy ones."""
    assert separation.compiled_kernels() is not None
    compiled = function()
    monkeypatch.setattr(separation, "USE_COMPILED", False)
    reference = function()
    monkeypatch.setattr(separation, "USE_COMPILED", True)
    return compiled, reference


def test_folded_gaussian_kernel_is_the_two_exponentials():
    from persson.separation_numba import folded_gaussian_kernel

    rng = np.random.default_rng(3)
    u, scale, shift = rng.random(50) * 1e-6, 1 / (np.sqrt(2) * rng.random(30) * 1e-6), rng.random(30) * 6
    a = np.multiply.outer(u, scale)
    expected = np.exp(-np.minimum((a - shift) ** 2, 700.0)) + np.exp(-np.minimum((a + shift) ** 2, 700.0))
    out = np.empty((50, 30))
    assert folded_gaussian_kernel(u, scale, shift, 700.0, out) is out
    np.testing.assert_allclose(out, expected, rtol=1e-15, atol=1e-300)


def test_folded_gaussian_series_is_the_numpy_series_and_the_two_exponentials():
    """Near u = 0 (u s_k <= 0.01, b_k < 6): bit for bit the numpy series, and the two exponentials to rounding."""
    from persson.separation_numba import folded_gaussian_series

    rng = np.random.default_rng(5)
    scale, shift = 1 / (np.sqrt(2) * (1 + rng.random(30)) * 1e-6), rng.random(30) * 6
    u = np.geomspace(1e-12, 0.01 / np.max(scale), 40)
    beta, prefactor = separation._near_zero_series(shift)
    out = np.empty((40, 30))
    assert folded_gaussian_series(u**2, scale**2, beta, prefactor, out) is out
    np.testing.assert_array_equal(out, separation._folded_kernel_near_zero(u, scale, shift))
    a = np.multiply.outer(u, scale)
    np.testing.assert_allclose(out, np.exp(-(a - shift) ** 2) + np.exp(-(a + shift) ** 2), rtol=1e-14, atol=1e-300)


@pytest.mark.parametrize("pressure", [1e-2, 1e2, 15.5e3, 1e6])
def test_quadrature_equals_the_numpy_kernel(pressure, monkeypatch):
    distribution = MeanField(SMOOTH, LAYERED).solve(pressure).separation_distribution
    (nodes, weights), (reference_nodes, reference_weights) = _both(distribution.quadrature, monkeypatch)
    np.testing.assert_array_equal(nodes, reference_nodes)
    np.testing.assert_allclose(weights, reference_weights, rtol=1e-13, atol=0)


@pytest.mark.parametrize("pressure", [1e-9, 1e2, 15.5e3, 1e6, 1e8])
def test_separation_rows_equal_the_numpy_sums(pressure, monkeypatch):
    mf = MeanField(SMOOTH, LAYERED)
    grid = mf._grid
    sub_pressures = pressure / mf._state(min(pressure, 1e7)).area
    n = grid.q.size
    for rows in (np.array([0]), np.array([1, n - 2, n - 1]), np.arange(n)):
        compiled, reference = _both(lambda: grid._rows(rows, sub_pressures[rows]), monkeypatch)
        np.testing.assert_allclose(compiled, reference, rtol=1e-12, atol=0)
    compiled, reference = _both(lambda: grid.mean_separation(pressure), monkeypatch)
    assert compiled == pytest.approx(reference, rel=1e-12)


def test_rows_below_the_kernel_table_use_the_small_x_form(monkeypatch):
    # a pressure so small that x = p / 2t falls below the table's 1e-14 on some terms
    grid = MeanField(SMOOTH, LAYERED)._grid
    start = grid.kernel.position(np.log(0.5 * 1e-9))
    assert np.any(start + grid._terms.offset < 0)
    compiled, reference = _both(lambda: grid.mean_separation(1e-9), monkeypatch)
    assert compiled == pytest.approx(reference, rel=1e-12) and compiled > 0


def test_a_solve_and_a_sweep_with_electroadhesion_equal_the_numpy_ones(monkeypatch):
    law = presets.finger_electroadhesion(100.0, mode="ac")
    mf = MeanField(presets.calibrated_psd(), presets.finger_skin())
    compiled, reference = _both(lambda: mf.solve(presets.NOMINAL_PRESSURE, law), monkeypatch)
    for name in ("effective_pressure", "mean_adhesive_stress", "area_fraction", "mean_separation"):
        assert getattr(compiled, name) == pytest.approx(getattr(reference, name), rel=1e-10), name
    pressures = np.geomspace(1e2, 1e6, 12)
    compiled, reference = _both(lambda: mf.sweep(pressures, law), monkeypatch)
    columns = [c for c in reference.columns if c != "branch_count"]
    np.testing.assert_allclose(compiled[columns].to_numpy(float), reference[columns].to_numpy(float),
                               rtol=1e-10, atol=0)
    assert (compiled["branch_count"] == reference["branch_count"]).all()


def test_an_installed_numba_that_fails_to_import_falls_back_to_numpy_with_a_warning(monkeypatch):
    monkeypatch.setitem(sys.modules, "persson.separation_numba", None)  # import raises ImportError
    separation._import_compiled.cache_clear()
    try:
        with pytest.warns(RuntimeWarning, match="numba is installed but persson.separation_numba"):
            assert separation.compiled_kernels() is None
    finally:
        monkeypatch.undo()
        separation._import_compiled.cache_clear()
    assert separation.compiled_kernels() is not None

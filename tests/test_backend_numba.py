"""The compiled passes of the ``numba`` backend against their numpy twins and against explicit formulas.

Each fused pass of :class:`bem.backend_numba.NumbaBackend` is checked against an independent
float64 evaluation of its formula, and against the numpy reference of
:class:`bem.backend.ArrayBackend` (which :class:`bem.backend.ScipyBackend` runs); whole solves
under both backends must give the same state; the sums must not depend on the thread count;
non-finite values must reach the sums (the solver's divergence check depends on it).
"""
from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

import bem.backend_numba  # noqa: E402
from bem.backend import DEFAULT_BACKEND, ScipyBackend, get_backend  # noqa: E402
from bem.backend_numba import NumbaBackend  # noqa: E402
from bem.interactions import LennardJonesWall  # noqa: E402
from bem.solver import RMDSolver  # noqa: E402
from bem.surface import random_surface  # noqa: E402
from persson.electro import Electroadhesion  # noqa: E402
from persson.solids import HalfSpace  # noqa: E402
from persson.spectrum import SelfAffinePSD  # noqa: E402

SHAPE = (64, 48)
CELL = 1e-3
SKIN = HalfSpace(40e6, 0.49)
REFERENCE = ScipyBackend(workers=1)


def _fields(dtype, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.standard_normal(SHAPE).astype(dtype) for _ in range(4)]


@pytest.fixture(params=[1, 2], ids=["serial", "parallel"])
def compiled(request, monkeypatch):
    if request.param == 2:  # the parallel build even on the small test grids
        monkeypatch.setattr(bem.backend_numba, "PARALLEL_NODES", 0)
    return NumbaBackend(workers=request.param)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_difference_and_its_sum_of_squares(compiled, dtype):
    first, second = (field.astype(float) for field in _fields(np.float64)[:2])
    out = np.empty(SHAPE, dtype)
    total = compiled.difference_sumsq(first, second, out)
    expected = (first - second).astype(dtype)
    np.testing.assert_array_equal(out, expected)
    assert total == pytest.approx(np.sum(expected.astype(float) ** 2), rel=1e-12)
    reference_out = np.empty(SHAPE, dtype)
    assert total == pytest.approx(REFERENCE.difference_sumsq(first, second, reference_out), rel=1e-5)
    np.testing.assert_array_equal(out, reference_out)


@pytest.mark.parametrize("dtype", [np.complex64, np.complex128])
def test_spectrum_scaling_with_and_without_its_norm(compiled, dtype):
    rng = np.random.default_rng(1)
    spectrum = (rng.standard_normal(SHAPE) + 1j * rng.standard_normal(SHAPE)).astype(dtype)
    weights = rng.random(SHAPE).astype(np.float32 if dtype == np.complex64 else np.float64)
    expected = spectrum * weights
    scaled = spectrum.copy()
    total = compiled.scale_sumsq(scaled, weights)
    np.testing.assert_allclose(scaled, expected, rtol=1e-6 if dtype == np.complex64 else 1e-15)
    assert total == pytest.approx(np.sum(np.abs(expected.astype(complex)) ** 2), rel=1e-6)
    plain = spectrum.copy()
    compiled.scale(plain, weights)
    np.testing.assert_array_equal(plain, scaled)


def test_add_multiply_and_the_heavy_ball_update(compiled):
    first, second, third, _ = _fields(np.float32)
    wide = first.astype(float)
    np.testing.assert_array_equal(compiled.add(wide, second, np.empty(SHAPE)), wide + second.astype(float))
    mask = second > 0
    np.testing.assert_array_equal(compiled.multiply(third, mask, np.empty(SHAPE, np.float32)), third * mask)
    momentum = first.copy()
    compiled.heavy_ball(momentum, second, 0.25, 0.75)
    np.testing.assert_allclose(momentum, 0.75 * first.astype(float) + 0.25 * second.astype(float), rtol=1e-6,
                               atol=1e-7)
    reference = first.copy()
    REFERENCE.heavy_ball(reference, second, 0.25, 0.75)
    np.testing.assert_allclose(momentum, reference, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_wall_forces_sort_the_nodes_and_mask_the_force(compiled, dtype):
    rng = np.random.default_rng(2)
    gap = np.where(rng.random(SHAPE) < 0.3, 0.0, rng.random(SHAPE))  # 30 % held at the wall
    demand = rng.standard_normal(SHAPE)
    offset, release = -0.2, -0.5
    free, force = np.empty(SHAPE, bool), np.empty(SHAPE, dtype)
    total = compiled.wall_forces(gap, demand, offset, release, free, force)
    expected_free = (gap > 0) | (demand < release)
    expected = ((offset - demand) * expected_free).astype(dtype)
    np.testing.assert_array_equal(free, expected_free)
    np.testing.assert_array_equal(force, expected)
    assert total == pytest.approx(np.sum(expected.astype(float) ** 2), rel=1e-12)
    assert 0 < np.count_nonzero(~free) < gap.size  # both kinds of node present
    reference_free, reference_force = np.empty(SHAPE, bool), np.empty(SHAPE, dtype)
    assert total == pytest.approx(REFERENCE.wall_forces(gap, demand, offset, release, reference_free,
                                                        reference_force), rel=1e-5)
    np.testing.assert_array_equal(free, reference_free)
    np.testing.assert_array_equal(force, reference_force)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_wall_move_stops_free_nodes_at_the_wall(compiled, dtype):
    rng = np.random.default_rng(3)
    gap = rng.random(SHAPE) * 0.5
    velocity = (rng.standard_normal(SHAPE) * 0.3).astype(dtype)
    momentum = rng.standard_normal(SHAPE).astype(dtype)
    force = rng.standard_normal(SHAPE).astype(dtype)
    free = rng.random(SHAPE) < 0.8
    velocity *= free
    stopped_expected = free & (gap + velocity < 0)
    fields = [array.copy() for array in (gap, velocity, momentum)]
    stopped, velocity_force, velocity_momentum = compiled.wall_move(*fields, force, free)
    moved_gap, moved_velocity, moved_momentum = fields
    assert stopped == np.count_nonzero(stopped_expected) > 0
    np.testing.assert_array_equal(moved_gap, np.where(stopped_expected, 0.0, gap + velocity))
    np.testing.assert_array_equal(moved_velocity, np.where(stopped_expected, 0, velocity))
    np.testing.assert_array_equal(moved_momentum, np.where(stopped_expected, 0, momentum))
    assert np.all(moved_gap[free] >= 0)
    wide = moved_velocity.astype(float)
    assert velocity_force == pytest.approx(np.sum(wide * force), rel=1e-10)
    assert velocity_momentum == pytest.approx(np.sum(wide * moved_momentum), rel=1e-10)
    reference = [array.copy() for array in (gap, velocity, momentum)]
    reference_result = REFERENCE.wall_move(*reference, force, free)
    assert reference_result[0] == stopped
    assert reference_result[1:] == pytest.approx((velocity_force, velocity_momentum), rel=1e-5)
    for field, expected in zip(fields, reference):
        np.testing.assert_array_equal(field, expected)


def test_sums_do_not_depend_on_the_thread_count(monkeypatch):
    monkeypatch.setattr(bem.backend_numba, "PARALLEL_NODES", 0)  # the parallel build even on this small grid
    first, second = (field.astype(float) for field in _fields(np.float64, seed=5)[:2])
    sums = []
    for workers in (1, 2, -1):
        out = np.empty(SHAPE, np.float32)
        sums.append(NumbaBackend(workers).difference_sumsq(first, second, out))
    assert sums[0] == sums[1] == sums[2]


def test_non_finite_values_reach_the_sums(compiled):
    first, second = _fields(np.float64)[:2]
    first[3, 5] = np.nan
    assert np.isnan(compiled.difference_sumsq(first, second, np.empty(SHAPE, np.float32)))
    demand = second.copy()
    demand[7, 1] = np.inf
    total = compiled.wall_forces(np.ones(SHAPE), demand, 0.0, -1.0, np.empty(SHAPE, bool), np.empty(SHAPE))
    assert not np.isfinite(total)


def test_threads_follow_the_workers():
    assert NumbaBackend(1).threads == 1
    assert 1 <= NumbaBackend(-1).threads
    assert NumbaBackend(-1).threads >= NumbaBackend(1).threads
    assert repr(NumbaBackend(2)) == "NumbaBackend(workers=2)"
    with pytest.raises(ValueError, match="workers"):
        NumbaBackend(0)


def test_numba_is_the_default_backend_where_it_is_installed():
    assert DEFAULT_BACKEND == "numba"
    assert type(get_backend()) is NumbaBackend and isinstance(get_backend(), ScipyBackend)


PSD = SelfAffinePSD(hurst=0.8, q_rolloff=4 * np.pi / CELL, q_cutoff=64 * np.pi / CELL / 2,
                    q_min=2 * np.pi / CELL, rms_slope=0.5)

SOLVES = {
    "hard wall, load, mixed": ({}, "pressure"),
    "hard wall, load, double": ({"precision": "double"}, "pressure"),
    "hard wall, electroadhesion, load": ({"electroadhesion": Electroadhesion(voltage=100.0, h0=0.2e-6, mode="dc")},
                                         "pressure"),
    "hard wall, hardness, load": ({"hardness": 4e6}, "pressure"),
    "hard wall, displacement": ({}, "separation"),
    "Lennard-Jones, load": ({"interaction": LennardJonesWall()}, "pressure"),
}


@pytest.mark.parametrize("build", ["serial", "parallel"])
@pytest.mark.parametrize("case", list(SOLVES))
def test_a_solve_under_the_numba_backend_gives_the_scipy_state(case, build, monkeypatch):
    if build == "parallel":
        monkeypatch.setattr(bem.backend_numba, "PARALLEL_NODES", 0)
    options, control = SOLVES[case]
    surface = random_surface(PSD, 64, CELL, rng=11)
    states = []
    for backend in ("scipy", "numba"):
        solver = RMDSolver(surface, SKIN, backend=backend, **options)
        if control == "pressure":
            states.append(solver.solve_pressure(0.05 * SKIN.reduced_modulus * surface.rms_slope(), tol=1e-9))
        else:
            states.append(solver.solve(0.5 * surface.rms_height(), tol=1e-9))
    expected, state = states
    assert expected.converged and state.converged
    np.testing.assert_array_equal(state.contact, expected.contact)
    scale = np.sqrt(np.mean(expected.contact_pressure**2))
    assert np.sqrt(np.mean((state.contact_pressure - expected.contact_pressure) ** 2)) < 1e-7 * scale
    assert state.mean_separation == pytest.approx(expected.mean_separation, rel=1e-8)
    assert abs(state.n_steps - expected.n_steps) <= max(2, expected.n_steps // 20)


def test_an_installed_numba_that_fails_to_import_falls_back_to_scipy_with_a_warning(monkeypatch):
    import sys

    import bem.backend

    monkeypatch.setitem(sys.modules, "bem.backend_numba", None)  # import raises ImportError
    bem.backend._default_name.cache_clear()
    try:
        with pytest.warns(RuntimeWarning, match="numba is installed but bem.backend_numba could not be imported"):
            backend = get_backend()
        assert type(backend) is ScipyBackend
    finally:
        monkeypatch.undo()
        bem.backend._default_name.cache_clear()
    assert type(get_backend()) is NumbaBackend


@pytest.mark.parametrize("columns", [48, 47])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_half_spectrum_power_is_the_full_spectrum_sum(compiled, columns, dtype):
    from bem.surface import wavevector_magnitudes

    field = np.random.default_rng(6).standard_normal((64, columns)).astype(dtype)
    q = wavevector_magnitudes((64, columns), (CELL, CELL))
    full_q = np.hypot(*np.meshgrid(np.fft.fftfreq(64, CELL / 64), np.fft.fftfreq(columns, CELL / columns),
                                   indexing="ij")) * 2 * np.pi
    expected = np.sum(np.sqrt(full_q) * np.abs(np.fft.fft2(field.astype(float))) ** 2)  # weights sqrt(|q|), even
    spectrum = REFERENCE.rfft2(field)
    for backend in (compiled, REFERENCE):
        assert backend.half_spectrum_power(spectrum, np.sqrt(q), columns) == pytest.approx(expected, rel=1e-5)


@pytest.mark.parametrize("dtypes", [(np.float32, np.float32), (np.float64, np.float32), (np.float64, np.float64)])
def test_dot_product_of_two_fields_is_summed_in_float64(compiled, dtypes):
    first, second = (field.astype(dtype) for field, dtype in zip(_fields(np.float64, seed=8)[:2], dtypes))
    expected = float(np.sum(first.astype(float) * second.astype(float)))
    assert compiled.vdot(first, second) == pytest.approx(expected, rel=1e-13)
    assert compiled.vdot(first, second) == pytest.approx(REFERENCE.vdot(first, second), rel=1e-5)
    first[2, 3] = np.nan
    assert np.isnan(compiled.vdot(first, second))


def test_dot_product_of_other_arrays_is_the_reference(compiled):
    rng = np.random.default_rng(2)
    spectrum = (rng.standard_normal(SHAPE) + 1j * rng.standard_normal(SHAPE)).astype(np.complex64)
    assert compiled.vdot(spectrum, spectrum) == REFERENCE.vdot(spectrum, spectrum)
    vector = rng.standard_normal(50)
    assert compiled.vdot(vector, vector) == REFERENCE.vdot(vector, vector)

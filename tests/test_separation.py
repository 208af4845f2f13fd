"""Tests of persson.separation: the kernel I(x), u(p), its asymptote and P_u (docs/theory.md §2.1-2.2).

Independent references: scipy quadrature of I(x) (with the closed-form E1 part), the separation
formula integrated by adaptive quadrature in ln(q - q0) (exact G for the half-space; a dense,
separately validated G table for the layered solid), the asymptote u0 by quadrature, and numerical
integration of the returned densities on grids of their own.
"""
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import erf, exp1

from persson.contact import stress_variance
from persson.meanfield import MeanField
from persson.separation import SeparationDistribution, SeparationKernel
from persson.solids import HalfSpace, Layer, LayeredSolid
from persson.spectrum import SelfAffinePSD

GAMMA = 0.45
E_SC, NU = 40e6, 0.49
FINGERPRINT = SelfAffinePSD(hurst=0.8, q_rolloff=2 * np.pi / 0.5e-3, q_min=np.pi / 0.5e-3, q_cutoff=1e7,
                            h_rms=20e-6)
SMOOTH = SelfAffinePSD(hurst=0.8, q_rolloff=2 * np.pi / 100e-6, q_cutoff=1e7, h_rms=1e-6)
HALF_SPACE = HalfSpace(E_SC, NU)
LAYERED = LayeredSolid([Layer(E_SC, NU, 20e-6)], HalfSpace(0.1e6, NU))


def _erf_term(x):
    integrand = lambda t: erf(t) ** 2 * np.exp(-t * t) / t
    edges = [x] + [b for b in (0.5, 1.0, 2.0, 4.0) if b > x] + [x + 15.0]
    return sum(quad(integrand, a, b, epsabs=0, epsrel=1e-13, limit=200)[0] for a, b in zip(edges[:-1], edges[1:]))


def _kernel_reference(x, gamma=GAMMA):
    """I(x) = gamma E1(x^2)/2 + 3 (1 - gamma) int_x^inf erf^2 e^{-t^2}/t dt (docs/theory.md §2.1)."""
    return 0.5 * gamma * exp1(x * x) + 3 * (1 - gamma) * _erf_term(x)


def _separation_reference(psd, solid, pressure, variance_of_q):
    """sqrt(pi) int dq q^2 C E_eff s I(s p), s = 1/(2 sqrt G), by quad in ln(q - q0)."""
    q0, q1 = psd.q_min, psd.q_max

    def integrand(log_offset):
        q = q0 + np.exp(log_offset)
        s = 1.0 / (2.0 * np.sqrt(variance_of_q(q)))
        return np.exp(log_offset) * q**2 * psd(q) * float(solid.effective_modulus(q)) * s * _kernel_reference(s * pressure)

    edges = [np.log(1e-13 * q0)] + ([np.log(psd.q_rolloff - q0)] if psd.q_rolloff > q0 else []) + [np.log(q1 - q0)]
    return np.sqrt(np.pi) * sum(quad(integrand, a, b, epsrel=1e-11, limit=1000)[0]
                                for a, b in zip(edges[:-1], edges[1:]))


def _exact_half_space_variance(psd):
    return lambda q: 0.25 * np.pi * HALF_SPACE.reduced_modulus**2 * psd.cumulative_moment(2, q) / (2 * np.pi)


def _tabulated_layered_variance(psd, solid):
    # dense table of stress_variance (validated against quadrature to 1e-8 in test_contact), log-log in q - q0
    offsets = np.geomspace(1e-14 * psd.q_min, psd.q_max - psd.q_min, 20001)
    variance = stress_variance(psd, solid, np.concatenate(([psd.q_min], psd.q_min + offsets)))[1:]
    return lambda q: np.exp(np.interp(np.log(q - psd.q_min), np.log(offsets), np.log(variance)))


@pytest.mark.parametrize("x", [1e-13, 1e-8, 1e-3, 0.1, 0.5, 1.0, 2.0, 4.0])
def test_kernel_matches_quadrature(x):
    # ln I tabulated linearly in ln x: relative error ~ (Delta ln x)^2/8 |(ln I)''|, 2.5e-5 at x = 4
    tolerance = 1e-6 if x <= 1 else 3e-5
    assert SeparationKernel(GAMMA)(x) == pytest.approx(_kernel_reference(x), rel=tolerance)


def test_kernel_small_x_form():
    kernel = SeparationKernel(0.3)
    x = 1e-20  # below the table: I = -gamma ln x + c, with c from the closed form
    c = -0.3 * np.euler_gamma / 2 + 3 * 0.7 * _erf_term(1e-12)  # J(0) = J(1e-12) + O(1e-24)
    assert kernel(x) == pytest.approx(-0.3 * np.log(x) + c, rel=1e-12)


def test_head_integral_matches_quadrature():
    kernel = SeparationKernel(GAMMA)
    for pressure, first_t in ((1e3, 1e2), (1e3, 1e5), (1.0, 1e6)):
        expected, _ = quad(lambda t: _kernel_reference(pressure / (2 * t)), 0, first_t, epsrel=1e-10, limit=400,
                           points=[min(pressure, first_t / 2)])
        assert kernel.head_integral(pressure, first_t) == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("psd", [SMOOTH, FINGERPRINT], ids=["smooth", "fingerprint"])
@pytest.mark.parametrize("pressure", [1e2, 15.5e3, 1e6])
def test_mean_separation_half_space_matches_quadrature(psd, pressure):
    mf = MeanField(psd, HALF_SPACE)
    expected = _separation_reference(psd, HALF_SPACE, pressure, _exact_half_space_variance(psd))
    # fourth-order rule in t: measured error < 4e-7 at 400 nodes (the reference itself ~1e-8)
    assert mf.mean_separation(pressure) == pytest.approx(expected, rel=2e-6)


@pytest.mark.parametrize("pressure", [1e2, 15.5e3, 1e6])
def test_mean_separation_layered_matches_quadrature(pressure):
    mf = MeanField(FINGERPRINT, LAYERED)
    expected = _separation_reference(FINGERPRINT, LAYERED, pressure, _tabulated_layered_variance(FINGERPRINT, LAYERED))
    # E_eff rises 300-fold across q d ~ 1: measured error 1.7e-6 at 400 nodes
    assert mf.mean_separation(pressure) == pytest.approx(expected, rel=5e-6)


def test_separation_decreases_with_pressure():
    mf = MeanField(FINGERPRINT, HALF_SPACE, q_points=200)
    separations = [mf.mean_separation(p) for p in np.geomspace(1.0, 1e8, 12)]
    assert np.all(np.diff(separations) < 0) and separations[-1] > 0


@pytest.mark.parametrize("psd", [SMOOTH, FINGERPRINT], ids=["smooth", "fingerprint"])
def test_large_separation_asymptote(psd):
    mf = MeanField(psd, HALF_SPACE)
    asymptote = mf.separation_asymptote()
    # u0 = sqrt(pi) gamma int dq q^2 C w, w = (pi int_q0^q q'^3 C)^(-1/2) (Persson 2007), by quad
    q0, q1 = psd.q_min, psd.q_max

    def integrand(log_offset):
        q = q0 + np.exp(log_offset)
        return np.exp(log_offset) * q**2 * psd(q) / np.sqrt(psd.cumulative_moment(2, q) / 2)

    edges = [np.log(1e-14 * q0)] + ([np.log(psd.q_rolloff - q0)] if psd.q_rolloff > q0 else []) + [np.log(q1 - q0)]
    u0 = np.sqrt(np.pi) * GAMMA * sum(quad(integrand, a, b, epsrel=1e-12, limit=500)[0]
                                      for a, b in zip(edges[:-1], edges[1:]))
    assert asymptote.decay_length == pytest.approx(u0, rel=1e-5)
    e_star = HALF_SPACE.reduced_modulus
    # u(p) -> u0 ln(p_ref / p): the gap closes as the O(x^2) terms of I die out
    gaps = [abs(mf.mean_separation(p) - asymptote(p)) / u0 for p in e_star * np.array([1e-4, 1e-6, 1e-8, 1e-10])]
    assert gaps[0] > gaps[1] > gaps[2] and gaps[3] < 1e-6
    slope = (mf.mean_separation(1e-10 * e_star) - mf.mean_separation(1e-8 * e_star)) / np.log(100.0)
    assert slope == pytest.approx(u0, rel=1e-6)


@pytest.mark.parametrize("psd", [SMOOTH, FINGERPRINT], ids=["smooth", "fingerprint"])
def test_separation_pdf_is_normalised(psd):
    solution = MeanField(psd, HALF_SPACE).solve(15.5e3)
    distribution = solution.separation_distribution
    u = np.geomspace(1e-4 * distribution.widths.min(), 1e-2, 40001)
    density = solution.separation_pdf(u)
    mass = np.trapezoid(density * u, np.log(u)) + density[0] * u[0]
    assert mass + solution.separation_delta_weight == pytest.approx(1.0, abs=1e-4)
    assert distribution.continuous_weight + distribution.delta_weight == pytest.approx(1.0, abs=1e-12)
    assert np.all(density >= 0) and solution.separation_pdf(-1e-6) == 0.0


def test_separation_pdf_mean_is_mean_separation():
    # fingerprint preset at p0: A/A0 ~ 5e-4, where the folded-normal excess of Almqvist's form is small
    solution = MeanField(FINGERPRINT, HALF_SPACE).solve(15.5e3)
    u = np.geomspace(1e-12, 1e-2, 40001)
    mean = np.trapezoid(u * u * solution.separation_pdf(u), np.log(u))
    assert mean == pytest.approx(solution.mean_separation, rel=1e-3)
    assert solution.separation_distribution.mean == pytest.approx(mean, rel=1e-6)


@pytest.mark.parametrize("psd", [SMOOTH, FINGERPRINT], ids=["smooth", "fingerprint"])
@pytest.mark.parametrize("pressure", [1e3, 15.5e3, 1e5])
def test_recipe_moments_telescope(psd, pressure):
    # sum_k Delta A_k u1_k = u(p0) A(q0) - u(zeta1) A(zeta1) = u(p0) (docs/theory.md §2.2 recipe), and every folded
    # piece that can be is placed so that its own mean is u1_k: only rim pieces (u1_k < h_k sqrt(2/pi))
    # add to the mean, which keeps it within 1e-4 of u(p0) at these loads (the issue asks for 1e-3).
    solution = MeanField(psd, HALF_SPACE).solve(pressure)
    d = solution.separation_distribution
    rim = d.centres == 0
    rim_excess = np.sum(d.weights[rim] * d.widths[rim]) * np.sqrt(2 / np.pi)
    assert abs(d.mean - solution.mean_separation) <= rim_excess + 1e-12 * solution.mean_separation
    assert d.mean == pytest.approx(solution.mean_separation, rel=1e-4, abs=0)
    # second route: the mean by quadrature of u P_u(u) on a fine logarithmic grid
    u = np.geomspace(1e-6 * d.widths.min(), 1e-2, 40001)
    by_quadrature = np.trapezoid(u * u * d.pdf(u), np.log(u))
    assert by_quadrature == pytest.approx(solution.mean_separation, rel=1e-4, abs=0)


@pytest.mark.parametrize("psd", [SMOOTH, FINGERPRINT], ids=["smooth", "fingerprint"])
def test_piece_widths_are_the_unresolved_roughness_at_both_ends(psd):
    """Almqvist's width of the piece that leaves contact between q_k and q_k+1: h_k^2 the mean of the
    roughness variance above each end (docs/theory.md §2.2), here from the spectrum's closed-form
    band moment h_rms^2(q > q_k) rather than the solver's cumulative table."""
    field = MeanField(psd, HALF_SPACE, q_points=48)
    q = field.q
    areas = np.geomspace(1.0, 1e-3, q.size)  # every interval drops far more than the merging threshold
    widths = field._grid.distribution(areas, 1e4).widths
    above = psd.h_rms(q_lo=q) ** 2
    np.testing.assert_allclose(widths, np.sqrt(0.5 * (above[:-1] + above[1:])), rtol=1e-9)


def test_folded_pieces_keep_their_mean_gaps():
    from persson.separation import _folded_normal_mean, _mean_preserving_folded_normals
    means = np.array([0.0, 1e-9, 0.5e-6, 0.8e-6, 1e-6, 3e-6])
    widths = np.full(means.shape, 1e-6)
    centres, new_widths = _mean_preserving_folded_normals(means, widths)
    reachable = means >= widths * np.sqrt(2 / np.pi)
    np.testing.assert_allclose(_folded_normal_mean(centres[reachable], widths[reachable]), means[reachable],
                               rtol=1e-12)
    # rim pieces stay at the wall with Almqvist's width
    assert np.all(centres[~reachable] == 0)
    np.testing.assert_array_equal(new_widths, widths)
    assert np.all(centres >= 0) and np.all(centres <= means)
    # a piece far from the wall is left where the Almqvist recipe puts it
    assert centres[-1] == pytest.approx(means[-1], rel=1e-2)


@pytest.mark.parametrize("pressure", [1e2, 15.5e3, 1e6, 1e8])
def test_separation_rows_of_a_subset_equal_those_of_all_rows(pressure):
    # P_u evaluates only the sub-problems at the ends of its blocks; each row must sum the same terms
    # as in the evaluation of every row (the plain path), so the values are equal to the last bit
    mf = MeanField(SMOOTH, LAYERED)
    grid = mf._grid
    sub_pressures = pressure / mf._state(pressure).area
    every = grid.subproblem_separations(sub_pressures)
    n = grid.q.size
    rng = np.random.default_rng(7)
    for rows in (np.array([n - 1]), np.array([1, n - 2, n - 1]), np.sort(rng.choice(n, 37, replace=False)),
                 np.arange(1, n)):
        np.testing.assert_array_equal(grid._rows(rows, sub_pressures[rows]), every[rows])
    assert grid.mean_separation(pressure) == pytest.approx(grid._rows(np.arange(n), np.full(n, pressure))[0],
                                                           rel=1e-14)


def test_kernel_series_near_zero_equals_the_exponentials():
    # the P_u kernel's power series on the nodes far below every width (a = u / sqrt(2) h <= 0.01,
    # b = c / sqrt(2) h < 8 / sqrt(2)) against exp(-(a - b)^2) + exp(-(a + b)^2) written out here
    from persson.separation import _folded_kernel_near_zero
    widths = np.array([1e-9, 3e-8, 1e-6, 1e-6, 2e-6])
    ratios = np.array([0.0, 0.3, 1.0, 4.0, 7.99])  # c / h
    scale = 1 / (np.sqrt(2) * widths)
    u = np.concatenate(([0.0], np.geomspace(1e-8, 1.0, 40))) * 0.01 / scale.max()
    a, b = np.multiply.outer(u, scale), ratios / np.sqrt(2)
    expected = np.exp(-(a - b) ** 2) + np.exp(-(a + b) ** 2)
    np.testing.assert_allclose(_folded_kernel_near_zero(u, scale, b), expected, rtol=2e-15, atol=0)


@pytest.mark.parametrize("pressure", [1e-2, 1e2, 15.5e3, 1e6])
def test_quadrature_with_the_series_equals_the_plain_kernel(pressure, monkeypatch):
    from persson import separation
    d = MeanField(FINGERPRINT, LAYERED).solve(pressure).separation_distribution
    nodes, weights = d.quadrature()
    monkeypatch.setattr(separation, "_SERIES_REACH", 0.0)  # every node by the exponentials
    plain_nodes, plain_weights = d.quadrature()
    np.testing.assert_array_equal(nodes, plain_nodes)
    np.testing.assert_allclose(weights, plain_weights, rtol=1e-14, atol=0)


def test_quadrature_integrates_smooth_functions():
    d = MeanField(SMOOTH, HALF_SPACE).solve(15.5e3).separation_distribution
    nodes, weights = d.quadrature()
    assert np.sum(weights) == pytest.approx(d.continuous_weight, rel=1e-12)
    assert weights @ nodes == pytest.approx(d.mean, rel=1e-6)
    u = np.geomspace(1e-4 * d.widths.min(), 1e-3, 20001)
    for h0 in (1e-8, 2e-7, 1e-5):
        expected = np.trapezoid(u * d.pdf(u) / (u + h0) ** 2, np.log(u)) + d.pdf(u[0]) * u[0] / h0**2
        assert weights @ (1 / (nodes + h0) ** 2) == pytest.approx(expected, rel=1e-5)


def test_distribution_density_matches_its_parameters():
    d = SeparationDistribution(delta_weight=0.5, weights=np.array([0.3, 0.2]), centres=np.array([1e-6, 0.0]),
                               widths=np.array([5e-7, 1e-6]))
    u = np.array([0.0, 5e-7, 2e-6])
    normal = lambda x, m, s: np.exp(-(x - m) ** 2 / (2 * s * s)) / (np.sqrt(2 * np.pi) * s)
    expected = 0.3 * (normal(u, 1e-6, 5e-7) + normal(u, -1e-6, 5e-7)) + 0.2 * 2 * normal(u, 0.0, 1e-6)
    np.testing.assert_allclose(d.pdf(u), expected, rtol=1e-14)
    assert d.mean == pytest.approx(0.3 * (1e-6 * erf(np.sqrt(2)) + 5e-7 * np.sqrt(2 / np.pi) * np.exp(-2))
                                   + 0.2 * 1e-6 * np.sqrt(2 / np.pi), rel=1e-14)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="gamma"):
        SeparationKernel(0.0)
    with pytest.raises(ValueError, match="gamma"):
        MeanField(SMOOTH, HALF_SPACE, gamma=1.5)
    mf = MeanField(SMOOTH, HALF_SPACE, q_points=32)
    with pytest.raises(ValueError, match="pressure"):
        mf.mean_separation(-1.0)
    with pytest.raises(ValueError, match="pressure"):
        mf.mean_separation(0.0)

"""Tests of the analytic / semi-analytic references (bem.reference) and the Polonsky-Keer solver."""
import numpy as np
import pytest
from scipy import integrate

from bem.reference import hertz, westergaard
from bem.reference.coated_sphere import CoatedSphere
from bem.reference.polonsky_keer import compliance_grid, solve_hard_wall
from bem.state import ConvergenceWarning
from bem.surface import sinusoid, sphere
from persson.solids import HalfSpace, Layer, LayeredSolid

E_STAR = 1.0e6
AMPLITUDE, WAVELENGTH = 1e-6, 1e-4  # h / lambda = 0.01 (SI Fig. S3a)


def si_coated_solid(thickness=200e-6):
    """SI Fig. S3b: 1 MPa coating on a 2 MPa half-space, nu = 0.49."""
    return LayeredSolid((Layer(1e6, 0.49, thickness),), HalfSpace(2e6, 0.49))


def reduced(modulus, nu=0.49):
    return modulus / (1 - nu**2)


# --- Westergaard --------------------------------------------------------------------------------

def test_westergaard_values_quoted_in_the_theory_page():
    p_star = westergaard.full_contact_pressure(AMPLITUDE, WAVELENGTH, E_STAR)
    assert p_star / E_STAR == pytest.approx(0.031416, abs=5e-7)
    assert westergaard.mean_pressure(0.2, AMPLITUDE, WAVELENGTH, E_STAR) / E_STAR == pytest.approx(3.00e-3, abs=5e-6)
    assert westergaard.area_fraction(3.00e-3 * E_STAR, AMPLITUDE, WAVELENGTH, E_STAR) == pytest.approx(0.2, abs=1e-4)


def test_westergaard_area_and_pressure_are_inverse():
    fractions = np.linspace(0.0, 1.0, 11)
    pressures = westergaard.mean_pressure(fractions, AMPLITUDE, WAVELENGTH, E_STAR)
    np.testing.assert_allclose(westergaard.area_fraction(pressures, AMPLITUDE, WAVELENGTH, E_STAR), fractions,
                               atol=1e-12)
    p_star = westergaard.full_contact_pressure(AMPLITUDE, WAVELENGTH, E_STAR)
    assert westergaard.area_fraction(2 * p_star, AMPLITUDE, WAVELENGTH, E_STAR) == 1.0


@pytest.mark.parametrize("fraction", [0.05, 0.2, 0.6, 0.99])
def test_westergaard_profile_integrates_to_mean_pressure_and_vanishes_outside(fraction):
    p_mean = westergaard.mean_pressure(fraction, AMPLITUDE, WAVELENGTH, E_STAR)
    half_width = fraction * WAVELENGTH / 2

    def profile(x):
        return westergaard.pressure_profile(x, p_mean, AMPLITUDE, WAVELENGTH, E_STAR)

    integral, _ = integrate.quad(profile, -half_width, half_width, limit=200, epsabs=0, epsrel=1e-12)
    assert integral / WAVELENGTH == pytest.approx(p_mean, rel=1e-9)
    outside = np.linspace(half_width * 1.0001, WAVELENGTH - half_width * 1.0001, 50)
    assert np.all(profile(outside) == 0)
    assert profile(WAVELENGTH) == pytest.approx(profile(0.0))  # periodic


@pytest.mark.parametrize("fraction", [0.2, 0.7])
def test_westergaard_profile_deforms_the_solid_to_the_sinusoid(fraction):
    """Independent check: half-plane response w_q = 2 p_q / (|q| E*) of the closed-form pressure.

    Inside the contact the solid must follow the sinusoid (w - h constant); outside it the gap
    w - h - const must be positive.
    """
    n = 2**14
    x = np.arange(n) * WAVELENGTH / n
    heights = AMPLITUDE * np.cos(2 * np.pi * x / WAVELENGTH)
    p_mean = westergaard.mean_pressure(fraction, AMPLITUDE, WAVELENGTH, E_STAR)
    pressure = westergaard.pressure_profile(x, p_mean, AMPLITUDE, WAVELENGTH, E_STAR)
    q = 2 * np.pi * np.fft.rfftfreq(n, d=WAVELENGTH / n)
    kernel = np.zeros_like(q)
    kernel[1:] = 2 / (q[1:] * E_STAR)
    w = np.fft.irfft(kernel * np.fft.rfft(pressure), n)
    gap = w - heights
    contact = pressure > 0
    gap -= gap[contact].mean()
    assert np.max(np.abs(gap[contact])) < 1e-4 * AMPLITUDE
    well_outside = np.abs(((x + WAVELENGTH / 2) % WAVELENGTH) - WAVELENGTH / 2) > 1.05 * fraction * WAVELENGTH / 2
    assert np.all(gap[well_outside] > 0)


def test_westergaard_full_contact_profile():
    p_star = westergaard.full_contact_pressure(AMPLITUDE, WAVELENGTH, E_STAR)
    x = np.linspace(0, WAVELENGTH, 7)
    np.testing.assert_allclose(westergaard.pressure_profile(x, 1.5 * p_star, AMPLITUDE, WAVELENGTH, E_STAR),
                               1.5 * p_star + p_star * np.cos(2 * np.pi * x / WAVELENGTH))
    # continuous at the transition to full contact
    below = westergaard.pressure_profile(x, p_star * (1 - 1e-10), AMPLITUDE, WAVELENGTH, E_STAR)
    at = westergaard.pressure_profile(x, p_star, AMPLITUDE, WAVELENGTH, E_STAR)
    np.testing.assert_allclose(below, at, rtol=1e-6, atol=1e-6 * p_star)
    assert np.all(westergaard.pressure_profile(x, 0.0, AMPLITUDE, WAVELENGTH, E_STAR) == 0)


@pytest.mark.parametrize("call, match", [
    (lambda: westergaard.full_contact_pressure(0.0, 1.0, 1.0), "amplitude"),
    (lambda: westergaard.full_contact_pressure(1.0, -1.0, 1.0), "wavelength"),
    (lambda: westergaard.full_contact_pressure(1.0, 1.0, np.nan), "reduced_modulus"),
    (lambda: westergaard.area_fraction(-1.0, 1.0, 1.0, 1.0), "mean_pressure"),
    (lambda: westergaard.mean_pressure(1.5, 1.0, 1.0, 1.0), "area_fraction"),
    (lambda: westergaard.pressure_profile(np.nan, 1.0, 1.0, 1.0, 1.0), "x"),
])
def test_westergaard_rejects_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- Hertz --------------------------------------------------------------------------------------

def test_hertz_relations():
    radius = 1e-3
    a = hertz.contact_radius(1e-3, radius, E_STAR)
    assert hertz.force(a, radius, E_STAR) == pytest.approx(1e-3, rel=1e-14)
    assert hertz.approach(a, radius) == pytest.approx(a**2 / radius)
    radii = hertz.contact_radius(np.array([1e-4, 1e-3]), radius, E_STAR)
    assert radii[1] / radii[0] == pytest.approx(10 ** (1 / 3))


def test_hertz_pressure_integrates_to_force():
    radius, a = 1e-3, 1e-4
    integral, _ = integrate.quad(lambda r: 2 * np.pi * r * hertz.pressure_profile(r, a, radius, E_STAR), 0, a)
    assert integral == pytest.approx(hertz.force(a, radius, E_STAR), rel=1e-10)
    assert hertz.pressure_profile(2 * a, a, radius, E_STAR) == 0


@pytest.mark.parametrize("r0_over_a", [0.0, 0.4, 0.9])
def test_hertz_pressure_produces_paraboloid_and_approach(r0_over_a):
    """Boussinesq: w(r0) = (1/(pi E*)) int p(s) / |r0 - s| d^2s, in polar coordinates about r0."""
    radius, a = 1e-3, 1e-4
    r0 = r0_over_a * a

    def reach(theta):  # distance from r0 to the contact edge along direction theta
        return -r0 * np.cos(theta) + np.sqrt(a**2 - (r0 * np.sin(theta)) ** 2)

    def integrand(rho, theta):
        r = np.hypot(r0 + rho * np.cos(theta), rho * np.sin(theta))
        return hertz.pressure_profile(r, a, radius, E_STAR)

    w, _ = integrate.dblquad(integrand, 0, 2 * np.pi, 0, reach, epsabs=0, epsrel=1e-10)
    w /= np.pi * E_STAR
    assert w == pytest.approx(hertz.approach(a, radius) - r0**2 / (2 * radius), rel=1e-6)


def test_periodic_lattice_sum_constant():
    """Independent check of SQUARE_LATTICE_SUM: Gaussian-smeared point load in a periodic cell.

    Apex displacement (zero-mean cell) minus the isolated one, sqrt(pi/2) F / (pi E* s), tends to
    F / (pi E* L) * SQUARE_LATTICE_SUM as the smearing width s -> 0 (here s = L / 200).
    """
    period, width, load = 1.0, 0.005, 1.0
    k = np.arange(-300, 301)
    q = 2 * np.pi * np.hypot(k[:, None], k[None, :]) / period
    q[300, 300] = np.inf
    periodic = np.sum(2 * load / (q * E_STAR * period**2) * np.exp(-(q * width) ** 2 / 2))
    isolated = np.sqrt(np.pi / 2) * load / (np.pi * E_STAR * width)
    assert periodic - isolated == pytest.approx(-hertz.periodic_approach_offset(load, period, E_STAR), rel=1e-4)


@pytest.mark.parametrize("call, match", [
    (lambda: hertz.contact_radius(-1.0, 1.0, 1.0), "force"),
    (lambda: hertz.force(1.0, 0.0, 1.0), "radius"),
    (lambda: hertz.approach(-1.0, 1.0), "contact_radius"),
    (lambda: hertz.pressure_profile(0.0, 1.0, 1.0, -1.0), "reduced_modulus"),
    (lambda: hertz.periodic_approach_offset(1.0, 0.0, 1.0), "period"),
])
def test_hertz_rejects_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- coated sphere (Perriot-Barthel) ------------------------------------------------------------

# docs/theory.md §5.2 table: a/R, F_N [N], delta [um]
THEORY_TABLE = [
    (0.01, "1.7547e-06", "0.098"), (0.02, "1.4041e-05", "0.387"), (0.05, "2.2031e-04", "2.303"),
    (0.10, "1.8067e-03", "8.647"), (0.15, "6.3795e-03", "18.762"), (0.20, "1.5973e-02", "32.844"),
    (0.30, "5.9925e-02", "74.042"), (0.40, "1.5449e-01", "133.928"), (0.50, "3.2134e-01", "213.352"),
    (0.70, "9.5824e-01", "432.061"), (1.00, "2.9899e+00", "910.622"),
]


def last_digit(text):
    """One unit in the last printed digit of a number written as text."""
    mantissa, _, exponent = text.partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def test_coated_sphere_matches_the_table_of_docs_theory():
    model = CoatedSphere(si_coated_solid(), 1e-3)
    for a_over_r, force_text, approach_text in THEORY_TABLE:
        solution = model.solve(a_over_r * 1e-3)
        assert abs(solution.force - float(force_text)) <= last_digit(force_text), a_over_r
        assert abs(solution.approach * 1e6 - float(approach_text)) <= last_digit(approach_text), a_over_r


def test_coated_sphere_is_converged_in_nodes_and_kernel():
    solid = si_coated_solid()
    coarse, fine = CoatedSphere(solid, 1e-3, n_nodes=24), CoatedSphere(solid, 1e-3, n_nodes=160)
    for a in (1e-5, 3e-4, 1e-3):
        assert coarse.force(a) == pytest.approx(fine.force(a), rel=1e-12)
        assert coarse.approach(a) == pytest.approx(fine.approach(a), rel=1e-12)


@pytest.mark.parametrize("r", [0.0, 5e-5, 1e-3])
def test_coated_sphere_kernel_against_adaptive_cosine_quadrature(r):
    """K(r/2, r/2) - K(0, 0)/2 = k(r) / pi, with k(r) = int (S - 1) cos(k r) dk by QUADPACK (QAWO)."""
    model = CoatedSphere(si_coated_solid(), 1e-3)
    k_hat, _ = integrate.quad(model.kernel_integrand, 1e-9, 40 / 200e-6, weight="cos", wvar=r, limit=500)
    from_rule = np.pi * (model.kernel([r / 2], [r / 2], 1e-3)[0, 0] - model.kernel([0.0], [0.0], 1e-3)[0, 0] / 2)
    assert from_rule == pytest.approx(k_hat, rel=1e-9, abs=1e-9 * abs(model.kernel([0.0], [0.0], 1e-3)[0, 0]))


def test_coated_sphere_reduces_to_hertz_for_homogeneous_solid():
    radius = 1e-3
    for solid in (HalfSpace(1e6, 0.49), LayeredSolid((Layer(1e6, 0.49, 1e-4),), HalfSpace(1e6, 0.49))):
        model = CoatedSphere(solid, radius)
        for a in (1e-5, 2e-4, 1e-3):
            assert model.force(a) == pytest.approx(hertz.force(a, radius, reduced(1e6)), rel=1e-10)
            assert model.approach(a) == pytest.approx(hertz.approach(a, radius), rel=1e-10)


def test_coated_sphere_limits_are_the_two_hertz_lines():
    radius, a = 1e-3, 2e-4
    # thick coating (a / d = 0.01): the coating's Hertz line, relative deviation ~ (a/d)^3
    thick = CoatedSphere(si_coated_solid(thickness=100 * a), radius)
    assert thick.force(a) == pytest.approx(hertz.force(a, radius, reduced(1e6)), rel=1e-5)
    # thin coating: the substrate's Hertz line, approached like d / a
    deviations = [CoatedSphere(si_coated_solid(thickness=a / ratio), radius).force(a)
                  / hertz.force(a, radius, reduced(2e6)) - 1 for ratio in (12.5, 25, 50)]
    assert abs(deviations[-1]) < 0.02
    assert deviations[0] / deviations[1] == pytest.approx(2, rel=0.1)
    assert deviations[1] / deviations[2] == pytest.approx(2, rel=0.1)


def test_coated_sphere_ratio_tends_to_substrate_over_coating_for_large_radius():
    model = CoatedSphere(si_coated_solid(), 1e-3)
    ratios = [model.force(a) / hertz.force(a, 1e-3, reduced(1e6)) for a in (1e-5, 1e-4, 5e-4, 1e-3)]
    assert ratios[0] == pytest.approx(1.0, abs=1e-4)
    assert np.all(np.diff(ratios) > 0) and ratios[-1] < 2.0


def test_coated_sphere_contact_radius_inverts_force():
    model = CoatedSphere(si_coated_solid(), 1e-3)
    for a in (3e-5, 4e-4):
        assert model.contact_radius(model.force(a)) == pytest.approx(a, rel=1e-10)
    radii = model.contact_radius([1e-4, 1e-2])
    assert radii.shape == (2,) and radii[0] < radii[1]


def test_coated_sphere_rejects_bad_input():
    with pytest.raises(ValueError, match="radius"):
        CoatedSphere(si_coated_solid(), 0.0)
    with pytest.raises(ValueError, match="n_nodes"):
        CoatedSphere(si_coated_solid(), 1e-3, n_nodes=2)
    with pytest.raises(ValueError, match="elastic"):
        CoatedSphere(HalfSpace(1e6 + 1e5j, 0.49), 1e-3)
    with pytest.raises(ValueError, match="contact_radius"):
        CoatedSphere(si_coated_solid(), 1e-3).solve(-1.0)
    with pytest.raises(ValueError, match="force"):
        CoatedSphere(si_coated_solid(), 1e-3).contact_radius(0.0)


# --- Polonsky-Keer CG ---------------------------------------------------------------------------

def contact_nodes_exact(surface, p_mean):
    """Nodes with a positive Westergaard pressure (the crest sits at node 0)."""
    x = np.arange(surface.shape[0]) * surface.spacing[0]
    return np.count_nonzero(westergaard.pressure_profile(x, p_mean, AMPLITUDE, WAVELENGTH, E_STAR) > 0)


def test_polonsky_keer_full_contact_is_westergaard():
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (64, 4))
    solid = HalfSpace(E_STAR * (1 - 0.3**2), 0.3)
    p_mean = 1.3 * westergaard.full_contact_pressure(AMPLITUDE, WAVELENGTH, E_STAR)
    result = solve_hard_wall(surface, solid, p_mean)
    assert result.converged and result.area_fraction == 1.0
    x = np.arange(64) * surface.spacing[0]
    expected = westergaard.pressure_profile(x, p_mean, AMPLITUDE, WAVELENGTH, E_STAR)
    np.testing.assert_allclose(result.pressure, np.repeat(expected[:, None], 4, axis=1), rtol=1e-7)
    assert result.mean_pressure == pytest.approx(p_mean, rel=1e-12)
    np.testing.assert_allclose(result.gap, 0, atol=1e-8 * AMPLITUDE)


@pytest.mark.parametrize("fraction", [0.05, 0.1, 0.2, 0.5, 0.9])
def test_polonsky_keer_partial_contact_is_westergaard(fraction):
    """Contact edge within one grid spacing on each side (256 nodes per wavelength, SI Fig. S3a)."""
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (256, 2))
    p_mean = westergaard.mean_pressure(fraction, AMPLITUDE, WAVELENGTH, E_STAR)
    result = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean)
    assert result.converged
    nodes = np.count_nonzero(result.pressure[:, 0] > 0)
    assert abs(nodes - contact_nodes_exact(surface, p_mean)) <= 2
    assert result.area_fraction == pytest.approx(fraction, abs=2 / 256)
    assert np.all(result.gap > -1e-6 * AMPLITUDE)
    assert np.all(result.pressure >= 0)
    np.testing.assert_allclose(result.gap[result.pressure > 0], 0, atol=1e-6 * AMPLITUDE)


def test_polonsky_keer_sphere_is_hertz():
    """Paraboloid in a periodic cell (a/L = 0.1, 25 nodes per radius): area and approach."""
    period, n, radius = 1e-3, 256, 1e-3
    a = 0.1 * period
    load = hertz.force(a, radius, E_STAR)
    result = solve_hard_wall(sphere(radius, n, period), HalfSpace(E_STAR, 0.0), load / period**2)
    assert result.converged
    radius_from_area = np.sqrt(result.area_fraction * period**2 / np.pi)
    assert radius_from_area == pytest.approx(a, rel=0.01)
    apex = result.displacement[n // 2, n // 2] - result.displacement.mean()
    approach = apex + hertz.periodic_approach_offset(load, period, E_STAR)
    assert approach == pytest.approx(hertz.approach(a, radius), rel=0.003)
    # the pressure profile: node values against Hertz, away from the edge
    r = np.hypot(*np.meshgrid(*(np.arange(n) - n // 2,) * 2, indexing="ij")) * period / n
    core = r < 0.7 * a
    np.testing.assert_allclose(result.pressure[core], hertz.pressure_profile(r[core], a, radius, E_STAR), rtol=0.02)


def test_polonsky_keer_coated_sphere_matches_perriot_barthel():
    """Two independent methods for SI Fig. S3b at a/R = 0.2: FFT-BEM with the layered M_zz."""
    solid, radius = si_coated_solid(), 1e-3
    a = 0.2 * radius
    load = CoatedSphere(solid, radius).force(a)
    period, n = 8 * a, 256
    result = solve_hard_wall(sphere(radius, n, period), solid, load / period**2)
    assert result.converged
    assert np.sqrt(result.area_fraction * period**2 / np.pi) == pytest.approx(a, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("a_over_r", [0.1, 0.2, 0.3])
def test_polonsky_keer_coated_sphere_fine_mesh(a_over_r):
    """512^2 FFT-BEM (64 nodes per contact radius) within 0.5 % of Perriot-Barthel."""
    solid, radius = si_coated_solid(), 1e-3
    a = a_over_r * radius
    load = CoatedSphere(solid, radius).force(a)
    period, n = 8 * a, 512
    result = solve_hard_wall(sphere(radius, n, period), solid, load / period**2)
    assert result.converged
    assert np.sqrt(result.area_fraction * period**2 / np.pi) == pytest.approx(a, rel=0.005)


def test_compliance_grid_is_the_solid_compliance():
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (8, 6))
    solid = si_coated_solid()
    kernel = compliance_grid(solid, surface)
    assert kernel.shape == (8, 4) and kernel[0, 0] == 0
    assert kernel[1, 0] == pytest.approx(float(solid.compliance(2 * np.pi / WAVELENGTH)))


def test_polonsky_keer_rejects_bad_input():
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (8, 2))
    with pytest.raises(ValueError, match="mean_pressure"):
        solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), 0.0)
    with pytest.raises(ValueError, match="tol"):
        solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), 1.0, tol=-1.0)
    with pytest.raises(ValueError, match="max_iterations must be an integer >= 1, got 0"):
        solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), 1.0, max_iterations=0)
    with pytest.raises(TypeError, match="max_iterations"):
        solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), 1.0, max_iterations=2.5)


def test_polonsky_keer_reports_non_convergence():
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (64, 2))
    p_mean = westergaard.mean_pressure(0.3, AMPLITUDE, WAVELENGTH, E_STAR)
    with pytest.warns(ConvergenceWarning, match="max_iterations = 2"):
        result = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean, max_iterations=2)
    assert not result.converged and result.iterations == 2 and result.residual_history.shape == (2,)


def test_saturated_polonsky_keer_above_the_peak_is_the_elastic_solution():
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (64, 4))
    p_mean = westergaard.mean_pressure(0.5, AMPLITUDE, WAVELENGTH, E_STAR)
    elastic = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean, tol=1e-10)
    capped = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean, tol=1e-10, hardness=1.01 * elastic.pressure.max())
    assert capped.converged and not capped.plastic.any()
    np.testing.assert_allclose(capped.pressure, elastic.pressure, rtol=0, atol=1e-8 * p_mean)  # both to tol 1e-10


def test_saturated_polonsky_keer_caps_the_crest_and_keeps_the_load():
    """Cap at 80 % of the elastic peak: the crest saturates, the load and 0 <= p <= H hold, the gap
    is <= 0 under the cap (plastic) and 0 on the elastic contact."""
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (128, 2))
    p_mean = westergaard.mean_pressure(0.5, AMPLITUDE, WAVELENGTH, E_STAR)
    peak = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean).pressure.max()
    result = solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), p_mean, tol=1e-10, hardness=0.8 * peak)
    assert result.converged and result.plastic.any()
    assert result.mean_pressure == pytest.approx(p_mean, rel=1e-12)
    assert 0.0 <= result.pressure.min() and result.pressure.max() <= 0.8 * peak
    elastic = (result.pressure > 0) & ~result.plastic
    np.testing.assert_allclose(result.gap[elastic], 0, atol=1e-6 * AMPLITUDE)
    assert np.all(result.gap[result.plastic] < 1e-6 * AMPLITUDE)
    assert result.area_fraction > 0.5  # the flattened crest spreads the contact


@pytest.mark.parametrize("hardness", [1.0, 0.5])
def test_saturated_polonsky_keer_rejects_a_load_at_or_above_the_hardness(hardness):
    surface = sinusoid(AMPLITUDE, WAVELENGTH, (16, 2))
    with pytest.raises(ValueError, match="mean_pressure must be below the hardness"):
        solve_hard_wall(surface, HalfSpace(E_STAR, 0.0), 1.0, hardness=hardness)

"""Tests of persson.electro: Maxwell stress, dielectric stack, frequency model."""
import numpy as np
import pytest

from persson.electro import (
    VACUUM_PERMITTIVITY,
    DielectricLayer,
    Electroadhesion,
    crossover_frequency,
    electrical_thickness,
)

EPS0 = 8.8541878128e-12


def test_si_magnitudes():
    # docs/theory.md §3.1: sigma_max = 0.553 MPa at 100 V, h0 = 0.2 um (factor 1/4); E_max = 5e8 V/m.
    law = Electroadhesion(100.0, h0=0.2e-6, mode="ac")
    assert law.max_stress == pytest.approx(EPS0 * 100.0**2 / (4 * 0.2e-6**2), rel=1e-14)
    assert law.max_stress == pytest.approx(0.553e6, rel=1e-3)
    assert law.max_field == pytest.approx(5e8, rel=1e-14)
    assert Electroadhesion(400.0, h0=0.2e-6, mode="dc").max_stress == pytest.approx(17.7e6, rel=1e-3)


def test_dc_is_twice_ac_and_scales_with_voltage_squared():
    u = np.geomspace(1e-9, 1e-3, 7)
    ac = Electroadhesion(50.0, h0=1e-7, mode="ac")
    dc = Electroadhesion(50.0, h0=1e-7, mode="dc")
    np.testing.assert_allclose(dc.stress(u), 2 * ac.stress(u), rtol=1e-14)
    np.testing.assert_allclose(ac.with_voltage(100.0).stress(u), 4 * ac.stress(u), rtol=1e-14)
    assert np.all(Electroadhesion(0.0, h0=1e-7).stress(u) == 0)


def test_stack_is_sum_of_d_over_eps():
    layers = (DielectricLayer(0.8e-6, 4.0), DielectricLayer(1e-6, 2.0))
    assert electrical_thickness(layers) == pytest.approx(0.2e-6 + 0.5e-6, rel=1e-14, abs=0)
    law = Electroadhesion(10.0, dielectric_layers=layers)
    assert law.electrical_thickness == pytest.approx(0.7e-6, rel=1e-14, abs=0)


def test_frequency_limits_and_crossover():
    insulator = DielectricLayer(0.8e-6, 4.0)
    skin = DielectricLayer(20e-6, 100.0, conductivity=1e-6)
    assert crossover_frequency(skin) == pytest.approx(1e-6 / (2 * np.pi * EPS0 * 100), rel=1e-14)
    low = electrical_thickness((insulator, skin), frequency=1e-6)
    high = electrical_thickness((insulator, skin), frequency=1e12)
    assert low == pytest.approx(0.2e-6, rel=1e-6, abs=0)
    assert high == pytest.approx(0.2e-6 + 0.2e-6, rel=1e-6, abs=0)
    assert electrical_thickness((insulator, skin), frequency=None) == pytest.approx(0.2e-6, rel=1e-12, abs=0)
    assert electrical_thickness((insulator, skin), frequency=np.inf) == pytest.approx(0.4e-6, rel=1e-12, abs=0)
    # Stress at the crossover lies between the two limits.
    u = 1e-6
    s = [Electroadhesion(100, dielectric_layers=(insulator, skin), frequency=f).stress(u)
         for f in (1e-3, crossover_frequency(skin), 1e9)]
    assert s[0] > s[1] > s[2]


def test_phase_average_of_instantaneous_stress_is_ac_stress():
    # Independent route: average eps0 E(t)^2 / 2 over one period numerically.
    law = Electroadhesion(100.0, dielectric_layers=(DielectricLayer(0.8e-6, 4.0),
                                                    DielectricLayer(20e-6, 100.0, 1e-6)),
                          frequency=180.0, mode="ac")
    u = np.array([0.0, 1e-7, 1e-6, 1e-5])
    phases = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    mean = np.mean([law.at_phase(p).stress(u) for p in phases], axis=0)
    np.testing.assert_allclose(mean, law.stress(u), rtol=1e-10)


@pytest.mark.parametrize("frequency", [30.0, 300.0])
def test_instantaneous_stress_is_that_of_the_driven_circuit(frequency):
    """Second method: the stack as a circuit per unit area, integrated in time to its periodic state.

    Air gap and the insulating layer are capacitors (eps0/u, eps0 eps1/d1), the conducting layer a
    capacitor eps0 eps2/d2 in parallel with a conductance sigma2/d2, all in series with
    V0 cos(omega t).  The charge q on the gap is eps0 E; Kirchhoff: q = C_s (V - V2) with C_s the
    series capacitance of gap and insulator, and (C2 + C_s) dV2/dt = C_s dV/dt - G2 V2.  At 30 and
    300 Hz (the crossover is 180 Hz) the gap field lags the drive, which only the phase of the
    complex h0 carries."""
    from scipy.integrate import solve_ivp
    from persson.electro import VACUUM_PERMITTIVITY as eps0

    insulator, conductor = DielectricLayer(0.8e-6, 4.0), DielectricLayer(20e-6, 100.0, 1e-6)
    law = Electroadhesion(100.0, dielectric_layers=(insulator, conductor), frequency=frequency, mode="ac")
    omega = 2 * np.pi * frequency
    for u in (1e-7, 1e-6):
        series = 1.0 / (u / eps0 + insulator.thickness / (eps0 * insulator.permittivity))
        c2 = eps0 * conductor.permittivity / conductor.thickness
        g2 = conductor.conductivity / conductor.thickness
        drive_rate = lambda t: -law.voltage * omega * np.sin(omega * t)
        periods = 60  # many RC times (about 1 ms) at both frequencies: the start has died out
        end = periods * 2 * np.pi / omega
        phases = np.linspace(0.0, 2 * np.pi, 13)
        times = end + phases / omega
        solution = solve_ivp(lambda t, v: (series * drive_rate(t) - g2 * v) / (c2 + series), (0.0, times[-1]),
                             [0.0], t_eval=times, rtol=1e-11, atol=1e-12, method="DOP853")
        field = series * (law.voltage * np.cos(omega * times) - solution.y[0]) / eps0
        expected = 0.5 * eps0 * field ** 2
        ours = np.array([law.at_phase(phase).stress(u) for phase in phases])
        np.testing.assert_allclose(ours, expected, rtol=1e-6, atol=1e-9 * expected.max())


def test_derivative_and_inverses():
    law = Electroadhesion(100.0, h0=0.3e-6 - 0.1e-6j)
    u = np.geomspace(1e-9, 1e-4, 9)
    step = u * 1e-6
    fd = (law.stress(u + step) - law.stress(u - step)) / (2 * step)
    np.testing.assert_allclose(law.stress_derivative(u), fd, rtol=1e-6)
    np.testing.assert_allclose(law.separation_at_stress(law.stress(u)), u, rtol=1e-8)
    np.testing.assert_allclose(law.separation_at_field(law.field(u)), u, rtol=1e-8)
    assert np.isnan(law.separation_at_stress(2 * law.max_stress))
    assert np.isnan(law.separation_at_field(-1.0))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(voltage=np.nan, h0=1e-7), "voltage"),
        (dict(voltage=np.inf, h0=1e-7), "voltage"),
        (dict(voltage=10.0, h0=0.0), "h0"),
        (dict(voltage=10.0, h0=-1e-7), "h0"),
        (dict(voltage=10.0), "h0"),
        (dict(voltage=10.0, h0=1e-7, mode="rms"), "mode"),
        (dict(voltage=10.0, h0=1e-7, frequency=-1.0), "frequency"),
    ],
)
def test_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Electroadhesion(**kwargs)


@pytest.mark.parametrize(
    "args, name",
    [((0.0, 4.0), "thickness"), ((1e-6, -1.0), "permittivity"), ((1e-6, 4.0, -1.0), "conductivity")],
)
def test_bad_layer(args, name):
    with pytest.raises(ValueError, match=name):
        DielectricLayer(*args)


def test_empty_stack():
    with pytest.raises(ValueError, match="dielectric_layers"):
        electrical_thickness(())


def test_vacuum_permittivity_constant():
    assert VACUUM_PERMITTIVITY == EPS0

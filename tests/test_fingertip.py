"""The two-scale fingertip (fingercontact.fingertip) and its macro solver (bem.free_contact).

Independent references: Hertz (bem.reference.hertz) for a smooth paraboloid on a half-space,
Perriot-Barthel's integral equation (bem.reference.CoatedSphere) on the layered skin, the
interface law's own net stress (persson.InterfaceLaw) at the solved gaps, the Maxwell stress's V^2
scaling, and a second grid spacing.  The resolved check (one RMD run resolving the fingertip and
its roughness) and the spacing and trend tables are slow.
"""
import numpy as np
import pytest

import persson
from bem.free_boundary import FreeBoundaryKernel
from bem.free_contact import paraboloid, solve_hard_wall, solve_interface
from bem.reference import CoatedSphere, hertz
from fingercontact.fingertip import COLUMNS, Fingertip
from persson import presets

RADIUS = 8e-3
HALF_SPACE = persson.HalfSpace(0.1e6, 0.49)


@pytest.fixture(scope="module")
def fingertip():
    """The default two-scale fingertip on a small grid (64 nodes at the REV cell)."""
    return Fingertip(presets.calibrated_psd(), presets.finger_skin(),
                     presets.frequency_electroadhesion(100.0, frequency=125.0), grid=64, max_force=0.5)


def test_hertz_on_a_half_space():
    force = 0.5
    tip = Fingertip(None, HALF_SPACE, radius=RADIUS, grid=64, max_force=force)
    contact = tip.contact(force)
    state = contact.state
    a = hertz.contact_radius(force, RADIUS, HALF_SPACE.reduced_modulus)
    assert state.converged and state.force == pytest.approx(force, rel=1e-12)
    # a / dx = 21: the collocation errors are O((dx / a)^2), measured 6e-5 (approach) and 4e-4 (peak)
    assert state.approach == pytest.approx(hertz.approach(a, RADIUS), rel=5e-4)
    peak = hertz.pressure_profile(0.0, a, RADIUS, HALF_SPACE.reduced_modulus)
    assert state.repulsive_pressure.max() == pytest.approx(peak, rel=2e-3)
    # the node count carries the ragged edge: one node spacing of radius at most
    assert contact.apparent_contact_radius == pytest.approx(a, abs=tip.node_spacing)
    profile = contact.profile()
    inside = profile["radius_m"] < 0.8 * a
    expected = hertz.pressure_profile(profile["radius_m"][inside].to_numpy(), a, RADIUS, HALF_SPACE.reduced_modulus)
    np.testing.assert_allclose(profile["nominal_pressure_pa"][inside], expected, rtol=1e-2)


def test_perriot_barthel_on_the_layered_skin():
    force = 0.5
    skin = presets.finger_skin()
    tip = Fingertip(None, skin, radius=RADIUS, grid=64, max_force=force)
    state = tip.contact(force).state
    sphere = CoatedSphere(skin, RADIUS)
    solution = sphere.solve(sphere.contact_radius(force))
    assert state.converged
    # a / dx = 8.3 on this grid; measured 6e-5
    assert state.approach == pytest.approx(solution.approach, rel=5e-4)


def test_the_macro_solution_satisfies_the_interface_law(fingertip):
    """At every node the gap u, the approach and the displacement close u = h - delta + G * (p_rep - sigma_att),
    with the law's own stresses at u, and the net force is F_N."""
    contact = fingertip.contact(0.5, 100.0)
    state, law = contact.state, fingertip.interface(100.0)
    assert state.converged
    np.testing.assert_allclose(state.repulsive_pressure, law.stress(state.gap), rtol=1e-12)
    np.testing.assert_allclose(state.attraction, law.attraction_stress(state.gap), rtol=1e-12)
    assert state.force == pytest.approx(0.5, rel=1e-8)
    gap = fingertip.profile - state.approach + fingertip.kernel.convolve(state.net_pressure)
    stiffness = np.abs(law.stress_derivative(state.gap)) + np.abs(law.attraction.stress_derivative(state.gap))
    assert np.max(np.abs(gap - state.gap) * stiffness) < 1e-8 * state.net_pressure.max()
    np.testing.assert_allclose(contact.area_fraction, law.area_fraction(state.gap), rtol=1e-12)


def test_a_300_v_contact_converges_to_an_equilibrium_of_the_law(fingertip):
    """At the top of the haptics range (300 V, 125 Hz) the net law has a deep tensile minimum (the
    attraction exceeds the repulsion over a few um of gap): the solve converges, the net force is F_N,
    the stresses are the law's own at the solved gaps, and u = h - delta + G * (p_rep - sigma_att)."""
    contact = fingertip.contact(0.5, 300.0, 125.0)
    state, law = contact.state, fingertip.interface(300.0, 125.0)
    assert state.converged and contact.route == "smooth contact"
    assert float(np.min(law.net_stress(np.geomspace(1e-7, 1e-4, 400)))) < -1e4  # measured -1.3e5 Pa
    assert state.force == pytest.approx(0.5, rel=1e-8)
    assert state.attractive_force > 0.5  # the attraction exceeds the load: measured 10 N
    np.testing.assert_allclose(state.repulsive_pressure, law.stress(state.gap), rtol=1e-12)
    np.testing.assert_allclose(state.attraction, law.attraction_stress(state.gap), rtol=1e-12)
    gap = fingertip.profile - state.approach + fingertip.kernel.convolve(state.net_pressure)
    stiffness = np.abs(law.stress_derivative(state.gap)) + np.abs(law.attraction.stress_derivative(state.gap))
    assert np.max(np.abs(gap - state.gap) * stiffness) < 1e-8 * state.net_pressure.max()
    assert np.isfinite(state.energy)


def test_the_300_v_state_is_the_end_of_a_voltage_continuation(fingertip):
    """The voltage raised from 0 V at fixed force in equal steps of V^2, each step warm-started from the
    one before (the continuation a contact falls back on, CONTINUATION_STEPS), ends in the state the
    solve from the smooth contact reaches directly: the same real area, electrostatic force and energy
    (measured: equal to 1e-9)."""
    from fingercontact.fingertip import START_TOLERANCE

    direct = fingertip.contact(0.5, 300.0, 125.0)
    tried = []
    state = fingertip._continuation(0.5, 300.0, 125.0, fingertip.smooth_contact(0.5, START_TOLERANCE), tried)
    assert state.converged and tried[-1][0].startswith("voltage continuation")
    law = fingertip.interface(300.0, 125.0)
    assert float(np.sum(law.area_fraction(state.gap))) == pytest.approx(float(np.sum(direct.area_fraction)), rel=1e-6)
    assert state.attractive_force == pytest.approx(direct.state.attractive_force, rel=1e-6)
    assert state.energy == pytest.approx(direct.state.energy, rel=1e-9)


def test_a_soft_finger_at_100_v_converges():
    """A 1 MPa half-space at 100 V: the REV's attraction at contact exceeds the largest pressure of its
    table, so the repulsion must diverge as the mean gap closes (the power-law barrier of
    persson.interface_law); the contact converges and balances the force."""
    tip = Fingertip(presets.calibrated_psd(), persson.HalfSpace(1e6, 0.49),
                    presets.frequency_electroadhesion(100.0, frequency=125.0), grid=64, max_force=1.0)
    law = tip.interface(100.0, 125.0)
    assert law.attraction_stress(0.0) > law.tables.highest
    contact = tip.contact(1.0, 100.0, 125.0)
    assert contact.state.converged
    assert contact.state.force == pytest.approx(1.0, rel=1e-8)
    assert np.all(contact.area_fraction <= 1.0)


def test_a_stiff_interface_tends_to_the_smooth_contact(fingertip):
    """The REV's gaps vary by a few um while the fingertip indents by mm: the nominal pressure is that of
    the smooth (hard-wall) contact up to the interface's compliance (measured: pressure-weighted rms
    radii within 0.4 %), and the approach is smaller by the REV's mean gap over the contact, between the
    law's gaps at the smooth contact's peak pressure and at a tenth of its mean (measured 2.8 um)."""
    smooth = fingertip.smooth_contact(0.5)
    rough = fingertip.contact(0.5, 0.0, start=smooth).state
    axis = (np.arange(fingertip.grid) - (fingertip.grid - 1) / 2) * fingertip.node_spacing
    squared = np.add.outer(axis**2, axis**2)

    def rms_radius(state):
        return np.sqrt(np.sum(state.net_pressure * squared) / np.sum(state.net_pressure))

    assert rms_radius(rough) == pytest.approx(rms_radius(smooth), rel=1e-2)
    law = fingertip.interface(0.0)
    mean_pressure = 0.5 / (np.count_nonzero(smooth.repulsive_pressure) * smooth.cell_area)
    shift = smooth.approach - rough.approach
    assert law.separation(smooth.repulsive_pressure.max()) < shift < law.separation(0.1 * mean_pressure)


def test_electrostatic_force_grows_as_the_voltage_squared_at_low_voltage(fingertip):
    low, high = fingertip.contact(0.5, 5.0), fingertip.contact(0.5, 10.0)
    # at 5-10 V the attraction barely changes the contact (A_r within 1e-3), so F_e ~ V^2
    assert high.real_contact_area == pytest.approx(low.real_contact_area, rel=2e-2)
    assert high.state.attractive_force / low.state.attractive_force == pytest.approx(4.0, rel=2e-2)


def test_the_answers_do_not_depend_on_the_spacing():
    """The same fingertip at a node spacing of one and of two REV cells (the grid covering the same extent):
    measured A_r within 1e-5 and F_e within 7e-4 of each other (at three cells F_e moves by 6e-3: the
    apparent contact is then six nodes across its radius)."""
    law = presets.frequency_electroadhesion(100.0, frequency=125.0)
    cell = 2 * np.pi / presets.calibrated_psd().q_min
    tables = [Fingertip(presets.calibrated_psd(), presets.finger_skin(), law, grid=grid, spacing=spacing * cell,
                        max_force=0.5).solve(0.5, 100.0) for grid, spacing in ((128, 1.0), (64, 2.0))]
    fine, coarse = tables
    for column in ("real_contact_area_m2", "electrostatic_force_n", "friction_force_n"):
        assert coarse[column].iloc[0] == pytest.approx(fine[column].iloc[0], rel=2e-3), column


def test_anchor_trends_on_a_homogeneous_finger():
    """On a homogeneous finger (Hertz-like: the mean contact pressure grows with F_N) the friction
    coefficient falls with the normal force and the relative gain of the voltage is largest at the
    smallest force, as Hess & Forsbach (2020) report; the layered skin's stiff stratum corneum plate
    makes the mean pressure fall with F_N instead (the fingertip figure and the benchmark show it)."""
    tip = Fingertip(presets.calibrated_psd(), persson.HalfSpace(10e6, 0.49),
                    presets.frequency_electroadhesion(100.0, frequency=125.0), grid=64, max_force=2.0)
    table = tip.sweep([0.3, 1.0, 2.0], [0.0, 100.0])
    assert table["converged"].all()
    on = table[table["voltage_v"] == 100.0]
    assert np.all(np.diff(on["enhancement"].to_numpy()) < 0)  # measured 1.40, 1.29, 1.23
    assert np.all(np.diff(on["friction_coefficient"].to_numpy()) < 0)
    assert np.all(on["enhancement"].to_numpy() > 1.0)


def test_sweep_columns_and_enhancement(fingertip):
    table = fingertip.sweep([0.2, 0.5], [0.0, 100.0])
    assert list(table.columns) == list(COLUMNS)
    assert len(table) == 4 and table["converged"].all()
    off = table[table["voltage_v"] == 0.0]
    on = table[table["voltage_v"] == 100.0]
    np.testing.assert_allclose(off["enhancement"], 1.0)
    assert np.all(on["enhancement"].to_numpy() > 1.0)
    np.testing.assert_allclose(table["friction_force_n"], presets_shear() * table["real_contact_area_m2"], rtol=1e-12)
    np.testing.assert_allclose(table["friction_coefficient"], table["friction_force_n"] / table["normal_force_n"])
    np.testing.assert_allclose(on["enhancement"].to_numpy(),
                               on["friction_force_n"].to_numpy() / off["friction_force_n"].to_numpy())


def presets_shear():
    from fingercontact.fingertip import SHEAR_STRENGTH
    return SHEAR_STRENGTH


def test_bad_inputs_name_the_parameter(fingertip):
    with pytest.raises(ValueError, match="normal_force"):
        fingertip.solve(-0.1)
    with pytest.raises(ValueError, match="max_force"):
        fingertip.solve(1.0)
    with pytest.raises(ValueError, match="radius"):
        Fingertip(presets.calibrated_psd(), presets.finger_skin(), radius=50e-6)
    with pytest.raises(ValueError, match="spacing"):
        Fingertip(presets.calibrated_psd(), presets.finger_skin(), spacing=20e-6)
    with pytest.raises(ValueError, match="law"):
        Fingertip(presets.calibrated_psd(), presets.finger_skin(), grid=32, max_force=0.5).solve(0.5, 100.0)
    with pytest.raises(ValueError, match="psd"):
        Fingertip(None, presets.finger_skin(), presets.finger_electroadhesion(100.0), grid=32).solve(0.5, 100.0)
    with pytest.raises(ValueError, match="voltage"):
        fingertip.solve(0.5, -10.0)
    with pytest.raises(ValueError, match="grid"):
        Fingertip(None, HALF_SPACE, grid=8)


def test_free_contact_solvers_refuse_bad_input():
    kernel = FreeBoundaryKernel.from_solid(HALF_SPACE, (16, 16), 1e-4)
    profile = paraboloid((16, 16), 1e-4, RADIUS)
    with pytest.raises(ValueError, match="force"):
        solve_hard_wall(kernel, profile, 0.0)
    with pytest.raises(ValueError, match="profile"):
        solve_hard_wall(kernel, profile[:8], 0.1)
    with pytest.raises(TypeError, match="interaction"):
        solve_interface(kernel, profile, 0.1, interaction=1.0)
    with pytest.raises(TypeError, match="kernel"):
        solve_hard_wall("kernel", profile, 0.1)


def test_cli_prints_and_writes_the_sweep(tmp_path, capsys):
    from fingercontact.cli import main

    status = main(["fingertip", "--force", "0.2N,300mN", "--voltage", "0,100", "--frequency", "125", "--grid", "32",
                   "--output", str(tmp_path)])
    assert status == 0
    printed = capsys.readouterr().out
    assert "normal_force_n" in printed and "enhancement" in printed
    import pandas as pd

    table = pd.read_csv(tmp_path / "fingertip.csv")
    assert list(table.columns) == list(COLUMNS)
    np.testing.assert_allclose(sorted(set(table["normal_force_n"])), [0.2, 0.3])
    assert set(table["voltage_v"]) == {0.0, 100.0}
    profile = pd.read_csv(tmp_path / "profile.csv")
    assert {"radius_m", "nominal_pressure_pa", "area_fraction", "voltage_v"} <= set(profile.columns)


def test_cli_takes_the_spectrum_of_a_surface_file(tmp_path, capsys):
    import warnings

    from bem.surface import random_surface
    from fingercontact.cli import main

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        surface = random_surface(presets.calibrated_psd(), 64, 2 * np.pi / presets.calibrated_psd().q_min, 7)
    path = tmp_path / "skin.npy"
    np.save(path, surface.heights * 1e6)
    status = main(["fingertip", "--force", "0.3N", "--voltage", "0", "--grid", "32", "--surface", str(path),
                   "--size", "100um", "--unit", "um"])
    assert status == 0
    assert "REV cell" in capsys.readouterr().out


@pytest.mark.parametrize("arguments, name", [
    (["--force", "-1N"], "force"), (["--force", "1kg"], "force"), (["--voltage", "-5"], "voltage"),
    (["--radius", "50um"], "radius"), (["--grid", "4"], "grid"),
])
def test_cli_bad_input_exits_2_naming_the_parameter(arguments, name, capsys):
    from fingercontact.cli import main

    assert main(["fingertip", *arguments]) == 2
    assert name in capsys.readouterr().err


@pytest.mark.slow
def test_resolved_check_one_bem_run_resolving_fingertip_and_roughness():
    """One periodic RMD run resolving both scales against the two-scale model, at 0 V and 50 V (dc).

    A paraboloid of R = 1 mm of the stratum-corneum half-space with a narrow band of roughness
    (H = 0.8, wavelengths 1.25-5 um, h_rms = 0.1 um, rms slope 0.23) on a 1024^2 cell of 256 um
    (0.25 um spacing: five nodes per shortest wavelength; the cell is twice the Hertz contact
    diameter), hard wall, load control at the Hertz force of a 60 um contact radius.  The
    two-scale model puts the same spectrum's mean field (REV cell 5 um, twelve across the contact
    radius) on the same paraboloid.  Measured BEM / two-scale: A_r 1.08 (0 V) and 1.07 (50 V), F_e
    0.98 (50 V); within the mean field's own error against the BEM (the agreement table: area
    ratios 0.75-1.05).  Bound: within 25 %.
    """
    import warnings

    import bem

    solid = presets.stratum_corneum_halfspace()
    q0 = 2 * np.pi / 5e-6
    psd = persson.SelfAffinePSD(hurst=0.8, q_rolloff=q0, q_min=q0, q_cutoff=4 * q0, h_rms=0.1e-6)
    radius, nodes, cell = 1e-3, 1024, 256e-6
    force = hertz.force(60e-6, radius, solid.reduced_modulus)
    law = presets.finger_electroadhesion(50.0, mode="dc")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rough = bem.random_surface(psd, nodes, cell, rng=3)
    surface = bem.Surface(rough.heights + bem.sphere(radius, nodes, cell).heights, cell)
    resolved = {}
    for voltage, electroadhesion in ((0.0, None), (50.0, law)):
        state = bem.RMDSolver(surface, solid, attraction=electroadhesion).solve_pressure(
            force / cell**2, tol=1e-6, max_steps=20000, raise_on_failure=True)
        resolved[voltage] = (state.area_fraction * cell**2, float(np.mean(state.adhesive_stress)) * cell**2)
    tip = Fingertip(psd, solid, law, radius=radius, grid=64, max_force=force)
    assert tip.node_spacing == pytest.approx(tip.cell)
    table = tip.sweep([force], [0.0, 50.0])
    assert table["converged"].all()
    for (voltage, (area, attraction)), row in zip(sorted(resolved.items()), table.itertuples()):
        print(f"{voltage:g} V: A_r BEM {area:.4g} m^2, two-scale {row.real_contact_area_m2:.4g} m^2 "
              f"(ratio {area / row.real_contact_area_m2:.3f}); F_e BEM {attraction:.4g} N, two-scale "
              f"{row.electrostatic_force_n:.4g} N")
        assert area / row.real_contact_area_m2 == pytest.approx(1.0, abs=0.25)
        if voltage > 0:
            assert attraction / row.electrostatic_force_n == pytest.approx(1.0, abs=0.25)


class _StiffnessFreeLaw:
    """A repulsion of constant stress (Pa): no node has stiffness, so no Newton system can be built."""

    level = 1e3

    def stress(self, u):
        return np.full_like(np.asarray(u, dtype=float), self.level)

    def stress_derivative(self, u):
        return np.zeros_like(np.asarray(u, dtype=float))

    def potential(self, u):
        return -self.level * np.asarray(u, dtype=float)


def test_a_law_without_stiffness_stops_unconverged_with_its_diagnostics():
    """Where no node has stiffness left the solve stops with converged False, a warning and its residual
    history, instead of failing on an empty Newton system."""
    from bem.state import ConvergenceWarning
    kernel = FreeBoundaryKernel.from_solid(HALF_SPACE, (16, 16), 1e-4)
    profile = paraboloid((16, 16), 1e-4, RADIUS)
    with pytest.warns(ConvergenceWarning, match="no stiffness left"):
        state = solve_interface(kernel, profile, 0.1, interaction=_StiffnessFreeLaw())
    assert not state.converged
    assert len(state.residual_history) >= 1 and state.residual_history[-1] >= 1e-8

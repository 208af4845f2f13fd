"""The contact-rule seam (bem.rules) and the control modes (bem.control).

"A new non-smooth law is one file": :class:`OffsetWall` below is a complete contact law, a hard
wall at the separation ``u = d`` instead of 0, written only against the documented
:class:`bem.rules.ContactRule` protocol.  It is checked against an independent method, the
Polonsky-Keer CG reference (bem.reference.polonsky_keer): the contact pressure is the hard-wall
one, and every separation is the hard-wall separation plus ``d``.
"""
from dataclasses import dataclass

import numpy as np
import pytest

from bem.control import DisplacementControl, LoadControl
from bem.interactions import HardWall, LennardJonesWall, contact_rule
from bem.kernel import SpectralKernel
from bem.reference.polonsky_keer import solve_hard_wall
from bem.rules import ContactRule, Evaluation, HardWallRule, SmoothWallRule, stop_nodes
from bem.solver import RMDSolver
from bem.surface import random_surface
from persson.solids import HalfSpace
from persson.spectrum import SelfAffinePSD

SKIN = HalfSpace(40e6, 0.49)
CELL = 1e-3
N = 64


# --- the toy law: one file's worth of code ------------------------------------------------------

@dataclass(frozen=True)
class OffsetWall:
    """Rigid wall at the separation ``offset`` (m): ``u >= offset``, ``p >= 0``, ``(u - offset) p = 0``."""

    offset: float

    def rule(self, kernel, hardness, dtype):
        if hardness is not None:
            raise ValueError("hardness: the offset wall is elastic only")
        return OffsetWallRule(self.offset, kernel, dtype)


class OffsetWallRule:
    """The hard-wall projection at ``g = offset``: free above it, held at it, released under tension."""

    def __init__(self, offset, kernel, dtype):
        self.floor = offset
        self._backend, self._dtype = kernel.backend, dtype

    def initial_gap(self, gap):
        return np.maximum(gap, self.floor, out=gap)

    def evaluate(self, gap, demand, control, guess, free_weights):
        guess = control.sorting_pressure(guess)
        free = (gap > self.floor) | (demand < -guess)
        force = control.force_offset - demand
        external = control.balance(force, free, free_weights, guess, self._backend)
        force *= free
        return Evaluation(force.astype(self._dtype), free, free, self._backend.vdot(force, force), external)

    def settle(self, gap, momentum, velocity, evaluation, demand):
        return stop_nodes(np.flatnonzero(gap < self.floor), self.floor, gap, momentum, velocity)

    def separation(self, gap):
        return np.maximum(gap, self.floor)

    def contact_stress(self, gap, pressure):
        return np.where(gap <= self.floor, np.maximum(pressure, 0.0), 0.0), np.zeros(gap.shape, dtype=bool)

    def contact_mask(self, separation, stress):
        return stress > 0


# --- tests ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def rough():
    psd = SelfAffinePSD(hurst=0.8, q_rolloff=4 * np.pi / CELL, q_cutoff=N * np.pi / CELL / 2,
                        q_min=2 * np.pi / CELL, rms_slope=0.5)
    return random_surface(psd, N, CELL, rng=5)


def test_toy_offset_wall_matches_polonsky_keer_shifted(rough):
    offset = 0.3 * rough.rms_height()
    load = 0.05 * SKIN.reduced_modulus * rough.rms_slope()
    reference = solve_hard_wall(rough, SKIN, load, tol=1e-10)
    state = RMDSolver(rough, SKIN, interaction=OffsetWall(offset)).solve_pressure(load, tol=1e-8)
    assert reference.converged and state.converged
    assert abs(state.area_fraction - reference.area_fraction) <= 2 / N**2
    difference = np.linalg.norm(state.contact_pressure - reference.pressure) / np.linalg.norm(reference.pressure)
    assert difference < 1e-3
    assert np.max(np.abs(state.separation - (reference.gap + offset))) < 1e-3 * rough.rms_height()
    assert state.mean_separation == pytest.approx(reference.mean_separation + offset, rel=1e-3)
    assert state.separation.min() == pytest.approx(offset, rel=1e-12)


def test_toy_offset_wall_under_displacement_control_is_the_shifted_hard_wall(rough):
    offset = 0.2 * rough.rms_height()
    mean_separation = 0.6 * rough.rms_height()
    toy = RMDSolver(rough, SKIN, interaction=OffsetWall(offset)).solve(mean_separation, tol=1e-9)
    wall = RMDSolver(rough, SKIN).solve(mean_separation - offset, tol=1e-9)
    assert toy.converged and wall.converged
    np.testing.assert_array_equal(toy.contact, wall.contact)
    assert toy.mean_pressure == pytest.approx(wall.mean_pressure, rel=1e-6)
    np.testing.assert_allclose(toy.separation, wall.separation + offset, rtol=0, atol=1e-6 * rough.rms_height())


def test_toy_law_refusing_hardness_names_it(rough):
    with pytest.raises(ValueError, match="hardness"):
        RMDSolver(rough, SKIN, interaction=OffsetWall(1e-7), hardness=1e6)


@pytest.mark.parametrize("law, expected", [(HardWall(), HardWallRule), (LennardJonesWall(), SmoothWallRule)])
def test_each_law_builds_its_rule(law, expected):
    kernel = SpectralKernel.from_solid(SKIN, (16, 16), (CELL, CELL))
    rule = contact_rule(law, kernel, None, np.float32)
    assert type(rule) is expected and isinstance(rule, ContactRule)
    assert rule.floor == 0.0


def test_plug_in_law_without_rule_gets_the_smooth_rule():
    class Power:
        def stress(self, u):
            return 1e6 * (1e-8 / np.asarray(u, dtype=float)) ** 6

        def stress_derivative(self, u):
            return -6.0 * self.stress(u) / np.asarray(u, dtype=float)

    kernel = SpectralKernel.from_solid(SKIN, (16, 16), (CELL, CELL))
    rule = contact_rule(Power(), kernel, 2e6, np.float64)
    assert isinstance(rule, SmoothWallRule)
    assert Power().stress(rule.floor) == pytest.approx(2e6, rel=1e-12)  # the plastic separation u_pl


def test_control_modes_name_their_parameter():
    assert LoadControl(2.0).target == 2.0 and LoadControl(2.0).name == "pressure"
    assert DisplacementControl(1e-6).target == 1e-6 and DisplacementControl(1e-6).name == "separation"
    with pytest.raises(ValueError, match="mean_pressure"):
        LoadControl(-1.0)
    with pytest.raises(ValueError, match="mean_separation"):
        DisplacementControl(0.0)


def test_state_records_the_control_mode(rough):
    solver = RMDSolver(rough, SKIN)
    load = 0.05 * SKIN.reduced_modulus * rough.rms_slope()
    assert solver.solve_pressure(load).parameters["control"] == "pressure"
    state = solver.solve(rough.rms_height())
    assert state.parameters["control"] == "separation" and state.parameters["target"] == rough.rms_height()

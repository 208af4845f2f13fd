"""The RMD rule of a smooth repulsive law ``sigma_c(u)`` (SI eq. A4): explicit where soft, node by node where stiff.

Built for :class:`bem.interactions.LennardJonesWall` and for any plug-in law with ``stress(u)``
and ``stress_derivative(u)``; see :class:`bem.rules.ContactRule` and docs/theory.md §6.
"""
from __future__ import annotations

import numpy as np
from scipy import optimize

from .base import Evaluation, PlasticCap, force_buffers, stop_nodes

__all__ = ["CONTACT_STRESS_FRACTION", "REACH_FRACTION", "STIFF_WALL_FACTOR", "SEARCH_RANGE", "SmoothWallRule", "scalar_inverse"]

CONTACT_STRESS_FRACTION = 1e-3
"""Contact criterion of a smooth law: a node is in contact where ``sigma_c(u)`` exceeds this
fraction of the largest contact stress in the cell.  For the Lennard-Jones wall this is
``u < 10^(1/3) u_min ~ 2.15 u_min`` (``u_min`` the separation of the most loaded node), i.e. the
the usual ``u < 1.5 u0`` (docs/theory.md §6) when the most loaded node sits at ``0.7 u0`` (contact stresses
of order ``8 dgamma / (3 u0)``, the skin case); unlike a fixed multiple of ``u0`` it stays
insensitive when the contact stresses are far below or above the wall prefactor."""

STIFF_WALL_FACTOR = 3.0
"""A smooth law stiffer than this times the stiffest elastic mode is solved node by node."""

REACH_FRACTION = 1e-14
"""A smooth law is taken as zero where its stress is below this fraction of its stress at the
held-region boundary (relative to any realistic pressure scale, below double precision)."""


SEARCH_RANGE = (1e-18, 1.0)
"""Separations (m) within which :func:`scalar_inverse` brackets its root (the bracket search is capped)."""


def scalar_inverse(function, target: float, what: str) -> float:
    """The ``u > 0`` (m) where a positive, decreasing ``function(u)`` equals ``target``.

    The bracket is searched by halving and doubling from 1 nm within :data:`SEARCH_RANGE`.

    Raises
    ------
    ValueError
        Starting with ``what`` (e.g. ``"interaction: stress"``) when ``function`` does not cross
        ``target`` in :data:`SEARCH_RANGE` or is not finite and positive at a bracket point.
    """
    smallest, largest = SEARCH_RANGE

    def value(u):
        result = function(u)
        if not (np.isfinite(result) and result > 0):
            raise ValueError(f"{what} must be finite and > 0, got {result!r} at u = {u:.3g} m")
        return result

    low = high = 1e-9
    while value(low) < target:
        low *= 0.5
        if low < smallest:
            raise ValueError(f"{what} stays below {target:.3g} down to u = {smallest:.0e} m (a law this soft "
                             "cannot be bracketed; check its units)")
    while value(high) > target:
        high *= 2.0
        if high > largest:
            raise ValueError(f"{what} stays above {target:.3g} up to u = {largest:.0e} m (a law this long-ranged "
                             "cannot be bracketed; check its units)")
    return float(optimize.brentq(lambda u: np.log(value(u) / target), low, high,
                                 xtol=1e-14 * low, rtol=4.0 * np.finfo(float).eps))


class SmoothWallRule:
    """A smooth contact law: explicit where soft, solved node by node where stiff.

    Node sets from the gap: ``g < u_pl`` plastic (only with a hardness), ``u_pl <= g < g_stiff``
    held (the law is stiffer than ``STIFF_WALL_FACTOR`` times the stiffest elastic mode),
    ``g >= g_stiff`` free.  The law is evaluated only below its reach ``g_reach``, where its
    stress has fallen to ``REACH_FRACTION`` of ``sigma_c(g_stiff)``; beyond it counts as zero.

    Parameters
    ----------
    law : object with ``stress(u)`` and ``stress_derivative(u)``
        Positive, strictly decreasing contact stress (Pa) of the separation (m) and its derivative (Pa/m).
    kernel : bem.kernel.SpectralKernel
        Grid shape, the stiffest elastic mode (Pa/m) and the array backend.
    hardness : float or None
        ``p_pl`` in Pa, or None (elastic).
    work_dtype : numpy dtype
        dtype of the returned force (float32 in mixed precision).
    """

    def __init__(self, law, kernel, hardness: float | None, work_dtype=np.float64):
        self.law = law
        self.cap = PlasticCap(hardness)
        self._backend = backend = kernel.backend
        shape = kernel.shape
        self._force, self._work_force, self._free = force_buffers(backend, shape, work_dtype)
        self._dynamic = backend.empty(shape, bool)
        threshold = STIFF_WALL_FACTOR * kernel.max_stiffness

        def stress(u):
            return float(law.stress(u))

        self.stiff_gap = scalar_inverse(lambda u: -float(law.stress_derivative(u)), threshold,
                                        "interaction: -stress_derivative(u) (Pa/m)")
        stiff_stress = stress(self.stiff_gap)
        self.release_stress = 0.5 * stiff_stress
        self.reach = scalar_inverse(stress, REACH_FRACTION * stiff_stress, "interaction: stress(u) (Pa)")
        self.floor = scalar_inverse(stress, hardness, "interaction: stress(u) (Pa)") if self.cap.active else 0.0
        # lowest start / landing gap: u_pl with a hardness, else half the held region's boundary
        self.landing = self.floor if self.cap.active else 0.5 * self.stiff_gap

    def inverse(self, stress: np.ndarray, start: np.ndarray) -> np.ndarray:
        """Separation (m) carrying ``stress`` (Pa): one Newton step on ``log sigma`` vs ``log u``."""
        current = self.law.stress(start)
        slope = start * self.law.stress_derivative(start) / current  # d log sigma / d log u
        return start * np.exp(np.log(stress / current) / slope)

    def initial_gap(self, gap: np.ndarray) -> np.ndarray:
        return np.maximum(gap, self.landing, out=gap)

    def evaluate(self, gap, demand, control, guess, free_weights) -> Evaluation:
        """As :meth:`bem.rules.ContactRule.evaluate`; held nodes are listed (flat indices) for :meth:`settle`."""
        flat = gap.ravel()
        near = np.flatnonzero(flat < self.reach)
        near_gap = flat[near]
        near_stress = self.law.stress(np.maximum(near_gap, self.floor))
        near_held = near_gap < self.stiff_gap
        still = near[near_held]  # held and plastic nodes: their separation does not move with g
        if self.cap.active:
            near_plastic = near_gap < self.floor
            self.cap.saturate(near_stress, near_plastic)
            near_held &= ~near_plastic
        held = near[near_held]
        imbalance = self._force
        imbalance.fill(0.0)
        imbalance.ravel()[near] = near_stress
        imbalance -= demand
        imbalance += control.force_offset
        free = self._free
        free.fill(True)
        free.ravel()[still] = False
        external_pressure = control.balance(imbalance, free, free_weights, guess, self._backend)
        residual_sq = self._backend.vdot(imbalance, imbalance)
        dynamic = self._dynamic
        dynamic.fill(True)
        dynamic.ravel()[held] = False
        force = np.multiply(imbalance, dynamic, out=self._work_force)
        return Evaluation(force, dynamic, free, residual_sq, external_pressure, held)

    def settle(self, gap, momentum, velocity, evaluation, demand) -> int:
        """Held nodes take the separation that carries the demanded stress (a node asked for more
        than the hardness goes plastic, just below ``u_pl``); free nodes thrown below the landing
        gap are put back at it.  Returns the number of free nodes stopped (put back, or entering
        the held set)."""
        held = evaluation.held
        flat = gap.ravel()
        target = np.maximum(demand.ravel()[held] + evaluation.external_pressure, self.release_stress)
        held_gap = self.inverse(np.minimum(target, self.cap.ceiling), flat[held])
        if self.cap.active:
            held_gap = np.where(target < self.cap.hardness, held_gap, self.floor * (1.0 - 1e-12))
        flat[held] = held_gap
        stopped = stop_nodes(np.flatnonzero(self.cap.returned(gap, evaluation, self.landing)), self.landing, gap,
                             momentum, velocity)
        entering = np.flatnonzero(evaluation.free & (gap < self.stiff_gap))  # held from the next step on
        momentum.ravel()[entering] = 0.0
        velocity.ravel()[entering] = 0.0
        return stopped + int(entering.size)

    def separation(self, gap: np.ndarray) -> np.ndarray:
        return np.maximum(gap, self.floor)

    def contact_stress(self, gap, pressure) -> tuple[np.ndarray, np.ndarray]:
        stress = self.law.stress(np.maximum(gap, self.floor))
        return self.cap.saturate(stress, gap < self.floor if self.cap.active else None)

    def contact_mask(self, separation, stress) -> np.ndarray:
        """``sigma_c`` above :data:`CONTACT_STRESS_FRACTION` of the largest contact stress."""
        return stress > CONTACT_STRESS_FRACTION * stress.max()

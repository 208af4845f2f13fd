"""Agreement of the mean field and the BEM at V0 = 0, 100 and 400 V: a table and a chart of the ratios.

For each SI voltage the table compares the Persson mean field and the BEM/RMD for the *same*
inputs, those of the dc comparison shared with Fig. S11 (:mod:`compare.figures.dc_comparison`,
whose docstring describes them): the finger setup :data:`compare.finger_setup.FINGER` with the
spectrum as the BEM grid carries it (BEM under load control, hard wall), and the dc
electroadhesion of SI eq. A5 (factor 1/2) in both.  (Figs. S6-S10 compare the two at 0 and 100 V
with the period-averaged factor 1/4 of SI eq. B4 instead; their ``weights`` tables hold those numbers.)

Columns of the table (one row per voltage), ratios are BEM / mean field:

* ``voltage_v``, ``electroadhesion_mode`` ("dc");
* ``area_fraction_theory``, ``area_fraction_bem``, ``area_fraction_ratio``: ``A/A0``;
* ``mean_separation_theory_m``, ``mean_separation_bem_m``, ``mean_separation_ratio``: ``<u>``; the mean
  field's is ``u(p_eff)`` of docs/theory.md §2.1, the separation of the elastic energy of the *uncorrected*
  area curve, while its ``A/A0`` carries the Yang-Persson correction;
* ``mean_separation_consistent_theory_m``, ``mean_separation_consistent_ratio`` (with ``_ci_low``,
  ``_ci_high``): the mean field's separation implied by the elastic energy of its corrected area curve
  (``persson.MeanField.energy_consistent_separation`` at ``p_eff``) and the BEM's mean over it, NaN where
  ``mean_separation_ratio`` is;
* ``mean_adhesive_stress_theory_pa``, ``mean_adhesive_stress_bem_pa``, ``mean_adhesive_stress_ratio``:
  ``<sigma_adh>`` (the ratio NaN at 0 V);
* ``<quantity>_ratio_sem``, ``<quantity>_ratio_ci_low``, ``<quantity>_ratio_ci_high``: the standard
  error and the Student-t confidence interval (level ``confidence_level``) of each ratio from the
  scatter of the BEM realisations (the mean field is deterministic), cut at 0; beside it
  ``<quantity>_ratio_boot_low``/``_boot_high``, the seeded percentile bootstrap over the realisations,
  and ``<quantity>_ratio_cov``, the realisation CoV (:mod:`compare.statistics`);
* ``area_fraction_corrected_bem`` and ``area_fraction_corrected_ratio`` (with ``_t_low``, ``_t_high``,
  ``_boot_low``, ``_boot_high``, ``_cov``, ``_cov_boot_low``, ``_cov_boot_high``): the perimeter-corrected
  area (``ContactState.area_fraction_perimeter_corrected``) beside the node count;
  ``area_discretisation_bound``, ``|<A_nodes> - <A_corrected>|`` (the size of the correction, taken as the
  bound of its own residual error), and ``area_fraction_corrected_ratio_grid_low``/``_grid_high``, the
  Student-t interval of the corrected ratio widened by it on each side: the grid-honest interval;
* ``effective_pressure_theory_pa``, ``effective_pressure_bem_pa``, ``effective_pressure_ratio``: the
  mean field's ``p_eff = p0 + <sigma_adh>``; for the BEM the mean contact pressure per nominal
  area, ``<sigma_c> = p0 + <sigma_adh>`` under load control;
* ``separation_ks_distance``: the Kolmogorov-Smirnov distance between the separation densities'
  continuous parts, ``sup_u |F_BEM(u) - F_MF(u)|`` of the CDFs conditional on ``u > 0``
  (:func:`compare.statistics.ks_distance`, :func:`conditional_separation_cdf`), with
  ``separation_ks_boot_low``/``_boot_high``, the bootstrap of that pooled distance over whole realisations
  (:func:`compare.statistics.ks_bootstrap_interval`), and ``separation_ks_realisation_mean`` with
  ``_t_low``/``_t_high``, the mean of the realisations' own distances and its Student-t interval;
* ``mean_field_separation_density_error`` (:func:`separation_density_consistency`) and
  ``mean_field_separation_reliable``: where False (near full contact) the mean-separation ratio and
  the KS distance are NaN;
* ``bem_free_nodes`` (nodes with ``u > 0``, all realisations), ``bem_converged``;
* the mechanism terms ``<term>_theory<unit>``, ``<term>_bem<unit>`` of :mod:`compare.figures.mechanism`
  (``area_per_pressure_0v``, ``area_per_pressure``, ``attraction_per_contact_area``, ``free_attraction``,
  ``loop_gain``, ``predicted_area_fraction``, ``rim_attraction_1h0``, ``rim_attraction_10h0``,
  ``small_gap_weight``);
* ``rms_height_theory_m``, ``rms_height_bem_m``, ``rms_slope_theory``, ``rms_slope_bem``: the
  statistics of the spectrum and of the BEM surfaces (:func:`compare.figures.dc_comparison.surface_statistics`);
* ``realisations``, ``grid_nodes``, ``confidence_level``.

The table is the figure's data table ``table`` (``data/agreement_table.csv``) and is also written
by :func:`plot` as ``agreement.csv`` and ``agreement.md`` into ``config.output_dir``.  The
per-realisation table ``realisations`` (``data/agreement_realisations.csv``) holds every BEM state
behind it: ``voltage_v``, ``seed``, ``area_fraction``, ``area_fraction_corrected``,
``mean_separation_m``, ``mean_contact_pressure_pa``, ``mean_adhesive_stress_pa``,
``separation_ks_distance`` (NaN where not compared), ``converged``, ``solver_steps``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from compare.caption_terms import number_list
from compare.config import CONFIDENCE_LEVEL, RunConfig
from compare.figures import dc_comparison as dc
from compare.figures.comparison import continuous_weight_below, per_law, run_realisations
from compare.figures.mechanism import mechanism_columns, mechanism_paragraph
from compare.finger_setup import Resolution
from compare.statistics import (bootstrap_interval, coefficient_of_variation, interval_columns, ks_bootstrap_interval,
                                ks_distance, student_t_interval)
from compare.style import REFERENCE, VOLTAGE_COLORS, figure
from persson import presets
from persson.contact import DEFAULT_CORRECTION
from persson.support.files import atomic_write
from persson.separation import SeparationDistribution

FIGURE_ID = "agreement"
TITLE = "Mean field against BEM at 0, 100 and 400 V: area, mean separation, effective pressure, KS distance"
SI_NOTE = ("not in the SI",
           "Theory against BEM for the same spectrum, skin, load and DC law at 0, 100 and 400 V: area, mean "
           "separation, effective pressure and the Kolmogorov-Smirnov distance between the separation densities "
           "(figures/agreement.md). The path dependence of the BEM states is measured at every voltage of the "
           "transition figure.")

VOLTAGES = presets.SI_VOLTAGES
"""The dc voltages in V of the table (0, 100, 400 V; the SI's voltages) [SI]."""

LAWS = tuple(dc.law(v) for v in VOLTAGES)
"""The dc law at each voltage of :data:`VOLTAGES`, in that order (None at 0 V): built once, the mean field
and the BEM solve under them and their results are paired with them by position."""

NO_ATTRACTION = LAWS.index(None)
"""Position in :data:`LAWS` of the solve without attraction, the reference of the mechanism columns."""

MECHANISM_VOLTAGE = VOLTAGES[1]
"""Voltage in V whose area gap the mechanism paragraph explains (100 V, the SI's Figs. S6-S10)."""

CDF_GRID_POINTS = 4000
"""Log-spaced nodes on which the mean-field CDF is evaluated exactly and then interpolated in ``ln u``
(:func:`conditional_separation_cdf`): dense enough that the interpolation error stays far below any
distance reported."""

SEPARATION_CONSISTENCY = 0.01
"""Largest ``|int u P_u du / u(p_eff) - 1|`` (:func:`separation_density_consistency`) at which the mean
field's separation density is compared with the BEM's: beyond it (near full contact) the density does
not describe the state whose ``u(p_eff)`` it belongs to, and the mean-separation ratio and the KS distance
are not reported; the area and the attraction are."""

COMPARED = {"area_fraction": ("area_fraction", "area_fraction", ""),
            "mean_separation": ("mean_separation", "mean_separation", "_m"),
            "effective_pressure": ("effective_pressure", "mean_contact_pressure", "_pa"),
            "mean_adhesive_stress": ("mean_adhesive_stress", "mean_adhesive_stress", "_pa")}
"""Compared quantity -> (mean-field attribute, BEM summary field, unit suffix of its columns)."""

QUANTITIES = (("area_fraction", "$A/A_0$", "o"), ("mean_separation", "$\\bar u$", "s"),
              ("mean_separation_consistent", "$\\bar u$ (energy-consistent)", "v"),
              ("effective_pressure", "$p_\\mathrm{eff}$", "^"),
              ("mean_adhesive_stress", "$\\langle\\sigma_\\mathrm{adh}\\rangle$", "D"))
"""The compared quantities: column stem, legend label, marker (the mean separation twice: against the mean
field's u(p_eff) and against the separation its corrected area curve's energy implies)."""

BY_CONSTRUCTION = ("effective_pressure",)
"""Ratios not drawn at 0 V: under load control both models' effective pressure is p0 there, the ratio 1 by
construction (the table keeps it)."""

RATIO_AXIS = (0.25, 4.0)
"""Range of the ratio axis; a ratio outside it (e.g. the mean separation at 400 V, where the mean
field is nearly in full contact) is drawn at the edge with its value written beside it."""

PARAMETERS = {**dc.PARAMETERS, "voltages_v": VOLTAGES, "cdf_grid_points": CDF_GRID_POINTS}
"""Everything the table depends on (the cache key): the inputs of the dc comparison and the voltages."""

_TERMS = dc.SETUP.caption_terms()
CAPTION = (
    "Ratios BEM / Persson mean field of the contact area A/A0, the mean separation, the effective pressure "
    "(mean field p_eff = p0 + <sigma_adh>; BEM mean contact pressure; not drawn at 0 V, where both are p0 by "
    "construction) and the mean attraction <sigma_adh> (left), the Kolmogorov-Smirnov distance of the separation "
    "densities (continuous parts, CDFs conditional on u > 0; error bars: the bootstrap over whole realisations; "
    "middle) and the loop gain k0 c of the attraction feedback A/A0 = k0 p0/(1 - k0 c) (right, markers at the "
    "computed voltages only; k0 = A/A0 per p0 at 0 V, c = <sigma_adh> per unit contact area, "
    "compare/figures/mechanism.py; grey: k0 c >= 1, where the linear loop has no positive solution and the model "
    "does not apply), at the dc voltages V0 = "
    f"{number_list(VOLTAGES)} V. Both with the dc stress "
    f"eps0 V0^2/(2 (u + h0)^2) of SI eq. A5 ({_TERMS['h0']}), {_TERMS['pressure']}, layered finger skin "
    f"({_TERMS['solid']}), calibrated spectrum ({_TERMS['spectrum']}); BEM hard wall, load control, cell "
    f"{_TERMS['cell']}, quick mode {dc.RESOLUTIONS['quick'].realisations} realisations on "
    f"{dc.RESOLUTIONS['quick'].grid_nodes}^2 nodes, full mode {dc.RESOLUTIONS['full'].realisations} on "
    f"{dc.RESOLUTIONS['full'].grid_nodes}^2 (the table's realisations and grid_nodes columns say which). Error bars of "
    f"the ratios: {CONFIDENCE_LEVEL:.0%} confidence interval of the BEM mean (Student's t, n - 1 degrees of freedom) "
    "over the realisations, which differ in the phases of the spectrum; the table adds the percentile bootstrap, the "
    "realisation CoV, the perimeter-corrected area (Yastrebov et al. 2017) beside the node count and its ratio's "
    "interval widened by the size of the correction (the grid-honest interval); the per-realisation table holds "
    "every state. Where the mean field's P_u does not reproduce its own "
    f"mean separation to {SEPARATION_CONSISTENCY:.0%} (near full contact) neither the "
    "mean-separation ratio nor the KS distance is given (NaN and mean_field_separation_reliable = False in the "
    "table); the area and the attraction are compared there. The mean field's mean separation is u(p_eff) of "
    "docs/theory.md §2.1, the one the elastic energy of the uncorrected area curve implies, while its A/A0 carries "
    f"the {DEFAULT_CORRECTION} correction; the table gives beside it the separation implied by the energy of the "
    "corrected area curve (mean_separation_consistent_theory_m, persson.MeanField.energy_consistent_separation) and "
    "its ratio (drawn as the down triangles), and the gallery says how much of the 0 V separation gap that one explains. "
    "The table (agreement.csv / agreement.md) also gives the "
    "mechanism terms of each model (k0, k = A/p_eff, c, the free-surface and rim attractions from gaps below h0 and "
    "10 h0, the weight of P_u below h0, the predicted area) and the rms height and slope of the spectrum and of the "
    "BEM surfaces, which sample the spectrum cell-averaged. The transition figure samples the voltages in between, "
    "the causal figure tests what makes the two differ.")


# --- distance between the separation densities ------------------------------------------------

def conditional_separation_cdf(distribution: SeparationDistribution, separations) -> np.ndarray:
    """The mean field's CDF of the separation conditional on ``u > 0``, at ``separations`` (m).

    ``F(u) = W(u) / W(inf)`` with ``W(u)`` the continuous weight of ``P_u`` on ``(0, u]``
    (:func:`compare.figures.comparison.continuous_weight_below`, exact for the folded normals).
    ``W`` is evaluated exactly on :data:`CDF_GRID_POINTS` log-spaced nodes spanning the
    separations and interpolated linearly in ``ln u`` (``F`` is smooth on that scale).

    Parameters
    ----------
    distribution : persson.separation.SeparationDistribution
        The mean field's ``P_u`` (with a continuous part of positive weight).
    separations : array_like
        Separations in m (> 0).
    """
    separations = np.asarray(separations, dtype=float)
    if separations.size == 0 or not np.all(np.isfinite(separations)) or not np.all(separations > 0):
        raise ValueError("separations must be a non-empty array of finite separations > 0 (m)")
    total = distribution.continuous_weight
    if not total > 0:
        raise ValueError("distribution must have a continuous part of positive weight")
    low, high = float(separations.min()), float(separations.max())
    nodes = np.geomspace(low, high, CDF_GRID_POINTS) if high > low else np.array([low])
    weights = np.array([continuous_weight_below(distribution, u) for u in nodes]) / total
    if nodes.size == 1:
        return np.full(separations.shape, weights[0])
    return np.interp(np.log(separations), np.log(nodes), weights)


# --- the table ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class CorrectedDensities(dc.StateDensities):
    """:class:`compare.figures.dc_comparison.StateDensities` plus the state's perimeter-corrected area
    (``ContactState.area_fraction_perimeter_corrected``, dimensionless)."""

    area_fraction_corrected: float = float("nan")


@dataclass(frozen=True, eq=False)
class CorrectedReduction:
    """The dc comparison's reduction (``dc_comparison.StateReduction`` at ``resolution``), keeping the
    perimeter-corrected area too (:class:`CorrectedDensities`)."""

    resolution: Resolution

    def __call__(self, state) -> CorrectedDensities:
        base = dc.StateReduction(self.resolution)(state)
        return CorrectedDensities(**vars(base), area_fraction_corrected=float(state.area_fraction_perimeter_corrected))


def separation_density_consistency(solution) -> float:
    """Relative difference ``int u P_u du / u(p_eff) - 1`` of the mean field's ``P_u`` mean from its ``u(p_eff)``.

    The Almqvist-type ``P_u`` (``persson.separation``) reproduces ``u(p)`` closely at small area and
    not at all near full contact, where ``u(p)`` is sub-nanometre while its rim pieces are nanometres
    wide; the separation comparisons are then not made (:data:`SEPARATION_CONSISTENCY`).
    """
    return float(solution.separation_distribution.mean / solution.mean_separation - 1.0)


def _realisation_distances(solution, runs) -> list[float]:
    """Each realisation's KS distance of its separations ``u > 0`` from the mean field's conditional CDF."""
    gaps = [run.reduced.gaps[run.reduced.gaps > 0] for run in runs]
    return [ks_distance(g, conditional_separation_cdf(solution.separation_distribution, g)) for g in gaps]


def interval_statistics(solution, runs, reliable: bool) -> dict:
    """The bootstrap, CoV, perimeter-corrected and KS-interval columns of one row (module docstring).

    ``runs``: the BEM summaries of the realisations (their ``reduced`` a :class:`CorrectedDensities`);
    ``reliable``: whether the separation comparisons are made.
    """
    columns = {}
    for name, (theory, field, _) in COMPARED.items():
        theory = float(getattr(solution, theory))
        values = np.array([getattr(run, field) for run in runs], dtype=float)
        compared = theory != 0 and (name != "mean_separation" or reliable)
        low, high = bootstrap_interval(values, bounds=(0.0, np.inf)) if compared else (np.nan, np.nan)
        columns.update({f"{name}_ratio_boot_low": low / theory if compared else np.nan,
                        f"{name}_ratio_boot_high": high / theory if compared else np.nan,
                        f"{name}_ratio_cov": coefficient_of_variation(values) if compared else np.nan})
    area = float(solution.area_fraction)
    nodes = np.array([run.area_fraction for run in runs], dtype=float)
    corrected = np.array([run.reduced.area_fraction_corrected for run in runs], dtype=float)
    bound = abs(float(np.mean(nodes) - np.mean(corrected)))
    low, high = student_t_interval(corrected, bounds=(0.0, 1.0))
    columns.update({"area_fraction_corrected_bem": float(np.mean(corrected)),
                    **interval_columns(corrected, "area_fraction_corrected_ratio", bounds=(0.0, 1.0), scale=area),
                    "area_discretisation_bound": bound,
                    "area_fraction_corrected_ratio_grid_low": max(low - bound, 0.0) / area,
                    "area_fraction_corrected_ratio_grid_high": (high + bound) / area})
    keys = ("separation_ks_boot_low", "separation_ks_boot_high", "separation_ks_realisation_mean",
            "separation_ks_realisation_t_low", "separation_ks_realisation_t_high")
    if not reliable:
        return {**columns, **dict.fromkeys(keys, np.nan)}
    distribution = solution.separation_distribution
    pooled_low, pooled_high = ks_bootstrap_interval([run.reduced.gaps[run.reduced.gaps > 0] for run in runs],
                                                    lambda x: conditional_separation_cdf(distribution, x))
    distances = _realisation_distances(solution, runs)
    t_low, t_high = student_t_interval(distances, bounds=(0.0, 1.0))
    return {**columns, **dict(zip(keys, (pooled_low, pooled_high, float(np.mean(distances)), t_low, t_high)))}


def realisation_rows(voltage: float, solution, runs, reliable: bool) -> list[dict]:
    """The per-realisation table's rows at one voltage (module docstring)."""
    distances = _realisation_distances(solution, runs) if reliable else [np.nan] * len(runs)
    return [{"voltage_v": float(voltage), "seed": run.seed, "area_fraction": run.area_fraction,
             "area_fraction_corrected": run.reduced.area_fraction_corrected, "mean_separation_m": run.mean_separation,
             "mean_contact_pressure_pa": run.mean_contact_pressure, "mean_adhesive_stress_pa": run.mean_adhesive_stress,
             "separation_ks_distance": distance, "converged": run.converged, "solver_steps": run.n_steps}
            for run, distance in zip(runs, distances)]


def consistent_separation_columns(theory: float, values, reliable: bool) -> dict:
    """The ``mean_separation_consistent_*`` columns: the energy-consistent mean-field separation ``theory`` (m)
    and the ratio of the BEM realisations' mean separations ``values`` (m) to it, with their Student-t interval;
    NaN ratios where the separation comparisons are not made (``reliable`` False)."""
    columns = {"mean_separation_consistent_theory_m": float(theory)}
    stem = "mean_separation_consistent_ratio"
    if not reliable:
        return {**columns, **dict.fromkeys((stem, f"{stem}_ci_low", f"{stem}_ci_high"), np.nan)}
    low, high = student_t_interval(values, bounds=(0.0, np.inf))
    return {**columns, stem: float(np.mean(values)) / theory, f"{stem}_ci_low": low / theory,
            f"{stem}_ci_high": high / theory}


def comparison_row(voltage: float, solution, bem: dc.PooledRealisations, runs, consistent_separation: float) -> dict:
    """One row of the table from the mean-field solution and the pooled BEM (``dc_comparison.pooled`` of ``runs``).

    ``consistent_separation`` (m): the mean field's energy-consistent separation at the solution's
    ``p_eff`` (``MeanField.energy_consistent_separation``), compared like ``mean_separation``.

    Ratios BEM / mean field of the realisation mean, with its standard error and its Student-t
    confidence interval (:func:`compare.statistics.student_t_interval`; the mean field is deterministic).
    Where the mean field's ``P_u`` is inconsistent with its ``u(p_eff)`` (:func:`separation_density_consistency`
    beyond :data:`SEPARATION_CONSISTENCY`) the mean-separation ratio and the KS distance are NaN.  The
    bootstrap, CoV, perimeter-corrected and KS-interval columns: :func:`interval_statistics`.
    """
    gaps = bem.gaps[bem.gaps > 0]
    inconsistency = separation_density_consistency(solution)
    reliable = abs(inconsistency) <= SEPARATION_CONSISTENCY
    row = {"voltage_v": float(voltage), "electroadhesion_mode": dc.ELECTROADHESION_MODE}
    for name, (theory, field, unit) in COMPARED.items():
        theory = float(getattr(solution, theory))
        values = bem.values[field]
        mean = float(np.mean(values))
        row[f"{name}_theory{unit}"] = theory
        row[f"{name}_bem{unit}"] = mean
        if theory == 0 or (name == "mean_separation" and not reliable):
            row.update({f"{name}_ratio{suffix}": np.nan for suffix in ("", "_sem", "_ci_low", "_ci_high")})
            continue
        low, high = student_t_interval(values, bounds=(0.0, np.inf))  # areas, separations, pressures: >= 0
        row[f"{name}_ratio"] = mean / theory
        row[f"{name}_ratio_sem"] = float(np.std(values, ddof=1) / np.sqrt(values.size) / theory) \
            if values.size > 1 else np.nan
        row[f"{name}_ratio_ci_low"], row[f"{name}_ratio_ci_high"] = low / theory, high / theory
    row.update(consistent_separation_columns(consistent_separation, bem.values["mean_separation"], reliable))
    row["separation_ks_distance"] = (ks_distance(gaps, conditional_separation_cdf(solution.separation_distribution,
                                                                                  gaps)) if reliable else np.nan)
    row.update(interval_statistics(solution, runs, reliable))
    row["mean_field_separation_density_error"] = inconsistency
    row["mean_field_separation_reliable"] = bool(reliable)
    row["bem_free_nodes"] = int(gaps.size)
    row["bem_converged"] = bool(bem.converged)
    return row


def compute(config: RunConfig) -> dict[str, pd.DataFrame]:
    """The mean field and the BEM ensemble (the surfaces of Fig. S11) at each voltage, one row per voltage."""
    resolution = config.select(**dc.RESOLUTIONS)
    model = dc.mean_field(resolution)
    realisations = run_realisations(config, dc.SETUP, resolution, LAWS, dc.BEM_TOLERANCE, CorrectedReduction(resolution))
    statistics = dc.surface_statistics(realisations, resolution)
    surfaces = {f"{name}_{source}{unit}": statistics[label][f"{name}{unit}"]
                for name, unit in (("rms_height", "_m"), ("rms_slope", ""))
                for source, label in (("theory", "mean field"), ("bem", "BEM"))}
    solutions = [model.solve(dc.SETUP.mean_pressure, law) for law in LAWS]
    runs_per_law = per_law(realisations)
    rows, per_realisation = [], []
    for voltage, solution, runs in zip(VOLTAGES, solutions, runs_per_law, strict=True):
        row = comparison_row(voltage, solution, dc.pooled(runs), runs,
                             model.energy_consistent_separation(solution.effective_pressure))
        mechanism = mechanism_columns(solution, solutions[NO_ATTRACTION], runs, runs_per_law[NO_ATTRACTION],
                                      dc.SETUP.h0)
        rows.append({**row, **mechanism, **surfaces, "realisations": resolution.realisations,
                     "grid_nodes": resolution.grid_nodes, "confidence_level": CONFIDENCE_LEVEL})
        per_realisation += realisation_rows(voltage, solution, runs, row["mean_field_separation_reliable"])
    return {"table": pd.DataFrame(rows), "realisations": pd.DataFrame(per_realisation)}


def markdown_table(table: pd.DataFrame) -> str:
    """``table`` as a GitHub-flavoured Markdown table (numbers to 4 significant digits)."""
    def cell(value) -> str:
        if isinstance(value, (bool, np.bool_)):
            return str(bool(value))
        if isinstance(value, (int, np.integer)):
            return str(int(value))
        if isinstance(value, (float, np.floating)):
            return f"{value:.4g}"
        return str(value)

    lines = ["| " + " | ".join(table.columns) + " |", "|" + "|".join("---" for _ in table.columns) + "|"]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in table.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def write_table(table: pd.DataFrame, output_dir: Path) -> tuple[Path, Path]:
    """Write ``agreement.csv`` (plain CSV, full precision) and ``agreement.md`` into ``output_dir``.

    ``agreement.md`` holds the table and, below it, the mechanism paragraph at :data:`MECHANISM_VOLTAGE`
    (:func:`compare.figures.mechanism.mechanism_paragraph`, built from the table).
    """
    output_dir = Path(output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    csv, markdown = output_dir / "agreement.csv", output_dir / "agreement.md"
    with atomic_write(csv, newline="") as handle:
        table.to_csv(handle, index=False)
    with atomic_write(markdown) as handle:
        handle.write(markdown_table(table) + "\n" + mechanism_paragraph(table, MECHANISM_VOLTAGE) + "\n")
    return csv, markdown


# --- drawing -----------------------------------------------------------------------------------

VOLTAGE_OFFSETS = 9.0
"""Horizontal spread in V of the markers of the compared quantities at one voltage (so that they do not hide each other)."""


def plot(data: dict[str, pd.DataFrame], config: RunConfig) -> Figure:
    """Write the table files; draw against the voltage (a continuous axis) the ratios with their confidence
    intervals (log axis, :data:`RATIO_AXIS`), the KS distance with its bootstrap interval, and the loop gain
    ``k0 c`` of both models at the computed voltages only (markers; grey: ``k0 c >= 1``, outside the model)."""
    table = data["table"]
    write_table(table, config.output_dir)
    fig = figure("double", aspect=0.36)
    ratios, distance, gain = fig.subplots(1, 3, width_ratios=(1.6, 1.0, 1.0))
    voltages = table.voltage_v.to_numpy(float)
    offsets = np.linspace(-VOLTAGE_OFFSETS, VOLTAGE_OFFSETS, len(QUANTITIES))
    colours = [VOLTAGE_COLORS[v] for v in voltages]
    low, high = RATIO_AXIS
    for (name, label, marker), offset in zip(QUANTITIES, offsets):
        for position, row, colour in zip(voltages + offset, table.itertuples(index=False), colours):
            ratio = getattr(row, f"{name}_ratio")
            if not np.isfinite(ratio) or (name in BY_CONSTRUCTION and row.voltage_v == 0):
                continue  # not defined (no attraction at 0 V), not reliable (see the caption), or 1 by construction
            shown = min(max(ratio, low), high)
            if shown != ratio:  # off the axis: marker at the edge, the value written beside it
                ratios.annotate(f"{ratio:.3g}", (position, shown), xytext=(4, -3 if ratio > high else 3),
                                textcoords="offset points", fontsize="x-small", color=colour,
                                va="top" if ratio > high else "bottom")
            ratios.scatter(position, shown, marker=marker, s=22, facecolors="none", edgecolors=colour,
                           linewidths=1.0, clip_on=False, zorder=3)
            ci = np.array([getattr(row, f"{name}_ratio_ci_low"), getattr(row, f"{name}_ratio_ci_high")])
            if shown == ratio and np.all(np.isfinite(ci)):
                ci = np.clip(ci, low, high)
                ratios.errorbar(position, ratio, yerr=[[ratio - ci[0]], [ci[1] - ratio]], fmt="none", ecolor=colour,
                                elinewidth=0.8, capsize=1.5)
    legend = [Line2D([], [], linestyle="none", marker=marker, markersize=5, markerfacecolor="none", color="0.2",
                     label=label) for _, label, marker in QUANTITIES]
    ratios.axhline(1.0, **REFERENCE)
    ratios.set_yscale("log")
    ratios.set_ylim(low, high)
    ticks = low * 2.0 ** np.arange(int(round(np.log2(high / low))) + 1)
    ratios.set_yticks(ticks, [f"{tick:g}" for tick in ticks])
    ratios.set_ylabel("BEM / mean field")
    ratios.legend(handles=legend, loc="lower left", ncols=2, fontsize="x-small")
    reliable = table.mean_field_separation_reliable.to_numpy(bool)
    shown = table[reliable]
    errors = np.array([shown.separation_ks_distance - shown.separation_ks_boot_low,
                       shown.separation_ks_boot_high - shown.separation_ks_distance], dtype=float)
    distance.bar(voltages[reliable], shown.separation_ks_distance, width=2.5 * VOLTAGE_OFFSETS,
                 color=[c for c, r in zip(colours, reliable) if r],
                 yerr=np.where(np.isfinite(errors), np.maximum(errors, 0.0), 0.0), ecolor="0.5", capsize=2)
    for voltage in voltages[~reliable]:
        distance.text(voltage, 0.05, "not compared:\nmean-field\n$P_u$ not\nconsistent", ha="right",
                      va="bottom", fontsize="x-small")
    distance.set_ylim(0.0, 1.0)
    distance.set_ylabel("KS distance of $P_u$ ($u > 0$)")
    top = 1.15 * max(1.0, float(np.nanmax(table[["loop_gain_theory", "loop_gain_bem"]].to_numpy())))
    gain.axhspan(1.0, top, color="0.9", linewidth=0, zorder=0)  # k0 c >= 1: the linear loop has no solution
    for source, marker, offset in (("theory", "o", -0.5 * VOLTAGE_OFFSETS), ("bem", "s", 0.5 * VOLTAGE_OFFSETS)):
        gain.plot(voltages + offset, table[f"loop_gain_{source}"], marker, linestyle="none", color="0.2",
                  markerfacecolor="none", label="mean field" if source == "theory" else "BEM")
    gain.axhline(1.0, **REFERENCE)
    gain.set_ylabel("loop gain $k_0 c$")
    gain.set_ylim(0.0, top)
    gain.legend(loc="upper left", fontsize="x-small")
    margin = 0.08 * float(voltages.max() - voltages.min())
    for ax in (ratios, distance, gain):
        ax.set_xlim(voltages.min() - margin, voltages.max() + margin)
        ax.set_xticks(voltages, [f"{v:g}" for v in voltages])
        ax.set_xlabel(f"voltage $V_0$ (V, {dc.ELECTROADHESION_MODE})")
        ax.minorticks_off()
    return fig

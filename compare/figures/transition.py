"""The electroadhesive transition: mean field and BEM along a voltage ladder, dc and ac.

Between 0 and 400 V (dc, SI eq. A5) the contact area of the finger setup
(:data:`compare.finger_setup.FINGER`: calibrated spectrum, layered skin, ``p0``, ``h0``, hard wall,
load control) grows by two and a half decades, and the mean field and the BEM pass through that
transition at different voltages.  This figure samples it: :data:`DC_VOLTAGES` (dense over the
transition) and :data:`AC_VOLTAGES` (period-averaged law, SI eq. B4), the mean field on a dense
voltage grid and the BEM ensemble of :data:`LADDER_ENSEMBLES` (grid and realisations per mode: in full
mode those of :data:`compare.config.BEM_ENSEMBLES`; the quick mode samples a shorter ladder,
:data:`QUICK_LADDERS`, on a coarser grid).

The BEM is multistable across the transition, so every state comes with its path
(:mod:`compare.figures.ladder`).  The ladder tables quote the ``ramp up`` branch in the solver's
default (mixed) precision: the voltage raised from 0 V at ``p0``, each voltage warm-started from
the last, the continuation the mean field's default root follows (``persson.MeanField.solve``,
continuation from ``V0 = 0``).  The path study (:data:`PATH_ENSEMBLES`: the first surfaces, on a
coarser grid) solves every dc voltage along every path (ramp up and down, cold start, approach) in
both precisions, with each state's energy ``G`` (``compare.state_energy``): the ``paths`` table says
how far they spread and whether the quoted branch is the lowest in energy.

Tables
------
``states``: every BEM state (``study`` "ladder" or "paths", then ``compare.figures.ladder.ROW_COLUMNS``),
the per-realisation table.
``theory``: the mean field per (``electroadhesion_mode``, ``voltage_v``): ``area_fraction``,
``effective_pressure_pa``, ``mean_adhesive_stress_pa``, ``mean_separation_m`` (``u(p_eff)`` of the
separation formula, docs/theory.md §2.1), ``branch_count``, ``on_ladder``.
``summary``, ``crossings``, ``crossing_realisations``, ``paths``, ``path_summary``, ``hysteresis``, ``steps``: the
reductions of :mod:`compare.figures.transition_tables` (their docstrings give the columns).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib import ticker

from compare.caption_terms import number_list
from compare.config import BEM_ENSEMBLES, CONFIDENCE_LEVEL, EnsembleSize, RunConfig, open_executor
from compare.figures import dc_comparison as dc
from compare.figures import transition_tables as tables
from compare.figures.ladder import APPROACH_STEPS, ROW_COLUMNS, LadderSolver, LadderSurface, run_task
from compare.finger_setup import FINGER
from compare.statistics import BOOTSTRAP_RESAMPLES
from compare.style import REFERENCE, figure
from persson.contact import DEFAULT_CORRECTION, DEFAULT_GAMMA

FIGURE_ID = "transition"
TITLE = "The electroadhesive transition: mean field against BEM from 0 to 400 V dc and 0 to 500 V ac"
SI_NOTE = ("not in the SI",
           "The SI samples 0, 100 and 400 V; this ladder passes through the transition between them, where the mean "
           "field and the BEM differ most, with the BEM's path dependence and the solver's steps at every voltage.")

SETUP = FINGER
"""The finger of Figs. S6-S11 and the agreement table."""

DC_VOLTAGES = (0.0, 50.0, 100.0, 120.0, 140.0, 160.0, 180.0, 200.0, 220.0, 240.0, 260.0, 280.0, 300.0, 320.0,
               360.0, 400.0)
"""The dc ladder in V: 0-400 V, every 20 V over 120-320 V where the two models' areas pass 0.1 and 0.5."""

AC_VOLTAGES = (0.0, 100.0, 200.0, 275.0, 350.0, 425.0, 500.0)
"""The ac ladder in V: the period-averaged stress is half the dc one, so the same areas need sqrt(2) times
the voltage; the ladder reaches 500 V to pass the BEM's transition."""

AREA_LEVELS = (0.1, 0.5)
"""Areas ``A/A0`` whose crossing voltages are the headline numbers."""

TINY_LADDERS = {"dc": (0.0, 100.0, 200.0, 300.0, 400.0), "ac": (0.0, 250.0, 500.0)}
"""The ladders of the tiny mode (the test suite builds every figure in it): every fifth voltage or so."""

QUICK_LADDERS = {"dc": (0.0, 100.0, 150.0, 200.0, 250.0, 300.0, 400.0), "ac": (0.0, 200.0, 350.0, 500.0)}
"""The ladders of the quick mode (the README's first command builds it): every 50 V through the dc
transition, so that the crossing voltages are interpolated over 50 V instead of 20 V."""

LADDER_ENSEMBLES = {"tiny": EnsembleSize(32, 2), "quick": EnsembleSize(320, 4), "full": BEM_ENSEMBLES["full"]}
"""Per mode: grid and realisations of the ladder (full mode: the ensemble of Figs. S6-S11; quick mode:
its four realisations on 320^2, the smallest grid that carries the whole spectrum, so that the quick
gallery builds in minutes)."""

PATH_ENSEMBLES = {"tiny": EnsembleSize(16, 1), "quick": EnsembleSize(128, 1), "full": EnsembleSize(512, 4)}
"""Per mode: grid and surfaces (the first seeds) of the path study, every dc voltage along every path in
both precisions.  It is a coarser grid than the ladder's: a surface takes about 190 solves there, most of
them in the transition where a solve takes several times the 0 V steps; at the ladder's grid the path study
alone would take longer than the ladder (full mode: about 2 core-hours more at 1024^2)."""

PATH_PRECISIONS = ("mixed", "double")
"""Precisions of the path study (``bem.RMDSolver(precision=...)``)."""

TOLERANCE = 1e-8
"""Relative force-residual tolerance of every solve."""

THEORY_SPACING = {"dc": 5.0, "ac": 5.0}
"""Voltage spacing in V of the dense mean-field curves."""

LADDERS = {"dc": DC_VOLTAGES, "ac": AC_VOLTAGES}
"""The ladders of the quick and full modes, per drive."""

MODE_LADDERS = {"tiny": TINY_LADDERS, "quick": QUICK_LADDERS, "full": LADDERS}
"""The voltage ladders (V) per drive, per run mode."""


PARAMETERS = {**dc.PARAMETERS, "dc_voltages_v": DC_VOLTAGES, "ac_voltages_v": AC_VOLTAGES,
              "area_levels": AREA_LEVELS, "path_ensembles": {mode: vars(e) for mode, e in PATH_ENSEMBLES.items()}, "path_precisions": PATH_PRECISIONS,
              "approach_steps": APPROACH_STEPS, "tolerance": TOLERANCE, "theory_spacing_v": THEORY_SPACING,
              "mode_ladders": MODE_LADDERS,
              "ensembles": {mode: vars(e) for mode, e in LADDER_ENSEMBLES.items()}, "quoted": tables.QUOTED,
              "bootstrap_resamples": BOOTSTRAP_RESAMPLES, "confidence_level": CONFIDENCE_LEVEL}
"""Everything the tables depend on (the cache key)."""


def ladders(run_mode: str) -> dict[str, tuple]:
    """The voltage ladders (V) per drive in ``run_mode`` ("tiny", "quick", "full")."""
    return MODE_LADDERS[run_mode]


def ladder_steps(voltages, drive: str) -> list[tuple]:
    """The ``(voltage, drive, law)`` steps of a ladder of ``voltages`` (V) under ``drive`` ("dc", "ac"), above 0 V."""
    return [(v, drive, SETUP.law(v, drive)) for v in voltages if v != 0]


ZERO_STEP = (0.0, "none", None)
"""The 0 V step, shared by both ladders."""


THREADED_FFT_FROM = 256
"""Grids (nodes per axis) from which a solve running alone uses all cores for its FFTs; below it the threads
cost more than they save."""


def fft_workers(config: RunConfig, grid_nodes: int) -> int:
    """FFT threads of each solver: all cores (-1) when the tasks run one at a time on a large grid, else 1."""
    return -1 if config.jobs == 1 and grid_nodes >= THREADED_FFT_FROM else 1


def surface_spec(grid_nodes: int, seed: int, workers: int) -> LadderSurface:
    """The setup's surface of ``seed`` on ``grid_nodes``^2 nodes (the spectrum the grid carries)."""
    return LadderSurface(SETUP.bem_psd(grid_nodes), grid_nodes, SETUP.size, SETUP.solid, SETUP.mean_pressure,
                         SETUP.sampling, seed, tol=TOLERANCE, workers=workers)


STUDIES = ("ladder", "paths")
"""The two BEM studies, the ``study`` column of the states: the quoted branch of the whole ensemble, and the
path study of :data:`PATH_ENSEMBLES`."""


@dataclass(frozen=True)
class LadderTask:
    """The quoted branch of one surface (study "ladder"): the dc and the ac ramp up from 0 V through
    ``ladders`` (V per drive)."""

    surface: LadderSurface
    ladders: dict

    def __call__(self) -> list[dict]:
        solver = LadderSolver(self.surface)
        precision = tables.QUOTED[1]
        rows, zero = solver.ramp([ZERO_STEP], precision, "ramp up")
        for drive, voltages in self.ladders.items():
            rows += solver.ramp(ladder_steps(voltages, drive), precision, "ramp up", initial=zero, first_step=1)[0]
        return [{**row, "study": STUDIES[0]} for row in rows]


@dataclass(frozen=True)
class PathTask:
    """Every path of one surface at every dc voltage in one ``precision`` (study "paths"): the ramp up and
    back down, the cold starts and the approaches; in the quoted precision each state of the ramp up also
    gets the solver's perturbed restart (``stability_returned``)."""

    surface: LadderSurface
    precision: str
    voltages: tuple

    def __call__(self) -> list[dict]:
        solver = LadderSolver(self.surface)
        steps = [ZERO_STEP, *ladder_steps(self.voltages, "dc")]
        quoted = self.precision == tables.QUOTED[1]
        rows, top = solver.ramp(steps, self.precision, "ramp up", check_stability=quoted)
        rows += solver.ramp(steps[-2::-1], self.precision, "ramp down", initial=top)[0]
        rows += solver.cold(steps, self.precision) + solver.approach(steps, self.precision)
        return [{**row, "study": STUDIES[1]} for row in rows]


def theory_table(resolution, drive_ladders: dict) -> pd.DataFrame:
    """The mean field (default branch) per drive on the dense grid and the ``drive_ladders`` voltages (V)."""
    model = dc.mean_field(resolution)
    frames = []
    for mode, ladder in drive_ladders.items():
        dense = np.arange(0.0, ladder[-1] + 0.5 * THEORY_SPACING[mode], THEORY_SPACING[mode])
        voltages = np.union1d(dense, ladder)
        sweep = model.voltage_sweep(SETUP.mean_pressure, voltages, attraction=SETUP.law(1.0, mode))
        sweep.insert(0, "electroadhesion_mode", mode)
        sweep["on_ladder"] = np.isin(sweep.voltage_v, ladder)
        frames.append(sweep)
    return pd.concat(frames, ignore_index=True)


def compute(config: RunConfig) -> dict[str, pd.DataFrame]:
    """Every ladder and path task (one surface and precision each), the mean field and the reductions."""
    ensemble, path_ensemble = LADDER_ENSEMBLES[config.mode], PATH_ENSEMBLES[config.mode]
    drive_ladders = ladders(config.mode)
    tasks = ([PathTask(surface_spec(path_ensemble.grid_nodes, seed, fft_workers(config, path_ensemble.grid_nodes)),
                       precision, drive_ladders["dc"])
              for seed in SETUP.seeds(path_ensemble.realisations) for precision in PATH_PRECISIONS]
             + [LadderTask(surface_spec(ensemble.grid_nodes, seed, fft_workers(config, ensemble.grid_nodes)),
                           drive_ladders) for seed in SETUP.seeds(ensemble.realisations)])
    with open_executor(config) as executor:
        rows = [row for task_rows in executor.map(run_task, tasks) for row in task_rows]
    states = pd.DataFrame(rows, columns=["study", *ROW_COLUMNS]).sort_values(
        ["study", "seed", "path", "precision", "electroadhesion_mode", "voltage_v", "step"],
        kind="stable").reset_index(drop=True)
    ladder, paths = (states[states.study == study] for study in STUDIES)
    theory = theory_table(config.select(**dc.RESOLUTIONS), drive_ladders)
    per_realisation, crossings = tables.crossing_tables(ladder, theory, AREA_LEVELS)
    spread = tables.path_spread(paths, path_ensemble.grid_nodes)
    return {"states": states, "theory": theory,
            "summary": tables.ladder_summary(ladder, theory, ensemble.grid_nodes),
            "crossings": crossings, "crossing_realisations": per_realisation,
            "paths": spread, "path_summary": tables.path_summary(spread, theory),
            "hysteresis": tables.hysteresis(paths), "steps": tables.steps_table(states)}


_TERMS = SETUP.caption_terms()
_QUICK, _FULL = LADDER_ENSEMBLES["quick"], LADDER_ENSEMBLES["full"]
CAPTION = (
    f"The electroadhesive transition of the finger contact: Persson mean field (lines; small-contact correction "
    f"{DEFAULT_CORRECTION}, gamma = {DEFAULT_GAMMA:g}; default root, the continuation from 0 V) and BEM/RMD "
    f"(markers: realisation mean with its {CONFIDENCE_LEVEL:.0%} Student-t interval; hard wall, load control) at "
    f"V0 = {number_list(DC_VOLTAGES)} V with the dc stress eps0 V0^2/(2 (u + h0)^2) of SI eq. A5 (circles, solid) and "
    f"at {number_list(AC_VOLTAGES)} V with the period-averaged stress eps0 V0^2/(4 (u + h0)^2) of SI eq. B4 (squares, "
    f"dashed; quick mode: {number_list(QUICK_LADDERS['dc'])} V dc and {number_list(QUICK_LADDERS['ac'])} V ac); "
    f"{_TERMS['h0']}, {_TERMS['pressure']}, layered finger skin ({_TERMS['solid']}), calibrated spectrum "
    f"({_TERMS['spectrum']}), BEM cell {_TERMS['cell']}; quick mode {_QUICK.realisations} realisations on "
    f"{_QUICK.grid_nodes}^2 nodes, full mode {_FULL.realisations} on {_FULL.grid_nodes}^2. Top: A/A0 (open markers: "
    "node count; crosses: perimeter-corrected, Yastrebov et al. 2017), the effective pressure (mean field p0 + "
    "<sigma_adh>, BEM mean contact pressure), the mean separation (mean field u(p_eff)) and <sigma_adh>. Bottom: (e) "
    "the area ratio BEM / mean field (node count and perimeter-corrected; grey band: the corrected ratio's interval "
    f"widened by the perimeter correction, the grid-honest interval) with the crossing voltages of A/A0 = "
    f"{' and '.join(f'{a:g}' for a in AREA_LEVELS)} (vertical lines: mean field solid, BEM dashed); (f)-(g) the path "
    f"study on the first surfaces on a coarser grid (quick mode {PATH_ENSEMBLES['quick'].realisations} on "
    f"{PATH_ENSEMBLES['quick'].grid_nodes}^2, full mode {PATH_ENSEMBLES['full'].realisations} on "
    f"{PATH_ENSEMBLES['full'].grid_nodes}^2): (f) hysteresis, the dc ramp down against the ramp up per surface and "
    "precision; (g) the spread of the area at p0 over the solver paths per surface (cold start, voltage ramp up and "
    f"down, the solver's approach from first contact in {APPROACH_STEPS} displacement steps then load control; mixed "
    "and double precision; filled: the quoted branch is not the state of lowest potential, the elastic and attraction "
    "energy plus p0 u_bar of bem.energy); (h) the solver's steps per state over its 0 V cold-start count on the same "
    "grid (the dc and the ac ramp up of the ladder, the dc paths of the path study). "
    f"The tables quote the {tables.QUOTED[0]} branch in {tables.QUOTED[1]} precision at every voltage: the voltage "
    "raised from 0 V at p0, each step warm-started from the last, the branch the mean field's default root follows; "
    "the paths and path_summary tables give each state's energy and whether the quoted one is the lowest. Intervals "
    "over the "
    f"realisations: Student's t and the percentile bootstrap ({BOOTSTRAP_RESAMPLES} seeded resamples) in the tables.")


# --- drawing -----------------------------------------------------------------------------------

STYLES = {"dc": ("o", "-", "tab:blue"), "ac": ("s", "--", "tab:green")}
"""Marker, theory line style and colour per drive mode."""

STEP_CURVES = (("ladder", "ramp up", "mixed", "dc"), ("ladder", "ramp up", "mixed", "ac"),
               ("paths", "cold", "mixed", "dc"), ("paths", "cold", "double", "dc"), ("paths", "approach", "mixed", "dc"))
"""(study, path, precision, drive) of the step counts drawn in panel (h), each from its 0 V state; the steps
table has every path."""

STEP_AXIS_HEADROOM = 3.0
"""Factor by which the top of the step axis (h) is raised above the data, so that its legend clears the curves."""

LABELLED_MINOR = (2.0, 3.0, 5.0)
"""Mantissas of the minor ticks that get a label on the ratio and step axes."""

SEPARATION_FLOOR = 1e-9
"""Lower end (m) of the mean-separation axis: near full contact the mean field's u(p_eff) falls far below
the BEM's (the table holds both)."""

PANELS = (("area_fraction", "$A/A_0$"), ("effective_pressure_pa", "$p_\\mathrm{eff}$ (Pa)"),
          ("mean_separation_m", "$\\bar u$ (m)"), ("mean_adhesive_stress_pa", "$\\langle\\sigma_\\mathrm{adh}\\rangle$ (Pa)"))
"""The quantities of the top row: column, axis label."""


def _errors(rows: pd.DataFrame, stem: str) -> np.ndarray:
    mean = rows[stem].to_numpy(float)
    errors = np.array([mean - rows[f"{stem}_t_low"], rows[f"{stem}_t_high"] - mean], dtype=float)
    return np.where(np.isfinite(errors), np.maximum(errors, 0.0), 0.0)


def _draw_values(axes, theory: pd.DataFrame, summary: pd.DataFrame) -> None:
    for ax, (quantity, label) in zip(axes, PANELS):
        for mode, (marker, line, colour) in STYLES.items():
            curve = theory[theory.electroadhesion_mode == mode]
            positive = curve[quantity] > 0
            ax.plot(curve.voltage_v[positive], curve[quantity][positive], line, color=colour, linewidth=1.1,
                    label=f"mean field {mode}")
            rows = summary[(summary.electroadhesion_mode == mode) & (summary[f"{quantity}_bem"] > 0)]
            ax.errorbar(rows.voltage_v, rows[f"{quantity}_bem"], yerr=_errors(rows, f"{quantity}_bem"), fmt=marker,
                        color=colour, markerfacecolor="none", markersize=3.5, capsize=1.5, label=f"BEM {mode}")
            if quantity == "area_fraction":
                ax.plot(rows.voltage_v, rows.area_fraction_corrected_bem, "x", color=colour, markersize=3.5)
        ax.set_yscale("log")
        ax.set_ylabel(label)
    axes[2].set_ylim(bottom=SEPARATION_FLOOR)
    axes[2].legend(loc="lower left", fontsize="x-small")  # the empty corner: small V, gaps far below the BEM's


def _plain_log_labels(ax) -> None:
    """Tick labels of a log axis spanning about a decade as plain numbers (0.2, 0.5, 1, 3), not powers of ten;
    of the minor ticks only those at 2, 3 and 5 times a power of ten are labelled."""
    ax.yaxis.set_major_formatter(ticker.StrMethodFormatter("{x:g}"))  # as the S5 and slope figures' axes
    ax.yaxis.set_minor_formatter(ticker.FuncFormatter(
        lambda value, _: f"{value:g}" if round(value / 10.0 ** np.floor(np.log10(value)), 6) in LABELLED_MINOR else ""))
    ax.tick_params(axis="y", which="minor", labelsize="x-small")


def _draw_ratio(ax, summary: pd.DataFrame, crossings: pd.DataFrame) -> None:
    for mode, (marker, line, colour) in STYLES.items():
        rows = summary[summary.electroadhesion_mode == mode]
        ax.errorbar(rows.voltage_v, rows.area_fraction_ratio, yerr=_errors(rows, "area_fraction_ratio"), fmt=marker,
                    linestyle=line, linewidth=0.8, color=colour, markerfacecolor="none", markersize=3.5, capsize=1.5,
                    label=mode)
        ax.fill_between(rows.voltage_v, rows.area_fraction_corrected_ratio_grid_low,
                        rows.area_fraction_corrected_ratio_grid_high, color=colour, alpha=0.15, linewidth=0)
        ax.plot(rows.voltage_v, rows.area_fraction_corrected_ratio, "x", color=colour, markersize=3.5)
        for source, style in (("mean field", "-"), ("BEM", "--")):
            for voltage in crossings[(crossings.electroadhesion_mode == mode) & (crossings.source == source)].voltage_v:
                if np.isfinite(voltage):
                    ax.axvline(voltage, color=colour, linestyle=style, linewidth=0.7, alpha=0.7)
    ax.axhline(1.0, **REFERENCE)
    ax.set_yscale("log")
    _plain_log_labels(ax)
    ax.set_ylabel("$A/A_0$: BEM / mean field")
    ax.legend(loc="lower left", fontsize="x-small")


def _draw_paths(hysteresis_ax, spread_ax, steps_ax, hysteresis: pd.DataFrame, paths: pd.DataFrame,
                steps: pd.DataFrame) -> None:
    for (seed, precision), rows in hysteresis.groupby(["seed", "precision"]):
        hysteresis_ax.plot(rows.voltage_v, 100.0 * rows.relative_difference, "-" if precision == "mixed" else ":",
                           marker=".", linewidth=0.8, label=f"{seed} {precision}")
    hysteresis_ax.axhline(0.0, **REFERENCE)
    hysteresis_ax.set_ylabel("ramp down / up - 1 (%)")
    hysteresis_ax.legend(loc="upper left", fontsize=5, ncols=2)
    for seed, rows in paths.groupby("seed"):
        line, = spread_ax.plot(rows.voltage_v, 100.0 * rows.relative_spread, "-", linewidth=0.8, label=str(seed))
        off = rows[~rows.quoted_is_lowest]
        spread_ax.plot(off.voltage_v, 100.0 * off.relative_spread, "o", color=line.get_color(), markersize=3.5)
    spread_ax.set_ylabel("area spread over paths (%)")
    spread_ax.legend(loc="upper left", fontsize=5)
    for study, path, precision, drive in STEP_CURVES:
        rows = steps[(steps.study == study) & (steps.path == path) & (steps.precision == precision)
                     & steps.electroadhesion_mode.isin((drive, ZERO_STEP[1]))].sort_values("voltage_v")
        if rows.empty:
            continue
        grid = int(rows.grid_nodes.iloc[0])
        steps_ax.plot(rows.voltage_v, rows.steps_over_zero_volt, "-" if precision == "mixed" else ":",
                      marker="." if drive == "dc" else "s", markersize=3 if drive == "dc" else 2.5,
                      linewidth=1.4 if study == STUDIES[0] else 0.7, label=f"{path} {drive} {precision} {grid}$^2$")
    steps_ax.axhline(tables.STEP_FACTOR, **REFERENCE)
    steps_ax.set_yscale("log")
    steps_ax.set_ylim(top=STEP_AXIS_HEADROOM * steps_ax.get_ylim()[1])  # room for the legend above the curves
    _plain_log_labels(steps_ax)
    steps_ax.set_ylabel("steps / 0 V cold-start steps")
    steps_ax.legend(loc="upper left", fontsize=5)


def plot(data: dict[str, pd.DataFrame], config: RunConfig) -> Figure:
    """Top: the four quantities against V0; bottom: the area ratio, hysteresis, path spread, solver steps."""
    fig = figure("double", aspect=0.62)
    axes = fig.subplots(2, 4).ravel()
    _draw_values(axes[:4], data["theory"], data["summary"])
    _draw_ratio(axes[4], data["summary"], data["crossings"])
    _draw_paths(axes[5], axes[6], axes[7], data["hysteresis"], data["paths"], data["steps"])
    for ax, letter in zip(axes, "abcdefgh"):
        ax.set_title(f"({letter})", loc="left", fontsize="small")
        ax.set_xlabel("$V_0$ (V)")
    return fig

"""The README's measured table, rendered from the benchmark records and the committed figure data.

Every number of the table ``## Validation and performance (measured)`` comes from a file: the
benchmark records of ``benchmarks/results/`` (written by ``--json`` of the benchmarks, see
``benchmarks/records.py``) or the data CSVs of the committed gallery (``figures/data/`` of the
full build where it exists, else ``figures/quick/data/``).  Each row names its file and the
commit (and, for records, the UTC date) that computed it; a row whose file does not exist says
``not recorded`` and gives the command that writes it.  Timings are shown as ratios measured in
one run (ours against a reference, one step against one FFT pair); absolute times only as
"on this machine" context.

Run (from the repository root)::

    python -m benchmarks.readme_table           # print the block
    python -m benchmarks.readme_table --write   # replace the block between the markers in README.md
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

if __package__ in (None, ""):  # run as a script (python benchmarks/readme_table.py): use the checkout
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.records import read_record  # noqa: E402
from compare.cache import read_csv_header, read_data_csv  # noqa: E402
from persson.support.files import atomic_write  # noqa: E402

__all__ = ["BEGIN", "END", "Row", "main", "render_block", "render_rows", "replace_block"]

ROOT = Path(__file__).resolve().parents[1]
BEGIN = "<!-- measured-table:begin -->"
END = "<!-- measured-table:end -->"
RESULTS = "benchmarks/results"
GALLERIES = ("figures", "figures/quick")
"""Gallery directories searched for a figure's data: the full build first, then the quick one."""

RMD_COMMANDS = {
    "rmd": "python -m benchmarks.bench_rmd --sizes 256 512 1024 --cg-max 1024 --lj-max 0 --double-max 1024 "
           "--json benchmarks/results/rmd.json",
    "rmd_large": "python -m benchmarks.bench_rmd --sizes 2048 4096 --json benchmarks/results/rmd_large.json",
    "rmd_8192": "python -m benchmarks.bench_rmd --sizes 8192 --cg-max 0 --lj-max 0 --double-max 0 --tamaas-max 0 "
                "--json benchmarks/results/rmd_8192.json",
}
"""The command that writes each RMD record (shown in a "not recorded" row)."""
NO_SOURCE = "—"
"""The source column of a row whose file does not exist."""


@dataclass(frozen=True)
class Row:
    """One table row: what was checked, the result and where the result came from."""

    check: str
    result: str
    source: str

    def markdown(self) -> str:
        return f"| {self.check} | {self.result} | {self.source} |"


def _number(value: float, digits: int = 2) -> str:
    """``value`` to ``digits`` significant digits: plain from 1e-3 to 1e5 (``550``, ``0.061``), else ``5.9e-9``."""
    rounded = float(f"{value:.{digits}g}")
    if not math.isfinite(rounded):
        return str(rounded)
    if rounded == 0 or 1e-3 <= abs(rounded) < 1e5:
        return f"{rounded:.{max(digits, 1) + 6}g}"
    return _strip_zeros(_sci(rounded, digits))


def _strip_zeros(text: str) -> str:
    """``5.90e-9`` -> ``5.9e-9``: the trailing zeros of a scientific mantissa."""
    mantissa, exponent = text.split("e")
    return f"{mantissa.rstrip('0').rstrip('.') if '.' in mantissa else mantissa}e{exponent}"


def _sci(value: float, digits: int = 2) -> str:
    """``value`` as ``5.9e-9`` (``digits`` significant digits, always scientific)."""
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _ratio(value: float) -> str:
    """A ratio near 1 with two decimals (``0.63``)."""
    return f"{value:.2f}"


def _speed_ratio(ratio: float) -> str:
    """``ratio`` (reference time over ours) as "R× faster", or "R× slower" below 1."""
    return f"{_number(ratio, 3)}× faster" if ratio >= 1 else f"{_number(1.0 / ratio, 3)}× slower"


def _percent(value: float, digits: int = 2) -> str:
    return f"{_number(100.0 * value, digits)} %"


def _not_recorded(command: str) -> str:
    return f"not recorded: run `{command}`"


# ----------------------------------------------------------------------------------------------
# sources


@dataclass(frozen=True)
class RecordSource:
    """A benchmark record and the file it was read from (relative to the repository root)."""

    path: str
    record: Mapping[str, Any]

    @property
    def results(self) -> Mapping[str, Any]:
        return self.record["results"]

    def citation(self) -> str:
        build = self.record["build"]
        commit = (build.get("git_commit") or "unknown")[:7]
        modified = ", modified" if build.get("git_dirty") else ""
        return f"`{self.path}` (commit {commit}{modified}, {self.record['date_utc'][:10]})"

    def machine(self) -> str:
        machine = self.record["machine"]
        load = machine.get("load_average")
        load_text = f", load {load[0]:.1f}" if load else ""
        return f"{machine['cpu_count']} cores{load_text}"


@dataclass(frozen=True)
class CsvSource:
    """A figure data CSV (its table and its ``# key: value`` header)."""

    path: str
    table: Any
    header: Mapping[str, str]

    def citation(self) -> str:
        commit = self.header.get("computed_commit") or self.header.get("git_commit") or "unknown"
        mode = self.header.get("mode")
        mode_text = f"{mode} mode, " if mode else ""
        return f"`{self.path}` ({mode_text}commit {commit[:7]})"


def load_record(root: Path, name: str) -> RecordSource | None:
    relative = f"{RESULTS}/{name}.json"
    record = read_record(root / relative)
    return None if record is None else RecordSource(relative, record)


def load_csv(root: Path, name: str) -> CsvSource | None:
    """The data CSV ``name`` of the first gallery (full, then quick) that holds it, or None."""
    for directory in GALLERIES:
        relative = f"{directory}/data/{name}.csv"
        if (root / relative).is_file():
            return CsvSource(relative, read_data_csv(root / relative), read_csv_header(root / relative))
    return None


def _make_command(figure: str) -> str:
    return f"python -m compare make {figure}"


# ----------------------------------------------------------------------------------------------
# rows from the figure data


def _unconverged_note(table) -> str:
    """`` (not all converged)`` when a solve of the figure's table did not converge, else empty."""
    return "" if bool(table["converged"].all()) else " (not all converged)"


def westergaard_row(root: Path) -> Row:
    source = load_csv(root, "S3a_rmd")
    check = "Westergaard sinusoid (SI Fig. S3a)"
    if source is None:
        return Row(check, _not_recorded(_make_command("S3a")), NO_SOURCE)
    table = source.table
    nodes = int(table["nodes_per_wavelength"].iloc[0])
    worst = float(table["edge_error_grid_spacings"].abs().max())
    return Row(f"{check}, {nodes} nodes per wavelength",
               f"contact edges within {_number(worst)} grid spacings of the analytic edges at {len(table)} loads "
               f"up to A/A0 = {_number(float(table['area_fraction'].max()))}"
               + _unconverged_note(table),
               source.citation())


def coated_sphere_row(root: Path) -> Row:
    source = load_csv(root, "S3b_rmd")
    check = "Rigid sphere on a coated half-space (SI Fig. S3b)"
    if source is None:
        return Row(check, _not_recorded(_make_command("S3b")), NO_SOURCE)
    table = source.table
    grids = sorted(table["nodes_per_side"].unique())
    worst = [f"{_percent(float(table.loc[table['nodes_per_side'] == n, 'relative_error'].abs().max()))} ({n}²)"
             for n in grids]
    forces = table["force_n"]
    return Row(check,
               f"contact radius within {', '.join(worst)} of the semi-analytic radius, loads "
               f"{_number(float(forces.min()))} to {_number(float(forces.max()))} N"
               + _unconverged_note(table),
               source.citation())


def agreement_row(root: Path) -> Row:
    source = load_csv(root, "agreement_table")
    check = "mean field vs BEM at each voltage, same spectrum, skin, load and law"
    if source is None:
        return Row(check, _not_recorded(_make_command("agreement")), NO_SOURCE)
    table = source.table
    ratios = [f"{_ratio(r.area_fraction_ratio)} [{_ratio(r.area_fraction_ratio_ci_low)}, "
              f"{_ratio(r.area_fraction_ratio_ci_high)}] at {_number(float(r.voltage_v), 3)} V"
              for r in table.itertuples()]
    level = float(table["confidence_level"].iloc[0])
    gallery = source.path.rsplit("/data/", 1)[0]
    return Row(check,
               f"contact area BEM / mean field {'; '.join(ratios)} ({_percent(level, 3)} confidence intervals, "
               f"{int(table['realisations'].iloc[0])} realisations of {int(table['grid_nodes'].iloc[0])}² nodes); "
               f"all ratios with their intervals in `{gallery}/agreement.md`, written by "
               f"`{_make_command('agreement')}`",
               source.citation())


def _law(voltage: float, mode: str) -> str:
    return f"{_number(voltage, 3)} V" + ("" if mode == "none" else f" {mode}")


def _seed_changes(law, grids, column: str):
    """Per seed, the relative change of ``column`` from the second finest to the finest of ``grids``."""
    coarse, fine = (law.loc[law["grid_nodes"] == n].set_index("seed")[column] for n in grids[-2:])
    return (fine / coarse - 1.0).dropna()


def _change_text(changes) -> str:
    """The seed mean of ``changes`` (relative), with their range where there are several."""
    text = _signed_percent(float(changes.mean()))
    if len(changes) > 1:
        text += f" ({_signed_percent(float(changes.min()))} to {_signed_percent(float(changes.max()))})"
    return text


def grid_convergence_row(root: Path) -> Row:
    source = load_csv(root, "convergence_grids")
    check = "BEM grid convergence (figure `convergence`)"
    if source is None:
        return Row(check, _not_recorded(_make_command("convergence")), NO_SOURCE)
    limits = load_csv(root, "convergence_limits")
    table = source.table if "seed" in source.table else source.table.assign(seed=0)
    grids = sorted(table["grid_nodes"].unique())
    seeds = table["seed"].nunique()
    parts = []
    for (voltage, mode), law in table.groupby(["voltage_v", "electroadhesion_mode"], sort=False):
        text = (f"{_law(voltage, mode)}: A/A0 {_change_text(_seed_changes(law, grids, 'area_fraction'))}, "
                f"mean separation {_change_text(_seed_changes(law, grids, 'mean_separation_m'))}")
        if limits is not None:
            flagged = limits.table.query("voltage_v == @voltage and electroadhesion_mode == @mode "
                                         "and quantity == 'area_fraction'")
            order = flagged.loc[flagged["asymptotic"].astype(bool), "observed_order"]
            if len(order):
                median = _number(float(order.median()))
                text += (f" (A/A0 observed order {median})" if len(flagged) == 1 else
                         f" (A/A0 asymptotic on {len(order)} of {len(flagged)} seeds, median observed order {median})")
        parts.append(text)
    citations = source.citation() + ("" if limits is None else ", " + limits.citation())
    over = "" if seeds == 1 else f", mean over {seeds} seeds (range)"
    return Row(f"{check}, {_size(grids[0])} to {_size(grids[-1])}, {seeds} {'seed' if seeds == 1 else 'seeds'}",
               f"change from {_size(grids[-2])} to {_size(grids[-1])}{over}: " + "; ".join(parts)
               + _unconverged_note(table), citations)


def _signed_percent(value: float) -> str:
    return f"{'+' if value >= 0 else '−'}{_percent(abs(value))}"


# ----------------------------------------------------------------------------------------------
# rows from the benchmark records


def kernel_row(root: Path) -> Row:
    source = load_record(root, "kernel")
    if source is None:
        return Row("M_zz of a layered solid on an rfft grid",
                   _not_recorded("python -m benchmarks.bench_kernel --json benchmarks/results/kernel.json"), NO_SOURCE)
    r = source.results
    return Row(f"M_zz on a {r['grid']}² rfft grid ({r['layers']} layers on a half-space)",
               f"{_number(r['ratio'])} rfft2+irfft2 pairs (budget {_number(r['max_ratio'])}; on this machine "
               f"{_number(r['kernel_seconds'] * 1e3)} ms against {_number(r['fft_pair_seconds'] * 1e3)} ms a pair, "
               f"best of {r['repeats']}, {source.machine()})",
               source.citation())


def meanfield_row(root: Path) -> Row:
    source = load_record(root, "meanfield")
    if source is None:
        return Row("mean-field solve and sweep with electroadhesion",
                   _not_recorded("python -m benchmarks.bench_meanfield --json benchmarks/results/meanfield.json"), NO_SOURCE)
    r = source.results["old_and_new"]
    old, new = r["old"], r["new"]
    volts = _number(r["voltage_v"], 3)
    threads = f" on {r['sweep_threads']} threads" if "sweep_threads" in r else ""  # records before the threaded sweep
    return Row(f"mean-field solve with electroadhesion ({volts} V, {r['q_points']} q nodes); "
               f"{r['sweep_pressures']}-pressure sweep at {volts} V",
               f"against the code of {r['reference_commit'][:7]} in the same run: solve "
               f"{_number(old['solve_wall_s'] / new['solve_wall_s'])}× faster in wall time "
               f"({_number(old['solve_cpu_s'] / new['solve_cpu_s'])}× CPU; {new['solve_states']} mean-field states "
               f"against {old['solve_states']}), sweep {_number(old['sweep_wall_s'] / new['sweep_wall_s'])}× "
               f"({_number(old['sweep_cpu_s'] / new['sweep_cpu_s'])}× CPU; {new['sweep_states']} states against "
               f"{old['sweep_states']}); results equal to {_sci(r['solve_difference'])} (solve) and "
               f"{_sci(r['sweep_difference'])} (sweep); on this machine solve {_number(new['solve_wall_s'] * 1e3)} ms, "
               f"sweep {_number(new['sweep_wall_s'])} s wall{threads}, fastest of {r['repeats']} ({source.machine()})",
               source.citation())


def fingertip_row(root: Path) -> Row:
    source = load_record(root, "fingertip")
    if source is None:
        return Row("two-scale fingertip: a force x voltage sweep",
                   _not_recorded("python -m benchmarks.bench_fingertip --json benchmarks/results/fingertip.json"),
                   NO_SOURCE)
    r = source.results
    forces, voltages = r["forces_n"], r["voltages_v"]
    converged = "all converged" if r["all_converged"] else "NOT all converged"
    return Row(f"two-scale fingertip (fingercontact.Fingertip): {len(forces)} forces "
               f"({_number(min(forces), 3)}–{_number(max(forces), 3)} N) × {len(voltages)} voltages "
               f"({_number(min(voltages), 3)}–{_number(max(voltages), 3)} V, {_number(r['frequency_hz'], 3)} Hz) on a "
               f"{r['grid']}² free-boundary grid",
               f"{_number(r['convolutions_per_contact'], 3)} full-grid convolution times per contact, "
               f"{_number(r['newton_steps_mean'], 3)} Newton steps on average, {converged}; on this machine the "
               f"sweep took {_number(r['sweep_s'], 3)} s (target {_number(r['target_s'])} s; micro tables "
               f"{_number(r['tables_s'])} s and kernel {_number(r['kernel_s'])} s once; {source.machine()})",
               source.citation())


def _rmd_rows(root: Path, name: str) -> tuple[RecordSource | None, list[Mapping[str, Any]]]:
    source = load_record(root, name)
    return source, ([] if source is None else list(source.results["rows"]))


def _size(n: int) -> str:
    return f"{n}²"


def _area_difference(difference: float) -> str:
    return "identical contact area" if difference == 0 else f"contact area difference {_sci(abs(difference))}"


def rmd_cg_row(root: Path) -> Row:
    source, rows = _rmd_rows(root, "rmd")
    check = "RMD hard wall vs our Polonsky–Keer CG (same surface and load)"
    compared = [row for row in rows if "cg_seconds" in row]
    if not compared:
        return Row(check, _not_recorded(RMD_COMMANDS["rmd"]), NO_SOURCE if source is None else source.citation())
    parts = [f"{_size(row['n'])}: {_area_difference(row['area_fraction'] - row['cg_area_fraction'])}, "
             f"pressures within {_sci(row['pressure_difference'])} (relative L2), separations within "
             f"{_sci(row['gap_difference'])} h_rms" for row in compared]
    return Row(check, "; ".join(parts), source.citation())


def rmd_speed_row(root: Path) -> Row:
    source, rows = _rmd_rows(root, "rmd")
    check = "RMD hard wall, load control"
    if not rows:
        return Row(check, _not_recorded(RMD_COMMANDS["rmd"]), NO_SOURCE)
    settings = source.results["settings"]
    if "rms_slope" in settings:
        check += f", rms slope {_number(settings['rms_slope'])}"
    parts = []
    for row in rows:
        text = (f"{_size(row['n'])}: {row['steps']} steps, {_number(row['step_cost_pairs'], 3)} float64 "
                f"rfft2+irfft2 pairs per step in wall time ({_number(row['fft_calls'] / max(row['steps'], 1), 3)} "
                f"rfft2 per step by count)")
        if "cg_seconds" in row:
            text += f", {_number(row['cg_seconds'] / row['seconds'])}× faster than our CG ({row['cg_iterations']} iterations)"
        parts.append(text + f"; on this machine {_number(row['seconds'])} s, a pair {_number(row['fft_pair_seconds'] * 1e3)} ms")
    areas = [100.0 * row["area_fraction"] for row in rows]
    area = f"{min(areas):.1f}–{max(areas):.1f} %" if len(rows) > 1 else f"{areas[0]:.1f} %"
    return Row(f"{check}, p0/(E* h') = {_number(settings['pressure_ratio'])} (A/A0 = {area}), "
               f"tol {_number(settings['tolerance'])}",
               "; ".join(parts) + f" ({source.machine()})", source.citation())


def rmd_large_row(root: Path, name: str, check: str) -> Row:
    source, rows = _rmd_rows(root, name)
    if not rows:
        return Row(check, _not_recorded(RMD_COMMANDS[name]), NO_SOURCE)
    check += ", " + " and ".join(_size(row["n"]) for row in rows)
    parts = []
    for row in rows:
        estimate = row.get("estimate_mib")
        memory = (f"peak RSS of the process after the solve {_number(row['peak_rss_mib'] / 1024, 3)} GiB"
                  + ("" if estimate is None else f" (bem.memory estimate {_number(estimate / 1024, 3)} GiB)"))
        parts.append(f"{_size(row['n'])}: {row['steps']} steps{'' if row['converged'] else ' (not converged)'}, "
                     f"{_number(row['step_cost_pairs'], 3)} pairs per step, {memory}; on this machine "
                     f"{_number(row['seconds'], 3)} s")
    return Row(check, "; ".join(parts) + f" ({source.machine()})", source.citation())


def _comparison_row(root: Path, check: str, key: str, describe: Callable[[Mapping[str, Any]], str],
                    missing: str = "") -> Row:
    """A row over the RMD records' rows that hold ``key``: ``"N²: describe(row)"`` for each, joined."""
    found = [(source, row) for name in RMD_COMMANDS for source, rows in [_rmd_rows(root, name)]
             for row in rows if key in row]
    if not found:
        return Row(check, _not_recorded(RMD_COMMANDS["rmd"]) + missing, NO_SOURCE)
    citations = sorted({source.citation() for source, _ in found})
    return Row(check, "; ".join(f"{_size(row['n'])}: {describe(row)}" for _, row in found), ", ".join(citations))


def precision_row(root: Path) -> Row:
    return _comparison_row(
        root, "mixed vs double precision RMD (same surface and load)", "double_seconds",
        lambda row: (f"pressure fields within {_sci(row['double_pressure_difference'])} (relative L2), "
                     f"{row['steps']} / {row['double_steps']} steps, solve "
                     f"{_speed_ratio(row['double_seconds'] / row['seconds'])}"))


def tamaas_row(root: Path) -> Row:
    return _comparison_row(
        root, "RMD hard wall vs tamaas' Polonsky–Keer–Rey (same surface, load and tolerance, same run)",
        "tamaas_seconds",
        lambda row: (f"{_speed_ratio(row['tamaas_seconds'] / row['seconds'])} than tamaas "
                     f"{row.get('tamaas_version', '')}".rstrip()
                     + f", {_area_difference(row['area_fraction'] - row['tamaas_area_fraction'])}"),
        missing=" with tamaas installed")


def compiled_passes_row(root: Path) -> Row:
    return _comparison_row(
        root, "RMD with the compiled passes (numba backend) vs the same passes in numpy (scipy backend), same solve",
        "numpy_passes_seconds",
        lambda row: (f"{_speed_ratio(row['numpy_passes_seconds'] / row['seconds'])}, "
                     f"{_number(row['step_cost_pairs'], 3)} against {_number(row['numpy_passes_step_cost_pairs'], 3)} "
                     f"pairs per step, {row['steps']} / {row['numpy_passes_steps']} steps"))


ROW_BUILDERS: tuple[Callable[[Path], Row], ...] = (
    westergaard_row,
    coated_sphere_row,
    rmd_cg_row,
    agreement_row,
    grid_convergence_row,
    kernel_row,
    meanfield_row,
    fingertip_row,
    rmd_speed_row,
    lambda root: rmd_large_row(root, "rmd_large", "RMD hard wall, larger grids (same surface family)"),
    lambda root: rmd_large_row(root, "rmd_8192", "RMD hard wall, largest grid (same surface family, mixed precision)"),
    precision_row,
    compiled_passes_row,
    tamaas_row,
)


def render_rows(root: Path = ROOT) -> list[Row]:
    """The table's rows, in order, from the records and figure data under ``root``."""
    return [build(Path(root)) for build in ROW_BUILDERS]


def render_block(root: Path = ROOT) -> str:
    """The Markdown between the markers: a note on the sources and the table."""
    lines = ["Generated by `python -m benchmarks.readme_table --write` from the benchmark records in "
             f"`{RESULTS}/` and the committed figure data; do not edit by hand.", "",
             "| check | result | source |", "|---|---|---|"]
    lines += [row.markdown() for row in render_rows(root)]
    return "\n".join(lines)


def replace_block(text: str, block: str) -> str:
    """``text`` with everything between the markers :data:`BEGIN` and :data:`END` replaced by ``block``.

    Raises ValueError unless each marker occurs exactly once, BEGIN before END.
    """
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"the README must hold {BEGIN!r} once, followed by {END!r} once; found "
                         f"{text.count(BEGIN)} and {text.count(END)}")
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    return f"{head}{BEGIN}\n{block}\n{END}{tail}"


def current_block(text: str) -> str:
    """The text between the markers (without the newlines next to them)."""
    replace_block(text, "")  # checks the markers
    return text.split(BEGIN)[1].split(END)[0].strip("\n")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="replace the block in the README (atomically)")
    parser.add_argument("--root", type=Path, default=ROOT, help="repository root (default: this checkout)")
    parser.add_argument("--readme", type=Path, help="the README to update (default: ROOT/README.md)")
    args = parser.parse_args(argv)
    block = render_block(args.root)
    if not args.write:
        print(block)
        return 0
    readme = args.readme or args.root / "README.md"
    text = replace_block(readme.read_text(encoding="utf-8"), block)
    with atomic_write(readme) as handle:
        handle.write(text)
    print(f"wrote the measured table into {readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The README's measured table is generated: it equals what benchmarks.readme_table renders.

Also unit tests of the renderer on small synthetic records and figure data: the numbers are
formatted from the files, a missing file gives a "not recorded" row with the command that writes
it, and a record from another commit is shown with that commit.
"""
import json
import re
from pathlib import Path

import pandas as pd
import pytest

from benchmarks import readme_table
from benchmarks.records import make_record, read_record, write_record
from compare.cache import write_data_csv

ROOT = Path(__file__).resolve().parents[1]


def test_readme_block_equals_the_rendered_table():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert readme_table.current_block(text) == readme_table.render_block(ROOT), (
        "the README's measured table differs from the records; run `python -m benchmarks.readme_table --write`")


def test_readme_block_is_inside_the_measured_section():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Validation and performance (measured)", 1)[1].split("\n## ", 1)[0]
    assert readme_table.BEGIN in section and readme_table.END in section


# ---------------------------------------------------------------------------------------------
# synthetic records


def _record(path: Path, benchmark: str, results: dict, commit: str = "0123456789abcdef", dirty: bool = False,
            date: str = "2030-01-02T03:04:05+00:00") -> None:
    record = make_record(benchmark, f"python -m benchmarks.bench_{benchmark}", results)
    record.update(build={"package_version": "9.9", "git_commit": commit, "git_dirty": dirty}, date_utc=date,
                  machine={"cpu_count": 3, "platform": "test", "python": "3", "load_average": [1.25, 1.0, 1.0]})
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(record))


def _rmd_row(n: int, **extra) -> dict:
    row = {"n": n, "steps": 40, "converged": True, "seconds": 2.0, "fft_pair_seconds": 0.01,
           "step_cost_pairs": 5.0, "fft_calls": 88, "area_fraction": 0.104, "peak_rss_mib": 2048.0,
           "estimate_mib": 1536.0}
    row.update(extra)
    return row


def _rmd_results(rows: list) -> dict:
    return {"settings": {"pressure_ratio": 0.05, "rms_slope": 1.0, "tolerance": 1e-8}, "rows": rows}


@pytest.fixture
def empty_root(tmp_path):
    return tmp_path


def test_every_row_of_an_empty_checkout_says_not_recorded_with_its_command(empty_root):
    rows = readme_table.render_rows(empty_root)
    assert len(rows) == len(readme_table.ROW_BUILDERS)
    for row in rows:
        assert row.result.startswith("not recorded: run `python -m "), row
        assert not re.search(r"\d", re.sub(r"SI Fig\. S\d+[a-z]?", "", row.check)), row  # figure ids only
        assert not any(character.isdigit() for character in row.result.split("`")[0]), row
    commands = " ".join(row.result for row in rows)
    for name in ("rmd.json", "rmd_large.json", "rmd_8192.json", "kernel.json", "meanfield.json", "fingertip.json"):
        assert f"--json benchmarks/results/{name}" in commands
    assert "python -m compare make S3a" in commands


def test_fingertip_row_formats_the_sweep_from_the_record(empty_root):
    _record(empty_root / "benchmarks/results/fingertip.json", "fingertip",
            {"grid": 512, "forces_n": [0.1, 0.5, 2.0], "voltages_v": [0.0, 200.0], "frequency_hz": 125.0,
             "tables_s": 1.25, "kernel_s": 3.33, "convolution_s": 0.023, "sweep_s": 28.34, "target_s": 60.0,
             "contacts": 6, "convolutions_per_contact": 30.71, "newton_steps_mean": 5.75, "all_converged": False})
    row = readme_table.fingertip_row(empty_root)
    assert "3 forces (0.1–2 N) × 2 voltages (0–200 V, 125 Hz) on a 512² free-boundary grid" in row.check
    assert row.result.startswith("30.7 full-grid convolution times per contact, 5.75 Newton steps")
    assert "NOT all converged" in row.result and "28.3 s (target 60 s" in row.result
    assert row.source.startswith("`benchmarks/results/fingertip.json` (commit ")


def test_kernel_row_formats_the_ratio_and_cites_commit_and_date(empty_root):
    _record(empty_root / "benchmarks/results/kernel.json", "kernel",
            {"grid": 512, "repeats": 3, "layers": 4, "distinct_q": 10, "kernel_seconds": 0.0345,
             "fft_pair_seconds": 0.0101, "ratio": 3.4158, "max_ratio": 20.0})
    row = readme_table.kernel_row(empty_root)
    assert row.check == "M_zz on a 512² rfft grid (4 layers on a half-space)"
    assert row.result.startswith("3.4 rfft2+irfft2 pairs (budget 20; on this machine 34 ms against 10 ms a pair")
    assert "3 cores, load 1.2" in row.result
    assert row.source == "`benchmarks/results/kernel.json` (commit 0123456, 2030-01-02)"


def test_a_record_from_another_commit_is_shown_with_its_commit_and_dirty_flag(empty_root):
    _record(empty_root / "benchmarks/results/rmd.json", "rmd",
            _rmd_results([_rmd_row(256, cg_seconds=24.0, cg_iterations=300, cg_area_fraction=0.104,
                                   pressure_difference=5.94e-9, gap_difference=1.2e-8)]),
            commit="fedcba9876543210", dirty=True, date="2001-05-06T00:00:00+00:00")
    row = readme_table.rmd_speed_row(empty_root)
    assert row.source == "`benchmarks/results/rmd.json` (commit fedcba9, modified, 2001-05-06)"
    assert "256²: 40 steps, 5 float64 rfft2+irfft2 pairs per step" in row.result
    assert "(2.2 rfft2 per step by count), 12× faster than our CG (300 iterations)" in row.result
    assert "on this machine 2 s, a pair 10 ms" in row.result
    assert row.check == "RMD hard wall, load control, rms slope 1, p0/(E* h') = 0.05 (A/A0 = 10.4 %), tol 1e-8"
    cg = readme_table.rmd_cg_row(empty_root)
    assert cg.result == "256²: identical contact area, pressures within 5.9e-9 (relative L2), separations within 1.2e-8 h_rms"


def test_rmd_cg_row_gives_a_contact_area_difference_where_there_is_one(empty_root):
    _record(empty_root / "benchmarks/results/rmd.json", "rmd", _rmd_results(
        [_rmd_row(512, cg_seconds=1.0, cg_iterations=9, cg_area_fraction=0.1045, pressure_difference=1e-3,
                  gap_difference=2e-3), _rmd_row(1024)]))
    row = readme_table.rmd_cg_row(empty_root)
    assert row.result.startswith("512²: contact area difference 5.0e-4, pressures within 1.0e-3")
    assert "1024²" not in row.result  # solved without the CG


def test_large_rmd_rows_read_their_own_records_when_they_exist(empty_root):
    assert readme_table.rmd_large_row(empty_root, "rmd_large", "x").result.startswith("not recorded")
    _record(empty_root / "benchmarks/results/rmd_large.json", "rmd",
            _rmd_results([_rmd_row(2048), _rmd_row(4096, steps=144, converged=False)]))
    row = readme_table.rmd_large_row(empty_root, "rmd_large", "x")
    assert row.check == "x, 2048² and 4096²"
    assert "2048²: 40 steps, 5 pairs per step, peak RSS of the process after the solve 2 GiB (bem.memory estimate 1.5 GiB)" in row.result
    assert "4096²: 144 steps (not converged)" in row.result
    assert readme_table.rmd_large_row(empty_root, "rmd_8192", "y").result.startswith("not recorded")


def test_precision_row_collects_the_double_solves_of_every_record(empty_root):
    _record(empty_root / "benchmarks/results/rmd.json", "rmd", _rmd_results(
        [_rmd_row(512, double_seconds=3.0, double_steps=41, double_pressure_difference=2e-10)]), commit="a" * 40)
    _record(empty_root / "benchmarks/results/rmd_large.json", "rmd", _rmd_results(
        [_rmd_row(2048, double_seconds=2.5, double_steps=40, double_pressure_difference=1e-11)]), commit="b" * 40)
    row = readme_table.precision_row(empty_root)
    assert "512²: pressure fields within 2.0e-10 (relative L2), 40 / 41 steps, solve 1.5× faster" in row.result
    assert "2048²: pressure fields within 1.0e-11" in row.result and "solve 1.25× faster" in row.result
    assert "commit aaaaaaa" in row.source and "commit bbbbbbb" in row.source


def test_figure_rows_read_the_quick_gallery_and_prefer_the_full_one(empty_root):
    frame = pd.DataFrame({"edge_error_grid_spacings": [0.25, -0.61, 0.1], "nodes_per_wavelength": [64] * 3,
                          "area_fraction": [0.05, 0.1, 0.21], "converged": [True] * 3})
    write_data_csv(frame, empty_root / "figures/quick/data/S3a_rmd.csv", {"mode": "quick", "git_commit": "c" * 40})
    row = readme_table.westergaard_row(empty_root)
    assert row.check == "Westergaard sinusoid (SI Fig. S3a), 64 nodes per wavelength"
    assert row.result == "contact edges within 0.61 grid spacings of the analytic edges at 3 loads up to A/A0 = 0.21"
    assert row.source == "`figures/quick/data/S3a_rmd.csv` (quick mode, commit ccccccc)"
    write_data_csv(frame.assign(nodes_per_wavelength=256, converged=[True, False, True]),
                   empty_root / "figures/data/S3a_rmd.csv",
                   {"mode": "full", "git_commit": "d" * 40, "computed_commit": "e" * 40})
    row = readme_table.westergaard_row(empty_root)
    assert "256 nodes" in row.check and row.result.endswith("(not all converged)")
    assert row.source == "`figures/data/S3a_rmd.csv` (full mode, commit eeeeeee)"


def test_coated_sphere_row_gives_the_worst_error_per_grid(empty_root):
    frame = pd.DataFrame({"nodes_per_side": [64, 64, 128, 128], "force_n": [1e-5, 1.0, 1e-5, 1.0],
                          "relative_error": [0.03, -0.034, 0.005, -0.0018], "converged": [True] * 4})
    write_data_csv(frame, empty_root / "figures/quick/data/S3b_rmd.csv", {"mode": "quick", "git_commit": "f" * 40})
    row = readme_table.coated_sphere_row(empty_root)
    assert row.result == ("contact radius within 3.4 % (64²), 0.5 % (128²) of the semi-analytic radius, "
                          "loads 1e-5 to 1 N")


def test_replace_block_swaps_only_the_marked_text_and_checks_the_markers():
    text = f"head\n{readme_table.BEGIN}\nold 1.23\n{readme_table.END}\ntail\n"
    new = readme_table.replace_block(text, "| a | b |")
    assert new == f"head\n{readme_table.BEGIN}\n| a | b |\n{readme_table.END}\ntail\n"
    assert readme_table.replace_block(new, "| a | b |") == new
    assert readme_table.current_block(new) == "| a | b |"
    with pytest.raises(ValueError, match="once"):
        readme_table.replace_block("no markers", "x")
    with pytest.raises(ValueError, match="once"):
        readme_table.replace_block(f"{readme_table.END}\n{readme_table.BEGIN}", "x")


def test_write_option_updates_the_readme_from_the_records(empty_root, capsys):
    readme = empty_root / "README.md"
    readme.write_text(f"# t\n{readme_table.BEGIN}\nhand-typed 42\n{readme_table.END}\nrest\n")
    assert readme_table.main(["--root", str(empty_root)]) == 0
    printed = capsys.readouterr().out
    assert "hand-typed" not in printed and "not recorded" in printed
    assert readme_table.main(["--root", str(empty_root), "--write"]) == 0
    text = readme.read_text()
    assert "hand-typed 42" not in text and text.endswith(f"{readme_table.END}\nrest\n")
    assert readme_table.current_block(text) == readme_table.render_block(empty_root)


def test_records_round_trip_with_provenance(tmp_path):
    path = write_record(tmp_path / "k.json", "kernel", "python -m benchmarks.bench_kernel", {"ratio": 3.5})
    record = read_record(path)
    assert record["results"] == {"ratio": 3.5} and record["benchmark"] == "kernel"
    assert set(record["build"]) == {"package_version", "git_commit", "git_dirty"}
    assert record["machine"]["cpu_count"] >= 1 and record["date_utc"].endswith("+00:00")
    assert read_record(tmp_path / "missing.json") is None
    (tmp_path / "bad.json").write_text("[1, 2]")
    with pytest.raises(ValueError, match="not a benchmark record"):
        read_record(tmp_path / "bad.json")
    with pytest.raises(ValueError, match="benchmark must be"):
        make_record("", "x", {})


def test_grid_convergence_row_gives_the_change_between_the_two_finest_grids(empty_root):
    grids = pd.DataFrame({"voltage_v": [0.0] * 3 + [100.0] * 3, "electroadhesion_mode": ["none"] * 3 + ["ac"] * 3,
                          "grid_nodes": [32, 64, 128] * 2, "area_fraction": [0.3, 0.2, 0.19, 0.5, 0.4, 0.41],
                          "mean_separation_m": [1e-6, 1e-6, 1.001e-6, 2e-6, 2e-6, 2e-6], "converged": [True] * 6})
    write_data_csv(grids, empty_root / "figures/quick/data/convergence_grids.csv", {"mode": "quick", "git_commit": "1" * 40})
    row = readme_table.grid_convergence_row(empty_root)
    assert row.check.endswith("(figure `convergence`), 32² to 128², 1 seed")
    assert row.result == ("change from 64² to 128²: 0 V: A/A0 −5 %, mean separation +0.1 %; "
                          "100 V ac: A/A0 +2.5 %, mean separation +0 %")
    limits = pd.DataFrame({"voltage_v": [0.0, 100.0], "electroadhesion_mode": ["none", "ac"],
                           "quantity": ["area_fraction"] * 2, "observed_order": [1.96, float("nan")],
                           "asymptotic": [True, False]})
    write_data_csv(limits, empty_root / "figures/quick/data/convergence_limits.csv", {"mode": "quick", "git_commit": "2" * 40})
    row = readme_table.grid_convergence_row(empty_root)
    assert "0 V: A/A0 −5 %, mean separation +0.1 % (A/A0 observed order 2);" in row.result
    assert row.result.endswith("100 V ac: A/A0 +2.5 %, mean separation +0 %")
    assert "commit 1111111" in row.source and "commit 2222222" in row.source


def test_grid_convergence_row_averages_the_change_over_the_seeds(empty_root):
    """Several seeds: the seed mean of each change with its range, and how many seeds are asymptotic."""
    grids = pd.DataFrame({"seed": [1, 1, 2, 2], "voltage_v": [0.0] * 4, "electroadhesion_mode": ["none"] * 4,
                          "grid_nodes": [64, 128] * 2, "area_fraction": [0.2, 0.19, 0.2, 0.17],
                          "mean_separation_m": [1e-6, 1.001e-6, 1e-6, 1e-6], "converged": [True] * 4})
    write_data_csv(grids, empty_root / "figures/quick/data/convergence_grids.csv", {"mode": "quick", "git_commit": "1" * 40})
    limits = pd.DataFrame({"seed": [1, 2], "voltage_v": [0.0, 0.0], "electroadhesion_mode": ["none"] * 2,
                           "quantity": ["area_fraction"] * 2, "observed_order": [1.5, 3.0], "asymptotic": [True, False]})
    write_data_csv(limits, empty_root / "figures/quick/data/convergence_limits.csv", {"mode": "quick", "git_commit": "2" * 40})
    row = readme_table.grid_convergence_row(empty_root)
    assert row.check.endswith("64² to 128², 2 seeds")
    assert row.result == ("change from 64² to 128², mean over 2 seeds (range): 0 V: A/A0 −10 % (−15 % to −5 %), "
                          "mean separation +0.05 % (+0 % to +0.1 %) (A/A0 asymptotic on 1 of 2 seeds, median observed "
                          "order 1.5)")


@pytest.mark.parametrize("value, digits, text", [
    (550.2, 2, "550"), (0.0612, 2, "0.061"), (1.0e-5, 2, "1e-5"), (5.94e-9, 2, "5.9e-9"), (1.25, 3, "1.25"),
    (123456.0, 2, "1.2e5"), (0.0, 2, "0"), (float("nan"), 2, "nan"), (-0.0404, 2, "-0.04"),
    (1.2e-4, 2, "1.2e-4"), (3.0e-4, 2, "3e-4"), (-7.1e-4, 2, "-7.1e-4")])  # below 1e-3 but above 1e-5: Python's g keeps no exponent
def test_number_formatting(value, digits, text):
    assert readme_table._number(value, digits) == text


def test_speed_ratios_below_one_read_as_slower():
    from benchmarks.readme_table import _speed_ratio

    assert _speed_ratio(54.0) == "54× faster" and _speed_ratio(1.234) == "1.23× faster"
    assert _speed_ratio(0.5) == "2× slower"

"""Benchmark of the RMD solver against the Polonsky-Keer CG reference (hard wall, same surface).

Problem: self-affine surface (H = 0.8, roll-off at L/4, cut-off at half the Nyquist wavevector,
rms slope 1) on an N x N periodic grid, half-space, nominal pressure ``p0 / (E* h') = 0.05``
(about 10 % contact), relative tolerance 1e-8.  Each size runs in its own subprocess so that its
peak resident memory (``resource.getrusage``) is its own.  Per size the child measures, in the
same process:

* after a warm-up solve on 64 x 64 (the compiled backend's kernels compile or load once per process),
  the wall time of one float64 rfft2 + irfft2 pair on the grid (the unit of "step cost"; the
  fastest of 20, before and after the solves);
* the RMD hard-wall solve under load control (steps, seconds (fastest of 3 up to 1024 x 1024);
  seconds per step in pairs ("step/pair", wall time); the transforms counted ("rfft2/step":
  rfft2 calls of the profiled solve per step, both precisions: one per pair, plus the lone rfft2
  of the mean-mode update every 8 steps); the share of the solve spent in the FFT kernels, both
  precisions, from a cProfile of the first solve);
* the backend of the solve (``repr``: ``NumbaBackend`` where the ``fast`` extra is installed)
  and, optionally, the same solve under the scipy backend (the fused passes in numpy, the
  solver's path without numba): its seconds as a ratio to the default backend's;
* optionally the same solve with ``precision="double"`` (every transform in float64): its steps,
  its time per step in pairs, and the difference of the two pressure fields;
* optionally the Polonsky-Keer CG reference (iterations, seconds, and the differences of the
  two solutions: contact area, pressure field, separation field);
* optionally the Lennard-Jones wall (default parameters, warm-started from the hard-wall state),
  as a ratio to the hard-wall time;
* optionally tamaas' Polonsky-Keer-Rey solver on the same surface and load, where tamaas is
  installed (seconds as a ratio to the RMD solve, contact-area difference);
* the peak resident memory of the process once the default solve is done, before any of the
  optional solvers, next to the estimate of :func:`bem.memory.solver_bytes` for that solver
  (where ``bem.memory`` exists); the peak includes the interpreter, the imported libraries and
  the surface.

Every time per step is reported as a ratio to the fastest float64 FFT pair of the same child
(``step/pair``; the double-precision solve as ``f64 step/pair``), so that rows measured on a
loaded machine stay comparable.  8192 x 8192 is optional (about 10 GiB; run it alone)::

    python benchmarks/bench_rmd.py --sizes 256 512 1024 2048 4096 --cg-max 1024 --lj-max 2048 --double-max 2048
    python benchmarks/bench_rmd.py --sizes 8192 --cg-max 0 --lj-max 0 --double-max 0 --tamaas-max 0

``--json FILE`` writes the rows as a record (``benchmarks/records.py``, with the settings of the run);
the committed ones are ``benchmarks/results/rmd.json`` (256-1024), ``rmd_large.json`` (2048 and
4096) and ``rmd_8192.json``.

``OPENBLAS_NUM_THREADS=1`` is set before numpy is imported; the FFTs use all cores (workers=-1).
The children run with the allocator's defaults, as a user's process does: the solver's steps
allocate no grid-sized array (:mod:`bem.backend`), and the unit pair is the faster of
``scipy.fft`` and the backend's transforms into preallocated arrays (a fresh output array is
new pages from the operating system, zero-filled by the kernel at every call).
"""
from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import json  # noqa: E402
import pstats  # noqa: E402
import resource  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy import fft  # noqa: E402

if __package__ in (None, ""):  # run as a script (python benchmarks/bench_rmd.py): use the checkout
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.records import command_line, write_record  # noqa: E402

CELL = 1e-3  # m
SOLID_ARGS = (40e6, 0.49)  # Young's modulus (Pa), Poisson ratio: a stratum-corneum-like half-space
PRESSURE_RATIO = 0.05  # p0 / (E* h')
RMS_SLOPE = 1.0  # h' of the surface
TOLERANCE = 1e-8
SEED = 2018
SOLVE_REPEATS = 3  # solves per size up to 1024 x 1024 (the fastest is reported)
OPTIONAL_SIZES = (4096, 8192)  # beyond the default sizes; 8192 x 8192 needs about 10 GiB
MIB = 2.0**20


def memory_estimate_mib(n: int) -> float | None:
    """Peak MiB that ``bem.memory.solver_bytes`` predicts for the default solver (mixed precision,
    hard wall, load control), or None without the module."""
    try:
        from bem.memory import solver_bytes
    except ImportError:
        return None
    return solver_bytes(n, "mixed", "pressure") / MIB


def tamaas_row(surface, solid, pressure) -> dict:
    """tamaas' Polonsky-Keer-Rey solve of the same periodic problem, or {} where tamaas is not installed."""
    try:
        import tamaas
    except ImportError:
        return {}
    model = tamaas.ModelFactory.createModel(tamaas.model_type.basic_2d, list(surface.size), list(surface.shape))
    model.E, model.nu = solid.reduced_modulus, 0.0  # tamaas' E* = E / (1 - nu^2)
    heights = np.array(surface.heights, dtype=float)  # a writeable copy, kept alive while tamaas holds it
    solver = tamaas.PolonskyKeerRey(model, heights, TOLERANCE)
    solver.max_iter = 10000
    start = time.perf_counter()
    solver.solve(pressure)
    seconds = time.perf_counter() - start
    traction = np.asarray(model.traction, dtype=float)
    return {"tamaas_seconds": seconds, "tamaas_area_fraction": float(np.mean(traction > 0)),
            "tamaas_version": str(getattr(tamaas, "__version__", "unknown"))}


def make_problem(n: int):
    from bem.surface import random_surface
    from persson.solids import HalfSpace
    from persson.spectrum import SelfAffinePSD

    psd = SelfAffinePSD(hurst=0.8, q_rolloff=4 * 2 * np.pi / CELL, q_cutoff=n * np.pi / CELL / 2,
                        q_min=2 * np.pi / CELL, rms_slope=RMS_SLOPE)
    surface = random_surface(psd, n, CELL, rng=SEED)
    solid = HalfSpace(*SOLID_ARGS)
    pressure = PRESSURE_RATIO * solid.reduced_modulus * surface.rms_slope()
    return surface, solid, pressure


def fft_pair_seconds(n: int, repeats: int = 20) -> float:
    """Fastest of ``repeats`` wall times of one float64 rfft2 + irfft2 pair on an n x n grid (workers=-1).

    Each of two ways is timed ``repeats`` times: ``scipy.fft`` (new output arrays) and the default
    backend into preallocated ones (:mod:`bem.backend`); the fastest repetition of either is the
    unit.  The minimum, not the median: on a shared machine the pair time spreads by up to 50 %
    between runs, and the least disturbed repetition is the reproducible unit.
    """
    from bem.backend import default_backend

    backend = default_backend()
    field = np.random.default_rng(0).standard_normal((n, n))
    spectrum, back = np.empty((n, n // 2 + 1), complex), np.empty((n, n))
    pairs = (lambda: fft.irfft2(fft.rfft2(field, workers=-1), s=field.shape, workers=-1, overwrite_x=True),
             lambda: backend.irfft2(backend.rfft2(field, spectrum), field.shape, back))
    times = []
    for pair in pairs:
        for repetition in range(repeats + 1):
            start = time.perf_counter()
            pair()
            if repetition:  # the first call of each plans the transforms
                times.append(time.perf_counter() - start)
    return float(np.min(times))


def warm_up() -> None:
    """One small solve of each kind the child times, so that the one-off compilation (or the loading
    from numba's disk cache) of the compiled backend's kernels is not timed with the first large solve."""
    from bem.interactions import LennardJonesWall
    from bem.solver import RMDSolver

    surface, solid, pressure = make_problem(64)
    for options in ({}, {"precision": "double"}, {"interaction": LennardJonesWall()}):
        RMDSolver(surface, solid, **options).solve_pressure(pressure, tol=TOLERANCE)


def best_seconds(function, repeats: int) -> float:
    """Fastest wall time of ``repeats`` calls of ``function`` (inf for none)."""
    times = [np.inf]
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return float(min(times))


def fft_seconds_in(profile: cProfile.Profile) -> tuple[float, int]:
    """Total time in the pocketfft kernels (both precisions) and the number of r2c calls (the rfft2).

    The transforms into preallocated arrays call the complex pass (c2c) and the real pass (c2r)
    of an inverse transform separately; ``scipy.fft`` calls c2r alone."""
    stats = pstats.Stats(profile).stats
    seconds, calls = 0.0, 0
    for (_, _, name), (_, primitive_calls, total_time, _, _) in stats.items():
        if name.endswith(("pypocketfft.r2c>", "pypocketfft.c2r>", "pypocketfft.c2c>")):
            seconds += total_time
            calls += primitive_calls if name.endswith("r2c>") else 0
    return seconds, calls


def run_child(n: int, with_cg: bool, with_lj: bool, with_double: bool, with_tamaas: bool,
              with_numpy_passes: bool) -> dict:
    from bem.backend import get_backend
    from bem.interactions import LennardJonesWall
    from bem.solver import RMDSolver

    surface, solid, pressure = make_problem(n)
    warm_up()
    pair_before = fft_pair_seconds(n)
    start = time.perf_counter()
    solver = RMDSolver(surface, solid)
    setup = time.perf_counter() - start
    profile = cProfile.Profile()
    start = time.perf_counter()
    with profile:
        state = solver.solve_pressure(pressure, tol=TOLERANCE)
    profiled_seconds = time.perf_counter() - start
    repeats = SOLVE_REPEATS - 1 if n <= 1024 else 0  # best of a few, like the pair
    seconds = min(profiled_seconds, best_seconds(lambda: solver.solve_pressure(pressure, tol=TOLERANCE), repeats))
    pair = min(pair_before, fft_pair_seconds(n))  # the unit, timed around the solves
    fft_seconds, fft_calls = fft_seconds_in(profile)
    steps = max(state.n_steps, 1)
    result = {
        "n": n, "steps": state.n_steps, "converged": state.converged, "seconds": seconds,
        "setup_seconds": setup, "fft_pair_seconds": pair, "step_cost_pairs": seconds / steps / pair,
        "fft_calls": fft_calls, "fft_share": fft_seconds / profiled_seconds,  # both from the profiled solve
        "area_fraction": state.area_fraction, "residual": state.residual,
        "estimate_mib": memory_estimate_mib(n), "backend": repr(get_backend()),
        # the default solve's peak, before the optional solvers add theirs
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }
    if with_numpy_passes:
        numpy_solver = RMDSolver(surface, solid, backend="scipy")
        start = time.perf_counter()
        numpy_state = numpy_solver.solve_pressure(pressure, tol=TOLERANCE)
        numpy_seconds = min(time.perf_counter() - start,
                            best_seconds(lambda: numpy_solver.solve_pressure(pressure, tol=TOLERANCE), repeats))
        result.update(numpy_passes_seconds=numpy_seconds, numpy_passes_steps=numpy_state.n_steps,
                      numpy_passes_step_cost_pairs=numpy_seconds / max(numpy_state.n_steps, 1) / pair)
    if with_double:
        double_solver = RMDSolver(surface, solid, precision="double")
        double = double_solver.solve_pressure(pressure, tol=TOLERANCE)
        double_seconds = best_seconds(lambda: double_solver.solve_pressure(pressure, tol=TOLERANCE), repeats + 1)
        result.update(double_seconds=double_seconds, double_steps=double.n_steps,
                      double_step_cost_pairs=double_seconds / max(double.n_steps, 1) / pair,
                      double_pressure_difference=float(
                          np.linalg.norm(state.contact_pressure - double.contact_pressure)
                          / np.linalg.norm(double.contact_pressure)))
    if with_lj:
        start = time.perf_counter()
        smooth = RMDSolver(surface, solid, interaction=LennardJonesWall()).solve_pressure(
            pressure, tol=TOLERANCE, initial=state)
        result.update(lj_seconds=time.perf_counter() - start, lj_steps=smooth.n_steps,
                      lj_converged=smooth.converged, lj_area_fraction=smooth.area_fraction)
    if with_cg:
        from bem.reference.polonsky_keer import solve_hard_wall

        start = time.perf_counter()
        reference = solve_hard_wall(surface, solid, pressure, tol=TOLERANCE)
        result.update(
            cg_seconds=time.perf_counter() - start, cg_iterations=reference.iterations,
            cg_converged=reference.converged, cg_area_fraction=reference.area_fraction,
            pressure_difference=float(np.linalg.norm(state.contact_pressure - reference.pressure)
                                      / np.linalg.norm(reference.pressure)),
            gap_difference=float(np.max(np.abs(state.separation - reference.gap)) / surface.rms_height()),
        )
    if with_tamaas:
        result.update(tamaas_row(surface, solid, pressure))
    return result


def format_table(rows: list[dict]) -> str:
    header = (f"{'N':>5} {'steps':>5} {'RMD s':>8} {'pair ms':>8} {'step/pair':>9} {'rfft2/step':>10} "
              f"{'f64 steps':>9} {'f64 step/pair':>13} {'FFT %':>5} {'peak MiB':>9} {'est MiB':>8} "
              f"{'CG its':>6} {'CG s':>8} {'CG/RMD':>7} {'dA':>9} {'dp/p':>9} {'du/hrms':>9} "
              f"{'LJ steps':>8} {'LJ/HW':>6} {'TM/RMD':>6} {'dA TM':>9} {'np step/pair':>12} {'np/RMD':>6}  backend")
    lines = [header]
    for row in rows:
        cg = (f"{row['cg_iterations']:>6d} {row['cg_seconds']:>8.2f} {row['cg_seconds'] / row['seconds']:>7.2f} "
              f"{row['area_fraction'] - row['cg_area_fraction']:>9.1e} {row['pressure_difference']:>9.1e} "
              f"{row['gap_difference']:>9.1e}") if "cg_seconds" in row else f"{'-':>6} {'-':>8} {'-':>7} {'-':>9} {'-':>9} {'-':>9}"
        double = (f"{row['double_steps']:>9d} {row['double_step_cost_pairs']:>13.2f}" if "double_seconds" in row
                  else f"{'-':>9} {'-':>13}")
        lj = (f"{row['lj_steps']:>8d} {row['lj_seconds'] / row['seconds']:>6.2f}"
              if "lj_seconds" in row else f"{'-':>8} {'-':>6}")
        tamaas = (f"{row['tamaas_seconds'] / row['seconds']:>6.2f} "
                  f"{row['area_fraction'] - row['tamaas_area_fraction']:>9.1e}" if "tamaas_seconds" in row
                  else f"{'-':>6} {'-':>9}")
        numpy_passes = (f"{row['numpy_passes_step_cost_pairs']:>12.2f} {row['numpy_passes_seconds'] / row['seconds']:>6.2f}"
                        if "numpy_passes_seconds" in row else f"{'-':>12} {'-':>6}")
        estimate = f"{row['estimate_mib']:>8.0f}" if row.get("estimate_mib") is not None else f"{'-':>8}"
        lines.append(f"{row['n']:>5d} {row['steps']:>5d} {row['seconds']:>8.2f} {row['fft_pair_seconds'] * 1e3:>8.2f} "
                     f"{row['step_cost_pairs']:>9.2f} {row['fft_calls'] / max(row['steps'], 1):>10.2f} {double} "
                     f"{100 * row['fft_share']:>5.0f} {row['peak_rss_mib']:>9.0f} {estimate} {cg} {lj} {tamaas} {numpy_passes}  "
                     f"{row.get('backend', '-')}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512, 1024, 2048],
                        help=f"grid sizes N (N x N nodes); optional larger ones: {OPTIONAL_SIZES}")
    parser.add_argument("--cg-max", type=int, default=1024, help="largest N also solved with Polonsky-Keer CG")
    parser.add_argument("--lj-max", type=int, default=2048, help="largest N also solved with the LJ wall")
    parser.add_argument("--json", help="write the rows to this JSON file (a benchmarks.records record)")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--with-cg", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--with-lj", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--double-max", type=int, default=1024,
                        help="largest N also solved with precision='double' (all transforms in float64)")
    parser.add_argument("--with-double", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--tamaas-max", type=int, default=1024,
                        help="largest N also solved with tamaas' Polonsky-Keer-Rey, where tamaas is installed")
    parser.add_argument("--with-tamaas", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--numpy-passes-max", type=int, default=2048,
                        help="largest N also solved with backend='scipy' (the fused passes in numpy)")
    parser.add_argument("--with-numpy-passes", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child is not None:
        print(json.dumps(run_child(args.child, args.with_cg, args.with_lj, args.with_double, args.with_tamaas,
                                   args.with_numpy_passes)))
        return 0
    rows = []
    for n in args.sizes:
        command = [sys.executable, os.path.abspath(__file__), "--child", str(n)]
        if n <= args.cg_max:
            command.append("--with-cg")
        if n <= args.lj_max:
            command.append("--with-lj")
        if n <= args.double_max:
            command.append("--with-double")
        if n <= args.tamaas_max:
            command.append("--with-tamaas")
        if n <= args.numpy_passes_max:
            command.append("--with-numpy-passes")
        environment = dict(os.environ, OPENBLAS_NUM_THREADS="1")
        completed = subprocess.run(command, capture_output=True, text=True, env=environment)
        if completed.returncode != 0:
            print(completed.stderr, file=sys.stderr)
            return completed.returncode
        rows.append(json.loads(completed.stdout.strip().splitlines()[-1]))
        print(format_table(rows[-1:]).splitlines()[-1] if len(rows) > 1 else format_table(rows), flush=True)
    print()
    print(format_table(rows))
    if args.json:
        settings = {"sizes": args.sizes, "cg_max": args.cg_max, "lj_max": args.lj_max, "double_max": args.double_max,
                    "tamaas_max": args.tamaas_max, "numpy_passes_max": args.numpy_passes_max,
                    "pressure_ratio": PRESSURE_RATIO, "rms_slope": RMS_SLOPE, "tolerance": TOLERANCE, "seed": SEED,
                    "solve_repeats": SOLVE_REPEATS}
        write_record(args.json, "rmd", command_line("benchmarks.bench_rmd", argv),
                     {"settings": settings, "rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())

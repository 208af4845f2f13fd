"""Tests of bem.ensemble: ordered, executor-independent ensembles over seeds."""
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from bem.ensemble import RandomContactTask, run_ensemble
from bem.reference.polonsky_keer import solve_hard_wall
from bem.surface import random_surface
from persson.solids import HalfSpace
from persson.spectrum import SelfAffinePSD

CELL = 1e-3
PSD = SelfAffinePSD(hurst=0.8, q_rolloff=4 * np.pi / CELL, q_cutoff=16 * np.pi / CELL, q_min=2 * np.pi / CELL,
                    h_rms=1e-6)
SOLID = HalfSpace(1e6, 0.5)
SEEDS = [11, 3, 7, 0]


def hard_wall_task(seed):
    """Module-level (picklable) task: a random surface solved by the Polonsky-Keer reference."""
    surface = random_surface(PSD, 32, CELL, rng=seed)
    result = solve_hard_wall(surface, SOLID, 2e3)
    return np.concatenate([surface.heights.ravel(), result.pressure.ravel(), [result.mean_separation]])


def test_results_identical_for_serial_threads_and_processes():
    serial = [hard_wall_task(seed) for seed in SEEDS]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = run_ensemble(hard_wall_task, SEEDS, executor=pool)
    with ProcessPoolExecutor(max_workers=2) as pool:
        processes = run_ensemble(hard_wall_task, SEEDS, executor=pool)
    default = run_ensemble(hard_wall_task, SEEDS)
    for results in (threaded, processes, default):
        assert len(results) == len(SEEDS)
        for expected, got in zip(serial, results):
            np.testing.assert_array_equal(got, expected)
    # seed order, not completion order: different seeds give different results
    assert not np.array_equal(serial[0], serial[1])


def test_results_identical_on_a_dask_cluster():
    """A local Dask cluster's executor (``distributed.Client.get_executor()``) gives the serial numbers.

    Dask is not a dependency: the test runs where ``distributed`` is installed and is skipped elsewhere.
    """
    distributed = pytest.importorskip("distributed")
    serial = [hard_wall_task(seed) for seed in SEEDS]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        results = run_ensemble(hard_wall_task, SEEDS, executor=client.get_executor())
    for expected, got in zip(serial, results):
        np.testing.assert_array_equal(got, expected)


def test_empty_and_generator_seeds():
    assert run_ensemble(hard_wall_task, []) == []
    with ThreadPoolExecutor(max_workers=1) as pool:
        results = run_ensemble(hard_wall_task, (s for s in SEEDS[:2]), executor=pool)
    np.testing.assert_array_equal(results[1], hard_wall_task(SEEDS[1]))


def test_rejects_bad_arguments():
    with pytest.raises(ValueError, match="task"):
        run_ensemble(42, SEEDS)
    with pytest.raises(ValueError, match="executor"):
        run_ensemble(hard_wall_task, SEEDS, executor="threads")


def test_random_contact_task_is_picklable_and_validated():
    task = RandomContactTask(PSD, 32, CELL, SOLID, mean_pressure=2e3)
    assert pickle.loads(pickle.dumps(task)) == task
    with pytest.raises(ValueError, match="mean_pressure"):
        RandomContactTask(PSD, 32, CELL, SOLID, mean_pressure=0.0)


def test_random_contact_task_same_under_threads_and_processes():
    task = RandomContactTask(PSD, 32, CELL, SOLID, mean_pressure=2e3, tol=1e-6)
    serial = [task(seed) for seed in SEEDS[:2]]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = run_ensemble(task, SEEDS[:2], executor=pool)
    processes = run_ensemble(task, SEEDS[:2])
    assert threaded == serial and processes == serial
    summary = serial[0]
    assert summary["seed"] == SEEDS[0] and summary["converged"]
    assert summary["mean_pressure"] == pytest.approx(2e3, rel=1e-6)
    assert 0 < summary["area_fraction"] < 1
    # the same surface solved by the independent Polonsky-Keer CG
    reference = solve_hard_wall(random_surface(PSD, 32, CELL, rng=SEEDS[0]), SOLID, 2e3)
    assert summary["area_fraction"] == pytest.approx(reference.area_fraction, abs=2 / 32**2)

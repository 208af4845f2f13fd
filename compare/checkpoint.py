"""Finished tasks of a figure's computation, kept on disk: an interrupted build resumes where it stopped.

The long figures (the transition ladder, the causal experiments, the convergence and loading-path
studies, the BEM ensembles of Figs. S6-S11) hand their tasks to :func:`compare.config.open_executor`.
Inside ``python -m compare make`` each result such a task returns is written, as soon as the task
finishes, to ``<output_dir>/.cache/<figure id>/<key>.tasks/<task hash>.json``; the same build run
again after an interruption (Ctrl-C, a lost session, a killed job) takes those results instead of
recomputing them, and only the missing tasks run.  Once the figure's data are in the cache
(:mod:`compare.cache`) its task files are removed.

The task folder marks an unfinished build of the figure, which takes precedence over its cached
data.  ``--force`` empties the folders of every figure it is asked for when the make starts (and so
recomputes everything); a forced build that was interrupted is resumed by the same command
*without* ``--force``: the figures it had finished come from the cache, the others are computed,
each with the tasks it had finished kept.

A task is identified by the SHA-256 of the figure's cache key (figure, mode, version, parameters),
the digest of the solver's and the theory's sources (:func:`source_digest`: a build resumed after
``bem/`` or ``persson/`` changed recomputes its tasks instead of mixing results of two codes in one
table), the function's qualified name and the ``repr`` of its arguments (frozen dataclasses of numbers and
strings: the grid, the seed, the spectrum, the solid, the voltages).  A task whose ``repr`` holds an
object address (``<... at 0x...>``, not reproducible across processes) or whose result is not made
of numbers, strings, booleans, ``None``, lists, tuples and string-keyed dicts is simply not kept.
A task file is JSON (floats round-trip exactly), written through
:func:`persson.support.files.atomic_write`; one that cannot be read or parsed is recomputed, with
a one-line note on the ``compare.checkpoint`` logger.
"""
from __future__ import annotations

import contextvars
import functools
import hashlib
import importlib
import json
import logging
import shutil
from concurrent.futures import Executor, Future
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator

import numpy as np

from persson.support.files import atomic_write

__all__ = ["CheckpointingExecutor", "TaskStore", "current_store", "source_digest", "task_checkpoints"]

logger = logging.getLogger(__name__)

FORMAT = "fingercontact.compare.task/1"
"""The ``format`` field of every task file."""

GENERATED_SOURCES = ("_build_info.py",)
"""Files of those packages written at install time (the commit), left out of :func:`source_digest`."""


def package_sources_digest(roots: Iterable[Path]) -> str:
    """SHA-256 over the relative path and the bytes of every ``.py`` file under each folder of ``roots``
    (except :data:`GENERATED_SOURCES`), in a fixed order."""
    digest = hashlib.sha256()
    for root in roots:
        root = Path(root)
        for path in sorted(root.rglob("*.py")):
            if path.name in GENERATED_SOURCES or "__pycache__" in path.parts:
                continue
            digest.update(f"{root.name}/{path.relative_to(root).as_posix()}\n".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


@functools.lru_cache(maxsize=1)
def source_digest() -> str:
    """The digest (:func:`package_sources_digest`) of the imported packages of ``compare.staleness.DATA_SOURCES`` (``bem``, ``persson``)."""
    # imported here: importing compare must not import compare.staleness, which `python -m` runs as __main__
    from .staleness import DATA_SOURCES
    return package_sources_digest(Path(importlib.import_module(name).__file__).parent for name in DATA_SOURCES)


_STORE: contextvars.ContextVar["TaskStore | None"] = contextvars.ContextVar("compare_task_store", default=None)


class _NotPlain(TypeError):
    """A value that a task file cannot hold exactly."""


def _encoded(value: Any) -> Any:
    """``value`` as JSON-ready data; tuples tagged so that they come back as tuples."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, np.generic) and isinstance(value.item(), (bool, int, float, str)):
        return value.item()
    if isinstance(value, list):
        return [_encoded(item) for item in value]
    if isinstance(value, tuple):
        return {"__tuple__": [_encoded(item) for item in value]}
    if isinstance(value, dict) and all(isinstance(key, str) for key in value) and "__tuple__" not in value:
        return {key: _encoded(item) for key, item in value.items()}
    raise _NotPlain(type(value).__name__)


def _decoded(value: Any) -> Any:
    if isinstance(value, list):
        return [_decoded(item) for item in value]
    if isinstance(value, dict):
        if set(value) == {"__tuple__"}:
            return tuple(_decoded(item) for item in value["__tuple__"])
        return {key: _decoded(item) for key, item in value.items()}
    return value


class TaskStore:
    """The task files of one figure and cache key, in ``directory``.

    Parameters
    ----------
    directory : pathlib.Path
        Folder of the task files (created on the first store).
    figure_key : str
        The figure's cache key (:func:`compare.cache.parameter_hash`), part of every task's hash.
    sources : str, optional
        Digest of the code the tasks run, part of every task's hash (default :func:`source_digest`).
    """

    def __init__(self, directory: Path, figure_key: str, sources: str | None = None) -> None:
        self.directory, self.figure_key = Path(directory), figure_key
        self.sources = source_digest() if sources is None else sources
        self.restored = 0  # results taken from task files by this build (its computation record says so)

    def key(self, function: Callable, arguments: tuple) -> str | None:
        """The hash of one call, or None when its arguments have no reproducible ``repr``."""
        text = repr(arguments)
        if " at 0x" in text:
            return None
        name = f"{getattr(function, '__module__', '')}.{getattr(function, '__qualname__', repr(function))}"
        return hashlib.sha256(f"{self.figure_key}\n{self.sources}\n{name}\n{text}".encode()).hexdigest()

    def path(self, key: str) -> Path:
        return self.directory / f"{key}.json"

    def load(self, key: str) -> tuple[bool, Any]:
        """``(True, result)`` of a kept task, else ``(False, None)`` (absent, or unreadable: noted)."""
        path = self.path(key)
        if not path.is_file():
            return False, None
        try:
            content = json.loads(path.read_text(encoding="utf-8"))
            if content.get("format") != FORMAT or content.get("key") != key:
                raise ValueError("not a task file of this key")
            return True, _decoded(content["result"])
        except (OSError, ValueError, KeyError, AttributeError) as exc:
            logger.warning("note: task file %s not used (%s); recomputing the task", path, exc)
            return False, None

    def store(self, key: str, result: Any) -> bool:
        """Keep ``result`` of the task ``key``; False (nothing written) when it is not plain data."""
        try:
            encoded = _encoded(result)
        except _NotPlain:
            return False
        self.directory.mkdir(parents=True, exist_ok=True)
        with atomic_write(self.path(key)) as handle:
            json.dump({"format": FORMAT, "key": key, "result": encoded}, handle)
        return True

    def clear(self) -> None:
        """Remove every task file (and the folder): the figure's build is finished."""
        shutil.rmtree(self.directory, ignore_errors=True)

    def restart(self) -> None:
        """Remove every task file and leave the empty folder: a build of the figure is under way (``--force``)."""
        self.clear()
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:  # an unwritable cache: the build goes on, it only cannot be resumed
            logger.warning("note: %s not created (%s); an interruption will not be resumable", self.directory, exc)

    def pending(self) -> bool:
        """Whether a build of the figure was begun and not finished (the folder exists)."""
        return self.directory.is_dir()


@contextmanager
def task_checkpoints(store: TaskStore) -> Iterator[TaskStore]:
    """Within the block, :func:`compare.config.open_executor` keeps and reuses the tasks of ``store``."""
    token = _STORE.set(store)
    try:
        yield store
    finally:
        _STORE.reset(token)


def current_store() -> TaskStore | None:
    """The :class:`TaskStore` of the figure being built, or None outside :func:`task_checkpoints`."""
    return _STORE.get()


class CheckpointingExecutor(Executor):
    """An executor that takes kept results from ``store`` and keeps each new one as soon as it finishes.

    ``submit`` (and so ``map``, which submits every call) returns a finished future for a call
    whose result is kept, and otherwise runs the call on ``inner`` and keeps its result when it
    succeeds.  Shutting it down shuts ``inner`` down.
    """

    def __init__(self, inner: Executor, store: TaskStore) -> None:
        self.inner, self.store = inner, store

    def submit(self, fn, /, *args, **kwargs) -> Future:
        key = self.store.key(fn, (args, sorted(kwargs.items())))
        found, result = self.store.load(key) if key is not None else (False, None)
        if found:
            self.store.restored += 1
            future: Future = Future()
            future.set_result(result)
            return future
        future = self.inner.submit(fn, *args, **kwargs)
        if key is not None:
            future.add_done_callback(self._keeper(key))
        return future

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        self.inner.shutdown(wait=wait, cancel_futures=cancel_futures)

    def _keeper(self, key: str) -> Callable[[Future], None]:
        def keep(future: Future) -> None:
            if future.cancelled() or future.exception() is not None:
                return
            try:
                self.store.store(key, future.result())
            except OSError as exc:  # a full disk must not fail the computation that finished
                logger.warning("note: task file %s not written (%s)", self.store.path(key), exc)
        return keep

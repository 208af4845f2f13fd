"""The ``numpy.fft`` backend (registered as ``"numpy"``): the second backend of :mod:`bem.backend`.

It differs from the default :class:`bem.backend.ScipyBackend` only in its FFT library
(``numpy.fft`` instead of ``scipy.fft``, single-threaded) and its fused update (a numpy expression
instead of BLAS ``axpy``).  It exists to show that a backend is one file plus one registry line,
and a test runs every solve through it with ``scipy.fft`` disabled.  Results agree with the
default backend to rounding (the two FFT libraries order their operations differently).
"""
from __future__ import annotations

import numpy as np

from .backend import ArrayBackend, require_workers, write_into

__all__ = ["NumpyBackend"]


class NumpyBackend(ArrayBackend):
    """``numpy.fft`` transforms, numpy updates and reductions.

    Parameters
    ----------
    workers : int
        Accepted for the registry's ``factory(workers)`` signature (nonzero int) and ignored:
        ``numpy.fft`` runs on one thread.
    """

    def __init__(self, workers: int = 1):
        require_workers(workers)

    def rfft2(self, field: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        return write_into(out, np.fft.rfft2(field))

    def irfft2(self, spectrum: np.ndarray, shape: tuple[int, int], out: np.ndarray | None = None) -> np.ndarray:
        return write_into(out, np.fft.irfft2(spectrum, s=shape))

    def __repr__(self) -> str:
        return "NumpyBackend()"

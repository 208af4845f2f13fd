"""persson: Persson's mean-field contact mechanics for a finger on a touchscreen.

Public names are re-exported here; see the README for a runnable example.
"""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("fingercontact")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

from .electro import (
    VACUUM_PERMITTIVITY,
    DielectricLayer,
    Electroadhesion,
    InstantaneousElectroadhesion,
    crossover_frequency,
    electrical_thickness,
)
from .spectrum import (
    SelfAffinePSD,
    TabulatedPSD,
    from_surface_topography,
    psd_from_heights,
    to_surface_topography,
)
from .solids import HalfSpace, Layer, LayeredSolid
from . import presets
from .contact import CORRECTIONS, DEFAULT_CORRECTION, DEFAULT_GAMMA, contact_areas, pressure_distribution, stress_variance
from .separation import SeparationAsymptote, SeparationDistribution
from .meanfield import MeanField, MeanFieldSolution, SelfConsistencyError

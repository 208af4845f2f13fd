"""bem: deterministic residual-molecular-dynamics boundary-element contact solver."""
from persson import __version__

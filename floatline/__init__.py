"""floatline: hydrodynamic loads and time-domain analysis of long floating slender structures.

The load model is the strip-theory model for partly submerged elements of
``reference/seed.md``: loads on each sub-element at its instantaneous position relative to
the wave surface, with immersion-dependent 2D added mass and damping from Frank close-fit.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("floatline")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]

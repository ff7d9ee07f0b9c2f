"""floatline: hydrodynamic loads and time-domain analysis of long floating slender structures.

The load model is the strip-theory model for partly submerged, floating elements (Aarsnes et
al. 1988; Ormberg 1991): loads on each sub-element at its instantaneous position relative to
the local wave surface, with immersion-dependent 2D added mass and damping from Frank
close-fit.

Quick use::

    import floatline
    ds = floatline.load_model("examples/hose.yaml").run("out/hose.nc")   # xarray.Dataset
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("floatline")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__", "load_model"]


def __getattr__(name: str) -> Any:
    # load_model is imported on first use: `import floatline` stays light (no pydantic/yaml).
    if name == "load_model":
        from floatline.model import load_model

        return load_model
    raise AttributeError(f"module 'floatline' has no attribute {name!r}")

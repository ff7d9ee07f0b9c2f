"""Which compute engine the FE kernels use.

numba is optional (not a declared dependency of floatline). When it is installed the
element loops (beam, bar), the scatter into the global matrix, the block rotations and
the nodal rotation update run as compiled loops; otherwise the numpy paths, which are the
reference, run. Setting the environment variable ``FLOATLINE_NUMBA=0`` forces numpy (to
test the fallback as CI without numba sees it).
"""

from __future__ import annotations

import importlib.util
import os

#: True when the compiled kernels are used.
NUMBA_AVAILABLE: bool = (
    importlib.util.find_spec("numba") is not None and os.environ.get("FLOATLINE_NUMBA", "1") != "0"
)

"""LAPACK's banded LU (``dgbtrf``, ``dgbtrs``) from scipy's own wrapper, without ``import scipy.linalg``.

The Lagrangian solver needs two LAPACK routines, and scipy ships them in its
compiled wrapper module ``scipy.linalg._flapack``. Importing them the usual
way (``from scipy.linalg.lapack import dgbtrf``) first runs ``scipy.linalg``'s
package ``__init__``, which loads all of scipy.linalg and scipy's array-API
layer (it does ``from numpy import *``, which pulls in ``numpy.f2py`` and
``numpy.testing``): 0.36 s of a 1.2 s ``biofilm run lagrangian`` on the 2-core
test machine (``python -X importtime``), against 0.01 s for the wrapper module
alone.

`load` therefore loads that one extension module by its file, with the
standard import machinery (`importlib.machinery.ExtensionFileLoader`). The
functions are scipy's own, so results are bit-identical (a test checks it).
If scipy.linalg is already imported, or the file cannot be found or loaded
(another scipy layout, another Python), it falls back to
``scipy.linalg.lapack``, which is always correct, only slower to import.
Set ``BIOFILM_PLAIN_SCIPY=1`` to force the fallback.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys
from pathlib import Path

__all__ = ["load"]

_NAME = "scipy.linalg._flapack"


def _direct():
    """scipy's ``_flapack`` extension module loaded by its path (None if that is not possible)."""
    spec = importlib.util.find_spec("scipy")
    if spec is None or spec.origin is None:
        return None
    folder = Path(spec.origin).parent / "linalg"
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / ("_flapack" + suffix)
        if path.is_file():
            loader = importlib.machinery.ExtensionFileLoader(_NAME, str(path))
            module = importlib.util.module_from_spec(
                importlib.util.spec_from_file_location(_NAME, str(path), loader=loader))
            loader.exec_module(module)
            # Leave sys.modules as a normal ``import scipy.linalg`` expects to find it: that
            # import then sets the module up as the package attribute itself.
            sys.modules.pop(_NAME, None)
            return module
    return None


def load():
    """(dgbtrf, dgbtrs): scipy's LAPACK wrappers, by the fast path when it is safe."""
    if "scipy.linalg" not in sys.modules and not os.environ.get("BIOFILM_PLAIN_SCIPY"):
        try:
            module = _direct()
        except Exception:  # any failure of the fast path: the plain import below is correct
            module = None
        if module is not None and hasattr(module, "dgbtrf") and hasattr(module, "dgbtrs"):
            return module.dgbtrf, module.dgbtrs
    from scipy.linalg.lapack import dgbtrf, dgbtrs

    return dgbtrf, dgbtrs

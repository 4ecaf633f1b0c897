"""The names of the wrinkling closures (a light module: no numpy, so ``--help`` stays fast).

The closures themselves are in `chemomech.wrinkling` (docs/model.md section 9); their names and
codes in `chemomech.codes`.
"""

from __future__ import annotations

from .codes import CLOSURES, DEFAULT_CLOSURE
from .errors import ParameterError

__all__ = ["CLOSURES", "DEFAULT_CLOSURE", "check_closure"]


def check_closure(closure) -> str:
    """Return `closure` if it names a closure of `CLOSURES`, else raise `ParameterError`.

    >>> check_closure("si")
    'si'
    """
    if not isinstance(closure, str) or closure not in CLOSURES:
        raise ParameterError("closure", closure, " or ".join(repr(c) for c in CLOSURES),
                             hint="'script': the published FEniCS script; 'si': derived from SI VI")
    return closure

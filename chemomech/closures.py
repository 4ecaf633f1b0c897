"""The names of the wrinkling closures (a light module: no numpy, so ``--help`` stays fast).

The closures themselves are in `chemomech.wrinkling` (docs/model.md section 9).
"""

from __future__ import annotations

from .errors import ParameterError

__all__ = ["CLOSURES", "DEFAULT_CLOSURE", "check_closure"]

#: The closures `chemomech.wrinkling.wrinkle_closure` implements (docs/model.md section 9).
CLOSURES = ("si", "script")
#: The published script's closure, with which the paper's figures were made.
DEFAULT_CLOSURE = "script"


def check_closure(closure) -> str:
    """Return `closure` if it names a closure of `CLOSURES`, else raise `ParameterError`.

    >>> check_closure("si")
    'si'
    """
    if not isinstance(closure, str) or closure not in CLOSURES:
        raise ParameterError("closure", closure, " or ".join(repr(c) for c in CLOSURES),
                             hint="'script': the published FEniCS script; 'si': derived from SI VI")
    return closure

"""Exceptions shared by every solver.

`ParameterError` is raised for bad input before any work is done and always
names the parameter, the offending value and the allowed range.
`ConvergenceError` is raised by a solver that cannot continue and says where
(the time tau) and why.
"""

from __future__ import annotations

import math

__all__ = ["ParameterError", "ConvergenceError", "Interrupted", "check_range", "check_positive", "check_finite"]


class ParameterError(ValueError):
    """A parameter is outside its allowed range.

    Parameters
    ----------
    name : str
        Name of the parameter as the user passes it.
    value : object
        The offending value.
    allowed : str
        Human-readable description of the allowed range, e.g. ``"(0, 0.5)"``.
    """

    def __init__(self, name: str, value, allowed: str, hint: str = ""):
        self.name = name
        self.value = value
        self.allowed = allowed
        msg = f"parameter '{name}' = {value!r} is out of range; allowed: {allowed}"
        if hint:
            msg += f" ({hint})"
        super().__init__(msg)


class ConvergenceError(RuntimeError):
    """A solver could not continue.

    Parameters
    ----------
    message : str
        Why the solver stopped.
    tau : float, optional
        Dimensionless time at which it stopped.
    """

    def __init__(self, message: str, tau: float | None = None):
        self.tau = tau
        if tau is not None:
            message = f"at tau = {tau:.6g}: {message}"
        super().__init__(message)


class Interrupted(KeyboardInterrupt):
    """A run stopped by the user (Ctrl-C, or SIGTERM turned into it by the command line).

    It is a `KeyboardInterrupt`, so code that does not know it still stops; ``tau`` is
    the last time the solver had reached (None: before the first step).
    """

    def __init__(self, tau: float | None = None):
        self.tau = tau
        where = "before the first step" if tau is None else f"at tau = {tau:.6g}"
        super().__init__(f"interrupted {where}")


def check_finite(name: str, value) -> float:
    """Return ``float(value)``, raising `ParameterError` if it is not a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a finite real number") from None
    if not math.isfinite(v):
        raise ParameterError(name, value, "a finite real number")
    return v


def check_range(name: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False) -> float:
    """Check ``lo <= value <= hi`` (``<`` where open) and return it as float.

    >>> check_range("k_r", 0.15, 0, 1, hi_open=True)
    0.15
    """
    v = check_finite(name, value)
    bad = False
    if lo is not None:
        bad |= v <= lo if lo_open else v < lo
    if hi is not None:
        bad |= v >= hi if hi_open else v > hi
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        if lo is None:
            left = "("
        if hi is None:
            right = ")"
        raise ParameterError(name, value, f"{left}{lo_s}, {hi_s}{right}")
    return v


def check_positive(name: str, value) -> float:
    """Check ``value > 0`` and return it as float."""
    return check_range(name, value, 0, None, lo_open=True)

"""Exceptions shared by every solver.

`ParameterError` is raised for bad input before any work is done and always
names the parameter, the offending value and the allowed range.
`ConvergenceError` is raised by a solver that cannot continue and says where
(the time tau) and why.
"""

from __future__ import annotations

import math
import numbers

__all__ = ["ParameterError", "ConvergenceError", "Interrupted", "WriteError", "check_range", "check_positive", "check_finite",
           "check_real", "check_flag", "check_choice", "check_int"]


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

    problem : str, optional
        What is wrong, ``"is out of range"`` by default (``"is not a real number"`` for a value
        of the wrong type).
    """

    def __init__(self, name: str, value, allowed: str, hint: str = "", *, problem: str = "is out of range"):
        self.name = name
        self.value = value
        self.allowed = allowed
        self.hint = hint
        self.problem = problem
        msg = f"parameter '{name}' = {value!r} {problem}; allowed: {allowed}"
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


class WriteError(OSError):
    """A result could not be written (full disk, file-size limit, quota, ...): the OS reason in one line.

    An `OSError` with ``errno`` and ``filename`` set; ``str()`` is the sentence alone, e.g.
    ``"no space left on results (writing run.nc)"``. Nothing half-written is left behind.

    >>> import errno
    >>> str(WriteError(errno.ENOSPC, "no space left on results", "results/run.nc"))
    'no space left on results'
    """

    def __str__(self):
        return str(self.strerror)


def check_finite(name: str, value) -> float:
    """Return ``float(value)``, raising `ParameterError` if it is not a finite real number.

    Strings and bools are refused (``'20'`` and ``True`` are not frictions), numpy scalars of
    any width accepted, as in `check_real`.
    """
    if not _real_kind(value):
        raise ParameterError(name, value, "a finite real number", problem="is not a real number")
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(name, value, "a finite real number")
    return v


def check_range(name: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False) -> float:
    """Check ``lo <= value <= hi`` (``<`` where open) and return it as float.

    >>> check_range("k_r", 0.15, 0, 1, hi_open=True)
    0.15
    """
    v = check_finite(name, value)
    if _outside(v, lo, hi, lo_open, hi_open):
        raise ParameterError(name, value, _interval(lo, hi, lo_open, hi_open))
    return v


def check_positive(name: str, value) -> float:
    """Check ``value > 0`` and return it as float."""
    return check_range(name, value, 0, None, lo_open=True)


def _is_bool(value) -> bool:
    """True for ``bool`` and numpy's bool scalar (``np.bool_``, named ``numpy.bool`` from numpy 2)."""
    t = type(value)
    return isinstance(value, bool) or (t.__module__ == "numpy" and t.__name__ in ("bool_", "bool"))


def _real_kind(value) -> bool:
    """True for a real number that is not a bool: int, float, numpy int/float scalars, 0-d arrays of them."""
    if _is_bool(value):
        return False
    if isinstance(value, numbers.Real):
        return True
    dtype = getattr(value, "dtype", None)  # numpy scalars and 0-d arrays, without importing numpy here
    return dtype is not None and getattr(value, "ndim", 1) == 0 and dtype.kind in "iuf"


def _outside(v, low, high, low_open, high_open) -> bool:
    """True if v lies outside the interval (open ends where asked, None for no bound)."""
    if low is not None and (v <= low if low_open else v < low):
        return True
    return high is not None and (v >= high if high_open else v > high)


def _interval(low, high, low_open, high_open, allow_inf=False) -> str:
    left = "(" if (low_open or low is None) else "["
    right = ")" if (high_open or (high is None and not allow_inf)) else "]"
    lo_s = "-inf" if low is None else f"{low:g}"
    hi_s = "inf" if high is None else f"{high:g}"
    return f"{left}{lo_s}, {hi_s}{right}"


def check_real(name: str, value, low=None, high=None, *, low_open=False, high_open=False,
               allow_inf=False, hint: str = "") -> float:
    """Check that ``value`` is a real number in ``[low, high]`` (open ends where asked); return it as float.

    Accepts ``int``, ``float`` and numpy integer or float scalars of any width (``np.float32(9)``
    is 9.0); refuses ``bool``, strings, ``None``, arrays and NaN with a `ParameterError` that
    names the allowed type and range. Infinity is refused unless ``allow_inf`` (then it must
    still lie in the range, so ``allow_inf`` with ``high=None`` admits ``+inf`` only). ``hint``
    is added to the message (what the bound means, say).

    >>> check_real("dt", 0.1, 0, None, low_open=True)
    0.1
    >>> check_real("friction", True, 0)
    Traceback (most recent call last):
    ...
    chemomech.errors.ParameterError: parameter 'friction' = True is not a real number; allowed: a real number in [0, inf)
    """
    allowed = f"a real number in {_interval(low, high, low_open, high_open, allow_inf)}"
    if not _real_kind(value):
        raise ParameterError(name, value, allowed, hint, problem="is not a real number")
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        raise ParameterError(name, value, allowed, hint)
    if _outside(v, low, high, low_open, high_open):
        raise ParameterError(name, value, allowed, hint)
    return v


def check_flag(name: str, value) -> bool:
    """Check that ``value`` is a bool (``True``/``False`` or ``np.bool_``) and return it as bool.

    Strings such as ``'no'`` and numbers are refused: they would be taken as true.

    >>> check_flag("uniform_growth", False)
    False
    >>> check_flag("uniform_growth", "no")
    Traceback (most recent call last):
    ...
    chemomech.errors.ParameterError: parameter 'uniform_growth' = 'no' is not a bool; allowed: True or False
    """
    if _is_bool(value):
        return bool(value)
    raise ParameterError(name, value, "True or False", problem="is not a bool")


def check_choice(name: str, value, choices, *, allow_none=False):
    """Check that ``value`` is one of ``choices`` (or None where ``allow_none``) and return it.

    >>> check_choice("method", "bdf", ("bdf", "explicit"))
    'bdf'
    """
    if value is None and allow_none:
        return None
    if isinstance(value, str) and value in choices:
        return value
    allowed = " or ".join(map(repr, choices))
    if allow_none:
        allowed = "None or " + allowed
    raise ParameterError(name, value, allowed)


def check_int(name: str, value, low=None, high=None) -> int:
    """Check that ``value`` is a whole number in ``[low, high]`` and return it as int.

    Accepts ints, numpy integers and integral floats (``20.0``); refuses bool, strings and
    fractions.

    >>> check_int("cells", 20.0, 16)
    20
    """
    lo_s = "-inf" if low is None else str(low)
    hi_s = "inf" if high is None else str(high)
    allowed = f"an integer in [{lo_s}, {hi_s}]" if high is not None else f"an integer >= {lo_s}"
    if low is None and high is None:
        allowed = "an integer"
    if not _real_kind(value):
        raise ParameterError(name, value, allowed, problem="is not an integer")
    v = float(value)
    if not (math.isfinite(v) and v == int(v)):
        raise ParameterError(name, value, allowed, problem="is not an integer")
    if (low is not None and v < low) or (high is not None and v > high):
        raise ParameterError(name, value, allowed)
    return int(v)

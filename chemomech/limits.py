"""Resource limits checked before a run starts, so that a resolution that cannot fit is refused.

`memory_budget()` is the memory a run may plan to use: 75 % of this machine's physical
memory, or the value (in GiB) of the environment variable ``BIOFILM_MEMORY_GB``.
`check_memory` refuses an estimate above it; `check_steps` refuses a fixed-step run of
more than `MAX_STEPS` steps (``BIOFILM_MAX_STEPS`` overrides). Each solver estimates its
own memory from the settings (bytes per node or cell, measured, times the saved fields).

The two variables are read when needed, and `check_environment` (called by the command line
before any work) refuses a value that is not a positive finite number (``inf``, ``nan``,
``abc``) with a `ParameterError` naming the variable.
"""

from __future__ import annotations

import math
import os

from .errors import ParameterError

__all__ = ["memory_budget", "check_memory", "check_steps", "check_saved_times", "check_environment", "max_steps",
           "MAX_STEPS", "MAX_SAVED_TIMES"]

#: most fixed steps a run may take (1e7 steps of even the cheapest solver take hours)
MAX_STEPS = 10_000_000
#: most saved times a run may ask for (tau_end / save_every): each is a copy of every field, and
#: 1e5 of them at 1,000 cells are ~10 GB; more is a save interval typed wrong, not a resolution
MAX_SAVED_TIMES = 100_000


def _physical_memory() -> int:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8 * 2**30


def _env_number(name: str, allowed: str, *, whole: bool = False):
    """The environment variable ``name`` as a positive finite number (None if unset or empty)."""
    env = os.environ.get(name)
    if env is None or not env.strip():
        return None
    try:
        v = float(env)
    except ValueError:
        raise ParameterError(name, env, allowed, problem="is not a number") from None
    if not (math.isfinite(v) and v > 0) or (whole and v != int(v)):
        raise ParameterError(name, env, allowed)
    return v


def memory_budget() -> int:
    """Bytes a run may plan to use (75 % of physical memory, or ``BIOFILM_MEMORY_GB``)."""
    gib = _env_number("BIOFILM_MEMORY_GB", "a finite number of GiB > 0")
    if gib is not None:
        return int(gib * 2**30)
    return int(0.75 * _physical_memory())


def max_steps() -> int:
    """Most fixed steps a run may take: `MAX_STEPS`, or ``BIOFILM_MAX_STEPS``."""
    v = _env_number("BIOFILM_MAX_STEPS", "a whole number of steps >= 1", whole=True)
    return MAX_STEPS if v is None else int(v)


def check_environment():
    """Refuse (`ParameterError` naming the variable) a bad ``BIOFILM_MEMORY_GB`` or ``BIOFILM_MAX_STEPS``."""
    memory_budget()
    max_steps()


def check_memory(what: str, estimate_bytes: float, *, flags: str):
    """Raise `ParameterError` (naming ``flags``) if ``estimate_bytes`` exceeds `memory_budget`."""
    budget = memory_budget()
    if estimate_bytes > budget:
        raise ParameterError(flags, what, f"a resolution needing at most {budget / 2**30:.1f} GiB",
                             hint=f"estimated {estimate_bytes / 2**30:.3g} GiB; the budget is 75 % of this "
                                  "machine's memory, or BIOFILM_MEMORY_GB")


def check_steps(flag: str, value, steps: float):
    """Raise `ParameterError` if a fixed step ``value`` means more than `MAX_STEPS` steps."""
    limit = max_steps()
    if steps > limit:
        raise ParameterError(flag, value, f"a step giving at most {limit:,} steps",
                             hint=f"this one needs {steps:.3g} steps")


def check_saved_times(flag: str, value, tau_end: float):
    """Raise `ParameterError` naming ``flag`` if a save interval ``value`` means more than `MAX_SAVED_TIMES`
    saved times to ``tau_end`` (the memory estimate would otherwise blame the resolution)."""
    count = tau_end / float(value)
    if count > MAX_SAVED_TIMES:
        raise ParameterError(flag, value, f">= {tau_end / MAX_SAVED_TIMES:.3g} (at most {MAX_SAVED_TIMES:,} saved times)",
                             hint=f"this one saves {count:.3g} times")

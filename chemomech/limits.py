"""Resource limits checked before a run starts, so that a resolution that cannot fit is refused.

`memory_budget()` is the memory a run may plan to use: 75 % of this machine's physical
memory, or the value (in GiB) of the environment variable ``BIOFILM_MEMORY_GB``.
`check_memory` refuses an estimate above it; `check_steps` refuses a fixed-step run of
more than `MAX_STEPS` steps (``BIOFILM_MAX_STEPS`` overrides). Each solver estimates its
own memory from the settings (bytes per node or cell, measured, times the saved fields).
"""

from __future__ import annotations

import os

from .errors import ParameterError

__all__ = ["memory_budget", "check_memory", "check_steps", "MAX_STEPS"]

#: most fixed steps a run may take (1e7 steps of even the cheapest solver take hours)
MAX_STEPS = 10_000_000


def _physical_memory() -> int:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8 * 2**30


def memory_budget() -> int:
    """Bytes a run may plan to use (75 % of physical memory, or ``BIOFILM_MEMORY_GB``)."""
    env = os.environ.get("BIOFILM_MEMORY_GB")
    if env:
        try:
            return int(float(env) * 2**30)
        except ValueError:
            raise ParameterError("BIOFILM_MEMORY_GB", env, "a number of GiB") from None
    return int(0.75 * _physical_memory())


def check_memory(what: str, estimate_bytes: float, *, flags: str):
    """Raise `ParameterError` (naming ``flags``) if ``estimate_bytes`` exceeds `memory_budget`."""
    budget = memory_budget()
    if estimate_bytes > budget:
        raise ParameterError(flags, what, f"a resolution needing at most {budget / 2**30:.1f} GiB",
                             hint=f"estimated {estimate_bytes / 2**30:.3g} GiB; the budget is 75 % of this "
                                  "machine's memory, or BIOFILM_MEMORY_GB")


def check_steps(flag: str, value, steps: float):
    """Raise `ParameterError` if a fixed step ``value`` means more than `MAX_STEPS` steps."""
    limit = int(float(os.environ.get("BIOFILM_MAX_STEPS", MAX_STEPS)))
    if steps > limit:
        raise ParameterError(flag, value, f"a step giving at most {limit:,} steps",
                             hint=f"this one needs {steps:.3g} steps")

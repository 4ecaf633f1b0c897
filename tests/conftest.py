"""Test configuration: non-interactive plotting and the `slow` marker (see pyproject)."""

import os

# as the command line does (comparisons/cli.py): one BLAS thread, set before numpy loads
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

# ------------------------------------------------------------------ the compiled kernels, once
#: run in a background process at the start of a parallel (xdist) session while the workers run the
#: tests that need no Eulerian kernel (those are collected last, below): it fills numba's disk cache,
#: so that each worker loads the polar and Cartesian kernels instead of compiling them again (the
#: cold compile is ~10 s of CPU per grid on the 2-core machine; each worker met both)
_WARMUP = """
from chemomech import ModelParameters
import eulerian
p = ModelParameters(friction=20.0)
eulerian.solve(p, tau_end=0.1, save_every=0.1, cells=40, domain=2.0, dataset=False)
eulerian.solve(p, tau_end=0.02, save_every=0.01, grid='cartesian', cells=16, domain=3.0, interface_width=0.3,
               dataset=False, check_domain=False)
"""
#: test modules run last (they compile or load the Eulerian kernels)
_KERNEL_MODULES = ("test_eulerian", "test_merge", "test_interrupts")
#: run first: their tests share one quick fit made under a lock (tests/test_fitting.py `_shared`);
#: at the head of the first worker's queue they are never stolen by the other worker (xdist's
#: worksteal takes from the tail), which would otherwise wait idle on the lock (36 s measured)
_FIRST_MODULES = ("test_fitting",)


def pytest_configure(config):
    import subprocess
    import sys

    workers = getattr(config.option, "numprocesses", None)
    if hasattr(config, "workerinput") or not workers or os.environ.get("BIOFILM_NO_WARMUP"):
        return
    config._kernel_warmup = subprocess.Popen([sys.executable, "-c", _WARMUP], stdout=subprocess.DEVNULL,
                                             stderr=subprocess.DEVNULL)


def pytest_unconfigure(config):
    proc = getattr(config, "_kernel_warmup", None)
    if proc is not None and proc.poll() is None:
        proc.kill()
        proc.wait()


def pytest_collection_modifyitems(config, items):
    def rank(item):
        module = getattr(item, "module", None)
        name = module.__name__.split(".")[-1] if module is not None else ""
        return 0 if name.startswith(_FIRST_MODULES) else 2 if name.startswith(_KERNEL_MODULES) else 1

    items.sort(key=rank)  # stable: the order within each group is kept

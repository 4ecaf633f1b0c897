"""Test configuration: non-interactive plotting and the `slow` marker (see pyproject)."""

import os

# as the command line does (comparisons/cli.py): one BLAS thread, set before numpy loads
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

# ------------------------------------------------------------------ collection order
#: run first: their tests share one quick fit made under a lock (tests/test_fitting.py `_shared`);
#: at the head of the first worker's queue they are never stolen by the other worker (xdist's
#: worksteal takes from the tail), which would otherwise wait idle on the lock (36 s measured)
_FIRST_MODULES = ("test_fitting",)


def pytest_collection_modifyitems(config, items):
    def rank(item):
        module = getattr(item, "module", None)
        name = module.__name__.split(".")[-1] if module is not None else ""
        return 0 if name.startswith(_FIRST_MODULES) else 1

    items.sort(key=rank)  # stable: the order within each group is kept

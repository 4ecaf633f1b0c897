"""Test configuration: non-interactive plotting and the collection order (see pyproject for `slow`)."""

import os
import re

# as the command line does (comparisons/cli.py): one BLAS thread, set before numpy loads
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib  # noqa: E402
import pytest  # noqa: E402

matplotlib.use("Agg")

# ------------------------------------------------------------------ collection order
# The order only decides which worker runs what and when (every test builds its own state or takes it
# from a fixture, so the suite passes in any order, e.g. with -n 0 or -p no:xdist). xdist's worksteal
# hands worker k the k-th contiguous slice of the collected list and later moves the *tail* of the
# longest queue to an idle worker.

#: run first: their tests share one quick fit made under a lock (tests/test_fitting.py `_shared`);
#: at the head of the first worker's queue they are never stolen by the other worker (worksteal takes
#: from the tail), which would otherwise wait idle on the lock (36 s measured)
_FIRST_MODULES = ("test_fitting",)

#: the tests that compile numba kernels of `eulerian` and `chemomech.kernels` (cache=True: the compiled
#: code is written to __pycache__ and loaded, in ~1-2 s, by any later process). A cold compile takes
#: 6-9 s CPU per kernel signature (measured: the polar LSODA rate; py-pde's rhs compiled the polar rate
#: a second time for its read-only arguments until `eulerian.pde_classes` passed writable copies; the
#: Cartesian rate likewise), and the kernels share
#: their chemomech leaves: two workers compiling at once compile the shared parts twice (measured before
#: this order: monod_k and growth_rate_k in both workers; with the leaves compiled first in the same
#: process, the polar rate's cold compilation took 19.6 s instead of 33.4 s, wall, loaded machine),
#: and a subprocess (tests/test_interrupts.py, the CLI tests) started before the cache is written compiles
#: all of it again. So they run as one block at the head of the second worker's slice: the leaves
#: (test_chemomech_kernels), the polar LSODA rate (the first Eulerian test of test_defaults), the rest of
#: the Eulerian tests, the Cartesian ones; the first worker meanwhile runs the rest of the suite.
_COMPILE_BLOCK = (
    re.compile(r"test_chemomech_kernels\.py|chemomech/kernels\.py"),
    re.compile(r"test_defaults\.py::test_eulerian_polar"),
    # test_eulerian*.py, eulerian/ doctests, Eulerian CLI runs; the README's example runs the polar solver
    re.compile(r"eulerian(?!_cartesian)|test_readme\.py", re.IGNORECASE),
    re.compile(r"cartesian", re.IGNORECASE),
)


def _compile_rank(nodeid):
    for k, pattern in enumerate(_COMPILE_BLOCK):
        if pattern.search(nodeid):
            return k
    return None


@pytest.hookimpl(trylast=True)   # after `-m` has deselected the slow tests: the slices are of what runs
def pytest_collection_modifyitems(config, items):
    def module_name(item):
        module = getattr(item, "module", None)
        return module.__name__.split(".")[-1] if module is not None else ""

    first = [it for it in items if module_name(it).startswith(_FIRST_MODULES)]
    rest = [it for it in items if not module_name(it).startswith(_FIRST_MODULES)]
    block = sorted((it for it in rest if _compile_rank(it.nodeid) is not None),
                   key=lambda it: _compile_rank(it.nodeid))   # stable: the order within each group is kept
    others = [it for it in rest if _compile_rank(it.nodeid) is None]
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    # the first worker's slice is the first len(items) // workers items (worksteal's initial split)
    cut = max(0, len(items) // workers - len(first)) if workers > 1 else len(others)
    items[:] = first + others[:cut] + block + others[cut:]

"""Test configuration: non-interactive plotting and the `slow` marker (see pyproject)."""

import os

# as the command line does (comparisons/cli.py): one BLAS thread, set before numpy loads
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

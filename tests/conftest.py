"""Test configuration: non-interactive plotting and the `slow` marker (see pyproject)."""

import matplotlib

matplotlib.use("Agg")

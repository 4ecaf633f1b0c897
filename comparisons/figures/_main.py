"""``python -m comparisons.figures.NAME [--out DIR] [--quick] ...``: a figure module run as a script.

Not a figure (the registry skips modules whose name starts with ``_``). It lives apart from the
registry (`comparisons.figures`), so the registry does not import the command line (`comparisons.cli`,
which imports the registry): no import cycle.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["script_main"]


def script_main(module_file):
    """The same as ``biofilm figure NAME ...`` for the figure module at ``module_file``; exits with its code."""
    import sys

    from comparisons.cli import main

    sys.exit(main(["figure", Path(module_file).stem.replace("_", "-"), *sys.argv[1:]]))

"""The command line's exit codes and its output-folder check (a light module: imports nothing heavy).

Shared by `comparisons.cli` and the commands it loads (`comparisons.report`), so that neither
imports the other's module for them.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["EXIT_BAD_INPUT", "EXIT_NUMERICAL", "EXIT_WRITE", "EXIT_INTERRUPTED", "check_out_folder"]

#: bad input (a flag's value, a file), a numerical failure (a run that diverged or lost accuracy,
#: a failed check), a write the disk refused, an interrupt (Ctrl-C, SIGTERM)
EXIT_BAD_INPUT, EXIT_NUMERICAL, EXIT_WRITE, EXIT_INTERRUPTED = 2, 3, 4, 130


def check_out_folder(folder: Path, filename: str) -> Path:
    """``folder/filename``, refused (`ParameterError` naming ``--out``) if it could not be written."""
    from chemomech.errors import ParameterError
    from chemomech.results import check_output_path

    if folder.exists() and not folder.is_dir():
        raise ParameterError("--out", str(folder), "a folder (this path is a file)")
    return check_output_path(folder / filename, flag="--out")

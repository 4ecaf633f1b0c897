"""One progress display for every solver and study.

`progress_bar(total, desc, enabled)` is a tqdm bar over the dimensionless time (or a
count) when ``enabled``, and a no-op object (tqdm not even imported) otherwise. Solver
bars do not stay on screen when done (``leave=False``): inside ``biofilm figure`` the
figure bar is the one that stays, and at most one inner bar is shown under it. The
libraries' own bars (py-pde's progress tracker) are never used.
"""

from __future__ import annotations

__all__ = ["progress_bar", "prints_above_bars"]


class _NoBar:
    n = 0.0

    def update(self, dn=1):
        self.n += dn

    def set_postfix_str(self, *_, **__):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def progress_bar(total, desc: str, enabled: bool, *, unit: str = "tau", delay: float = 0.5, leave: bool = False):
    """A tqdm bar (``enabled``) or a silent stand-in with the same ``update``/``close``."""
    if not enabled:
        return _NoBar()
    from tqdm.auto import tqdm

    fmt = "{l_bar}{bar}| {n:.2f}/{total:.2f} [{elapsed}<{remaining}]" if unit == "tau" else None

    class Bar(tqdm):
        """tqdm whose updates stop at its total: a solver's last step may pass tau_end by rounding
        (or a step beyond the saved time), which tqdm would report as a raw TqdmWarning."""

        def update(self, n=1):
            if self.total is not None:
                n = max(min(n, self.total - self.n), 0)
            return super().update(n)

    return Bar(total=total, desc=desc, unit=unit, delay=delay, leave=leave, bar_format=fmt, dynamic_ncols=True)


class _Above:
    """A stdout stand-in that writes whole lines through ``tqdm.write`` (above any bar)."""

    def __init__(self, stream):
        self.stream = stream
        self.buffer = ""

    def write(self, text):
        from tqdm import tqdm

        self.buffer += text
        *lines, self.buffer = self.buffer.split("\n")
        for line in lines:
            tqdm.write(line, file=self.stream)
        return len(text)

    def flush(self):
        if self.buffer:
            from tqdm import tqdm

            tqdm.write(self.buffer, file=self.stream)
            self.buffer = ""
        self.stream.flush()

    def __getattr__(self, name):
        return getattr(self.stream, name)


class prints_above_bars:
    """Context manager: ``print`` output goes above the progress bars instead of breaking them."""

    def __init__(self, enabled: bool = True):
        self.enabled = enabled

    def __enter__(self):
        import sys

        if self.enabled:
            self._old = sys.stdout
            sys.stdout = _Above(self._old)
        return self

    def __exit__(self, *exc):
        import sys

        if self.enabled:
            sys.stdout.flush()
            sys.stdout = self._old
        return False

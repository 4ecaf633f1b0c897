"""The claims' shared frame: `Context`, `Verdict`, the verdict words and how a claim reads a figure
(`figure_summary`, `figure_data`; see `comparisons.claims`)."""

from __future__ import annotations

import contextlib
import io
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Context", "Verdict", "REPRODUCED", "PARTLY", "CONTRADICTED", "NOT_ADDRESSED", "VERDICTS",
           "figure_summary", "figure_data"]

REPRODUCED, PARTLY, CONTRADICTED, NOT_ADDRESSED = "reproduced", "partly", "contradicted", "not addressed"
VERDICTS = (REPRODUCED, PARTLY, CONTRADICTED, NOT_ADDRESSED)
#: the solver packages whose source the cached figure numbers depend on (with `_source_names`)
_SOLVERS = ("chemomech", "lagrangian", "eulerian", "nutrient3d")
#: modules of `comparisons` that draw no figure: editing them does not change a figure's numbers
_NOT_FIGURE_CODE = ("__init__", "__main__", "claims", "report", "cli")
#: the Fig. 4C (authors' script: high friction) and the xi^(2/3)-scaled soft scene (xi = 4)
_WRINKLE_SCENES = {"xi 36, sigma_c 9": (36.0, 9.0), "xi 4, sigma_c 2.08": (4.0, None)}


@dataclass
class Context:
    """Where a check writes (``out``: figures, ``out/cache``: runs) and how coarse it runs."""

    out: Path
    quick: bool = False
    progress: bool = False
    log: list = field(default_factory=list)

    def __post_init__(self):
        self.out = Path(self.out)


@dataclass
class Verdict:
    """One claim's check: the model's numbers, the criterion, the verdict and the figures cited."""

    verdict: str
    numbers: str
    criterion: str
    figures: tuple = ()

    def __post_init__(self):
        if not any(self.verdict == v or self.verdict.startswith(v + " (") for v in VERDICTS):
            raise ValueError(f"verdict {self.verdict!r}: allowed {VERDICTS}")


def _jsonable(obj):
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (set, tuple)):
        return list(obj)
    return repr(obj)


def _plain(obj):
    """``obj`` as JSON gives it back (str keys, lists; non-finite floats kept)."""
    return json.loads(json.dumps(obj, default=_jsonable))


def _source_names() -> tuple:
    """What a figure's numbers depend on: the solvers, every module and subpackage of `comparisons`
    (its figures, studies, data) but this module, `comparisons.report` and the command line."""
    here = Path(__file__).parent.parent
    mods = [f"comparisons.{p.stem}" for p in here.glob("*.py") if p.stem not in _NOT_FIGURE_CODE]
    subs = [f"comparisons.{p.parent.name}" for p in here.glob("*/__init__.py") if p.parent.name not in _NOT_FIGURE_CODE]
    return _SOLVERS + tuple(sorted(mods + subs))


def figure_summary(ctx: Context, name: str, **options) -> dict:
    """The numbers ``make`` of figure ``name`` returns, the figure drawn into ``ctx.out`` (cached).

    The summary is kept in ``ctx.out/cache/report/NAME-<digest>.json``; the digest covers the
    figure, ``quick``, the options and the source of the solvers and of `comparisons` (`_source_names`:
    not of the claims, the report or the command line, so a changed criterion re-judges cached numbers). It is used
    only while the figure's picture is in ``ctx.out`` and not inside
    `chemomech.results.fresh_cache`. What the figure printed goes to ``ctx.log``.
    """
    from chemomech.results import cache_is_fresh, full_key, key_digest, make_folder, atomic_file

    from comparisons.figures import make_figure

    stored = full_key({"figure": name, "quick": bool(ctx.quick), "options": options}, _source_names())
    folder = make_folder(ctx.out / "cache" / "report")
    path = folder / f"{name}-{key_digest(stored)}.json"
    if path.exists() and (ctx.out / f"{name}.png").exists() and not cache_is_fresh():
        try:
            entry = json.loads(path.read_text())
            if entry.get("key") == _plain(stored):
                return entry["summary"]
        except (OSError, ValueError):
            pass
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        summary = make_figure(name, ctx.out, quick=ctx.quick, progress=ctx.progress, **options)
    ctx.log.append(f"--- figure {name}\n{text.getvalue().rstrip()}")
    summary = _plain(summary)
    with atomic_file(path) as tmp:
        Path(tmp).write_text(json.dumps({"key": _plain(stored), "summary": summary}, indent=1))
    return summary


def _figure_exists(name: str) -> bool:
    from comparisons.figures import available

    return name in available()


def _read(ctx, name):
    import xarray as xr

    with xr.open_dataset(ctx.out / f"{name}.nc") as ds:
        return ds.load()


def figure_data(ctx, name):
    """The data file of figure ``name`` at its default options, the figure made first if its cached
    numbers are not fresh (`figure_summary`): never a data file an earlier code left in ``ctx.out``."""
    figure_summary(ctx, name)
    return _read(ctx, name)


def _grade(n_ok: int, n: int) -> str:
    """All criteria met: reproduced; none: contradicted; some: partly."""
    return REPRODUCED if n_ok == n else CONTRADICTED if n_ok == 0 else PARTLY


def _passed(tests) -> int:
    """How many of ``tests`` (bools, numpy bools among them) hold (numpy's bool + bool is a logical or)."""
    return sum(1 for t in tests if bool(t))


def _h(tau) -> float:
    return 10.0 * float(tau)      # tau_0 = 10 h (chemomech.Scales)


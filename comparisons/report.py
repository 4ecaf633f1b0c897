"""``biofilm report [--quick] [--out DIR]``: every claim of the paper about its model, with a verdict.

Writes ``DIR/report.md`` (default folder `DEFAULT_OUT`, ``results/report``): one row per claim of
`comparisons.claims.CLAIMS` with the paper's words and section, the model's numbers, the
criterion, the verdict (reproduced / partly / contradicted / not addressed) and the figures it
cites, which are drawn into the same folder (``DIR/NAME.png`` with their data beside them). The rows
are also written as ``DIR/report.json`` and what the figures printed as ``DIR/report.log``.

The figures the claims read are made first, two at a time (one worker process per core, at most
two), and every run and every figure's numbers are cached in ``DIR/cache``
(`comparisons.claims.figure_summary`): a rerun recomputes nothing; ``--fresh`` recomputes all.
A check that fails is written as a row saying so; the command then exits with 3.

This module imports nothing heavy at import time (the command line builds its parser from it).
"""

from __future__ import annotations

import time
from pathlib import Path

__all__ = ["DEFAULT_OUT", "make_report", "write_markdown", "add_parser", "command"]

#: the output folder of ``biofilm report`` when ``--out`` is not given
DEFAULT_OUT = Path("results") / "report"


def _prefetch_job(out, quick, name):
    """One figure's numbers in a worker process (cached for the main process); returns the printed text or an error."""
    import contextlib
    import io

    from comparisons.sweep import local_workers
    from comparisons.claims import Context, figure_summary

    local_workers(1)
    ctx = Context(Path(out), quick=quick)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            figure_summary(ctx, name)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - the claim that needs it reports it (it is retried there)
        return name, f"{type(exc).__name__}: {exc}", []
    return name, None, ctx.log


def _prefetch(ctx, names, workers):
    """Make the figures ``names`` (cached) on ``workers`` processes before the claims read them."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from chemomech.results import cache_is_fresh

    if workers <= 1 or cache_is_fresh():
        return
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futs = [pool.submit(_prefetch_job, str(ctx.out), ctx.quick, n) for n in names]
        try:
            for f in as_completed(futs):
                name, error, log = f.result()
                ctx.log.extend(log)
                if error:
                    ctx.log.append(f"--- figure {name} failed in the worker: {error}")
        except BaseException:
            for f in futs:
                f.cancel()
            raise


def make_report(out_dir=DEFAULT_OUT, *, quick=False, progress=False, claims=None, workers=None) -> dict:
    """Check the claims (all, or the keys in ``claims``) and write ``report.md`` into ``out_dir``.

    Returns ``{"rows": [...], "failed": [keys], "wall_s": seconds, "path": Path}``.
    """
    import json
    import os

    from chemomech.results import atomic_file, make_folder

    from comparisons.claims import CLAIMS, FIGURES, NOT_ADDRESSED, Context, check
    from comparisons.figures import available

    keys = [c[0] for c in CLAIMS]
    chosen = keys if claims is None else list(claims)
    unknown = [k for k in chosen if k not in keys]
    if unknown:
        from chemomech.errors import ParameterError

        raise ParameterError("--claims", ",".join(unknown), ", ".join(keys))
    out = make_folder(Path(out_dir))
    ctx = Context(out, quick=quick, progress=progress)
    start = time.perf_counter()
    if claims is None:
        figs = [f for f in FIGURES if f in available()]
        _prefetch(ctx, figs, workers if workers is not None else min(2, os.cpu_count() or 1))
    rows, failed = [], []
    for k in chosen:
        try:
            rows.append(check(k, ctx))
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # noqa: BLE001 - written as the row's verdict, and the exit code says so
            section, words = next((c[1], c[2]) for c in CLAIMS if c[0] == k)
            rows.append({"key": k, "section": section, "words": words, "figures": [],
                         "verdict": f"{NOT_ADDRESSED} (the check failed: {type(exc).__name__}: {exc})",
                         "numbers": "-", "criterion": "-"})
            failed.append(k)
    wall = time.perf_counter() - start
    path = out / "report.md"
    with atomic_file(path) as tmp:
        Path(tmp).write_text(write_markdown(rows, quick=quick, wall=wall))
    with atomic_file(out / "report.json") as tmp:
        Path(tmp).write_text(json.dumps({"quick": quick, "wall_s": wall, "rows": rows}, indent=1))
    with atomic_file(out / "report.log") as tmp:
        Path(tmp).write_text("\n".join(ctx.log) + "\n")
    return {"rows": rows, "failed": failed, "wall_s": wall, "path": path}


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def write_markdown(rows, *, quick=False, wall=None) -> str:
    """The report as Markdown: a count of the verdicts, then one table row per claim."""
    from collections import Counter

    from comparisons.claims import VERDICTS

    count = Counter(next((v for v in VERDICTS if r["verdict"].startswith(v)), r["verdict"]) for r in rows)
    lines = ["# The paper's claims about its model, checked", "",
             f"Written by `biofilm report{' --quick' if quick else ''}` "
             f"({'coarse settings, for tests' if quick else 'the figures at their full settings'}); "
             + (f"{wall:.0f} s of wall time for this run (cached runs are not recomputed). " if wall is not None else "")
             + "Each verdict is computed from the numbers in its row by the criterion written beside them "
             "(`comparisons/claims/`, one function per claim); the figures are in this folder.", "",
             "Verdicts: " + ", ".join(f"{count.get(v, 0)} {v}" for v in VERDICTS) + f" ({len(rows)} claims).", "",
             "| # | Claim (the paper's words) | Where | Model's numbers | Criterion | Verdict | Figure |",
             "|---|---|---|---|---|---|---|"]
    for i, r in enumerate(rows, 1):
        figs = ", ".join(f"[{f}]({f})" for f in r["figures"]) or "-"
        lines.append(f"| {i} | **{r['key']}**: \"{_cell(r['words'])}\" | {_cell(r['section'])} | "
                     f"{_cell(r['numbers'])} | {_cell(r['criterion'])} | **{_cell(r['verdict'])}** | {figs} |")
    return "\n".join(lines) + "\n"


def add_parser(sub):
    """The ``report`` subcommand's parser (called by `comparisons.cli.build_parser`)."""
    p = sub.add_parser("report", help="check every claim of the paper about the model and write report.md",
                       description="Check every claim of the paper about its model: writes DIR/report.md (the "
                                   "paper's words, the model's numbers, the criterion, a verdict and the figure "
                                   "for each), the cited figures and their data, report.json and report.log.")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, metavar="DIR",
                   help=f"output folder (default {DEFAULT_OUT}); runs are cached in DIR/cache")
    p.add_argument("--quick", action="store_true", help="coarse settings of every figure (for tests)")
    p.add_argument("--claims", default=None, metavar="KEY,...",
                   help="check only these claims (comma-separated keys; default all)")
    p.add_argument("--fresh", action="store_true", help="ignore (and overwrite) cached runs")
    p.add_argument("--no-progress", action="store_true", help="do not show progress bars")
    return p


def command(args) -> int:
    """Run ``biofilm report``; the exit code of `comparisons.cli`."""
    from chemomech.errors import ParameterError, WriteError
    from chemomech.results import fresh_cache

    from comparisons.exits import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_NUMERICAL, EXIT_WRITE
    from comparisons.exits import check_out_folder as _check_out_folder

    prefix = "biofilm report"
    claims = None if args.claims is None else [k.strip() for k in args.claims.split(",") if k.strip()]
    try:
        _check_out_folder(args.out, "report.md")
        with fresh_cache(args.fresh):
            res = make_report(args.out, quick=args.quick, progress=not args.no_progress, claims=claims)
    except ParameterError as exc:
        print(f"{prefix}: {exc}", file=__import__("sys").stderr)
        return EXIT_BAD_INPUT
    except WriteError as exc:
        print(f"{prefix}: {exc}", file=__import__("sys").stderr)
        return EXIT_WRITE
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted; finished runs are kept in {args.out / 'cache'}", file=__import__("sys").stderr)
        return EXIT_INTERRUPTED
    for r in res["rows"]:
        print(f"  {r['key']:<26} {r['verdict']}")
    print(f"wrote {res['path']} ({len(res['rows'])} claims, {res['wall_s']:.1f} s)")
    if res["failed"]:
        print(f"{prefix}: {len(res['failed'])} checks failed: {', '.join(res['failed'])} (see report.md)",
              file=__import__("sys").stderr)
        return EXIT_NUMERICAL
    return 0

"""The ``biofilm`` command line (docs/model.md section 8).

``biofilm run SOLVER [options] --out FILE.nc`` runs one scene and writes its result;
``biofilm figure NAME [--out DIR] [--quick]`` reproduces one figure;
``biofilm figure --list`` names them all;
``biofilm fit velocity [--data DIR] [--scheduler ADDRESS] [--out DIR] [--quick]`` fits the
friction xi and the uptake rate Q_0 to velocity profiles (`comparisons.fitting`).

Every option is validated before any work starts (`comparisons.commands`), the output
path included. Errors are one line; the exit code says what happened:

* 0 done; 2 bad input (the message names the flag, the value and the allowed range);
* 3 numerical failure (where and why);
* 4 a result could not be written: the OS reason in one line ("no space left on FOLDER",
  "file too large; the file-size limit (ulimit -f) is ... bytes", ...); nothing half-written
  is left, and a figure's picture and data are replaced together or not at all;
* 130 interrupted (Ctrl-C or SIGTERM: "interrupted at tau = ..."; no partial or temporary
  file is left, and finished figure runs stay in the cache; ``figure all`` stops its worker
  processes within seconds and keeps the figures already made).

``--out`` of ``biofilm run`` names a file: a symbolic link is followed (and said so), a device
node or other non-regular file is refused, and a path ending in ``/`` (a folder) is refused.

Heavy libraries are imported only by the command that needs them.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import os
import signal
import sys
import time
from pathlib import Path

__all__ = ["main", "build_parser", "SOLVERS", "EXIT_BAD_INPUT", "EXIT_NUMERICAL", "EXIT_WRITE", "EXIT_INTERRUPTED"]

from .exits import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_NUMERICAL, EXIT_WRITE  # noqa: E402, F401 - re-exported
from .exits import check_out_folder as _check_out_folder  # noqa: E402

# One BLAS thread unless the user chose otherwise: the solves here are small or sparse, and on
# 2 cores multithreaded OpenBLAS made the FiPy 3D box 1.5-5x slower (measured); sweep workers
# inherit it. Set before numpy is first imported (this module imports no numpy).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

#: solver name -> module of `comparisons.commands`
SOLVERS = {name: f"comparisons.commands.{name}" for name in ("lagrangian", "eulerian", "nutrient3d", "coupled")}


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line (the flag and what is wrong), exit code 2."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _result_file(text: str) -> Path:
    """``--out FILE.nc`` of ``biofilm run``: a path ending in a separator names a folder, refused."""
    if text.endswith(("/", os.sep)) or text in (".", ".."):
        raise argparse.ArgumentTypeError(f"{text!r} names a folder; give a file, e.g. {text.rstrip('/') or '.'}"
                                         f"/result.nc")
    return Path(text)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="biofilm",
        description="Chemo-mechanics of bacterial biofilms on agar: run solvers, reproduce figures. "
                    "Units and the model: docs/model.md.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress messages")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    prun = sub.add_parser("run", help="run one scene with one solver and write its result",
                          description="Run one scene with one solver and write its result (netCDF). "
                                      "All values are dimensionless (docs/model.md section 1).")
    rsub = prun.add_subparsers(dest="solver", metavar="SOLVER", parser_class=_Parser)
    for name, modname in SOLVERS.items():
        mod = importlib.import_module(modname)
        sp = rsub.add_parser(name, help=mod.DESCRIPTION, description=mod.DESCRIPTION)
        mod.add_arguments(sp)
        o = sp.add_argument_group("output")
        o.add_argument("--out", type=_result_file, default=None, metavar="FILE.nc",
                       help=f"result file, netCDF (default results/{name}.nc; a symbolic link is followed)")
        o.add_argument("--no-progress", action="store_true", help="do not show a progress bar")
        sp.set_defaults(_module=modname)

    pfig = sub.add_parser("figure", help="reproduce a figure of the paper (or a comparison)",
                          description="Reproduce one figure: writes DIR/NAME.png and its data, "
                                      "and prints the numbers the paper states for it.")
    pfig.add_argument("name", nargs="?", help="figure name (see --list), or 'all'")
    pfig.add_argument("--list", action="store_true", help="list the available figures")
    pfig.add_argument("--out", type=Path, default=Path("figures"), metavar="DIR",
                      help="output folder (default figures)")
    pfig.add_argument("--quick", action="store_true", help="coarse, fast version (for tests)")
    pfig.add_argument("--calibrate", action="store_true",
                      help="(s3) also fit J_0 of models B and C to model A and draw the calibrated figure")
    pfig.add_argument("--fresh", action="store_true", help="ignore (and overwrite) cached runs")
    pfig.add_argument("--no-progress", action="store_true", help="do not show progress bars")
    pfig.add_argument("--scheduler", default=None, metavar="ADDRESS",
                      help="run the figure's parameter sweeps on a Dask distributed cluster "
                           "(e.g. tcp://host:8786; default: local processes)")

    pfit = sub.add_parser("fit", help="fit model parameters to measured data",
                          description="Fit model parameters to measured data (docs/model.md section 12).")
    fsub = pfit.add_subparsers(dest="target", metavar="TARGET", parser_class=_Parser)
    from .fit_defaults import FRICTION_RANGE, FULL, NEAR_FRACTION, QUICK, UPTAKE_RANGE

    pv = fsub.add_parser(
        "velocity", help="fit xi and Q_0 to velocity profiles (SI Fig. S1)",
        description=f"Fit the friction xi and the uptake rate Q_0 to velocity profiles by the Methods' "
                    f"normalised MSD: a log-spaced grid (xi {FRICTION_RANGE[0]:g}-{FRICTION_RANGE[1]:g}, "
                    f"Q_0 {UPTAKE_RANGE[0]:g}-{UPTAKE_RANGE[1]:g}; {FULL.grid[0]} x {FULL.grid[1]}, quick "
                    f"{QUICK.grid[0]} x {QUICK.grid[1]}) through the cached sweep runner, then Nelder-Mead from "
                    f"its best point; uncertainty: the region MSD <= {1 + NEAR_FRACTION:g} MSD* and a bootstrap "
                    f"over the measured points. Writes DIR/fit-velocity.nc and prints the numbers.")
    pv.add_argument("--data", type=Path, default=None, metavar="DIR",
                    help="folder of velocity_profile_<tag>_t<H>h.csv files and one kymograph_<tag>.csv "
                         "(the packaged format; default: the published 0.7 %% agar data)")
    pv.add_argument("--out", type=Path, default=Path("results") / "fit", metavar="DIR",
                    help="output folder: DIR/fit-velocity.nc and the run cache DIR/cache (default results/fit)")
    pv.add_argument("--quick", action="store_true", help="coarse grid and mesh, fast (for tests)")
    pv.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run the grid on a Dask distributed cluster (e.g. tcp://host:8786; default: local processes)")
    pv.add_argument("--bootstrap", type=int, default=None, metavar="N",
                    help=f"bootstrap replicates over the measured points (default {FULL.bootstrap}, "
                         f"quick {QUICK.bootstrap}; 0: none)")
    pv.add_argument("--fresh", action="store_true", help="ignore (and overwrite) cached runs")
    pv.add_argument("--no-progress", action="store_true", help="do not show progress bars")
    from .report import add_parser as add_report_parser  # biofilm report (comparisons.report)

    add_report_parser(sub)
    return parser


def _err(prefix: str, msg: str):
    print(f"{prefix}: {msg}", file=sys.stderr)


def _flag_message(exc, flags: dict) -> str:
    """The message of a `ParameterError`, with the core's parameter name replaced by its flag."""
    flag = flags.get(exc.name, exc.name)
    msg = f"{flag} = {exc.value!r} {getattr(exc, 'problem', 'is out of range')}; allowed: {exc.allowed}"
    hint = str(exc).split(f"allowed: {exc.allowed}", 1)[-1].strip()
    return msg + (f" {hint}" if hint else "")


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM raises KeyboardInterrupt, so it is handled (and cleaned up after) like Ctrl-C."""
    def handler(signum, frame):
        raise KeyboardInterrupt("SIGTERM")

    try:
        old = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _cmd_run(args) -> int:
    if getattr(args, "solver", None) is None:
        _err("biofilm run", "name a solver: " + ", ".join(SOLVERS))
        return EXIT_BAD_INPUT
    from chemomech.errors import ConvergenceError, ParameterError

    from chemomech.errors import WriteError

    prefix = f"biofilm run {args.solver}"
    mod = importlib.import_module(args._module)
    out = args.out or Path("results") / f"{args.solver}.nc"
    try:
        from chemomech.results import check_output_path

        s = mod.settings(args)
        target = check_output_path(out)
    except ParameterError as exc:
        _err(prefix, _flag_message(exc, getattr(mod, "FLAGS", {})))
        return EXIT_BAD_INPUT
    if target != out:
        _err(prefix, f"note: --out {out} is a symbolic link; writing its target {target}")
    t0 = time.perf_counter()
    try:
        res = mod.run(s, progress=not args.no_progress)
        wall = time.perf_counter() - t0
        from chemomech.results import write_atomic

        try:
            write_atomic(res, out)
        except KeyboardInterrupt:
            _err(prefix, f"interrupted while writing {out}; nothing written")
            return EXIT_INTERRUPTED
    except WriteError as exc:
        _err(prefix, f"{exc}; nothing written")
        return EXIT_WRITE
    except ParameterError as exc:
        _err(prefix, _flag_message(exc, getattr(mod, "FLAGS", {})))
        return EXIT_BAD_INPUT
    except ConvergenceError as exc:
        _err(prefix, f"stopped, nothing written: {exc}")
        return EXIT_NUMERICAL
    except KeyboardInterrupt as exc:
        where = str(exc) if str(exc).startswith("interrupted") else "interrupted"
        _err(prefix, f"{where}; nothing written")
        return EXIT_INTERRUPTED
    msg = f"wrote {out}  ({wall:.2f} s)"
    if "r_b" in res:
        msg += f"  r_b(tau={float(res['tau'][-1]):g}) = {float(res['r_b'][-1]):.6g}"
    print(msg)
    return 0


def _cmd_figure(args) -> int:
    from .figures import available

    figs = available()
    if args.list or not args.name:
        width = max(len(n) for n in figs) if figs else 4
        for name, desc in figs.items():
            print(f"{name:<{width}}  {desc}")
        if not args.list:
            _err("biofilm figure", "name a figure (above) or 'all'")
            return EXIT_BAD_INPUT
        return 0
    prefix = f"biofilm figure {args.name}"
    if args.name != "all" and args.name not in figs:
        _err("biofilm figure", f"unknown figure {args.name!r}; available: {', '.join(figs)}, all")
        return EXIT_BAD_INPUT
    if args.calibrate and args.name not in ("s3", "all"):
        _err(prefix, "--calibrate applies to s3 (and all) only")
        return EXIT_BAD_INPUT
    from chemomech.errors import ConvergenceError, ParameterError, WriteError

    from .figures import uses_scheduler

    try:
        if args.scheduler is not None and not uses_scheduler(args.name):
            raise ParameterError("--scheduler", args.scheduler, "not given",
                                 hint=f"figure {args.name} runs no parameter sweep")
        _check_scheduler(args.scheduler)
        _check_out_folder(args.out, f"{args.name}.png")
    except ParameterError as exc:
        _err(prefix, _flag_message(exc, {}))
        return EXIT_BAD_INPUT
    from chemomech.results import fresh_cache

    from .figures import make_figure

    try:
        with fresh_cache(args.fresh), _quiet_bars(not args.no_progress):
            make_figure(args.name, out_dir=args.out, quick=args.quick, calibrate=args.calibrate,
                        progress=not args.no_progress, scheduler=args.scheduler)
    except WriteError as exc:
        _err(prefix, f"{exc}; the previous files (if any) are left as they were")
        return EXIT_WRITE
    except ParameterError as exc:
        _err(prefix, str(exc))
        return EXIT_BAD_INPUT
    except (OSError, TimeoutError) as exc:
        if args.scheduler is None:
            raise
        _err(prefix, f"--scheduler {args.scheduler}: cannot use the cluster ({type(exc).__name__}: {exc})")
        return EXIT_BAD_INPUT
    except ConvergenceError as exc:
        _err(prefix, f"stopped: {exc}")
        return EXIT_NUMERICAL
    except KeyboardInterrupt:
        _err(prefix, f"interrupted; finished runs are kept in {args.out / 'cache'}")
        return EXIT_INTERRUPTED
    return 0


#: the address schemes of a Dask scheduler (`distributed.comm`)
_SCHEDULER_SCHEMES = ("tcp", "tls", "ucx", "ws", "wss", "inproc")
#: seconds to wait for a scheduler's port to answer (Dask's own connect timeout is 30 s)
SCHEDULER_CONNECT_TIMEOUT = 5.0


def _check_scheduler(address):
    """Refuse (`ParameterError` naming ``--scheduler``) an address that is no Dask address or does not answer.

    ``SCHEME://HOST:PORT`` (scheme one of `_SCHEDULER_SCHEMES`) or ``HOST:PORT``; a tcp, tls or
    websocket address must accept a connection within `SCHEDULER_CONNECT_TIMEOUT` seconds, so an
    unreachable cluster is reported at once, not after a figure's first runs.
    """
    import socket
    from urllib.parse import urlsplit

    from chemomech.errors import ParameterError

    if address is None:
        return
    allowed = "a Dask scheduler address SCHEME://HOST:PORT, e.g. tcp://127.0.0.1:8786"
    text = address if "://" in address else f"tcp://{address}"
    parts = urlsplit(text)
    if parts.scheme == "inproc":
        return
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in _SCHEDULER_SCHEMES or not parts.hostname or port is None or parts.path not in ("", "/"):
        raise ParameterError("--scheduler", address, allowed)
    if parts.scheme == "ucx":
        return
    try:
        socket.create_connection((parts.hostname, port), timeout=SCHEDULER_CONNECT_TIMEOUT).close()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ParameterError("--scheduler", address, "a scheduler that answers",
                             hint=f"cannot connect to {parts.hostname}:{port}: {reason}") from None


def _cmd_fit(args) -> int:
    if getattr(args, "target", None) is None:
        _err("biofilm fit", "name what to fit: velocity")
        return EXIT_BAD_INPUT
    prefix = f"biofilm fit {args.target}"
    from chemomech.errors import ConvergenceError, ParameterError, WriteError

    from .fit_defaults import MAX_BOOTSTRAP
    from .fitting import DataError, fit_cache_dir, read_velocity_data

    try:
        if args.bootstrap is not None and not (0 <= args.bootstrap <= MAX_BOOTSTRAP):
            raise ParameterError("--bootstrap", args.bootstrap, f"0 ... {MAX_BOOTSTRAP}")
        _check_scheduler(args.scheduler)
        out_file = _check_out_folder(args.out, "fit-velocity.nc")
    except ParameterError as exc:
        _err(prefix, _flag_message(exc, {}))
        return EXIT_BAD_INPUT
    try:
        read_velocity_data(args.data)
    except DataError as exc:
        _err(prefix, f"--data {args.data if args.data is not None else '(packaged data)'}: {exc}")
        return EXIT_BAD_INPUT
    from chemomech.results import fresh_cache, write_atomic

    from .fitting import fit_velocity, summary_lines

    cache = fit_cache_dir(args.out, args.quick)
    try:
        with fresh_cache(args.fresh), _quiet_bars(not args.no_progress):
            ds = fit_velocity(args.data, quick=args.quick, cache_dir=cache, scheduler=args.scheduler,
                              progress=not args.no_progress, bootstrap=args.bootstrap)
        write_atomic(ds, out_file)
    except WriteError as exc:
        _err(prefix, f"{exc}; nothing written")
        return EXIT_WRITE
    except (OSError, TimeoutError) as exc:
        if args.scheduler is None:
            raise
        _err(prefix, f"--scheduler {args.scheduler}: cannot use the cluster ({type(exc).__name__}: {exc})")
        return EXIT_BAD_INPUT
    except ConvergenceError as exc:
        _err(prefix, f"stopped: {exc}")
        return EXIT_NUMERICAL
    except KeyboardInterrupt:
        _err(prefix, f"interrupted; finished runs are kept in {cache}")
        return EXIT_INTERRUPTED
    print(f"{prefix}: xi and Q_0 from the Methods' normalised MSD (docs/model.md section 11, item 10)")
    for line in summary_lines(ds):
        print(f"  {line}")
    print(f"wrote {out_file}")
    return 0


@contextlib.contextmanager
def _quiet_bars(progress: bool):
    """Log lines go through tqdm while bars are shown, so they do not break a bar."""
    if not progress:
        yield
        return
    from tqdm.contrib.logging import logging_redirect_tqdm

    from chemomech.progress import prints_above_bars

    with logging_redirect_tqdm(), prints_above_bars():
        yield


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    if args.command in ("run", "figure", "fit", "report"):
        from chemomech.errors import ParameterError
        from chemomech.limits import check_environment

        try:
            check_environment()
        except ParameterError as exc:
            _err(f"biofilm {args.command}", _flag_message(exc, {}))
            return EXIT_BAD_INPUT
    with _sigterm_as_interrupt():
        try:
            if args.command == "run":
                return _cmd_run(args)
            if args.command == "figure":
                return _cmd_figure(args)
            if args.command == "fit":
                return _cmd_fit(args)
            if args.command == "report":
                from .report import command

                return command(args)
        except KeyboardInterrupt:
            _err("biofilm", "interrupted")
            return EXIT_INTERRUPTED
    parser.print_help()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

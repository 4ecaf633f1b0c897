"""First contact, measured: what a new user waits for, now and at the baseline commit, side by side.

Prints, for this working tree and for a checkout of the baseline commit (default 8c0f01e,
the first round's last landing) run alternately in the same invocation:

1. ``biofilm run lagrangian --no-progress`` (default scene, whole process; bar <= 1.0 s),
2. ``biofilm --help`` (bar <= 0.5 s),
3. ``biofilm figure all --quick`` from an empty output folder (bar <= 60 s),
4. the default test suite, ``python -m pytest -q`` (bar <= 120 s),

each as wall seconds (median of ``--repeat`` runs for 1-2, one run for 3-4) and as the
ratio now / baseline. Every run is cold, as on a fresh clone: the tree's ``__pycache__``
folders are removed and no bytecode is written (``PYTHONDONTWRITEBYTECODE``), numba's cache
is a new empty folder (``NUMBA_CACHE_DIR``). The installed libraries keep the bytecode pip
compiled at install time, and matplotlib its font cache (built once per machine). The baseline reads its experimental data from a ``shared`` folder beside its checkout: this
script puts a copy of the packaged data there. The baseline is called through
``python -c 'from chemomech.cli import main'`` (it is not installed); the current tree through
its installed ``biofilm`` console script.

Usage::

    python benchmarks/first_contact.py                 # all four (about 15 minutes on 2 cores)
    python benchmarks/first_contact.py --only run help # the quick ones
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BARS = {"run": 1.0, "help": 0.5, "figures": 60.0, "tests": 120.0}
LABELS = {"run": "biofilm run lagrangian --no-progress", "help": "biofilm --help",
          "figures": "biofilm figure all --quick (empty cache)", "tests": "python -m pytest -q (default suite)"}


def machine() -> str:
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            mem = f"{int(f.readline().split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"{platform.machine()}, {os.cpu_count()} cores, {mem}, Python {platform.python_version()}, "
            f"load average {load:.2f} at start")


def checkout_baseline(commit: str, tmp: Path) -> Path:
    base = tmp / "base"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(base), commit], check=True)
    data = tmp / "shared" / "data" / "fei2021"
    shutil.copytree(ROOT / "comparisons" / "data" / "fei2021", data)
    return base


def commands(kind: str, tree: Path, out: Path, baseline: bool):
    """(argv, cwd, extra environment) of one measured command."""
    if baseline:
        cli = [sys.executable, "-c", "import sys; from chemomech.cli import main; sys.exit(main())"]
        env = {"PYTHONPATH": str(tree)}
    else:
        exe = shutil.which("biofilm")
        cli = [exe] if exe else [sys.executable, "-m", "comparisons"]
        env = {"PYTHONPATH": str(tree)}
    if kind == "run":
        return cli + ["run", "lagrangian", "--no-progress", "--out", str(out / "lagrangian.nc")], tree, env
    if kind == "help":
        return cli + ["--help"], tree, env
    if kind == "figures":
        return cli + ["figure", "all", "--quick", "--no-progress", "--out", str(out / "figures")], tree, env
    return [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], tree, env


#: the trees whose command failed in this invocation (their rows say so)
FAILED = set()


def _children_cpu() -> float:
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def speed_probe() -> float:
    """Seconds of one fixed single-core workload (pure Python and a numpy matrix product; median of 5).

    Printed before and after the measurements: this VM's speed drifted by ~20 % within an hour
    (the same cold suite took 220 s and 256 s of CPU twenty minutes apart), which a change in this
    figure shows; read the side-by-side ratios rather than the absolute times.
    """
    import numpy as np

    def once():
        t0 = time.process_time()
        acc = 0
        for k in range(3_000_000):
            acc += k % 7
        a = np.random.default_rng(0).random((400, 400))
        for _ in range(20):
            a = a @ a
            a /= np.abs(a).max()
        return time.process_time() - t0

    return statistics.median(once() for _ in range(5))


def timed(argv, cwd, env, tmp: Path):
    """(wall seconds, CPU seconds: user + system of the command and its children) of one cold run."""
    fresh = Path(tempfile.mkdtemp(dir=tmp))
    for cache in Path(cwd).rglob("__pycache__"):
        shutil.rmtree(cache, ignore_errors=True)
    full = dict(os.environ, **env, PYTHONDONTWRITEBYTECODE="1", NUMBA_CACHE_DIR=str(fresh / "numba"))
    t0, c0 = time.perf_counter(), _children_cpu()
    res = subprocess.run(argv, cwd=cwd, env=full, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    cpu = _children_cpu() - c0
    if res.returncode != 0:  # reported with its wall: a failing side is still timed, and named
        lines = (res.stdout + res.stderr).strip().splitlines()
        tail = [ln for ln in lines if "FAILED" in ln or "Error" in ln][-8:] or lines[-5:]
        print(f"command failed ({res.returncode}) in {cwd}: {' '.join(map(str, argv))}\n  " + "\n  ".join(tail),
              flush=True)
        FAILED.add(str(cwd))
    return wall, cpu


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="8c0f01e", help="commit to compare with (default 8c0f01e)")
    ap.add_argument("--only", nargs="+", choices=list(BARS), default=list(BARS), help="which measurements")
    ap.add_argument("--repeat", type=int, default=3, help="runs of the short commands (median; default 3)")
    args = ap.parse_args(argv)

    print(f"machine: {machine()}")
    print(f"speed probe (fixed single-core workload): {speed_probe():.2f} s of CPU at start", flush=True)
    tmp = Path(tempfile.mkdtemp(prefix="first_contact-"))
    base = checkout_baseline(args.baseline, tmp)
    try:
        rows = []
        for kind in args.only:
            n = args.repeat if kind in ("run", "help") else 1
            walls = {"now": [], "base": []}
            cpus = {"now": [], "base": []}
            for _ in range(n):  # alternate, so both see the same machine load
                for label, tree, is_base in (("now", ROOT, False), ("base", base, True)):
                    out = Path(tempfile.mkdtemp(dir=tmp))
                    wall, cpu = timed(*commands(kind, tree, out, is_base), tmp)
                    walls[label].append(wall)
                    cpus[label].append(cpu)
            now, old = statistics.median(walls["now"]), statistics.median(walls["base"])
            cpu_now, cpu_old = statistics.median(cpus["now"]), statistics.median(cpus["base"])
            ok = "meets" if now <= BARS[kind] else "MISSES"
            rows.append((kind, now, old))
            failed = [lb for lb, t in (("now", ROOT), ("baseline", base)) if str(t) in FAILED]
            print(f"{LABELS[kind]:<44} now {now:8.2f} s   baseline {old:8.2f} s   ratio {now / old:6.3f}   "
                  f"bar {BARS[kind]:g} s: {ok}   (CPU {cpu_now:.1f} s / {cpu_old:.1f} s)"
                  + (f"   (FAILED: {', '.join(failed)})" if failed else ""), flush=True)
            FAILED.clear()
        print(f"speed probe (fixed single-core workload): {speed_probe():.2f} s of CPU at the end", flush=True)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], check=False)
        shutil.rmtree(tmp, ignore_errors=True)
    return rows


if __name__ == "__main__":
    main()

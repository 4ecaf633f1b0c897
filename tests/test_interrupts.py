"""Ctrl-C and SIGTERM stop a real run with "interrupted at tau = ...", exit code 130, and no file.

Each test starts ``biofilm run`` as a separate process, waits until its progress bar shows
that the time stepping has begun, sends the signal, and checks the message, the exit code
and that the output folder is empty (no result, no temporary file).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time

import pytest


def _default_sigint():
    """In the child, before Python starts: SIGINT back to its default action.

    A shell that starts pytest in the background (``cmd &`` without job control, as ``nohup`` does)
    ignores SIGINT, every child inherits the ignored disposition, and Python then installs no
    KeyboardInterrupt handler: the run would ignore Ctrl-C, as its caller asked, and this test would
    wait out its timeout (seen twice, with pytest started that way)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(tmp_path, args, marker, sig, timeout=120.0):
    out = tmp_path / "out"
    out.mkdir()
    proc = subprocess.Popen([sys.executable, "-m", "comparisons", "run", *args, "--out", str(out / "x.nc")],
                            stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, preexec_fn=_default_sigint)
    try:
        return _signal_and_wait(proc, out, marker, sig, timeout)
    finally:
        if proc.poll() is None:   # a failed check leaves no run behind
            proc.kill()
            proc.wait()


def _signal_and_wait(proc, out, marker, sig, timeout):
    buf = []
    reader = threading.Thread(target=lambda: buf.extend(iter(lambda: proc.stderr.read(1), "")), daemon=True)
    reader.start()
    deadline = time.time() + timeout
    while marker not in "".join(buf) and proc.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be interrupted: " + "".join(buf)[-300:]
    time.sleep(0.3)
    proc.send_signal(sig)
    proc.wait(timeout=60)
    reader.join(timeout=5)
    err = "".join(buf)
    return proc.returncode, err, sorted(p.name for p in out.iterdir())


# a long Lagrangian run: fixed steps of 2e-5 over tau 0-6 (minutes), so the signal lands mid-run
LAGRANGIAN = ["lagrangian", "--nodes", "201", "--fixed-step", "2e-5", "--tau-end", "6"]


# SIGTERM through the Lagrangian run is slow-only: the default suite sends SIGTERM to nutrient3d below,
# through the same handler (the CLI turns SIGTERM into KeyboardInterrupt), and SIGINT here
@pytest.mark.parametrize("sig", [signal.SIGINT, pytest.param(signal.SIGTERM, marks=pytest.mark.slow)],
                         ids=["SIGINT", "SIGTERM"])
def test_lagrangian_interrupt(tmp_path, sig):
    code, err, files = _interrupt(tmp_path, LAGRANGIAN, "lagrangian", sig)
    assert code == 130, err[-300:]
    assert "interrupted at tau = " in err and "Traceback" not in err
    assert files == []


def test_nutrient3d_interrupt(tmp_path):
    # the vertical column at a tight tolerance to tau = 50: about 10 s, its bar shows at once
    code, err, files = _interrupt(tmp_path, ["nutrient3d", "--model", "1d", "--rtol", "1e-7", "--tau-end", "50"],
                                  "nutrient3d", signal.SIGTERM)
    assert code == 130, err[-300:]
    assert "interrupted at tau = " in err and "Traceback" not in err
    assert files == []


def test_eulerian_interrupt(tmp_path):
    """py-pde catches Ctrl-C itself and returns normally; the solver must still report the interrupt.

    A fine grid (800 cells, about 8x the default's work) to tau = 6, so that the signal lands
    mid-run: the default run lasts only about 2 s."""
    code, err, files = _interrupt(tmp_path, ["eulerian", "--cells", "800", "--tau-end", "6"], "eulerian polar",
                                  signal.SIGINT,
                                  timeout=300)
    assert code == 130, err[-300:]
    assert "interrupted at tau = " in err and "Traceback" not in err
    assert "non-finite" not in err
    assert files == []


def test_interrupt_during_the_write_leaves_no_file(tmp_path, monkeypatch):
    """The write itself interrupted (as by SIGTERM): neither the file nor its temporary remain."""
    import numpy as np

    import chemomech.files as results  # where write_atomic writes

    def interrupted(obj, path):
        path.write_bytes(b"half a file")
        raise KeyboardInterrupt("SIGTERM")

    monkeypatch.setattr(results, "_write_netcdf", interrupted)
    from chemomech.results import make_result

    res = make_result(solver="t", coords={"tau": np.zeros(1)}, variables={"r_b": ("tau", np.ones(1))})
    with pytest.raises(KeyboardInterrupt):
        results.write_atomic(res, tmp_path / "x.nc")
    assert list(tmp_path.iterdir()) == []

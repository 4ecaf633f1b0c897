"""The run cache cannot lie: code changes, damaged entries and tampered data are all recomputed.

Checks `chemomech.results.cached_run` (the keyed run cache of the figures) and the sweep
runner's cache (`comparisons.sweep`): keys carry the package version and a digest of the
producing code's source; entries store their key and a checksum of their data, verified
on read; a bad entry is recomputed with one warning and replaced atomically.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import numpy as np
import pytest

from chemomech.results import cached_run, fresh_cache, make_result, source_digest

sys.path.insert(0, str(Path(__file__).parent))  # the sweep tasks, importable by name


@pytest.fixture
def fake_solver(tmp_path, monkeypatch):
    """A throw-away package whose source the cache digests."""
    pkg = tmp_path / "src" / "fakesolver_for_cache"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("FACTOR = 1.0\n")
    monkeypatch.syspath_prepend(str(tmp_path / "src"))
    source_digest.cache_clear()
    yield pkg
    source_digest.cache_clear()
    sys.modules.pop("fakesolver_for_cache", None)


def _compute(calls, value=1.0):
    def compute():
        calls.append(1)
        return make_result(solver="fake", coords={"tau": np.array([0.0, 1.0])},
                           variables={"r_b": ("tau", np.array([1.0, value]))})
    return compute


def _run(cache, calls, value=1.0):
    return cached_run(cache, "fake", {"x": 1}, _compute(calls, value), packages=("fakesolver_for_cache",))


def test_second_call_is_served_and_equal(tmp_path, fake_solver):
    calls = []
    a = _run(tmp_path / "c", calls)
    b = _run(tmp_path / "c", calls)
    assert len(calls) == 1 and float(b.r_b[-1]) == float(a.r_b[-1])


def test_changed_package_data_recomputes(tmp_path, fake_solver):
    """A package's data file is its code too (``nutrient3d/defaults.json``, the table a run given no spacing
    falls back on): editing it recomputes; numba's and Python's compiled files beside it do not."""
    calls = []
    (fake_solver / "table.json").write_text('{"dr": 0.1}\n')
    _run(tmp_path / "c", calls)
    (fake_solver / "__pycache__").mkdir()
    (fake_solver / "__pycache__" / "kernel.nbi").write_bytes(b"compiled")
    source_digest.cache_clear()
    _run(tmp_path / "c", calls)
    assert len(calls) == 1
    (fake_solver / "table.json").write_text('{"dr": 0.05}\n')
    source_digest.cache_clear()
    _run(tmp_path / "c", calls)
    assert len(calls) == 2


def test_changed_source_recomputes(tmp_path, fake_solver):
    calls = []
    _run(tmp_path / "c", calls)
    (fake_solver / "__init__.py").write_text("FACTOR = 1.5  # the solver changed\n")
    source_digest.cache_clear()
    ds = _run(tmp_path / "c", calls, value=1.5)
    assert len(calls) == 2 and float(ds.r_b[-1]) == 1.5


def test_fresh_ignores_the_cache(tmp_path, fake_solver):
    calls = []
    _run(tmp_path / "c", calls)
    with fresh_cache():
        _run(tmp_path / "c", calls)
    assert len(calls) == 2


def _entry(cache):
    (path,) = list(cache.glob("fake-*.nc"))
    return path


def _damage_truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _damage_garbage(path):
    path.write_bytes(b"this is not a netCDF file" * 40)


def _damage_data(path):
    """A valid netCDF entry with its key intact, whose data no longer match the checksum."""
    import netCDF4

    with netCDF4.Dataset(path, "a") as nc:
        nc["r_b"][1] = 99.0


@pytest.mark.parametrize("damage", [_damage_truncate, _damage_garbage, _damage_data],
                         ids=["truncated", "garbage", "checksum-mismatch"])
def test_damaged_entry_is_recomputed_with_one_warning(tmp_path, fake_solver, damage, caplog):
    calls = []
    cache = tmp_path / "c"
    _run(cache, calls)
    damage(_entry(cache))
    with caplog.at_level(logging.WARNING, logger="chemomech.results"):
        ds = _run(cache, calls)
    assert len(calls) == 2 and float(ds.r_b[-1]) == 1.0
    warnings = [r for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and "recomputing" in warnings[0].getMessage()
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="chemomech.results"):
        _run(cache, calls)  # replaced: served again, silently
    assert len(calls) == 2 and not caplog.records
    assert [p.name for p in cache.iterdir() if p.name.startswith(".")] == []  # no temporary files


# --- the sweep runner's cache --------------------------------------------------------------

def test_sweep_json_entry_tampered_is_recomputed(tmp_path, caplog):
    import json

    from comparisons.sweep import run_sweep
    from sweep_tasks import square

    cache = tmp_path / "sweep"
    assert run_sweep(square, [{"x": 3.0}], cache_dir=cache, workers=1, progress=False) == [{"x": 3.0, "y": 9.0}]
    (path,) = list(cache.glob("square-*.json"))
    entry = json.loads(path.read_text())
    entry["result"]["y"] = 10.0  # a lie
    path.write_text(json.dumps(entry))
    with caplog.at_level(logging.WARNING, logger="comparisons.sweep"):
        out = run_sweep(square, [{"x": 3.0}], cache_dir=cache, workers=1, progress=False)
    assert out == [{"x": 3.0, "y": 9.0}]
    assert any("checksum" in r.getMessage() for r in caplog.records)


def test_sweep_key_changes_with_the_task_source(tmp_path, monkeypatch):
    from comparisons import sweep
    from sweep_tasks import square

    k0 = sweep.cache_key(square, {"x": 1.0})
    monkeypatch.setattr("chemomech.results.source_digest", lambda *p: "different-code")
    assert sweep.cache_key(square, {"x": 1.0}) != k0

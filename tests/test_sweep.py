"""The sweep runner: local and Dask paths agree, the cache resumes an interrupted sweep."""

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from comparisons.sweep import SweepError, cached_result, run_sweep

sys.path.insert(0, str(Path(__file__).parent))
import sweep_tasks  # noqa: E402


def test_local_parallel_and_cache(tmp_path):
    params = [{"x": x, "marker_dir": str(tmp_path / "m")} for x in range(6)]
    res = run_sweep(sweep_tasks.square, params, cache_dir=tmp_path / "c", workers=2, progress=False)
    assert [r["y"] for r in res] == [x * x for x in range(6)]
    assert len(list((tmp_path / "m").iterdir())) == 6
    res2 = run_sweep(sweep_tasks.square, params, cache_dir=tmp_path / "c", workers=2, progress=False)
    assert res2 == res
    assert len(list((tmp_path / "m").iterdir())) == 6  # nothing recomputed


def test_dataset_results_are_cached_as_netcdf(tmp_path):
    res = run_sweep(sweep_tasks.dataset_task, [{"n": 3}, {"n": 4}], cache_dir=tmp_path, workers=1,
                    progress=False)
    assert float(res[1]["y"][-1]) == 9.0
    back = cached_result(sweep_tasks.dataset_task, {"n": 4}, tmp_path)
    assert float(back["y"][-1]) == 9.0
    assert len(list(tmp_path.glob("*.nc"))) == 2


def test_failure_names_parameters_and_keeps_finished(tmp_path):
    with pytest.raises(SweepError, match="x.: 2"):
        run_sweep(sweep_tasks.failing, [{"x": 1}, {"x": 2}, {"x": 3}], cache_dir=tmp_path, workers=1,
                  progress=False)
    assert cached_result(sweep_tasks.failing, {"x": 3}, tmp_path) == {"x": 3}
    assert cached_result(sweep_tasks.failing, {"x": 2}, tmp_path) is None


def test_dask_local_cluster_gives_the_same_numbers(tmp_path):
    distributed = pytest.importorskip("distributed")
    params = [{"x": x} for x in range(5)]
    local = run_sweep(sweep_tasks.square, params, cache_dir=tmp_path / "local", workers=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        dask_res = run_sweep(sweep_tasks.square, params, cache_dir=tmp_path / "dask",
                             scheduler=cluster.scheduler_address, progress=False)
    assert dask_res == local


def test_interrupted_sweep_resumes_from_cache(tmp_path):
    script = tmp_path / "run.py"
    script.write_text(textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        import sweep_tasks
        from comparisons.sweep import run_sweep
        params = [{{"x": x, "marker_dir": {str(tmp_path / 'm')!r}}} for x in range(10)]
        run_sweep(sweep_tasks.square, params, cache_dir={str(tmp_path / 'c')!r}, workers=1, progress=False)
    """))
    # slowed through the environment (0.4 s a run), so the resumed sweep below runs the same cache keys fast
    proc = subprocess.Popen([sys.executable, str(script)], env=dict(os.environ, SQUARE_DELAY="0.4"))
    cache = tmp_path / "c"
    deadline = time.time() + 60
    while time.time() < deadline and len(list(cache.glob("*.json"))) < 3:
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    done_before = len(list(cache.glob("*.json")))
    assert 3 <= done_before < 10, "the sweep was not interrupted mid-way"
    calls_before = len(list((tmp_path / "m").iterdir()))
    params = [{"x": x, "marker_dir": str(tmp_path / "m")} for x in range(10)]
    res = run_sweep(sweep_tasks.square, params, cache_dir=cache, workers=1, progress=False)
    assert [r["y"] for r in res] == [x * x for x in range(10)]
    calls_after = len(list((tmp_path / "m").iterdir()))
    # only the unfinished runs were computed again (the killed one at most once more)
    assert calls_after - calls_before == 10 - done_before

"""``biofilm report``: the claims checked on real (coarse) runs, the report written, a rerun served from the cache.

The default suite checks a few claims whose figures are cheap, once (module-scoped fixture); every
claim with ``--quick`` and the committed converged report (docs/report.md) are checked under
``slow``.
"""

import json
from pathlib import Path

import pytest

from comparisons.claims import CLAIMS, VERDICTS
from comparisons.report import make_report

ROOT = Path(__file__).resolve().parents[1]
#: cheap claims that cover the kinds of check: a figure's numbers (s8), a figure's data (s6, s14), the
#: wrinkle runs (zigzag-core) and runs of its own with a figure of its own (growth-stop); the guarded
#: fig4 and switch claims are checked on given numbers in tests/test_claims.py
CHEAP = ["stage-2-exponents", "anisotropy-positive", "zigzag-core", "growth-stop"]


def _verdict_word(text):
    return next(v for v in VERDICTS if text == v or text.startswith(v + " ("))


def test_quick_report_and_its_rerun(tmp_path, monkeypatch):
    """One test (so xdist runs it once): the rows on quick runs, then a rerun served from the cache."""
    res = make_report(tmp_path, quick=True, claims=CHEAP)
    assert res["failed"] == []
    assert [r["key"] for r in res["rows"]] == CHEAP
    text = (tmp_path / "report.md").read_text()
    for r in res["rows"]:
        _verdict_word(r["verdict"])
        assert r["words"] in text.replace("\\|", "|")
        for f in r["figures"]:
            assert (tmp_path / f).exists(), f
    rows = {r["key"]: r for r in res["rows"]}
    # measured on the quick runs: the SI's stage II exponents hold; the hoop stress is never below the radial
    assert rows["stage-2-exponents"]["verdict"] == "reproduced"
    assert rows["anisotropy-positive"]["verdict"] == "reproduced"
    # the growth-stop figure writes its data beside it
    assert (tmp_path / "growth-stop.csv").read_text().startswith("law,t_h,")
    assert json.loads((tmp_path / "report.json").read_text())["rows"] == res["rows"]

    import comparisons.figures
    import lagrangian

    def refuse(*a, **k):
        raise AssertionError("recomputed on a rerun")

    monkeypatch.setattr(comparisons.figures, "make_figure", refuse)
    monkeypatch.setattr(lagrangian, "solve", refuse)
    again = make_report(tmp_path, quick=True, claims=CHEAP)
    assert again["failed"] == [] and again["rows"] == res["rows"]


def test_cli_refuses_an_unknown_claim(tmp_path):
    from comparisons.cli import main

    assert main(["report", "--claims", "no-such-claim", "--out", str(tmp_path / "r")]) == 2
    assert not (tmp_path / "r" / "report.md").exists()


@pytest.mark.slow
def test_every_claim_quick(tmp_path):
    """``biofilm report --quick``: every claim gets a verdict (measured: 87 s wall under load 7, 46 s CPU)."""
    from comparisons.cli import main

    assert main(["report", "--quick", "--no-progress", "--out", str(tmp_path)]) == 0
    rows = json.loads((tmp_path / "report.json").read_text())["rows"]
    assert [r["key"] for r in rows] == [c[0] for c in CLAIMS]
    for r in rows:
        _verdict_word(r["verdict"])


#: claims whose converged figures are cheap enough to recompute here (< 60 s together)
CONVERGED_CHEAP = ["stage-1-duration", "stage-2-exponents", "velocity-profiles", "active-rim",
                   "stage-3-edge-velocity", "growth-stop"]


@pytest.mark.slow
def test_committed_report_is_what_the_code_computes(tmp_path):
    """The converged checks of the cheap claims give the verdicts docs/report.md states."""
    committed = {r["key"]: r for r in json.loads((ROOT / "docs" / "report" / "report.json").read_text())["rows"]}
    res = make_report(tmp_path, quick=False, claims=CONVERGED_CHEAP)
    for r in res["rows"]:
        assert r["verdict"] == committed[r["key"]]["verdict"], r["key"]

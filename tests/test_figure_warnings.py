"""The stability maps' expected warnings (issue 28 item 3): caught and counted, never printed raw; any
other warning still shows."""

import warnings

import numpy as np
import pytest

from comparisons.figures.stability import expected_warnings


def test_expected_warnings_are_counted_and_others_shown():
    with pytest.warns(UserWarning, match="a warning nobody expects") as shown:
        with expected_warnings() as caught:
            with np.errstate(over="warn", invalid="warn"):
                np.exp(np.array([1000.0]))                       # overflow, as an unstable cell's exp(q)
                np.array([np.inf]) - np.array([np.inf])          # invalid value
            warnings.warn("lsoda: Excess work done on this call (perhaps wrong Dfun type).", UserWarning)
            warnings.warn("a warning nobody expects", UserWarning)
    assert caught == {"overflow": 1, "invalid value": 1, "lsoda: Excess work done on this call": 1}
    assert [str(w.message) for w in shown] == ["a warning nobody expects"]


def test_stability_quick_prints_no_raw_warning(tmp_path, capsys, recwarn):
    """One cheap map of the figure (the Eulerian explicit map over xi at quick settings has an unstable cell)."""
    from comparisons.figures import stability

    with expected_warnings() as caught:
        stability._eulerian_xi_map(tmp_path, True, False)
    assert sum(caught.values()) > 0                  # the unstable cell did warn, and it was caught
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]

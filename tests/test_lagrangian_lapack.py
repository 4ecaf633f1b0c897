"""The fast path to LAPACK's banded LU (`lagrangian.lapack`) gives scipy's own results."""

import json
import os
import subprocess
import sys

import numpy as np

_PROBE = r"""
import json, sys
import numpy as np
from lagrangian.integrator import dgbtrf, dgbtrs
plain = "scipy.linalg" not in sys.modules
rng = np.random.default_rng(1)
n, kl, ku = 40, 3, 2
ab = np.zeros((2 * kl + ku + 1, n))
ab[kl:] = rng.normal(size=(kl + ku + 1, n))
ab[kl + ku] += 6.0  # diagonally dominant: a well-posed banded system
b = rng.normal(size=n)
lu, piv, info = dgbtrf(ab.copy(), kl, ku)
x, info2 = dgbtrs(lu, kl, ku, b, piv)
from lagrangian import solve
ds = solve(tau_end=0.5, save_every=0.25, nodes=41, dataset=False)
print(json.dumps({"scipy_linalg_imported": not plain, "info": [int(info), int(info2)],
                  "x": x.tolist(), "r_b": [float(x) for x in ds["r_b"]]}))
"""


def _probe(plain: bool) -> dict:
    env = dict(os.environ)
    env.pop("BIOFILM_PLAIN_SCIPY", None)
    if plain:
        env["BIOFILM_PLAIN_SCIPY"] = "1"
    out = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, env=env,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_fast_path_avoids_scipy_linalg_and_matches_it_bit_for_bit():
    fast, plain = _probe(False), _probe(True)
    assert not fast["scipy_linalg_imported"], "the fast path imported scipy.linalg"
    assert plain["scipy_linalg_imported"]
    assert fast["info"] == [0, 0] == plain["info"]
    # the same compiled LAPACK routines: identical bits, not merely close
    assert fast["x"] == plain["x"]
    assert fast["r_b"] == plain["r_b"]


def test_banded_solve_is_a_solve():
    """dgbtrf/dgbtrs in the layout the integrator uses solve A x = b (checked against a dense solve)."""
    from lagrangian.integrator import dgbtrf, dgbtrs

    rng = np.random.default_rng(2)
    n, kl, ku = 12, 2, 1
    A = np.zeros((n, n))
    for k in range(-kl, ku + 1):
        A += np.diag(rng.normal(size=n - abs(k)), k)
    A += 5 * np.eye(n)
    ab = np.zeros((2 * kl + ku + 1, n))
    for j in range(n):
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            ab[kl + ku + i - j, j] = A[i, j]
    b = rng.normal(size=n)
    lu, piv, _ = dgbtrf(ab, kl, ku)
    x, _ = dgbtrs(lu, kl, ku, b, piv)
    assert np.allclose(A @ x, b, rtol=0, atol=1e-12)

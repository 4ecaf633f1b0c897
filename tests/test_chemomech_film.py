"""The film law's one home (`chemomech.film`, `chemomech.codes`): what each field returns, its derivatives.

* `FilmLaw.piola_derivatives` of every law (incompressible, compressible, both closures in both
  regimes, deformation theory, von Mises yielding and not) against central differences of
  `FilmLaw.piola` itself, the independent quotient;
* every field of `FilmLaw.stress` against the law it names (`chemomech.mechanics`,
  `chemomech.plasticity`, `chemomech.wrinkling`);
* `chemomech.codes` imports nothing, and the packed codes of `eulerian.model` are its codes.
"""

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from chemomech import ModelParameters, incompressible_stress, piola_stress
from chemomech.codes import (CLOSURE_CODES, LAW_COMPRESSIBLE, LAW_DEFORMATION, LAW_INCOMPRESSIBLE, LAW_VON_MISES,
                             PLASTIC_CODES, REGIME_CODES)
from chemomech.film import FilmLaw
from chemomech.mechanics import compressible_stress, lame_ratio
from chemomech.plasticity import PlasticHistory, deformation_stress, von_mises_stress
from chemomech.wrinkling import wrinkle_closure, wrinkle_regime

ROOT = Path(__file__).resolve().parent.parent


def _states(n=160, seed=4):
    """Total stretches F_rr, F_tt and lambda_g: radially stretched, hoop compressed, as at a growing rim."""
    rng = np.random.default_rng(seed)
    lam = rng.uniform(1.0, 2.0, n)
    Frr = lam * rng.uniform(0.9, 1.6, n)
    Ftt = lam * rng.uniform(0.45, 1.05, n)
    return Frr, Ftt, lam


LAWS = {
    "incompressible": dict(),
    "compressible": dict(poisson_ratio=0.37),
    "script": dict(critical_stress=0.4),
    "si": dict(critical_stress=0.4, closure="si"),
    "compressible-si": dict(critical_stress=0.4, closure="si", poisson_ratio=0.3),
    "deformation": dict(plasticity="deformation", yield_stress=0.2),
    "von-mises": dict(plasticity="von-mises", yield_stress=0.2, plastic_modulus=0.1),
}


def _history(n, seed=5):
    rng = np.random.default_rng(seed)
    return PlasticHistory(rng.normal(0, 0.05, n), rng.normal(0, 0.05, n), np.abs(rng.normal(0, 0.5, n)),
                          np.zeros(n, bool))


@pytest.mark.parametrize("name", list(LAWS) + ["script-previous"])
def test_piola_derivatives_are_the_difference_quotients_of_piola(name):
    kw = LAWS["script" if name == "script-previous" else name]
    law = FilmLaw(**kw)
    Frr, Ftt, lam = _states()
    history = _history(Frr.size) if law.law == LAW_VON_MISES else None
    regime = None
    if name == "script-previous":   # flags of a nearby earlier state
        regime = law.regime_flags(Frr / lam * 0.99, Ftt / lam * 1.01)
    S_rr, S_tt, q, d = law.piola_derivatives(Frr, Ftt, lam, history, regime)
    # the derivative is one-sided across a branch of the closure or the yield surface: keep points whose
    # phase and yield state are the same at both ends of every quotient
    args = [Frr, Ftt, lam]
    keep = np.ones(Frr.size, bool)
    quotients = {}
    for i, x in enumerate(("Frr", "Ftt", "lam")):
        h = 1e-6 * args[i]
        up, dn = list(args), list(args)
        up[i], dn[i] = args[i] + h, args[i] - h
        fu = law.piola(*up, history, regime)
        fd = law.piola(*dn, history, regime)
        for state in (fu[3], fd[3]):
            if state is not None:
                keep &= state.phase == law.stress(Frr / lam, Ftt / lam, regime=regime).phase
        if history is not None:
            for a in (up, dn):
                keep &= (law.pre_stress(a[0] / a[2], a[1] / a[2], history)[3].yielding
                         == law.pre_stress(Frr / lam, Ftt / lam, history)[3].yielding)
        quotients["rr_" + x] = (fu[0] - fd[0]) / (2 * h)
        quotients["tt_" + x] = (fu[1] - fd[1]) / (2 * h)
        if "q_Frr" in d:
            quotients["q_" + x] = (np.broadcast_to(fu[2], Frr.shape) - np.broadcast_to(fd[2], Frr.shape)) / (2 * h)
    assert keep.sum() > 0.8 * Frr.size
    for key, want in quotients.items():
        got = np.broadcast_to(d[key], Frr.shape)
        scale = np.abs(want[keep]).max() + 1e-300
        np.testing.assert_allclose(got[keep], want[keep], rtol=1e-5, atol=1e-6 * scale, err_msg=f"{name}: {key}")
    if law.wrinkling:
        phases = set(law.stress(Frr / lam, Ftt / lam, regime=regime).phase[keep].tolist())
        assert {0, 1} <= phases   # flat and wrinkled points both checked
    if history is not None:
        yielding = law.pre_stress(Frr / lam, Ftt / lam, history)[3].yielding[keep]
        assert yielding.any() and not yielding.all()
    np.testing.assert_array_equal(S_rr, law.piola(Frr, Ftt, lam, history, regime)[0])
    np.testing.assert_array_equal(S_tt, law.piola(Frr, Ftt, lam, history, regime)[1])


@pytest.mark.parametrize("name", list(LAWS))
def test_every_field_of_the_stress_is_the_law_it_names(name):
    law = FilmLaw(**LAWS[name])
    Frr, Ftt, lam = _states(seed=9)
    a, b = Frr / lam, Ftt / lam
    history = _history(a.size) if law.law == LAW_VON_MISES else None
    f = law.stress(a, b, history)
    if law.law == LAW_VON_MISES:
        g, s0rr, s0tt, new = von_mises_stress(a, b, history, 0.2, 0.1)
        for got, want in zip(f.history, new):
            np.testing.assert_array_equal(got, want)
    elif law.law == LAW_DEFORMATION:
        g, s0rr, s0tt = deformation_stress(a, b, 0.2, 2.0)
    elif law.law == LAW_COMPRESSIBLE:
        g, s0rr, s0tt = compressible_stress(a, b, lame_ratio(law.poisson_ratio))
    else:
        g, s0rr, s0tt = incompressible_stress(a, b)
    np.testing.assert_array_equal(f.gamma, g)
    np.testing.assert_array_equal(f.s0_rr, s0rr)
    np.testing.assert_array_equal(f.s0_tt, s0tt)
    if law.wrinkling:
        w = wrinkle_closure(s0rr, s0tt, law.critical_stress, law.wrinkle_shape, closure=law.closure,
                            vertical_stretch=g)
        assert (w.phase > 0).any() and (w.phase == 0).any()
        want = (w.sigma_rr, w.sigma_tt, w.amplitude, w.shape, w.friction_factor, w.phase)
    else:
        want = (s0rr, s0tt, 0 * g, 0 * g, 1 + 0 * g, 0 * g)
    for got, expect in zip((f.sigma_rr, f.sigma_tt, f.amplitude, f.shape, f.friction_factor, f.phase), want):
        np.testing.assert_array_equal(got, expect)
    np.testing.assert_array_equal(f.T_rr, g * f.sigma_rr)
    np.testing.assert_array_equal(f.T_tt, g * f.sigma_tt)
    np.testing.assert_array_equal(law.regime_flags(a, b, history).wrinkled,
                                  wrinkle_regime(s0rr, s0tt, law.critical_stress).wrinkled)


def test_flat_piola_is_the_explicit_law_until_a_point_wrinkles():
    """Flat points take `chemomech.piola_stress` itself (bitwise), wrinkled ones gamma sigma F."""
    Frr, Ftt, lam = _states(seed=2)
    S_rr, S_tt, q, closed = FilmLaw(critical_stress=0.4).piola(Frr, Ftt, lam)
    flat = closed.phase == 0
    assert flat.any() and (~flat).any()
    ref = piola_stress(Frr, Ftt, lam)
    np.testing.assert_array_equal(S_rr[flat], ref[0][flat])
    np.testing.assert_array_equal(S_tt[flat], ref[1][flat])
    np.testing.assert_array_equal(S_rr[~flat], (closed.gamma * closed.sigma_rr * Ftt)[~flat])
    assert np.all(q[~flat] > 1.0) and np.all(q[flat] == 1.0)


def test_film_law_of_parameters_and_its_kernel_arguments():
    p = ModelParameters(critical_stress=0.7, closure="si", poisson_ratio=0.25, wrinkle_shape=0.6)
    law = FilmLaw.of(p)
    assert law.law == LAW_COMPRESSIBLE and law.lame == pytest.approx(1.0) and law.plastic is None
    assert law.kernel_arguments() == (LAW_COMPRESSIBLE, lame_ratio(0.25), math.inf, 2.0, 0.1, 0.7, 0.6,
                                      CLOSURE_CODES["si"])
    vm = FilmLaw.of(ModelParameters(plasticity="von-mises", yield_stress=0.3))
    assert vm.law == LAW_VON_MISES and vm.plastic.kind == "von-mises" and vm.lame == math.inf
    assert FilmLaw().law == LAW_INCOMPRESSIBLE and not FilmLaw().wrinkling


def test_codes_module_imports_nothing():
    tree = ast.parse((ROOT / "chemomech" / "codes.py").read_text())
    assert not [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]


def test_packed_codes_of_the_eulerian_solver_are_the_codes():
    """`eulerian.model` packs its flags as floats; they must be `chemomech.codes`' values, which the
    compiled film kernel and `chemomech.kernels.law_of_k` compare them with."""
    from eulerian import model

    for mine, packed in ((PLASTIC_CODES, model.PLASTIC_CODES), (CLOSURE_CODES, model.CLOSURE_CODES),
                         (REGIME_CODES, model.REGIME_CODES)):
        assert {k: float(v) for k, v in mine.items()} == packed


@pytest.mark.parametrize("name", ["incompressible", "compressible", "script", "si", "deformation", "von-mises"])
def test_rim_stretch_is_the_root_of_the_free_edge(name):
    """S_rr(F_rr, F_tt, lambda_g) = 0 at `FilmLaw.rim_stretch`, and not at its start (the root moved)."""
    law = FilmLaw(**LAWS[name])
    rng = np.random.default_rng(12)
    hit = 0
    for _ in range(12):
        lam = rng.uniform(1.0, 2.0)
        F_tt = lam * rng.uniform(0.6, 1.3)
        h = None
        if law.law == LAW_VON_MISES:
            h = PlasticHistory(*(float(v) for v in rng.normal(0, 0.05, 2)), abs(float(rng.normal(0, 0.2))), False)
        start = 1.5 * lam
        F = law.rim_stretch(start, F_tt, lam, h)
        hist = None if h is None else PlasticHistory(*(np.array([v]) for v in h))
        S_rr, S_tt, q, closed = law.piola(np.array([F]), np.array([F_tt]), np.array([lam]), hist)
        S0 = law.piola(np.array([start]), np.array([F_tt]), np.array([lam]), hist)[0]
        assert abs(S_rr[0]) <= 1e-9 * max(abs(S_tt[0]), 1.0), (name, F, S_rr, S_tt)
        assert abs(S0[0]) > 1e-3
        hit += closed is not None and closed.phase[0] > 0
    if law.wrinkling:
        assert hit > 0   # some edges in stripes: the closure's root, not the flat one


def test_film_law_defaults_are_the_model_parameters_defaults():
    """The film law's keyword defaults (FilmLaw, film_stress) are ModelParameters' (the paper's b = 2/3,
    the script closure, the SI's plastic constants): a call that leaves them out computes the
    default model's film, and a wrinkled film_stress call without wrinkle_shape uses b = 2/3."""
    import inspect

    from chemomech import ModelParameters
    from chemomech.film import FilmLaw, film_stress

    p = ModelParameters()
    sig = inspect.signature(film_stress).parameters
    for name in ("wrinkle_shape", "closure", "hardening_exponent", "plastic_modulus", "critical_stress",
                 "yield_stress", "poisson_ratio", "plasticity"):
        assert sig[name].default == getattr(p, name), name
        assert getattr(FilmLaw(), name) == getattr(p, name), name
    # and the value acts: stripes at sigma_c = 1 with the default b equal those with b = 2/3 given
    a = film_stress(0.5, 0.5, critical_stress=1.0)
    b = film_stress(0.5, 0.5, critical_stress=1.0, wrinkle_shape=2.0 / 3.0)
    assert a.phase == b.phase and float(a.sigma_rr) == float(b.sigma_rr)

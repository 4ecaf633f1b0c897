"""Gaps the mutation check found (issue 31, `benchmarks/mutation_check.py`): each test here kills a
mutant that survived the core tests (and, where noted in the mutation check's run, the default
suite), by checking against a source independent of the code: the documentation's numbers, the
docstrings' stated rules, or a computation written here.

* Parameter defaults against docs/model.md (the table of section 2, the text giving
  `chemomech.AGAR_MODELS` and model A, the `Scene` signature of section 7): a default changed by
  10 % (`plastic_modulus` 0.1, `AgarParameters.depth` 3, model C's depth and radius, model A's
  `rim_width = 1/sqrt(3)`, `Scene.tau_end`) passed the tests, which pass those values or do not
  read them. The numbers are read from the document, not copied here.
* Closed intervals and "at most" where the docstrings say so: `check_int` on ``[low, high]``,
  `check_memory` and `check_steps` at their limits; the environment's limits in their units.
* Scenes: several inocula (no axis, friction needed, centres 2 apart), the least-model rule at
  sigma_c and for agar scenes.
* Results: the near-duplicate last saved time (relative to tau_end), the hints naming a link or
  the file in the way, the progress bar's tau format.
"""

import dataclasses
import math
import re
from fractions import Fraction
from pathlib import Path

import pytest

from chemomech import AGAR_MODELS, AgarParameters, ModelParameters, reduced_model_parameters
from chemomech.errors import ParameterError, check_int

DOC = Path(__file__).resolve().parent.parent / "docs" / "model.md"
#: rows of the table whose code name is '-' but which are ModelParameters fields (their symbol and
#: meaning in the table: "exponent of the power-law deformation theory", "plastic (hardening) modulus")
SYMBOL_FIELDS = {"`n`": "hardening_exponent", "`G'`": "plastic_modulus"}


def _section(title):
    text = DOC.read_text()
    start = text.index(f"\n## {title}")
    end = text.index("\n## ", start + 1)
    return text[start:end]


def _number(cell):
    """The default a table cell gives: '20', '2/3', '`inf` (never wrinkle)', '`Q_0 a_c^2` = 0.5', '`None`'."""
    cell = cell.split("=")[-1].strip()
    token = cell.split()[0].strip("`")
    if token in ("None", "False", "True"):
        return {"None": None, "False": False, "True": True}[token]
    if token == "inf":
        return math.inf
    return float(Fraction(token))


def documented_defaults():
    """[(class, field, documented default)] from the parameter table of docs/model.md section 2."""
    rows = []
    for line in _section("2. Parameters").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 5 or not cells[0].startswith(("`", "-")) or cells[1] == "code name":
            continue
        symbol, code, default = cells[:3]
        if code == "-" and symbol in SYMBOL_FIELDS:
            cls, field = ModelParameters, SYMBOL_FIELDS[symbol]
        elif code.startswith("`"):
            name = code.split("`")[1]
            cls, field = (AgarParameters, name.split(".")[1]) if name.startswith("AgarParameters.") else \
                (ModelParameters, name.split(".")[-1])
        else:
            continue   # an argument of a function, a part of another quantity, a value with no field
        rows.append((cls, field, _number(default)))
    return rows


def test_the_table_is_read():
    rows = documented_defaults()
    fields = {(c.__name__, f) for c, f, _ in rows}
    # every row with a code name of its own, the derived diffusivities and the two '-' rows named above
    assert len(rows) == 18, rows
    assert {("ModelParameters", "friction"), ("ModelParameters", "plastic_modulus"),
            ("AgarParameters", "depth"), ("AgarParameters", "growth_factor")} <= fields


@pytest.mark.parametrize("cls, field, value", documented_defaults(),
                         ids=lambda x: x.__name__ if isinstance(x, type) else str(x))
def test_default_is_the_documented_one(cls, field, value):
    got = getattr(cls(), field)
    if value is None or isinstance(value, bool) or math.isinf(value):
        assert got == value
    else:
        assert got == pytest.approx(value, rel=1e-12), (cls.__name__, field, got, value)


def _calls(text, pattern):
    """keyword=value pairs of `pattern(...)` found in text, the values evaluated (numbers, 1/sqrt(3))."""
    out = []
    for args in re.findall(pattern + r"\(([^)]*)\)", text):
        pairs = [a.split("=") for a in args.split(",")]
        out.append({k.strip(): eval(v, {"sqrt": math.sqrt, "__builtins__": {}}) for k, v in pairs})
    return out


def test_agar_models_are_the_documented_ones():
    text = _section("2. Parameters")
    for key in ("B", "C"):
        kw = _calls(text.split(f'`"{key}"` is')[1].replace("\n", " "), r"`AgarParameters")[0]   # the first after
        assert set(kw) >= {"radius", "depth", "half_rate", "surface_uptake"}
        model = AGAR_MODELS[key]
        for name, value in kw.items():
            assert getattr(model, name) == pytest.approx(value, rel=1e-12), (key, name)
        # the sentence also says "both with D = 2/3"
        assert model.diffusivity == pytest.approx(2 / 3, rel=1e-12)


def test_model_a_is_the_documented_one():
    text = _section("2. Parameters").replace("\n", " ")
    sentence = text.split("Model A, the reduced 2D model, is")[1].split("together with")[0]
    kw = dict(pair for part in re.findall(r"`(\w+=[^`]+)`", sentence) for pair in [part.split("=")])
    kw = {k: eval(v, {"sqrt": math.sqrt, "__builtins__": {}}) for k, v in kw.items()}
    assert set(kw) == {"friction", "uptake_rate", "rim_width", "half_rate", "residual_growth"}
    p = reduced_model_parameters()
    for name, value in kw.items():
        assert getattr(p, name) == pytest.approx(value, rel=1e-12), name
    # "(so a_c^-2 = 3 and D = 2/3)"
    assert p.rim_width ** -2 == pytest.approx(3.0, rel=1e-12)
    assert p.diffusivity == pytest.approx(2 / 3, rel=1e-12)


def test_check_int_takes_the_closed_interval():
    """[low, high] as the docstring says: both bounds accepted, one past either refused."""
    assert check_int("n", 16, 16) == 16
    assert check_int("n", 16, 2, 16) == 16
    assert check_int("n", 2.0, 2, 16) == 2
    for bad in (1, 17):
        with pytest.raises(ParameterError, match=r"'n'.*\[2, 16\]"):
            check_int("n", bad, 2, 16)


def test_model_parameters_is_a_dataclass_of_the_table():
    """The table names every numeric field of ModelParameters with a default of its own (so that a
    field added without documenting it fails here, not silently)."""
    documented = {f for c, f, _ in documented_defaults() if c is ModelParameters}
    numeric = {f.name for f in dataclasses.fields(ModelParameters)
               if isinstance(f.default, float) and math.isfinite(f.default)}
    assert numeric <= documented, numeric - documented


# ------------------------------------------------------------------ the resource limits (chemomech.limits)
def test_max_steps_from_the_environment_is_a_whole_number(monkeypatch):
    """``BIOFILM_MAX_STEPS`` is "a whole number of steps >= 1": 100 is taken, 2.5 refused naming the variable."""
    from chemomech.limits import max_steps

    monkeypatch.setenv("BIOFILM_MAX_STEPS", "100")
    assert max_steps() == 100
    monkeypatch.setenv("BIOFILM_MAX_STEPS", "2.5")
    with pytest.raises(ParameterError, match="BIOFILM_MAX_STEPS.*whole number"):
        max_steps()


def test_memory_budget_from_the_environment_is_in_gib(monkeypatch):
    """``BIOFILM_MEMORY_GB`` is in GiB: 1 GiB = 2^30 bytes."""
    from chemomech.limits import memory_budget

    monkeypatch.setenv("BIOFILM_MEMORY_GB", "2")
    assert memory_budget() == 2 * 1024**3
    monkeypatch.setenv("BIOFILM_MEMORY_GB", "0.5")
    assert memory_budget() == 512 * 1024**2


def test_limits_are_at_most(monkeypatch):
    """The limits say "at most": an estimate equal to the budget and a step count equal to the limit pass,
    one byte or one step more is refused."""
    from chemomech.limits import check_memory, check_steps

    monkeypatch.setenv("BIOFILM_MEMORY_GB", "1")
    check_memory("nodes", 1024**3, flags="--nodes")
    with pytest.raises(ParameterError, match="--nodes"):
        check_memory("nodes", 1024**3 + 1, flags="--nodes")
    monkeypatch.setenv("BIOFILM_MAX_STEPS", "1000")
    check_steps("--dt", 0.001, 1000)
    with pytest.raises(ParameterError, match="--dt"):
        check_steps("--dt", 0.001, 1001)


# ------------------------------------------------------------------ scenes and the least-model rule
def test_two_inocula_are_not_axisymmetric():
    """Two discs have no common axis: the default is the Cartesian grid, axisymmetric=True is refused."""
    from chemomech.scene import Scene

    two = ((0.0, 0.0), (3.0, 0.0))
    assert Scene(inocula=two).axisymmetric is False
    assert Scene().axisymmetric is True
    with pytest.raises(ParameterError, match="axisymmetric"):
        Scene(inocula=two, axisymmetric=True)
    with pytest.raises(ParameterError, match="friction"):
        Scene(inocula=two, params=ModelParameters(friction=0.0))
    assert Scene(inocula=two, params=ModelParameters(friction=4.0)).params.friction == 4.0


def test_inocula_at_least_two_apart():
    """Discs of radius 1 that do not overlap: centres 2 apart are accepted (in any direction),
    closer ones refused; the distance is |a - b|, not |a + b|."""
    from chemomech.scene import Scene

    for b in ((2.0, 0.0), (0.0, -2.0), (-math.sqrt(2.0) - 1e-12, math.sqrt(2.0) + 1e-12)):
        assert Scene(inocula=((0.0, 0.0), b)).inocula[1] == b
    assert len(Scene(inocula=((5.0, 5.0), (5.0, 7.1))).inocula) == 2       # |a + b| would be 17
    for a, b in (((0.0, 0.0), (1.99, 0.0)), ((-1.0, 0.0), (0.9, 0.0)), ((3.0, 3.0), (4.0, 4.0))):
        with pytest.raises(ParameterError, match="at least 2 apart"):
            Scene(inocula=(a, b))


def test_least_model_keeps_the_closure_at_the_critical_stress():
    """The closure is dropped only when the flat run's compression stays below sigma_c: equal keeps it
    (the message says '>= sigma_c')."""
    from chemomech.scene import Scene, least_model

    s = Scene(params=ModelParameters(critical_stress=2.0))
    assert least_model(s, max_compression=1.999).mechanics == "flat"
    assert least_model(s, max_compression=2.0).mechanics == "wrinkling"
    assert least_model(s).mechanics == "wrinkling"


def test_least_model_agar_scenes_under_friction_are_coupled():
    """An axisymmetric agar scene with friction goes to the coupled model until a measured mechanics difference
    within the scene's tolerance sends it to the reduced one (at the tolerance: reduced; above: coupled, with
    the number in the reasons); a friction-free agar scene stays nutrient3d's kinematic run; a non-axisymmetric
    one keeps the 3D mesh and says that friction is ignored there."""
    from chemomech.scene import Scene, least_model

    agar = AGAR_MODELS["C"]
    scene = Scene(params=ModelParameters(friction=20.0), agar=agar, tolerance=0.01)
    first = least_model(scene)
    assert (first.solver, first.nutrient, first.mechanics) == ("coupled", "agar", "flat")
    at = least_model(scene, mechanics_difference=0.01)
    assert (at.solver, at.nutrient) == ("lagrangian", "surface") and any("0.01 <=" in r for r in at.reasons)
    above = least_model(scene, mechanics_difference=0.0101)
    assert above.solver == "coupled" and any("0.0101 >" in r for r in above.reasons)
    free = least_model(Scene(params=ModelParameters(friction=0.0), agar=agar))
    assert (free.solver, free.mechanics) == ("nutrient3d", "kinematic")
    assert not any("friction is ignored" in r for r in free.reasons)
    box = least_model(Scene(params=ModelParameters(friction=20.0), agar=agar, axisymmetric=False))
    assert (box.solver, box.mechanics) == ("nutrient3d", "kinematic")
    assert any("friction is ignored" in r for r in box.reasons)


# ------------------------------------------------------------------ saved times, progress display
def test_save_times_merge_a_near_duplicate_relative_to_tau_end():
    """"A multiple of h within 1e-9 tau_end of tau_end is replaced by tau_end": at tau_end = 1000 a
    last multiple 1e-7 short (1e-10 relative) is replaced, one 1e-5 short (1e-8 relative) is kept."""
    from chemomech.results import save_times

    tau_end = 1000.0
    t = save_times(tau_end, (tau_end - 1e-7) / 3)
    assert t.size == 4 and t[-1] == tau_end and t[-2] < tau_end - 100
    t = save_times(tau_end, (tau_end - 1e-5) / 3)
    assert t.size == 5 and t[-1] == tau_end and tau_end - t[-2] == pytest.approx(1e-5, rel=1e-3)


def test_progress_bar_over_tau_shows_two_decimals():
    """A bar over the dimensionless time shows n/total as 1.25/5.00; a count keeps tqdm's own format."""
    from chemomech.progress import progress_bar

    bar = progress_bar(5.0, "run", True)
    try:
        bar.update(1.25)
        assert "1.25/5.00" in str(bar)
    finally:
        bar.close()
    bar = progress_bar(5, "cases", True, unit="case")
    try:
        bar.update(1)
        assert "1/5" in str(bar) and "case/s" in str(bar)
    finally:
        bar.close()


# ------------------------------------------------------------------ where results are written
def test_resolve_target_names_the_link_only_for_a_link(tmp_path):
    """A folder in the way is refused; the hint names the link only when the path is a symbolic link."""
    from chemomech.results import resolve_target

    folder = tmp_path / "out"
    folder.mkdir()
    link = tmp_path / "run.nc"
    link.symlink_to(folder)
    with pytest.raises(ParameterError, match="the target of the link") as exc:
        resolve_target(link, flag="--output")
    assert "--output" in str(exc.value) and "a folder" in str(exc.value)
    with pytest.raises(ParameterError, match="a folder") as exc:
        resolve_target(folder, flag="--output")
    assert "the target of the link" not in str(exc.value)
    new = tmp_path / "new.nc"
    assert resolve_target(new) == new


def test_make_folder_names_the_file_in_the_way(tmp_path):
    """A regular file two levels up is named as the obstacle; an OS refusal (a name too long) is a WriteError."""
    import errno

    from chemomech.errors import WriteError
    from chemomech.results import make_folder

    (tmp_path / "plain").write_text("x")
    with pytest.raises(WriteError, match=r"plain is a file, not a folder"):
        make_folder(tmp_path / "plain" / "a" / "b")
    with pytest.raises(WriteError) as exc:
        make_folder(tmp_path / ("a" * 300))
    assert exc.value.errno == errno.ENAMETOOLONG
    assert make_folder(tmp_path / "x" / "y").is_dir()


def test_scene_defaults_are_the_documented_ones():
    """docs/model.md section 7 gives Scene's signature: tau_end=5, save_every=0.1, tolerance=2e-3."""
    from chemomech.scene import Scene

    line = next(ln for ln in DOC.read_text().splitlines() if ln.startswith("`chemomech.scene.Scene("))
    numeric = {k: float(v) for k, v in re.findall(r"(\w+)=([0-9.e+-]+)[,)]", line)}
    assert set(numeric) == {"tau_end", "save_every", "tolerance"}, numeric
    scene = Scene()
    for name, value in numeric.items():
        assert getattr(scene, name) == pytest.approx(value, rel=1e-12), name

"""Mutation check of the core laws: do the tests catch a changed law? (issue 31)

A seeded, reproducible sample of first-order mutants of each module named by ``--modules``
(default: every module of `chemomech` that has mutants, the law modules first, and
`lagrangian/model.py`), ``--per-module`` of each (default 8; each module's sample is drawn from its
own generator, seeded by the seed and the path, so a module's mutants are the same whichever
modules are run with it). A mutant is one of

* an arithmetic operator swapped: ``+`` <-> ``-``, ``*`` <-> ``/`` (``**`` and ``//`` untouched);
* a comparison flipped at its boundary: ``<`` <-> ``<=``, ``>`` <-> ``>=``, ``==`` <-> ``!=``;
* a numeric constant times 1.1: a float ``x`` becomes ``1.1 x``, an integer ``n`` the integer
  nearest ``1.1 n`` (``n + 1`` if that is ``n``: 2 -> 3, 6 -> 7), so that index arithmetic and
  exponents stay integers (0 and booleans are not mutated, nor integers that are indices, slice
  bounds, array sizes, loop counts or default arguments: a changed count is no changed law).

Nothing is ever written into the repository. The committed tree (``git archive HEAD``; or the
working tree with ``--worktree``) is copied once into a temporary directory; each mutant is
written into that copy, judged, and the pristine file is put back (checked by hash before the
next mutant). The tests run in the copy with ``PYTHONPATH`` pointing at it, so the editable
install is shadowed (its finder comes after the path finder on ``sys.meta_path``); the script
checks that ``chemomech`` and ``lagrangian`` are imported from the copy before it starts, and
that the unmutated copy passes the judge (else every mutant would look killed).

The judge is the default suite, core tests first, with a per-mutant time limit (``--timeout``):

1. ``pytest -x -n 0`` on the core tests (tests/test_law_derivatives.py, the chemomech tests, the
   module's doctests; for `lagrangian/model.py` also tests/test_lagrangian.py): a failure kills;
2. if they pass, the default suite ``python -m pytest -q -x -p no:cacheprovider`` (two workers)
   in the remaining time.

numba: `chemomech.kernels` is compiled with ``cache=True``, and the Eulerian kernels that call
its functions are cached with them inlined. numba's cache checks only the time stamp of the file
that defines the cached function, so a mutant of chemomech/kernels.py run against a warm cache
would still execute the Eulerian kernels compiled from the unmutated source. Mutants of
kernels.py, and of chemomech/codes.py (whose codes the compiled kernels freeze), therefore run
with ``NUMBA_CACHE_DIR`` set to a fresh, empty directory (everything is
compiled from the mutant: slower), the others with one cache directory warmed by the baseline run.
Python bytecode is not written (``PYTHONDONTWRITEBYTECODE``), so a mutant of the same size and
second as the previous one cannot be served a stale .pyc.

Surviving mutants judged equivalent (no input the laws are meant for changes their result) are
listed by hand in `EQUIVALENT`, keyed by a stable description (file, enclosing function, source
line, mutation), with the reason; the score is killed / (all - equivalent), timed-out mutants
counted as not killed.

Usage (long: each mutant runs the core tests, survivors the whole default suite)::

    nice -n 10 python benchmarks/mutation_check.py --seed 31 --per-module 8 --timeout 600
    python benchmarks/mutation_check.py --only 73 74     # re-judge mutants 73 and 74 of that sample

Measured (seed 31, commit 3bbbecd, 2-core machine at load average 2.5-7): 98 mutants in 40 min;
stage 1 kills in 2-20 s (64 s for one lagrangian/model.py mutant), a survivor's default-suite stage
84-244 s; no mutant timed out at 600 s. After the one-home move (film.py, codes.py in the sample:
114 mutants, commit e9a2006, load 2.5-7): 85 min, one lagrangian/model.py mutant timed out. Score:
README, section "Mutation check".
    python benchmarks/mutation_check.py --list --modules chemomech/growth.py   # the sample, no runs
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import io
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The modules holding the laws (the issue's five, the compiled kernels) and the Lagrangian model
#: that composes them.
LAW_MODULES = ("chemomech/mechanics.py", "chemomech/plasticity.py", "chemomech/wrinkling.py",
               "chemomech/growth.py", "chemomech/leading_angle.py", "chemomech/kernels.py",
               "chemomech/film.py", "chemomech/codes.py", "lagrangian/model.py")

#: Core tests, run first (stage 1); the default suite follows (stage 2).
CORE_TESTS = ("tests/test_law_derivatives.py", "tests/test_law_gaps.py", "tests/test_chemomech_mechanics.py", "tests/test_plasticity.py",
              "tests/test_chemomech_wrinkling.py", "tests/test_chemomech_core.py", "tests/test_chemomech_kernels.py",
              "tests/test_chemomech_film.py")
#: tests run in stage 1 for a module besides the core ones (where the module's own checks live)
EXTRA_CORE = {"lagrangian/model.py": ("tests/test_lagrangian.py",),
              "chemomech/errors.py": ("tests/test_bad_input.py", "tests/test_bad_input_round2.py"),
              "chemomech/parameters.py": ("tests/test_bad_input.py", "tests/test_scene_checks.py"),
              "chemomech/limits.py": ("tests/test_bad_input_round2.py",),
              "chemomech/scene.py": ("tests/test_scene_checks.py", "tests/test_scene_rule.py"),
              "chemomech/results.py": ("tests/test_merge.py", "tests/test_cache.py")}
#: the other modules of chemomech (infrastructure: errors, limits, parameter sets, results, scenes)
#: (chemomech/__init__.py and chemomech/closures.py have no mutant of the three kinds)
OTHER_CHEMOMECH = ("chemomech/errors.py", "chemomech/parameters.py", "chemomech/limits.py", "chemomech/scene.py",
                   "chemomech/results.py", "chemomech/progress.py")
#: The default sample: every module of chemomech that has mutants, the laws first, and lagrangian/model.py.
DEFAULT_MODULES = LAW_MODULES + OTHER_CHEMOMECH

#: Survivors judged equivalent: stable key (see `Mutant.key`) -> reason. Hand-kept; a key that no
#: longer matches a sampled mutant is simply unused.
EQUIVALENT: dict[str, str] = {
    "chemomech/plasticity.py::deformation_equivalent_stress::x = np.minimum(a, a ** (1.0 / (n + 1.0)))::"
    "1.0 -> 1.1 @28":
        "Newton's start x0 = min(a, a^(1.1/(n+1))) is still >= the root of x + x^(n+1) = a, so the iteration "
        "still decreases monotonically to the same root (measured: 3e-16 relative over e in [1e-6, 1e3], n 1.5-4)",
    "chemomech/leading_angle.py::leading_angle::if np.any(zeta >= zmax * (1 - 1e-12)):::>= -> > @19":
        "differs only at the single float zeta = zmax (1 - 1e-12), the refusal margin's own value",
    "lagrangian/model.py::ForceBalanceModel::kl, ku = 8, 5::8 -> 9 @13":
        "a wider band: the builder and the banded solver both read kl, and a band of 9 holds the same matrix",
    "lagrangian/model.py::ForceBalanceModel.jac::cols = np.arange(max(0, row - self.ku), min(self.n, row + "
    "self.kl + 1))::- -> + @40":
        "the held rows (r_0, c_{N-1}) are zero before they are zeroed: Jv[0] = 0 and every entry of the rim's "
        "c row is a product with 1/cmass = 0 there (ic[-1] = 0); the mutant's columns row+5..row+8 fall in "
        "LAPACK's fill-in rows of the band, which dgbtrf does not read on entry",
    "lagrangian/model.py::ForceBalanceModel.nodal_stretch::Frr[-1] = De[-1] + hb * (De[-1] - De[-2]) / (ha + hb)::"
    "+ -> - @25":
        "every caller passes lambda_g, and then the rim value is the free-edge root (closed form, or Newton "
        "started from max(this, De[-1]) for the compressible law), not the extrapolation",
    "chemomech/kernels.py::wrinkle_closure_k::stripes = D > 0 and regime_wrinkled and not zig::> -> >= @16":
        "differs only at the single float D = -s0_tt - sigma_c = 0, where the stripes branch returns the flat "
        "film's stresses (s0_rr + D/2 = s0_rr, -sigma_c = s0_tt), A~ = 0 and q = 1: only the phase label "
        "differs there, the closure's own onset value",
    "chemomech/film.py::FilmLaw.rim_stretch::if not np.isfinite(slope) or slope <= 0:::<= -> < @47":
        "differs only where the difference quotient of S_rr is exactly 0.0: the compressible law's S_rr is "
        "strictly increasing in F_rr, so the quotient over dF = 1e-7 F is positive at every admissible state",
    "chemomech/film.py::FilmLaw.rim_stretch::x -= np.clip(step, -1.0, 1.0)::1.0 -> 1.1 @37":
        "the damping bound of Newton's step in ln F_rr: the traction-free equation has one root (S_rr strictly "
        "increasing in F_rr), which the damped iteration reaches with either bound; the result is that root "
        "to the iteration's 1e-13",
    "chemomech/film.py::FilmLaw.rim_stretch::if abs(step) < 1e-13:::1e-13 -> 1.1000000000000001e-13 @27":
        "the stopping test of a quadratically converging Newton iteration: the returned root moves by less "
        "than 1.1e-13 in ln F_rr, below the rounding of the stresses computed from it",
    "chemomech/codes.py::<module>::PLASTIC_ELASTIC, PLASTIC_DEFORMATION, PLASTIC_VON_MISES = 0, 1, 2::2 -> 3 @64":
        "an enumeration's value changed consistently: every user reads the code by its name (the kernels, the packed vectors of eulerian.model, law_of), and the new value 3 (codes 0, 1, 3) is distinct from the others, so every choice is the same (the mutant runs on a fresh numba cache)",
    "chemomech/codes.py::<module>::REGIME_CURRENT, REGIME_PREVIOUS = 0, 1::1 -> 2 @37":
        "an enumeration's value changed consistently: every user reads the code by its name (the kernels, the packed vectors of eulerian.model, law_of), and the new value 2 (codes 0, 2) is distinct from the others, so every choice is the same (the mutant runs on a fresh numba cache)",
    "chemomech/codes.py::<module>::CLOSURE_SCRIPT, CLOSURE_SI = 0, 1::1 -> 2 @32":
        "an enumeration's value changed consistently: every user reads the code by its name (the kernels, the packed vectors of eulerian.model, law_of), and the new value 2 (codes 0, 2) is distinct from the others, so every choice is the same (the mutant runs on a fresh numba cache)",
    "chemomech/errors.py::_real_kind::return dtype is not None and getattr(value, \"ndim\", 1) == 0 and dtype.kind "
    "in \"iuf\"::1 -> 2 @56":
        "the default is read only for an object with a dtype but no ndim; 1 and 2 are both != 0, so such an "
        "object is refused either way",
    "chemomech/limits.py::_physical_memory::return 8 * 2**30::30 -> 33 @22":
        "the fallback for a platform whose os.sysconf lacks SC_PHYS_PAGES (marked 'no cover'): never run on "
        "POSIX, where the budget is 75 % of the sysconf memory",
    "chemomech/results.py::_umask::old = os.umask(0o022)::0o022 -> 20 @19":
        "the fallback where /proc/self/status has no Umask line: the umask set here is restored on the next "
        "line before anything is created, and the function returns the old one, whatever was set",
    "chemomech/progress.py::progress_bar::def progress_bar(total, desc: str, enabled: bool, *, unit: str = "
    "\"tau\", delay: float = 0.5, leave: bool = False):::0.5 -> 0.55 @87":
        "display only: how long tqdm waits before it first draws a bar (0.55 s instead of 0.5 s); no result, "
        "file, message or bar content changes",
}

#: The five mutants issue 31 names (two survivors of every test, three that only slowed the suite):
#: (file, function, a piece of the source line, old token, new token, which occurrence on the line).
ISSUE_MUTANTS = (
    ("chemomech/mechanics.py", "plane_stress_derivatives", "plane_stress(Frr / lm", "/", "*", 0),
    ("chemomech/plasticity.py", "PlasticLaw.rim_stretch", "d = float(history.plastic_rr -", "-", "+", 0),
    ("chemomech/mechanics.py", "piola_stress_derivatives", '"rr_lam": -6 * a / lam', "/", "*", 0),
    ("chemomech/mechanics.py", "piola_stress_derivatives", '"tt_Frr": 2 * b / F_rr', "/", "*", 0),
    ("chemomech/mechanics.py", "plane_stress_derivatives", '"rr_lam": -2 * F_rr**2 * il2 / lam', "/", "*", 0),
)

SWAP_BIN = {ast.Add: ("+", "-"), ast.Sub: ("-", "+"), ast.Mult: ("*", "/"), ast.Div: ("/", "*")}
SWAP_CMP = {ast.Lt: ("<", "<="), ast.LtE: ("<=", "<"), ast.Gt: (">", ">="), ast.GtE: (">=", ">"),
            ast.Eq: ("==", "!="), ast.NotEq: ("!=", "==")}
#: calls whose integer arguments are sizes or counts (x 1.1 would be a TypeError, not a changed law)
SIZE_CALLS = {"range", "zeros", "ones", "empty", "arange", "full", "linspace", "reshape", "astype", "int",
              "polyfit", "BandBuilder", "broadcast_to", "round", "enumerate", "zip", "sum", "max", "min",
              "swapaxes", "diff", "roll", "tile", "repeat", "eye", "identity", "take", "split"}


@dataclass
class Mutant:
    path: str          # relative to the repository
    line: int          # 1-based
    col: int           # byte offset of the replaced token in the line
    end_col: int
    old: str           # replaced token
    new: str
    kind: str          # 'binop', 'compare', 'constant'
    function: str      # enclosing qualified name ('<module>' at top level)
    source_line: str   # the original line, stripped

    @property
    def key(self) -> str:
        """Stable description: file, function, source line, mutation (not the line number)."""
        return f"{self.path}::{self.function}::{self.source_line}::{self.old} -> {self.new} @{self.col}"

    def describe(self) -> str:
        return f"{self.path}:{self.line} ({self.function}): {self.old!r} -> {self.new!r} in `{self.source_line}`"

    def apply(self, text: str) -> str:
        lines = text.split("\n")
        b = lines[self.line - 1].encode()
        assert b[self.col:self.end_col].decode() == self.old, (self.describe(), b[self.col:self.end_col])
        lines[self.line - 1] = (b[:self.col] + self.new.encode() + b[self.end_col:]).decode()
        return "\n".join(lines)


# ---------------------------------------------------------------------------------- the mutants
def _token_between(lines_b, start, end, tokens):
    """(line, col, token) of the first of `tokens` in the source between positions start and end
    ((line, col) 1-based lines, byte columns), skipping whitespace, parentheses and comments."""
    (l0, c0), (l1, c1) = start, end
    for ln in range(l0, l1 + 1):
        b = lines_b[ln - 1]
        lo = c0 if ln == l0 else 0
        hi = c1 if ln == l1 else len(b)
        seg = b[lo:hi]
        i = 0
        while i < len(seg):
            ch = seg[i:i + 1]
            if ch in b" \t()\\\r":
                i += 1
                continue
            if ch == b"#":
                break
            for tok in sorted(tokens, key=len, reverse=True):
                t = tok.encode()
                if seg[i:i + len(t)] == t:
                    return ln, lo + i, tok
            return None
    return None


class _Finder(ast.NodeVisitor):
    def __init__(self, path, text):
        self.path, self.lines = path, text.split("\n")
        self.lines_b = [ln.encode() for ln in self.lines]
        self.stack, self.out, self.skip = [], [], 0

    def _fn(self):
        return ".".join(self.stack) or "<module>"

    def _add(self, line, col, old, new, kind):
        self.out.append(Mutant(self.path, line, col, col + len(old.encode()), old, new, kind, self._fn(),
                               self.lines[line - 1].strip()))

    def visit_FunctionDef(self, node):
        self.stack.append(node.name)
        for d in node.decorator_list:
            self.visit(d)
        self._skip_children([node.args])   # integer defaults are counts (max_iter=60)
        body = node.body
        if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
                and isinstance(body[0].value.value, str):
            body = body[1:]   # the docstring
        for st in body:
            self.visit(st)
        self.stack.pop()

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_ClassDef(self, node):
        self.stack.append(node.name)
        self.generic_visit(node)
        self.stack.pop()

    def visit_JoinedStr(self, node):   # f-strings: messages, and their column offsets are unreliable
        return

    def _skip_children(self, nodes):
        self.skip += 1
        for n in nodes:
            self.visit(n)
        self.skip -= 1

    def visit_Subscript(self, node):
        self.visit(node.value)
        self._skip_children([node.slice])   # indices and slices: only their constants are skipped
        self.visit(node.ctx)

    def visit_Call(self, node):
        name = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
        self.visit(node.func)
        if name in SIZE_CALLS:
            self._skip_children(node.args + [k.value for k in node.keywords])
        else:
            for a in node.args + [k.value for k in node.keywords]:
                self.visit(a)

    def visit_Assign(self, node):
        if any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            return
        self.generic_visit(node)

    def visit_BinOp(self, node):
        sw = SWAP_BIN.get(type(node.op))
        if sw is not None and not (isinstance(node.left, ast.Constant) and isinstance(node.left.value, str)):
            hit = _token_between(self.lines_b, (node.left.end_lineno, node.left.end_col_offset),
                                 (node.right.lineno, node.right.col_offset), [sw[0], "**", "//"])
            if hit is not None and hit[2] == sw[0]:
                self._add(hit[0], hit[1], sw[0], sw[1], "binop")
        self.generic_visit(node)

    def visit_Compare(self, node):
        left = node.left
        for op, right in zip(node.ops, node.comparators):
            sw = SWAP_CMP.get(type(op))
            if sw is not None:
                hit = _token_between(self.lines_b, (left.end_lineno, left.end_col_offset),
                                     (right.lineno, right.col_offset), list(set(v[0] for v in SWAP_CMP.values())))
                if hit is not None and hit[2] == sw[0]:
                    self._add(hit[0], hit[1], sw[0], sw[1], "compare")
            left = right
        self.generic_visit(node)

    def visit_Constant(self, node):
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)) or v == 0 or node.lineno != node.end_lineno:
            return
        if isinstance(v, int) and self.skip:
            return
        old = self.lines_b[node.lineno - 1][node.col_offset:node.end_col_offset].decode()
        new = v * 1.1 if isinstance(v, float) else (round(v * 1.1) if round(v * 1.1) != v else v + 1)
        self._add(node.lineno, node.col_offset, old, repr(new), "constant")


def candidates(path: str, text: str) -> list[Mutant]:
    """Every mutant of the module `path` (relative) with source `text`, in source order."""
    f = _Finder(path, text)
    f.visit(ast.parse(text))
    seen, out = set(), []
    for m in sorted(f.out, key=lambda m: (m.line, m.col, m.new)):
        if (m.line, m.col, m.new) not in seen:
            seen.add((m.line, m.col, m.new))
            out.append(m)
    return out


def issue_mutants(root=ROOT) -> list[Mutant]:
    """The mutants of `ISSUE_MUTANTS`, found among the candidates (an error if one is missing)."""
    out = []
    for path, fn, piece, old, new, k in ISSUE_MUTANTS:
        hits = [m for m in candidates(path, (Path(root) / path).read_text())
                if m.function == fn and piece in m.source_line and m.old == old and m.new == new]
        if len(hits) <= k:
            raise SystemExit(f"mutation_check: issue mutant not found: {path} {fn} {piece!r} {old} -> {new}")
        out.append(hits[k])
    return out


def sample(modules, per_module, seed, root=ROOT) -> list[Mutant]:
    """`per_module` mutants of each module, drawn with random.Random(seed + module index)."""
    out = []
    for k, path in enumerate(modules):
        cand = candidates(path, (Path(root) / path).read_text())
        rng = random.Random(f"{seed}:{path}")
        out.extend(sorted(rng.sample(cand, min(per_module, len(cand))), key=lambda m: m.line))
    return out


# ---------------------------------------------------------------------------------- the judge
def _sha(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


def make_copy(dest: Path, worktree: bool):
    """The repository's tracked files in `dest` (HEAD via git archive, or the working tree)."""
    dest.mkdir(parents=True)
    if worktree:
        files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
        for f in files.split():
            src = ROOT / f
            if src.is_file():
                (dest / f).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dest / f)
    else:
        tar = subprocess.run(["git", "archive", "--format=tar", "HEAD"], cwd=ROOT, capture_output=True,
                             check=True).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as t:
            t.extractall(dest)


def _env(copy: Path, numba_cache: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(copy) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env["NUMBA_CACHE_DIR"] = str(numba_cache)
    env["MPLBACKEND"] = "Agg"
    return env


def check_imports(copy: Path, env: dict):
    code = "import chemomech, lagrangian, comparisons; print(chemomech.__file__, lagrangian.__file__, comparisons.__file__)"
    out = subprocess.run([sys.executable, "-c", code], cwd=copy, env=env, capture_output=True, text=True)
    files = out.stdout.split()
    if out.returncode != 0 or len(files) != 3 or not all(Path(f).resolve().is_relative_to(copy.resolve()) for f in files):
        raise SystemExit(f"mutation_check: the copy is not what is imported: {out.stdout} {out.stderr}")


def killer(out: str) -> str:
    """The first failing test (or error) named in pytest's short summary, '' if none."""
    for line in out.splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            return line.split(" - ")[0].split(" ", 1)[1]
    return ""


def _run(cmd, cwd, env, timeout):
    """(returncode or None on timeout, seconds, tail of the output); the whole process group is ended."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True)
    try:
        out, _ = p.communicate(timeout=max(timeout, 1.0))
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        rc = None
    return rc, time.monotonic() - t0, (out or "")[-1500:]


def judge(copy: Path, env: dict, module: str, timeout: float, full: bool = True):
    """'killed' / 'survived' / 'timeout', the stage that decided, and the seconds taken (``full``
    False: the core tests only, a quick look, not the benchmark's judge)."""
    py = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider"]
    core = [t for t in CORE_TESTS + EXTRA_CORE.get(module, ()) if (copy / t).exists()]
    stage1 = py + ["-n", "0"] + core + [module]          # the module's doctests too
    rc, t1, out = _run(stage1, copy, env, timeout)
    if rc is None:
        return "timeout", 1, t1, out
    if rc != 0:
        return "killed", 1, t1, out
    if not full:
        return "survived", 1, t1, out
    rc, t2, out = _run(py, copy, env, timeout - t1)
    if rc is None:
        return "timeout", 2, t1 + t2, out
    return ("killed" if rc != 0 else "survived"), 2, t1 + t2, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=31, help="sample seed (default 31)")
    ap.add_argument("--per-module", type=int, default=8, help="mutants per module (default 8)")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per mutant, both stages (default 600)")
    ap.add_argument("--modules", nargs="+", default=list(DEFAULT_MODULES), help="modules to mutate (repo-relative)")
    ap.add_argument("--worktree", action="store_true", help="copy the working tree instead of HEAD")
    ap.add_argument("--list", action="store_true", help="print the sample and exit")
    ap.add_argument("--issue", action="store_true", help="judge the five mutants issue 31 names instead of a sample")
    ap.add_argument("--core-only", action="store_true",
                    help="judge by the core tests alone (stage 1; quick, not the benchmark's score)")
    ap.add_argument("--only", type=int, nargs="+", metavar="N",
                    help="judge only these mutants of the sample (1-based numbers, as --list prints them)")
    ap.add_argument("--json", type=Path, help="write the results here")
    args = ap.parse_args(argv)
    for m in args.modules:
        if not (ROOT / m).is_file() or not m.endswith(".py"):
            ap.error(f"--modules: {m!r} is not a Python file of the repository")
    if args.per_module < 1:
        ap.error("--per-module must be >= 1")
    if args.timeout <= 0:
        ap.error("--timeout must be > 0 seconds")

    mutants = issue_mutants() if args.issue else sample(args.modules, args.per_module, args.seed)
    number = list(range(1, len(mutants) + 1))   # each mutant's number in the sample
    if args.only:
        bad = [n for n in args.only if not 1 <= n <= len(mutants)]
        if bad:
            ap.error(f"--only: {bad} outside 1..{len(mutants)} (the sample's numbers, see --list)")
        number = sorted(set(args.only))
        mutants = [mutants[n - 1] for n in number]
    if args.issue or args.only:
        args.modules = sorted({m.path for m in mutants})
    print(f"mutation_check: seed {args.seed}, {args.per_module} per module, {len(mutants)} mutants"
          + (f" (--only {' '.join(map(str, number))})" if args.only else "") + f", timeout {args.timeout:.0f} s")
    if args.list:
        for n, m in zip(number, mutants):
            print(f"  [{n}] " + m.describe())
        return 0

    work = Path(tempfile.mkdtemp(prefix="mutation_check_"))
    try:
        copy = work / "repo"
        make_copy(copy, args.worktree)
        pristine = {m: (copy / m).read_bytes() for m in args.modules}
        hashes = {m: _sha(copy / m) for m in args.modules}
        for m in args.modules:   # the sample was drawn from the repository's file: it must be the copy's
            if hashes[m] != _sha(ROOT / m):
                print(f"  note: {m} differs between the copy and the working tree (uncommitted edits?); "
                      "mutants are drawn from the working tree and applied to the copy", flush=True)
        warm = work / "numba_cache"
        env = _env(copy, warm)
        check_imports(copy, env)
        t0 = time.monotonic()
        status, stage, secs, out = judge(copy, env, args.modules[0], 10 * args.timeout, not args.core_only)
        print(f"baseline (unmutated copy): {status} in {secs:.0f} s", flush=True)
        if status != "survived":
            print(out)
            raise SystemExit("mutation_check: the unmutated copy does not pass the judge")
        results = []
        for i, m in zip(number, mutants):
            target = copy / m.path
            if _sha(target) != hashes[m.path]:
                raise SystemExit(f"mutation_check: {m.path} in the copy is not pristine before mutant {i}")
            text = pristine[m.path].decode()
            try:
                mutated = m.apply(text)
            except AssertionError as e:
                print(f"  [{i}] skipped, could not apply: {e}")
                continue
            cache = warm
            if m.path in ("chemomech/kernels.py", "chemomech/codes.py"):
                cache = work / f"numba_cache_{i}"
            try:
                target.write_text(mutated)
                status, stage, secs, out = judge(copy, _env(copy, cache), m.path, args.timeout,
                                                   not args.core_only)
            finally:
                target.write_bytes(pristine[m.path])
                os.utime(target, ns=(os.stat(ROOT / m.path).st_atime_ns, os.stat(ROOT / m.path).st_mtime_ns))
                if cache != warm:
                    shutil.rmtree(cache, ignore_errors=True)
            eq = EQUIVALENT.get(m.key) if status == "survived" else None
            by = killer(out) if status == "killed" else ""
            results.append(dict(asdict(m), number=i, key=m.key, status=status, stage=stage, seconds=round(secs, 1),
                                equivalent=eq, killed_by=by))
            print(f"  [{i}] {status:8s} (stage {stage}, {secs:5.0f} s) {m.describe()}"
                  + (f"\n        by {by}" if by else ""), flush=True)
        total = time.monotonic() - t0
    finally:
        shutil.rmtree(work, ignore_errors=True)
    _table(results, args, total)
    if args.json:
        args.json.write_text(json.dumps(dict(seed=args.seed, per_module=args.per_module, timeout=args.timeout,
                                             modules=args.modules, results=results), indent=1))
    return 0


def _table(results, args, total):
    print(f"\nmutation_check: seed {args.seed}, {args.per_module} per module, timeout {args.timeout:.0f} s, "
          f"{total / 60:.1f} min")
    print(f"{'module':32s} {'mutants':>7s} {'killed':>6s} {'survived':>8s} {'timeout':>7s} {'equiv':>5s} {'score':>6s}")
    groups = {}
    for r in results:
        groups.setdefault(r["path"], []).append(r)
    groups_all = dict(groups)
    cm = [r for r in results if r["path"].startswith("chemomech/")]
    if cm:
        groups_all["chemomech (all sampled)"] = cm
    groups_all["all"] = results
    for name, rs in groups_all.items():
        k = sum(r["status"] == "killed" for r in rs)
        s = sum(r["status"] == "survived" for r in rs)
        t = sum(r["status"] == "timeout" for r in rs)
        e = sum(bool(r["equivalent"]) for r in rs)
        score = k / (len(rs) - e) if len(rs) > e else float("nan")
        print(f"{name:32s} {len(rs):7d} {k:6d} {s:8d} {t:7d} {e:5d} {100 * score:5.1f}%")
    surv = [r for r in results if r["status"] != "killed" and not r["equivalent"]]
    print("\nsurvivors and timed out (not equivalent):" if surv else "\nno survivors apart from the equivalent ones")
    for r in surv:
        print(f"  [{r['number']}] {r['status']:8s} {r['path']}:{r['line']} ({r['function']}): {r['old']!r} -> {r['new']!r} "
              f"in `{r['source_line']}`")
    eq = [r for r in results if r["equivalent"]]
    if eq:
        print("\nsurvivors judged equivalent:")
        for r in eq:
            print(f"  [{r['number']}] {r['path']}:{r['line']} ({r['function']}): {r['old']!r} -> {r['new']!r}: "
                  f"{r['equivalent']}")


if __name__ == "__main__":
    sys.exit(main())

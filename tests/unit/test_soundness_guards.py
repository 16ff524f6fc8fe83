"""AST guard over the decision code: no unsound operation on Arb balls.

Scanned: every module of certify/numeric, certify/constants, certify/hypotheses,
certify/quantizers, certify/tuning, certify/checker (those that exist) and certify/check.py.

Rules (each finding names file:line and the rule):

- ``float-ball``: ``float(b)`` / ``bool(b)`` on a ball ``b``.
- ``builtin-ball``: Python's ``max``, ``min``, ``sum``, ``sorted`` with a ball argument or over
  balls (Arb's own ``a.max(b)``, ``bmax`` are the sound ones).
- ``eq-ball``: ``==`` / ``!=`` with a ball operand.
- ``negated-compare``: ``not (a < b)`` (any ordering) with a ball operand: for overlapping balls
  both ``a < b`` and ``a >= b`` are False, so the negation claims too much.
- ``else-of-compare``: ``if a < b: ... else: <FALSE>`` or ``T if a < b else F`` on balls, where
  the else branch states FALSE (``Truth.FALSE``, ``False``, ``NOT_CERTIFIED``): an implicit
  negation of an uncertain comparison.  An else branch with a conservative fallback (``arb(0)``
  as a lower bound) is sound and not flagged.
- ``implicit-bool``: a ball used directly as a condition (``if b:``, ``b and c``).
- ``mpmath-iv``: any use of ``mpmath.iv`` (not sound: exp can miss the true value).
- ``eval``: ``eval``, ``exec``, ``compile``, ``__import__``, ``sympify``, ``parse_expr`` (calls
  or imports).

Heuristics, chosen for few false positives:

- What is a ball is inferred per function, flow-insensitively: parameters and variables
  annotated with ``arb`` / ``acb`` / ``arb_mat`` / ``acb_mat`` (anywhere in the annotation);
  results of ``arb(...)``, ``acb(...)``, ``arb_mat(...)``, ``acb_mat(...)``, ``arb.pi()`` and
  other ``arb.*`` constructors; of certify's ball helpers (``ball``, ``bmax``, ``bmin``); of
  any function defined in the scanned modules whose return annotation mentions a ball type, or
  whose name starts with ``enclose_``; of a method call on a ball (except the ones returning
  Python values: ``is_finite``, ``contains``, ``str``, ``nrows``, ...); arithmetic, ``abs``,
  subscripts and attributes of a ball; loop variables over balls.
- Display and estimates are exempt: ``float(b.mid())`` (an explicit midpoint is a deliberate
  estimate; ``float(b)`` hides that choice), a ``float`` inside an f-string or passed as
  ``mid=`` (the display field of an enclosure), and anything inside a function whose name
  starts with ``estimate`` / ``_estimate`` (by convention such names decide nothing).
  Deciding from a midpoint is not detectable syntactically; review catches it.
- ``ball`` / ``bmax`` / ``bmin`` count as ball helpers only when imported from
  ``certify.numeric.balls`` (the checker's exact intervals have functions of the same names).
  Ball-returning functions are module-level ones only: a context's ``max`` method returning
  ``arb`` must not make every ``np.max`` a ball.
- A line may opt out with ``# soundness-guard: ok (reason)``; the reason is mandatory.

Findings in code this file's owner does not own are xfail(strict=True) with file:line, so the
test turns red as soon as they are fixed (and the xfail must be removed).
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("numeric", "constants", "hypotheses", "quantizers", "tuning", "checker")
EXTRA = ("check.py",)

BALL_TYPES = {"arb", "acb", "arb_mat", "acb_mat", "arb_poly", "acb_poly", "arb_series"}
BALL_HELPERS = {"ball", "bmax", "bmin", "ball_q", "ball_of"}
NON_BALL_METHODS = {
    "is_finite", "is_exact", "is_zero", "is_nan", "is_integer", "contains", "overlaps",
    "contains_interior", "contains_integer", "str", "repr", "nrows", "ncols", "man_exp",
    "mid_rad_10exp", "rel_accuracy_bits", "rel_one_accuracy_bits", "bits", "unique_fmpz",
    "tolist", "entries", "__len__", "items", "keys",
}
EVAL_NAMES = {"eval", "exec", "compile", "__import__", "sympify", "parse_expr"}
OPT_OUT = re.compile(r"#\s*soundness-guard:\s*ok\s*\(.+\)")
ORDER_OPS = (ast.Lt, ast.LtE, ast.Gt, ast.GtE)


@dataclass(frozen=True)
class Finding:
    path: str
    line: int
    rule: str
    text: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.rule}: {self.text}"


def _mentions_ball(ann: ast.expr | None) -> bool:
    if ann is None:
        return False
    for n in ast.walk(ann):
        if isinstance(n, ast.Name) and n.id in BALL_TYPES:
            return True
        if isinstance(n, ast.Attribute) and n.attr in BALL_TYPES:
            return True
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and any(
                re.search(rf"\b{t}\b", n.value) for t in BALL_TYPES):
            return True
    return False


def ball_functions(trees: list[ast.Module]) -> dict[str, ast.expr | None]:
    """Module-level functions of the scanned code that return balls: name -> return annotation.

    Methods are left out on purpose: a context's ``max`` returning ``arb`` must not make every
    ``np.max`` a ball.
    """
    out: dict[str, ast.expr | None] = {}
    for tree in trees:
        for n in tree.body:
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and (
                    n.name.startswith("enclose_") or _mentions_ball(n.returns)):
                out[n.name] = n.returns
    return out


def _ball_helpers(tree: ast.Module) -> set[str]:
    """Names bound by ``from certify.numeric.balls import ...`` (ball, bmax, bmin, ...)."""
    out: set[str] = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.ImportFrom) and n.module == "certify.numeric.balls":
            out |= {a.asname or a.name for a in n.names if a.name in BALL_HELPERS}
    return out


FALSE_LIKE = {"FALSE", "NOT_CERTIFIED", "false", "not-certified"}


def _asserts_false(nodes: list[ast.stmt] | ast.expr) -> bool:
    """Does this else branch state FALSE (Truth.FALSE, False, Verdict.NOT_CERTIFIED, ...)?"""
    roots = nodes if isinstance(nodes, list) else [nodes]
    for r in roots:
        for n in ast.walk(r):
            if isinstance(n, ast.Constant) and (n.value is False or n.value in FALSE_LIKE):
                return True
            if isinstance(n, ast.Attribute) and n.attr in FALSE_LIKE:
                return True
    return False


def _call_name(f: ast.expr) -> str:
    if isinstance(f, ast.Name):
        return f.id
    if isinstance(f, ast.Attribute):
        return f.attr
    return ""


class _Scope:
    """Ball inference for one function body (flow-insensitive fixpoint)."""

    def __init__(self, fn: ast.AST, ball_fns: dict[str, ast.expr | None],
                 helpers: set[str] | None = None) -> None:
        self.fn = fn
        self.ball_fns = ball_fns
        self.helpers = helpers if helpers is not None else set(BALL_HELPERS)
        self.balls: set[str] = set()
        args = getattr(fn, "args", None)
        if args is not None:
            for a in [*args.posonlyargs, *args.args, *args.kwonlyargs,
                      *([args.vararg] if args.vararg else []),
                      *([args.kwarg] if args.kwarg else [])]:
                if _mentions_ball(a.annotation):
                    self.balls.add(a.arg)
        changed = True
        while changed:
            before = len(self.balls)
            for n in self._own_nodes():
                if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name) and (
                        _mentions_ball(n.annotation)
                        or (n.value is not None and self.is_ball(n.value))):
                    self.balls.add(n.target.id)
                elif isinstance(n, ast.Assign) and self.is_ball(n.value):
                    for t in n.targets:
                        self._bind_value(t, n.value)
                elif (isinstance(n, (ast.AugAssign, ast.NamedExpr)) and self.is_ball(n.value)
                      or isinstance(n, (ast.For, ast.comprehension)) and self.is_ball(n.iter)):
                    self._bind(n.target)
            changed = len(self.balls) != before

    def _own_nodes(self) -> list[ast.AST]:
        """Nodes of this function, not of nested functions (they get their own scope)."""
        out: list[ast.AST] = []
        stack = list(ast.iter_child_nodes(self.fn))
        while stack:
            n = stack.pop()
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                continue
            out.append(n)
            stack.extend(ast.iter_child_nodes(n))
        return out

    def _bind_value(self, t: ast.expr, value: ast.expr) -> None:
        """``a, b = f(...)`` with ``f -> tuple[X, Y]``: bind only the positions that are balls."""
        ann = None
        if isinstance(value, ast.Call) and isinstance(value.func, ast.Name):
            ann = self.ball_fns.get(value.func.id)
        if (isinstance(t, ast.Tuple) and isinstance(ann, ast.Subscript)
                and isinstance(ann.value, ast.Name) and ann.value.id == "tuple"
                and isinstance(ann.slice, ast.Tuple) and len(ann.slice.elts) == len(t.elts)):
            for elt, typ in zip(t.elts, ann.slice.elts, strict=True):
                if _mentions_ball(typ):
                    self._bind(elt)
            return
        if isinstance(t, ast.Tuple) and isinstance(value, ast.Tuple) and len(t.elts) == len(
                value.elts):
            for elt, v in zip(t.elts, value.elts, strict=True):
                if self.is_ball(v):
                    self._bind(elt)
            return
        self._bind(t)

    def _bind(self, t: ast.expr) -> None:
        if isinstance(t, ast.Name):
            self.balls.add(t.id)
        elif isinstance(t, (ast.Tuple, ast.List)):
            for e in t.elts:
                self._bind(e)
        elif isinstance(t, ast.Starred):
            self._bind(t.value)

    def is_ball(self, e: ast.expr | None) -> bool:
        if e is None:
            return False
        if isinstance(e, ast.Name):
            return e.id in self.balls
        if isinstance(e, ast.Call):
            name = _call_name(e.func)
            if isinstance(e.func, ast.Name) and (name in BALL_TYPES or name in self.helpers
                                                 or name in self.ball_fns):
                return True
            if isinstance(e.func, ast.Name) and name == "abs":
                return any(self.is_ball(a) for a in e.args)
            if isinstance(e.func, ast.Attribute):
                owner = e.func.value
                if isinstance(owner, ast.Name) and owner.id in BALL_TYPES:
                    return True  # arb.pi(), arb_mat.eye(n), ...
                if name in NON_BALL_METHODS:
                    return False
                if name.startswith("enclose_"):
                    return True
                return self.is_ball(owner)
            return False
        if isinstance(e, ast.BinOp):
            return self.is_ball(e.left) or self.is_ball(e.right)
        if isinstance(e, ast.UnaryOp) and not isinstance(e.op, ast.Not):
            return self.is_ball(e.operand)
        if isinstance(e, ast.Subscript):
            return self.is_ball(e.value)
        if isinstance(e, ast.Attribute):
            return self.is_ball(e.value)
        if isinstance(e, ast.IfExp):
            return self.is_ball(e.body) or self.is_ball(e.orelse)
        if isinstance(e, (ast.Tuple, ast.List, ast.Set)):
            return any(self.is_ball(x) for x in e.elts)
        if isinstance(e, ast.Dict):
            return any(self.is_ball(v) for v in e.values)
        if isinstance(e, (ast.ListComp, ast.GeneratorExp, ast.SetComp)):
            inner = _Scope.__new__(_Scope)
            inner.ball_fns, inner.balls, inner.fn = self.ball_fns, set(self.balls), e
            inner.helpers = self.helpers
            for g in e.generators:
                if inner.is_ball(g.iter):
                    inner._bind(g.target)
            return inner.is_ball(e.elt)
        if isinstance(e, ast.DictComp):
            return self.is_ball(e.value)
        if isinstance(e, ast.Starred):
            return self.is_ball(e.value)
        return False

    def ordering_on_balls(self, e: ast.expr) -> bool:
        return (isinstance(e, ast.Compare) and any(isinstance(o, ORDER_OPS) for o in e.ops)
                and any(self.is_ball(x) for x in [e.left, *e.comparators]))


def _parents(tree: ast.AST) -> dict[ast.AST, ast.AST]:
    return {c: p for p in ast.walk(tree) for c in ast.iter_child_nodes(p)}


def _exempt_float(node: ast.Call, parents: dict[ast.AST, ast.AST], fn_name: str) -> bool:
    if fn_name.startswith(("estimate", "_estimate")):
        return True
    arg = node.args[0]
    if isinstance(arg, ast.Call) and isinstance(arg.func, ast.Attribute) and (
            arg.func.attr == "mid"):
        return True  # an explicit midpoint: a deliberate estimate
    p = parents.get(node)
    while p is not None:
        if isinstance(p, ast.JoinedStr):
            return True
        if isinstance(p, ast.keyword) and p.arg == "mid":
            return True
        if isinstance(p, (ast.stmt, ast.Lambda)):
            break
        p = parents.get(p)
    return False


def _mpmath_names(tree: ast.Module) -> set[str]:
    out = {"mpmath"}
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            out |= {a.asname or a.name for a in n.names if a.name == "mpmath"}
        elif isinstance(n, ast.ImportFrom) and n.module == "mpmath":
            out |= {a.asname or a.name for a in n.names if a.name in ("mp", "mpf", "fp")}
    return out


def scan_source(source: str, path: str,
                ball_fns: dict[str, ast.expr | None] | None = None) -> list[Finding]:
    tree = ast.parse(source)
    fns = ball_fns if ball_fns is not None else ball_functions([tree])
    helpers = _ball_helpers(tree) | ({"ball", "bmax", "bmin"} if path.startswith("<") else set())
    mp_names = _mpmath_names(tree)
    lines = source.splitlines()
    parents = _parents(tree)
    findings: list[Finding] = []

    def add(node: ast.AST, rule: str) -> None:
        line = getattr(node, "lineno", 0)
        if 0 < line <= len(lines) and OPT_OUT.search(lines[line - 1]):
            return
        text = lines[line - 1].strip() if 0 < line <= len(lines) else ""
        findings.append(Finding(path, line, rule, text[:100]))

    # imports and attribute uses that need no inference
    for n in ast.walk(tree):
        if isinstance(n, ast.ImportFrom):
            names = {a.name for a in n.names}
            if n.module and n.module.split(".")[0] == "mpmath" and (
                    "iv" in names or n.module.startswith("mpmath.iv")):
                add(n, "mpmath-iv")
            if names & EVAL_NAMES:
                add(n, "eval")
        elif isinstance(n, ast.Import):
            if any(a.name.startswith("mpmath.iv") for a in n.names):
                add(n, "mpmath-iv")
        elif (isinstance(n, ast.Attribute) and n.attr == "iv" and isinstance(n.value, ast.Name)
              and n.value.id in mp_names):
            add(n, "mpmath-iv")
        elif isinstance(n, ast.Call) and (
                (isinstance(n.func, ast.Name) and n.func.id in EVAL_NAMES)
                or (isinstance(n.func, ast.Attribute) and n.func.attr in ("sympify",
                                                                            "parse_expr"))):
            add(n, "eval")

    scopes: list[tuple[ast.AST, str]] = [(tree, "<module>")]
    scopes += [(n, n.name) for n in ast.walk(tree)
               if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    for fn, fn_name in scopes:
        sc = _Scope(fn, fns, helpers)
        for n in sc._own_nodes():
            if isinstance(n, ast.Call) and isinstance(n.func, ast.Name):
                name = n.func.id
                if name in ("float", "bool") and n.args and sc.is_ball(n.args[0]) \
                        and not _exempt_float(n, parents, fn_name):
                    add(n, "float-ball")
                if name in ("max", "min", "sum", "sorted") and any(
                        sc.is_ball(a) for a in n.args):
                    add(n, "builtin-ball")
            elif isinstance(n, ast.Compare):
                if any(isinstance(o, (ast.Eq, ast.NotEq)) for o in n.ops) and any(
                        sc.is_ball(x) for x in [n.left, *n.comparators]):
                    add(n, "eq-ball")
            elif isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.Not):
                if sc.ordering_on_balls(n.operand):
                    add(n, "negated-compare")
                elif sc.is_ball(n.operand):
                    add(n, "implicit-bool")
            elif isinstance(n, (ast.If, ast.IfExp, ast.While)):
                if sc.ordering_on_balls(n.test) and n.orelse and _asserts_false(n.orelse):
                    add(n, "else-of-compare")
                elif sc.is_ball(n.test):
                    add(n, "implicit-bool")
            elif isinstance(n, ast.BoolOp):
                for v in n.values:
                    if sc.is_ball(v):
                        add(v, "implicit-bool")
    return sorted(set(findings), key=lambda f: (f.line, f.rule))


def decision_files() -> list[Path]:
    files: list[Path] = []
    for pkg in PACKAGES:
        d = ROOT / "certify" / pkg
        if d.is_dir():
            files += sorted(d.rglob("*.py"))
    files += [ROOT / "certify" / e for e in EXTRA if (ROOT / "certify" / e).exists()]
    return files


def _module_name(f: Path) -> str:
    rel = f.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def scan_all() -> dict[str, list[Finding]]:
    """Scan every decision file; ball functions are the module's own plus those it imports."""
    files = decision_files()
    trees = {f: ast.parse(f.read_text()) for f in files}
    by_module = {_module_name(f): ball_functions([t]) for f, t in trees.items()}
    out: dict[str, list[Finding]] = {}
    for f, tree in trees.items():
        fns = dict(by_module[_module_name(f)])
        for n in ast.walk(tree):
            if isinstance(n, ast.ImportFrom) and n.module in by_module:
                for a in n.names:
                    if a.name in by_module[n.module]:
                        fns[a.asname or a.name] = by_module[n.module][a.name]
        rel = str(f.relative_to(ROOT))
        out[rel] = scan_source(f.read_text(), rel, fns)
    return out


# -- the guard ---------------------------------------------------------------------------------

#: Known findings in code owned by others, file -> reason (listed in the report to the lead).
KNOWN: dict[str, str] = {}

_RESULTS = scan_all()


@pytest.mark.parametrize("path", [
    pytest.param(p, marks=pytest.mark.xfail(strict=True, reason=KNOWN[p])) if p in KNOWN else p
    for p in sorted(_RESULTS)
])
def test_decision_code_is_sound(path: str) -> None:
    found = _RESULTS[path]
    assert not found, "\n".join(str(f) for f in found)


def test_the_guard_scans_something() -> None:
    assert len(_RESULTS) >= 5
    assert any(p.startswith("certify/numeric/") for p in _RESULTS)


# -- the guard itself: it must flag the bad and pass the good ------------------------------------

BAD = {
    "float-ball": "from flint import arb\ndef f(a: arb) -> float:\n    return float(a)\n",
    "float-ball-bool": "from flint import arb\ndef f(a: arb):\n    return bool(a < 1)\n"
                       "def g(x: arb):\n    return bool(x)\n",
    "builtin-ball": "from flint import arb\ndef f(a: arb, b: arb):\n    return max(a, b)\n",
    "builtin-ball-gen": "from flint import arb\ndef f(xs: list[arb]):\n"
                        "    return sum(x * 2 for x in xs)\n",
    "builtin-ball-sorted": "def f(v):\n    bs = [ball(x) for x in v]\n    return sorted(bs)\n",
    "eq-ball": "from flint import arb\ndef f(q):\n    b = arb(q)\n    return b == 0\n",
    "eq-ball-ne": "def f(x: 'arb'):\n    if x.exp() != 1:\n        return 1\n",
    "negated-compare": "from flint import arb\ndef f(a: arb, b):\n    return not (a < b)\n",
    "else-of-compare": "from flint import arb\ndef f(a: arb):\n    if a < 1:\n"
                       "        return Truth.TRUE\n    else:\n        return Truth.FALSE\n",
    "else-of-compare-ifexp": "def f(m: 'arb_mat'):\n    return True if m[0, 0] <= 2 else False\n",
    "implicit-bool": "from flint import arb\ndef f(a: arb):\n    if a:\n        return 1\n",
    "implicit-bool-ret": "def enclose_x():\n    return 1\ndef f():\n    v = enclose_x()\n"
                         "    return v and 2\n",
    "mpmath-iv": "import mpmath\ndef f():\n    return mpmath.iv.mpf(1)\n",
    "mpmath-iv-import": "from mpmath import iv\n",
    "eval": "def f(s):\n    return eval(s)\n",
    "eval-sympify": "import sympy\ndef f(s):\n    return sympy.sympify(s)\n",
    "eval-import": "from sympy.parsing.sympy_parser import parse_expr\n",
}

GOOD = {
    "arb-max": "from flint import arb\ndef f(a: arb, b: arb):\n    return a.max(b)\n",
    "three-valued": "from flint import arb\ndef lt(a: arb, b: arb):\n    if a < b:\n"
                    "        return 'T'\n    if a >= b:\n        return 'F'\n    return 'U'\n",
    "float-of-fraction": "from fractions import Fraction\ndef f(q: Fraction):\n"
                         "    return float(q)\n",
    "display": "from flint import arb\ndef f(a: arb):\n    return f'{float(a.mid()):.3g}'\n",
    "mid-keyword": "from flint import arb\ndef f(a: arb):\n    return E(mid=float(a.mid()))\n",
    "estimate": "from flint import arb\ndef estimate_x(a: arb):\n    return float(a) < 1\n",
    "is-finite": "from flint import arb\ndef f(a: arb):\n    if not a.is_finite():\n"
                 "        return 0\n    return 1 if a.contains(0) else 2\n",
    "max-of-floats": "def f(xs: list[float]):\n    return max(xs), sorted(xs), sum(xs)\n",
    "eq-of-ints": "from flint import arb\ndef f(m: arb, n: int):\n"
                  "    return n == 0 and m.nrows() == 2\n",
    "opt-out": "from flint import arb\ndef f(a: arb):\n"
               "    return float(a)  # soundness-guard: ok (tie-breaking only)\n",
    "ctx-max": "def f(ctx, a, b):\n    return ctx.max(a, b)\n",
    "fallback-else": "from flint import arb\ndef f(a: arb, b: arb):\n"
                     "    return a.sqrt() if a > 0 else arb(0)\n",
    "np-max": "import numpy as np\nclass C:\n    def max(self, a) -> 'arb':\n        return a\n"
              "def f(v):\n    return max(np.max(v), 1.0)\n",
    "re-compile": "import re\nR = re.compile('x')\n",
    "own-iv": "from certify.checker import rational as R\ndef f(q):\n    return R.iv(q)\n",
    "explicit-mid": "from flint import arb\ndef f(a: arb):\n    return float(a.mid()) * 2\n",
    "negated-fraction": "from fractions import Fraction\ndef f(q: Fraction):\n"
                        "    return not (q < 1)\n",
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_guard_flags_bad(name: str) -> None:
    rule = "eval" if name.startswith("eval") else None
    found = scan_source(BAD[name], f"<{name}>")
    assert found, name
    want = {"float-ball-bool": "float-ball", "builtin-ball-gen": "builtin-ball",
            "builtin-ball-sorted": "builtin-ball", "eq-ball-ne": "eq-ball",
            "else-of-compare-ifexp": "else-of-compare", "implicit-bool-ret": "implicit-bool",
            "mpmath-iv-import": "mpmath-iv", "eval-sympify": "eval",
            "eval-import": "eval"}.get(name, rule or name)
    assert want in {f.rule for f in found}, found


@pytest.mark.parametrize("name", sorted(GOOD))
def test_guard_passes_good(name: str) -> None:
    assert scan_source(GOOD[name], f"<{name}>") == []


def test_opt_out_needs_a_reason() -> None:
    src = "from flint import arb\ndef f(a: arb):\n    return float(a)  # soundness-guard: ok\n"
    assert [f.rule for f in scan_source(src, "<x>")] == ["float-ball"]


def _ball_names(path: str) -> set[str]:
    tree = ast.parse((ROOT / path).read_text())
    fns = ball_functions([tree])
    names: set[str] = set()
    for n in ast.walk(tree):
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names |= _Scope(n, fns, _ball_helpers(tree)).balls
    return names


def test_inference_sees_the_real_balls() -> None:
    """The guard is not vacuous: it recognises the balls of the real decision code."""
    assert {"a", "b"} <= _ball_names("certify/numeric/balls.py")


@pytest.mark.parametrize(("old", "new", "rule"), [
    ("    if a < b:\n        return Truth.TRUE", "    if not (a >= b):\n        return Truth.TRUE",
     "negated-compare"),
    ("    if a < b:\n        return Truth.TRUE", "    if float(a) < float(b):\n"
     "        return Truth.TRUE", "float-ball"),
    ("    if a < b:\n        return Truth.TRUE", "    if max(a, b) == b:\n"
     "        return Truth.TRUE", "builtin-ball"),
])
def test_guard_catches_a_bug_injected_into_real_code(old: str, new: str, rule: str) -> None:
    src = (ROOT / "certify/numeric/balls.py").read_text()
    assert old in src
    assert scan_source(src, "balls.py") == []
    found = scan_source(src.replace(old, new, 1), "balls.py")
    assert rule in {f.rule for f in found}, found


# -- injection: a non-finite or infinitely wide constant never yields "certified" ------------------

CERTIFIED_EXAMPLE = ROOT / "examples" / "paper_theorem1_holds.json"

#: Every constant that run_check passes through its ``perturb`` hook on the example (pinned, so
#: a new constant is noticed: test_hook_sees_every_constant).
HOOKED = (
    "C0", "C1", "Delta_P", "M0", "M1", "M2", "M3", "Mbar", "Mbar1", "Mbar2", "Mbar3", "Omega",
    "T", "bound_coefficient", "bound_paper_t0", "delta", "delta1", "delta2", "gamma", "norm_A",
    "norm_Acl", "norm_B", "norm_K", "norm_initial", "p", "phi", "rate", "small_gain2_lhs",
    "small_gain_lhs", "t0_bound", "threshold", "varphi1",
)
KINDS = ("nan", "+inf", "-inf", "inf-radius")

# History: the first run of these injections found that run_check certified with a NaN or
# infinite switching constant, rate or gamma, and that an infinite constant crashed the advice
# (ZeroDivisionError); both were fixed in certify/check.py and certify/advice.py.


@pytest.fixture(scope="module")
def certified_plant():  # noqa: ANN201 - yields (plant, run_check)
    import importlib
    from functools import lru_cache

    from certify.check import run_check

    # the module, not the public function certify.check that shadows it as an attribute
    check = importlib.import_module("certify.check")
    from certify.spec.reader import read_plant

    plant = read_plant(str(CERTIFIED_EXAMPLE))
    # The exponential-bound decision (with its evidence) takes no constant through the hook; it
    # is decided once and reused so that the 128 injections stay fast (it dominates run_check).
    real = check.decide_exp_bound
    cached = lru_cache(maxsize=None)(real)
    mp = pytest.MonkeyPatch()
    mp.setattr(check, "decide_exp_bound", lambda *a, **k: cached(*a, **k))
    yield plant, run_check
    mp.undo()


def test_hook_sees_every_constant(certified_plant: object) -> None:
    from certify.result import Verdict

    plant, run_check = certified_plant  # type: ignore[misc]
    names: list[str] = []

    def probe(name: str, value: object) -> object:
        names.append(name)
        return value

    assert run_check(plant, perturb=probe).verdict is Verdict.CERTIFIED  # the control
    assert tuple(sorted(set(names))) == HOOKED


def _bad(kind: str, value: object) -> object:
    from flint import arb

    if kind == "nan":
        return arb.nan()
    if kind == "+inf":
        return arb.pos_inf()
    if kind == "-inf":
        return arb.neg_inf()
    return arb(value.mid(), float("inf"))  # type: ignore[attr-defined]


@pytest.mark.parametrize(("kind", "name"), [(k, n) for k in KINDS for n in HOOKED])
def test_injected_constant_never_certifies(certified_plant: object, kind: str,
                                           name: str) -> None:
    """NaN, +-inf or an infinite radius in one constant: the verdict is never "certified".

    prec_cap=256 keeps the escalation short; the escalation itself is the same at any cap.
    """
    from certify.result import Verdict

    plant, run_check = certified_plant  # type: ignore[misc]

    def perturb(n: str, value: object) -> object:
        return _bad(kind, value) if n == name else value

    result = run_check(plant, perturb=perturb, prec_cap=256)
    assert result.verdict is not Verdict.CERTIFIED, result.reason

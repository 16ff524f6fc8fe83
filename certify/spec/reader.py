"""Read and validate a ``certify/plant@1`` file into an exact :class:`~certify.spec.plant.Plant`.

Validation happens here, before any numerics.  Every problem raises :class:`SpecError` naming
the file, the field (a JSON pointer), the value and what was expected.
"""

from __future__ import annotations

import errno
import json
import os
import stat
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any, Final

from certify.errors import SpecError
from certify.spec.digest import sha256_hex
from certify.spec.jsonload import MISSING, Obj, escape, load_document, ptr, show
from certify.spec.limits import (
    MAX_DEPTH,
    MAX_DIMENSION,
    MAX_FILE_BYTES,
    MAX_NAME_CHARS,
    MAX_SAMPLES,
    MAX_SIMULATION_STEPS,
)
from certify.spec.numbers import NonFinite, NumberText, parse_exact
from certify.spec.plant import (
    AUTO,
    U0,
    Design,
    Floor,
    Initial,
    Matrix,
    Param,
    Plant,
    Quantizer,
    QuantMode,
    QuantType,
    Simulation,
    U0Constant,
    U0Expression,
    U0Samples,
    Vector,
)

__all__ = [
    "FORMAT",
    "MAX_FILE_BYTES",
    "MAX_DEPTH",
    "MAX_DIMENSION",
    "MAX_SAMPLES",
    "MAX_NAME_CHARS",
    "MAX_SIMULATION_STEPS",
    "read_plant",
    "parse_plant_bytes",
]

FORMAT: Final = "certify/plant@1"

_TOP_KEYS: Final = ("format", "name", "A", "B", "K", "D", "quantizer", "design", "initial",
                    "simulation")
_REQUIRED_TOP: Final = ("format", "A", "B", "K", "D", "quantizer", "design", "initial")
_QUANT_KEYS: Final = ("mode", "type", "M", "Delta", "M_hat", "floor", "layer")
_DESIGN_KEYS: Final = ("lambda", "sigma", "M_sigma", "epsilon", "nu", "mu0", "tau")
_INITIAL_KEYS: Final = ("X0", "u0")
_SIM_KEYS: Final = ("horizon", "dt", "overrides")
_OVERRIDE_KEYS: Final = ("Mbar", "Mbar1", "Omega", "T")
_NUMBER_HINT: Final = "a number (JSON number or exact string such as \"1/3\")"


def _did_you_mean(v: str, allowed: tuple[str, ...]) -> str | None:
    """The allowed value ``v`` was probably meant as: equal ignoring case and surrounding
    blanks, or a close spelling (difflib)."""
    key = v.strip().casefold()
    for a in allowed:
        if a.casefold() == key:
            return a
    import difflib  # only for the message of a bad key

    close = difflib.get_close_matches(key, [a.casefold() for a in allowed], n=1, cutoff=0.75)
    if close:
        return next(a for a in allowed if a.casefold() == close[0])
    return None


class _Reader:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, pointer: str, value: Any, expected: str) -> SpecError:
        return SpecError(self.source, escape(pointer), show(value), expected)

    # -- structure ---------------------------------------------------------------------------
    def obj(self, v: Any, p: str, allowed: tuple[str, ...], required: tuple[str, ...]) -> Obj:
        if not isinstance(v, Obj):  # every JSON object comes through our hook as an Obj
            raise self.fail(p, v, "an object")
        if v.duplicates:
            k = v.duplicates[0]
            raise self.fail(ptr(p, k), v[k], "each key once (this key appears twice)")
        for k in v:
            if k not in allowed:
                import difflib  # only for the message

                hint = difflib.get_close_matches(k, allowed, n=1)
                more = f"; did you mean {hint[0]!r}?" if hint else ""
                raise self.fail(ptr(p, k), v[k],
                                f"a known key ({', '.join(allowed)}){more}")
        for k in required:
            if k not in v:
                raise self.fail(ptr(p, k), MISSING, "a required key")
        return v

    def number(self, v: Any, p: str) -> Fraction:
        if isinstance(v, NonFinite):
            raise self.fail(p, v, "a finite number")
        if isinstance(v, str):  # a NumberText (JSON number) or an exact string
            q = parse_exact(str(v))
            if isinstance(q, str):
                raise self.fail(p, v, q)
            return q
        raise self.fail(p, v, _NUMBER_HINT)  # booleans, null, objects, lists are not numbers

    def positive(self, v: Any, p: str, what: str) -> Fraction:
        q = self.number(v, p)
        if q <= 0:
            raise self.fail(p, v, f"{what} must be > 0")
        return q

    def param(self, v: Any, p: str, what: str) -> Param:
        if isinstance(v, str) and not isinstance(v, NumberText):
            if v == AUTO:
                return AUTO
            if isinstance(parse_exact(v), str) and _did_you_mean(v, (AUTO,)):  # not a number
                raise self.fail(p, v, f'{what}: a number > 0 or "auto"; did you mean "auto"?')
        return self.positive(v, p, what)

    def vector(self, v: Any, p: str, n: int | None, what: str) -> Vector:
        if not isinstance(v, list):
            raise self.fail(p, v, f"{what}: a list of numbers")
        if len(v) == 0:
            raise self.fail(p, v, f"{what}: a non-empty list")
        if n is not None and len(v) != n:
            raise self.fail(p, v, f"{what}: a list of {n} numbers (n = {n} from A)")
        return tuple(self.number(x, ptr(p, i)) for i, x in enumerate(v))

    def square(self, v: Any, p: str) -> Matrix:
        if not isinstance(v, list) or len(v) == 0:
            raise self.fail(p, v, "a non-empty n x n nested list of numbers")
        n = len(v)
        if n > MAX_DIMENSION:
            raise self.fail(p, v, f"a state dimension of at most {MAX_DIMENSION}")
        rows = []
        for i, row in enumerate(v):
            if not isinstance(row, list):
                raise self.fail(ptr(p, i), row, f"a row of {n} numbers (A must be n x n)")
            if len(row) != n:
                raise self.fail(ptr(p, i), row,
                                f"a row of {n} numbers (A must be square, n = {n})")
            rows.append(tuple(self.number(x, ptr(ptr(p, i), j)) for j, x in enumerate(row)))
        return tuple(rows)

    def column(self, v: Any, p: str, n: int) -> Vector:
        """B: n numbers or an n x 1 nested list (scalar input only)."""
        if isinstance(v, list) and v and all(isinstance(r, list) for r in v):
            if len(v) != n:
                raise self.fail(p, v, f"an n x 1 matrix with n = {n} rows")
            out = []
            for i, r in enumerate(v):
                if len(r) != 1:
                    raise self.fail(ptr(p, i), r,
                                    "a row with exactly one entry (certify handles scalar "
                                    "input: B is n x 1)")
                out.append(self.number(r[0], ptr(ptr(p, i), 0)))
            return tuple(out)
        return self.vector(v, p, n, "B")

    def row(self, v: Any, p: str, n: int) -> Vector:
        """K: n numbers or a 1 x n nested list."""
        if isinstance(v, list) and len(v) == 1 and isinstance(v[0], list):
            return self.vector(v[0], ptr(p, 0), n, "K")
        if isinstance(v, list) and v and all(isinstance(r, list) for r in v):
            raise self.fail(p, v, "a 1 x n matrix (certify handles scalar input: K is 1 x n)")
        return self.vector(v, p, n, "K")

    def text(self, v: Any, p: str, allowed: tuple[str, ...]) -> str:
        if not isinstance(v, str) or isinstance(v, NumberText) or v not in allowed:
            hint = _did_you_mean(v, allowed) if isinstance(v, str) else None
            more = f"; did you mean {json.dumps(hint)}?" if hint else ""
            raise self.fail(p, v, "one of " + ", ".join(json.dumps(a) for a in allowed) + more)
        return v

    # -- sections ----------------------------------------------------------------------------
    def quantizer(self, v: Any, p: str) -> Quantizer:
        q = self.obj(v, p, _QUANT_KEYS, ("mode", "type", "M", "Delta"))
        mode = QuantMode(self.text(q["mode"], ptr(p, "mode"), ("state", "input")))
        qtype = QuantType(self.text(q["type"], ptr(p, "type"), ("uniform", "abstract")))
        M = self.positive(q["M"], ptr(p, "M"), "the quantizer range M")
        Delta = self.positive(q["Delta"], ptr(p, "Delta"), "the quantizer error Delta")
        M_hat: Fraction | None = None
        if "M_hat" in q:
            M_hat = self.positive(q["M_hat"], ptr(p, "M_hat"), "M_hat")
            if M_hat >= M:
                raise self.fail(ptr(p, "M_hat"), q["M_hat"], "M_hat must be < M")
        elif qtype is QuantType.ABSTRACT:
            raise self.fail(ptr(p, "M_hat"), MISSING,
                            "a required key for an abstract quantizer (P3's M_hat)")
        floor = Floor(self.text(q.get("floor", "standard"), ptr(p, "floor"),
                                ("standard", "paper")))
        layer: Fraction | None = None
        if "layer" in q:
            if qtype is not QuantType.UNIFORM:
                raise self.fail(ptr(p, "layer"), q["layer"],
                                "no layer: it applies to the uniform quantizer only")
            layer = self.positive(q["layer"], ptr(p, "layer"), "the layer width")
            if layer >= Delta:
                raise self.fail(ptr(p, "layer"), q["layer"],
                                "a layer narrower than the step Delta")
        return Quantizer(mode, qtype, M, Delta, M_hat, floor, layer)

    def design(self, v: Any, p: str) -> Design:
        d = self.obj(v, p, _DESIGN_KEYS, ())
        def prm(key: str, what: str) -> Param:
            return self.param(d[key], ptr(p, key), what) if key in d else AUTO
        mu0 = self.positive(d.get("mu0", NumberText("1")), ptr(p, "mu0"), "mu0")
        tau = self.param(d.get("tau", NumberText("1")), ptr(p, "tau"), "tau")
        return Design(
            lam=prm("lambda", "lambda"),
            sigma=prm("sigma", "sigma"),
            M_sigma=prm("M_sigma", "M_sigma"),
            epsilon=prm("epsilon", "epsilon"),
            nu=prm("nu", "nu"),
            mu0=mu0,
            tau=tau,
        )

    def u0(self, v: Any, p: str, D: Fraction) -> U0:
        if isinstance(v, (NumberText, NonFinite)):
            return U0Constant(self.number(v, p))
        if isinstance(v, str):
            q = parse_exact(v)
            if not isinstance(q, str):
                return U0Constant(q)
            from certify.spec import expr as u0expr  # only a plant with an expression

            return U0Expression(v, u0expr.parse_u0(v, self.source, escape(p), D))
        if isinstance(v, dict):
            s = self.obj(v, p, ("x", "u"), ("x", "u"))
            xs, us = s["x"], s["u"]
            if isinstance(xs, list) and len(xs) > MAX_SAMPLES:
                raise self.fail(ptr(p, "x"), xs, f"at most {MAX_SAMPLES} samples")
            x = self.vector(xs, ptr(p, "x"), None, "u0 sample points")
            u = self.vector(us, ptr(p, "u"), len(x), "u0 sample values")
            if len(x) < 2:
                raise self.fail(ptr(p, "x"), xs, "at least two sample points")
            if x[0] != 0 or x[-1] != D:
                raise self.fail(ptr(p, "x"), xs, f"sample points from 0 to D = {D}")
            for i in range(1, len(x)):
                if x[i] <= x[i - 1]:
                    raise self.fail(ptr(ptr(p, "x"), i), xs[i],
                                    "strictly increasing sample points")
            return U0Samples(x, u)
        raise self.fail(p, v, "a number, {\"x\": [...], \"u\": [...]} or an expression in x")

    def simulation(self, v: Any, p: str, D: Fraction) -> Simulation:
        s = self.obj(v, p, _SIM_KEYS, ())
        horizon = self.positive(s.get("horizon", NumberText("20")), ptr(p, "horizon"),
                                "the horizon")
        dt = self.positive(s["dt"], ptr(p, "dt"), "dt") if "dt" in s else D / 100
        if horizon / dt > MAX_SIMULATION_STEPS:
            # the field at fault: dt when it alone (with the default horizon 20) breaks the
            # limit, else the horizon
            key = ("dt" if "dt" in s and 20 / dt > MAX_SIMULATION_STEPS
                   else "horizon" if "horizon" in s else "dt")
            raise self.fail(ptr(p, key), s.get(key, NumberText(str(horizon))),
                            f"at most {MAX_SIMULATION_STEPS} time steps (horizon / dt = "
                            f"{horizon // dt}{'' if 'dt' in s else ', dt = D/100'})")
        overrides: list[tuple[str, Fraction]] = []
        if "overrides" in s:
            o = self.obj(s["overrides"], ptr(p, "overrides"), _OVERRIDE_KEYS, ())
            for k in sorted(o):
                overrides.append((k, self.positive(o[k], ptr(ptr(p, "overrides"), k), k)))
        return Simulation(horizon, dt, tuple(overrides))


def parse_plant_bytes(data: bytes, source: str) -> Plant:
    """Validate the bytes of a plant file; raises SpecError on any problem."""
    doc = load_document(data, source)
    r = _Reader(source)
    top = r.obj(doc, "", _TOP_KEYS, _REQUIRED_TOP)
    r.text(top["format"], "/format", (FORMAT,))
    name = top.get("name", "")
    if not isinstance(name, str) or isinstance(name, (NumberText, NonFinite)):
        raise r.fail("/name", name, "a string")
    if len(name) > MAX_NAME_CHARS:
        raise r.fail("/name", name, f"a name of at most {MAX_NAME_CHARS} characters")
    A = r.square(top["A"], "/A")
    n = len(A)
    B = r.column(top["B"], "/B", n)
    K = r.row(top["K"], "/K", n)
    D = r.positive(top["D"], "/D", "the delay")
    quant = r.quantizer(top["quantizer"], "/quantizer")
    design = r.design(top["design"], "/design")
    ini = r.obj(top["initial"], "/initial", _INITIAL_KEYS, _INITIAL_KEYS)
    X0 = r.vector(ini["X0"], "/initial/X0", n, "X0")
    u0 = r.u0(ini["u0"], "/initial/u0", D)
    if "simulation" in top:
        sim = r.simulation(top["simulation"], "/simulation", D)
    else:
        # No section: check alone needs no simulation, so a tiny D is no input error here.
        sim = Simulation(Fraction(20), D / 100, (), defaulted=True)
    return Plant(
        name=name, A=A, B=B, K=K, D=D, quantizer=quant, design=design,
        initial=Initial(X0, u0), simulation=sim, source=source,
        sha256=sha256_hex(data), document=doc,
        text=data.decode("utf-8", errors="replace"),
    )


def _refuse(path: str, value: str, expected: str) -> SpecError:
    return SpecError(escape(path), "", value, expected)


def read_plant(path: str | os.PathLike[str] | Mapping[str, Any], *,
               opener: Callable[[str], bytes] | None = None, source: str = "<dict>") -> Plant:
    """Read a plant file from ``path`` -- or take a dict of Python values (validated exactly
    like a file; ``source`` names it in messages); directories, FIFOs and devices are refused.

    The file is opened without blocking (a FIFO would otherwise wait for a writer) and checked
    with ``fstat`` on the open descriptor, so a swap after the check cannot smuggle one in.
    """
    if isinstance(path, Mapping):
        from certify.spec.pyvalues import to_json_text

        return parse_plant_bytes(to_json_text(path, source).encode("utf-8"), escape(source))
    if isinstance(path, os.PathLike):
        path = os.fspath(path)
    if not isinstance(path, str):
        raise TypeError(f"read_plant: a path (str or os.PathLike) or a dict, not "
                        f"{type(path).__name__}")
    if opener is not None:
        try:
            data = opener(path)
        except OSError as exc:
            raise _refuse(path, "(file)", f"a readable file ({exc.strerror})") from None
        return parse_plant_bytes(data, escape(path))
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
                     | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        if exc.errno == errno.EISDIR:
            raise _refuse(path, "(a directory)", "a regular file") from None
        raise _refuse(path, "(file)", f"a readable file ({exc.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = ("a directory" if stat.S_ISDIR(st.st_mode) else
                    "a FIFO" if stat.S_ISFIFO(st.st_mode) else
                    "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode) else
                    "a socket" if stat.S_ISSOCK(st.st_mode) else "not a regular file")
            raise _refuse(path, f"({kind})", "a regular file")
        if st.st_size > MAX_FILE_BYTES:
            raise _refuse(path, f"{st.st_size} bytes", f"a file of at most {MAX_FILE_BYTES} bytes")
        chunks: list[bytes] = []
        total = 0
        while total <= MAX_FILE_BYTES:  # the size may lie (/proc, a growing file)
            chunk = os.read(fd, MAX_FILE_BYTES + 1 - total)
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise _refuse(path, "(file)", f"a readable file ({exc.strerror})") from None
    finally:
        os.close(fd)
    return parse_plant_bytes(b"".join(chunks), escape(path))

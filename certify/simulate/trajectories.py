"""What :func:`certify.simulate.run.simulate` returns: the recorded samples of each trajectory.

:class:`Trajectories` is the public result.  A run of a prepared simulation returns the
subclass :class:`PackedTrajectories`: the same fields, read from the call's one output array
(:mod:`certify.simulate.packed`) as views made when a field is first read, so a short run does
not pay for the 16 arrays, the switch-log lists and the shared fields it never reads.  It is a
:class:`Trajectories` in every respect (``dataclasses.replace``, ``fields``, pickling).
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from certify.laws.registry import Law
from certify.simulate.constants import SwitchingConstants
from certify.simulate.packed import rec_offsets
from certify.simulate.state import SATURATION, U_SUP, W_SUP, X_NORM

__all__ = ["Scheme", "Trajectories", "Header", "PackedTrajectories", "packed_trajectories"]

F64 = npt.NDArray[np.float64]


class Scheme(enum.Enum):
    CHARACTERISTICS = "characteristics"  # second order, every law (the default)
    CHARACTERISTICS4 = "characteristics4"  # fourth order, the unquantized law only
    LAX_FRIEDRICHS = "lax-friedrichs"  # the paper's scheme, first order


@dataclass(frozen=True)
class Trajectories:
    """Recorded samples (at the grid steps (r steps) // (R - 1), r < R) of each trajectory b."""

    law: Law
    scheme: Scheme
    dt: float
    dx: float
    N: int
    steps: int
    t: F64  # (R,)
    X: F64  # (batch, R, n)
    U: F64  # (batch, R): U(t) = u(D, t)
    mu: F64  # (batch, R)
    norm: F64  # (batch, R): |X| + ||u||_inf
    w_sup: F64  # (batch, R): ||w||_inf (eq. backstepping_direct_transformation), NaN if off
    t0: F64  # (batch,): NaN when the event never held (or the law has none)
    norm_max: F64  # (batch,): max over every grid time
    switch_times: list[list[float]]
    switch_mu: list[list[float]]
    X_end: F64
    u_end: F64  # (batch, N+1) node values at the final time
    constants: SwitchingConstants | None
    mu_fixed: float | None = None
    notes: tuple[str, ...] = field(default=())
    kernel_seconds: float = 0.0  # wall time of the compiled loop alone (for benchmarks)
    # CPU time of the process (all threads) over that loop: measured by run(cpu_time=True) only
    # (a system call, a few us: the whole cost of a short run)
    kernel_cpu_seconds: float = 0.0
    # the optional signals (``signals=``), None when not asked for; (batch, R) each
    x_norm: F64 | None = None  # |X(t)|
    u_sup: F64 | None = None  # ||u(t)||_inf
    w_inf: F64 | None = None  # ||w(t)||_inf (sliding update; Lax-Friedrichs: from the buffer)
    saturated: npt.NDArray[np.bool_] | None = None  # (batch, R, 3): SAT_COLUMNS

    @property
    def horizon(self) -> float:
        return self.steps * self.dt


class Header(NamedTuple):
    """What every run of one prepared simulation shares (built once per prepared)."""

    law: Law
    scheme: Scheme
    dt: float
    dx: float
    N: int
    steps: int
    t: F64
    constants: SwitchingConstants | None
    mu_fixed: float | None
    R: int  # recorded samples
    n: int
    maxsw: int  # room of each switch log
    flags: int  # certify.simulate.state flag bits


class _Source:
    """One run's output array; the layout of its fields is computed when first needed."""

    __slots__ = ("head", "out", "nb", "offsets")

    def __init__(self, head: Header, out: F64, nb: int) -> None:
        self.head = head
        self.out = out
        self.nb = nb
        self.offsets = rec_offsets(nb, head.R, head.n, head.N + 1, head.maxsw, head.flags)

    def part(self, i: int, shape: tuple[int, ...]) -> F64:
        """Field i of :func:`certify.simulate.packed.rec_offsets`, with this shape."""
        o = self.offsets
        return self.out[o[i]:o[i + 1]].reshape(shape)

    def series(self, i: int) -> F64:
        return self.part(i, (self.nb, self.head.R))

    def optional(self, i: int, bit: int) -> F64 | None:
        return self.series(i) if self.head.flags & bit else None

    def switch_log(self, i: int) -> list[list[float]]:
        """Switch times (i = 11) or the new mu (i = 12), per trajectory."""
        log = self.part(i, (self.nb, self.head.maxsw))
        counts = self.part(13, (self.nb,)).view(np.int64).tolist()
        return [log[b, :min(c, self.head.maxsw)].tolist() for b, c in enumerate(counts)]

    def saturated(self) -> npt.NDArray[np.bool_] | None:
        if not self.head.flags & SATURATION:
            return None
        nb, R = self.nb, self.head.R
        raw = self.part(8, (-1,)).view(np.uint8)[:nb * R * 3]
        return raw.reshape((nb, R, 3)).view(np.bool_)


_MAKERS: dict[str, Callable[[_Source], Any]] = {
    "law": lambda s: s.head.law, "scheme": lambda s: s.head.scheme, "dt": lambda s: s.head.dt,
    "dx": lambda s: s.head.dx, "N": lambda s: s.head.N, "steps": lambda s: s.head.steps,
    "t": lambda s: s.head.t, "constants": lambda s: s.head.constants,
    "mu_fixed": lambda s: s.head.mu_fixed,
    "X": lambda s: s.part(0, (s.nb, s.head.R, s.head.n)), "U": lambda s: s.series(1),
    "mu": lambda s: s.series(2), "norm": lambda s: s.series(3), "w_sup": lambda s: s.series(4),
    "x_norm": lambda s: s.optional(5, X_NORM), "u_sup": lambda s: s.optional(6, U_SUP),
    "w_inf": lambda s: s.optional(7, W_SUP), "saturated": lambda s: s.saturated(),
    "t0": lambda s: s.part(9, (s.nb,)), "norm_max": lambda s: s.part(10, (s.nb,)),
    "switch_times": lambda s: s.switch_log(11), "switch_mu": lambda s: s.switch_log(12),
    "X_end": lambda s: s.part(14, (s.nb, s.head.n)),
    "u_end": lambda s: s.part(15, (s.nb, s.head.N + 1)),
}


class _Lazy:
    """A field read from the run's output when first asked for, then kept in the instance
    (a non-data descriptor: the dataclass ``__init__``, e.g. of ``dataclasses.replace``,
    stores plain values over it)."""

    __slots__ = ("name", "make")

    def __init__(self, name: str, make: Callable[[_Source], Any]) -> None:
        self.name = name
        self.make = make

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return self
        d = obj.__dict__
        src = d.get("_src")
        if src is None:  # the first field read: the run's (head, output array, batch)
            src = d["_src"] = _Source(*d["_run"])
        v = d[self.name] = self.make(src)
        return v


class PackedTrajectories(Trajectories):
    """:class:`Trajectories` whose fields are read from one run's output array on demand."""

    def __reduce__(self) -> tuple[Any, ...]:  # pickled as a plain Trajectories
        return _plain, ({f: getattr(self, f) for f in _FIELDS},)


_FIELDS = tuple(Trajectories.__dataclass_fields__)
for _name, _make in _MAKERS.items():
    setattr(PackedTrajectories, _name, _Lazy(_name, _make))


def _plain(values: dict[str, Any]) -> Trajectories:
    return Trajectories(**values)


def packed_trajectories(head: Header, out: F64, nb: int, most_switches: int,
                        seconds: float, cpu_seconds: float = 0.0) -> PackedTrajectories:
    """The result of one run (``seconds``, ``cpu_seconds``: the compiled loop's wall and CPU
    time)."""
    tr = _new(PackedTrajectories)  # no frozen-dataclass __setattr__ per field
    d = tr.__dict__
    d["_run"] = (head, out, nb)
    d["kernel_seconds"] = seconds
    if cpu_seconds:
        d["kernel_cpu_seconds"] = cpu_seconds
    if most_switches > head.maxsw:
        d["notes"] = _TRUNCATED
    return tr


_new = object.__new__
#: the ``notes`` of a run whose switch log overflowed
_TRUNCATED = ("switch log truncated",)

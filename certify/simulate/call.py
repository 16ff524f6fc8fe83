"""One compiled call of a simulation kernel without numba's per-call argument typing.

A numba dispatcher types every argument on every call to choose the compiled version (~5 us
for the 38 arrays of the kernels' former four named tuples; ~0.35 us still for the packed
arguments of :mod:`certify.simulate.packed`), a large part of a short run.  The kernels have
exactly one compiled version (every argument has one numba type), so :class:`KernelCall` types
the arguments of its first call, finds that version and from then on calls its compiled entry
point directly (the arguments are still unboxed, ~0.6 us).  This is only sound when every
later call passes the same types: :func:`as_input` makes the caller's initial data
C-contiguous, aligned and writable float64 or int64 arrays (copying those that are not), and
the other arguments are built by :mod:`certify.simulate.run` with fixed types
(``tests/unit/test_sim_call.py`` checks the types along every path).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["KernelCall", "as_input", "F64_DTYPE", "INPUT_FLAGS"]


#: numpy's flag bits (ndarray.flags.num) every input must have: C-contiguous, aligned,
#: writeable (a caller that tests them itself, to spare a call, takes these two names)
INPUT_FLAGS = 0x0001 | 0x0100 | 0x0400
F64_DTYPE: np.dtype[Any] = np.dtype(np.float64)
_DTYPES: dict[type, np.dtype[Any]] = {np.float64: F64_DTYPE, np.int64: np.dtype(np.int64)}


def as_input(a: npt.NDArray[Any], dtype: type) -> npt.NDArray[Any]:
    """``a`` when it already is a C-contiguous, aligned, writable array of ``dtype`` (native
    byte order), else a copy that is (the one numba type the kernels are compiled for)."""
    if a.dtype is _DTYPES[dtype] and a.flags.num & INPUT_FLAGS == INPUT_FLAGS:
        return a
    return np.array(a, dtype=dtype, order="C")


class KernelCall:
    """``KernelCall(dispatcher)(*args)`` runs the compiled kernel and returns its int result."""

    def __init__(self, dispatcher: Any) -> None:
        self.dispatcher = dispatcher
        self.entry: Callable[..., int] | None = None
        self.key: tuple[Any, ...] | None = None

    def arg_types(self, *args: Any) -> tuple[Any, ...]:
        """The numba types of ``args`` (slow: ~0.1 ms; the first call and tests only)."""
        return tuple(self.dispatcher.typeof_pyval(a) for a in args)

    def _resolve(self, args: tuple[Any, ...]) -> Callable[..., int] | None:
        key = self.arg_types(*args)
        found = self.dispatcher.overloads.get(key)
        if found is None:
            return None
        self.key = key
        entry: Callable[..., int] | None = getattr(found, "entry_point", None)
        return entry

    def __call__(self, *args: Any) -> int:
        entry = self.entry
        if entry is not None:
            return int(entry(*args))
        got = self.dispatcher(*args)  # compiles or loads the cached version, and runs it
        # the entry point from now on; the dispatcher itself if numba offers none
        self.entry = self._resolve(args) or self.dispatcher
        return int(got)

"""Dynamic sharing of a batch's trajectories between the threads of a parallel kernel.

numba's ``prange`` hands each thread a fixed, equal share of the iterations before the loop
starts; when one core is also busy with another process, the thread there finishes its share
late while the other idles.  Instead the parallel kernels start one worker per thread
(``Init.workers``, from :func:`n_workers` on the Python side: numba's thread count cannot be
read in a cached compiled function), and each worker takes the next run of :func:`chunk_size`
consecutive trajectories from a shared counter (:func:`claim`, an atomic fetch-and-add) until
none is left: a faster thread simply takes more.
Each index is taken exactly once, so the outputs are those of the serial loop.

Each worker (``_worker`` in each kernel module) is one compiled call: it forms its own views of
the call's arrays (:func:`certify.simulate.packed.views_of`, the outputs initialised once before
the threads start) and runs the trajectories it claims with the trajectory inlined.  Handing
the workers the four tuples instead cost a compiled call over them per trajectory (~0.4 us: 32
arrays passed by value) and, inlined over tuples that are arguments, ran ~0.5 us a trajectory
slower still: at N = 3 a batch took ~1.5 against ~0.9 us a trajectory on 2 threads.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numba
import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["claim", "chunk_size", "n_workers", "new_counter"]


@intrinsic
def _fetch_add(typingctx: Any, counter: Any) -> Any:  # noqa: ARG001 - numba's signature
    if not (isinstance(counter, types.Array) and counter.dtype == types.int64):
        return None

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        ary = context.make_array(sig.args[0])(context, builder, value=args[0])
        zero = context.get_constant(types.intp, 0)
        item: Any = cgutils.get_item_pointer  # untyped numba internals
        ptr = item(context, builder, sig.args[0], ary, [zero])
        one = context.get_constant(types.int64, 1)
        return builder.atomic_rmw("add", ptr, one, "monotonic")

    return types.int64(counter), codegen


if TYPE_CHECKING:
    def claim(counter: np.ndarray) -> int:
        """The next unclaimed index (counter[0] before an atomic increment)."""
        return int(counter[0])
else:
    claim = _fetch_add


@njit(cache=True)
def new_counter() -> np.ndarray:
    """A counter at 0 for :func:`claim`."""
    return np.zeros(1, dtype=np.int64)


#: the most consecutive trajectories one claim takes
MAX_CHUNK = 16


@njit(cache=True, inline="always")
def chunk_size(count: int, workers: int) -> int:
    """Trajectories per claim: consecutive ones, so that two workers rarely write neighbouring
    outputs (rows of adjacent trajectories share a cache line at their ends; written by two
    cores, that line moves between them on every write, which at N = 3 cost as much as the
    trajectory itself), yet at least 8 claims per worker so a slow thread still sheds work."""
    return max(1, min(MAX_CHUNK, count // (8 * workers)))


def n_workers(nb: int) -> int:
    """One worker per thread of numba's pool, never more than the trajectories."""
    return max(1, min(numba.get_num_threads(), nb))

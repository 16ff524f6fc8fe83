"""Borrowed array views for the kernels' time loops (no reference counting).

numba reference-counts every array handed to a function, inlined or not, and cannot remove the
counting when the function uses the array on some paths only (a read on one branch, a switch
log, the n = 2 special case); in the time loop that atomic counting costs more than the step itself
(measured: 5x).  :func:`borrowed` returns the same array without its owner (a NULL meminfo),
which numba does not count.  The caller keeps the owner alive until the loop is done (arguments
of the kernel are alive for the whole call; an array the function allocated is kept by a use
after the loop, :func:`alive`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["borrowed", "alive"]


T = TypeVar("T")


@intrinsic
def _borrowed(typingctx: Any, arr: Any) -> Any:  # noqa: ARG001 - numba's intrinsic signature
    if not isinstance(arr, types.Array):
        return None

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        ary = context.make_array(sig.args[0])(context, builder, value=args[0])
        null: Any = cgutils.get_null_value  # untyped numba internals
        ary.meminfo = null(ary.meminfo.type)
        ary.parent = null(ary.parent.type)
        return ary._getvalue()

    return arr(arr), codegen


if TYPE_CHECKING:
    def borrowed(arr: T) -> T:
        """The array ``arr`` itself, without owner: valid while the owner is alive."""
        return arr
else:
    borrowed = _borrowed


@njit(cache=True)
def alive(*owners: Any) -> int:
    """A use of the owners after the loop (so that numba does not free them earlier)."""
    return len(owners)

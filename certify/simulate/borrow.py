"""Borrowed array views for the kernels' time loops (no reference counting).

numba reference-counts every array handed to a function, inlined or not, and cannot remove the
counting when the function uses the array on some paths only (a read on one branch, a switch
log, the n = 2 special case); in the time loop that atomic counting costs more than the step itself
(measured: 5x).  :func:`borrowed` returns the same array without its owner (a NULL meminfo),
which numba does not count.  The caller keeps the owner alive until the loop is done: the
kernels borrow only from their arguments, alive for the whole call (:func:`carved` cuts the
step matrices, the outputs and the workers' scratch buffers out of the two flat argument arrays
of :mod:`certify.simulate.packed`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import populate_array

__all__ = ["borrowed", "carved"]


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


@intrinsic
def _carved(typingctx: Any, arr: Any, offset: Any, shape: Any,  # noqa: ARG001
            dtype: Any) -> Any:
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C"
            and isinstance(offset, types.Integer) and isinstance(shape, types.UniTuple)
            and isinstance(shape.dtype, types.Integer)
            and isinstance(dtype, (types.NumberClass, types.DTypeSpec))):
        return None
    elem = dtype.dtype if isinstance(dtype, types.DTypeSpec) else dtype.instance_type
    ndim = shape.count
    ret = types.Array(elem, ndim, "C", readonly=not arr.mutable)

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        src = context.make_array(sig.args[0])(context, builder, value=args[0])
        dst = context.make_array(sig.return_type)(context, builder)
        intp = context.get_value_type(types.intp)
        unpack: Any = cgutils.unpack_tuple  # untyped numba internals
        dims = [builder.sext(d, intp) if d.type.width < intp.width else d
                for d in unpack(builder, args[2], ndim)]
        size = context.get_abi_sizeof(context.get_data_type(elem))
        strides: list[Any] = []
        acc = context.get_constant(types.intp, size)
        for d in reversed(dims):
            strides.insert(0, acc)
            acc = builder.mul(acc, d)
        start = builder.gep(src.data, [args[1]])  # element ``offset`` of arr
        data = builder.bitcast(start, context.get_data_type(elem).as_pointer())
        populate: Any = populate_array  # untyped numba internals
        populate(dst, data=data, shape=dims, strides=strides,
                 itemsize=context.get_constant(types.intp, size), meminfo=None)
        return dst._getvalue()

    return ret(arr, offset, shape, dtype), codegen


if TYPE_CHECKING:
    def carved(arr: Any, offset: int, shape: tuple[int, ...], dtype: Any) -> Any:
        """A C-contiguous array of ``dtype`` and ``shape`` over the memory of the 1-D
        C-contiguous ``arr`` from its element ``offset`` on, without owner (like
        :func:`borrowed`: valid while ``arr`` is alive, which the caller checks fits)."""
        return arr
else:
    carved = _carved

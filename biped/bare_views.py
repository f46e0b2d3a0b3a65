"""Views of arrays without reference counts, for Numba kernels (this module stands on nothing).

Every view a compiled kernel takes of a counted array (a row of a batch's stack, a block of a
row) adds a reference on creation and drops it on release, each an atomic instruction; over
the many small views of a batch's control period they cost about a quarter of its time
(measured with ``perf``: the time sat in ``NRT_incref`` / ``NRT_decref``). A view made from the
array's raw address (``numba.carray``) has no count, nor has any view taken of it, so a kernel
that strips its arguments once on entry (:func:`bare_floats`, :func:`bare_ints`,
:func:`bare_bytes`) pays nothing per row. The caller keeps the arrays alive while the kernel
runs (it holds them as arguments); the arrays must be C-contiguous.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import types
from numba.extending import intrinsic


def _pointer_intrinsic(dtype):
    pointer = types.CPointer(dtype)

    @intrinsic
    def cast(typingctx, address):
        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(pointer))

        return pointer(types.int64), codegen

    return cast


#: The int64 ``address`` as a pointer to float64, int64 or uint8 (for ``numba.carray``).
float_pointer = _pointer_intrinsic(types.float64)
int_pointer = _pointer_intrinsic(types.int64)
byte_pointer = _pointer_intrinsic(types.uint8)


@numba.njit(cache=True, inline="always")
def bare_floats(a: np.ndarray) -> np.ndarray:
    """The C-contiguous float64 array ``a`` as a view without a reference count."""
    return numba.carray(float_pointer(a.ctypes.data), a.shape)


@numba.njit(cache=True, inline="always")
def bare_ints(a: np.ndarray) -> np.ndarray:
    """The C-contiguous int64 array ``a`` as a view without a reference count."""
    return numba.carray(int_pointer(a.ctypes.data), a.shape)


@numba.njit(cache=True, inline="always")
def bare_bytes(a: np.ndarray) -> np.ndarray:
    """The C-contiguous uint8 array ``a`` as a view without a reference count."""
    return numba.carray(byte_pointer(a.ctypes.data), a.shape)


__all__ = ["bare_bytes", "bare_floats", "bare_ints", "byte_pointer", "float_pointer", "int_pointer"]

"""The one way the simulation compiles its hot loops: numba, cached on disk.

Every kernel (sensor read, node pulses, effector and dynamics laws) is a plain function over flat
numpy arrays decorated with :func:`kernel`. numba compiles it to machine code the first time it is
called with a given set of argument types and, because ``cache=True``, keeps the machine code on
disk so later processes load it instead of compiling again.

Where the cache lives: numba writes beside the source file (``__pycache__``) when the package
folder is writable; when it is not (a wheel installed system-wide), numba falls back by itself to
a folder in the user's cache directory (``~/.cache/numba`` on Linux, or ``NUMBA_CACHE_DIR`` when
set). Nothing here sets global state.

Kernels see only validated worlds (see ``vehicles.reading``), so they do no input checking of
their own; they must stay deterministic: no parallel reductions, no ``fastmath`` (which would let
the compiler reorder floating-point sums and break bit-for-bit replays).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

F = TypeVar("F", bound=Callable[..., Any])


def kernel(function: F) -> F:
    """Compile ``function`` with numba in nopython mode, cached on disk.

    Args:
        function: a function of numpy arrays and scalars only.

    Returns:
        The compiled dispatcher; it is called exactly like ``function``.
    """
    return cast(F, numba.njit(cache=True, nogil=True, fastmath=False)(function))

"""Slots of the float64 parameter vector passed to every compiled loop.

One flat array keeps the compiled signatures short and identical for every
model; the names below are the only place the slots are defined.
"""

import numpy as np

(H, ALPHA, MASS, WALL_MASS, C0, RHO0, NU, ALPHA_AV, DELTA, MK_K, GZ, CS_DX2, CI_DX2, TAIT_B, ALPHA_WALL,
 GRAD_ALPHA) = range(16)
SIZE = 16


def pack(**values) -> np.ndarray:
    """Build the parameter vector from keyword values named as the slots (lower case); ``grad_alpha``, the
    constant of the kernel gradient, defaults to ``alpha`` (no gradient normalisation)."""
    values.setdefault("grad_alpha", values.get("alpha", 0.0))
    prm = np.zeros(SIZE)
    for name, value in values.items():
        prm[globals()[name.upper()]] = value
    return prm


#: the floating-point licence of every hot loop (numba ``fastmath``): LLVM's fast flags but ``reassoc``.  Licensed to
#: reassociate, LLVM compiles the pair loops 1.1-3x slower on this machine's Xeon
#: (interleaved in one process, 2026-12-23:
#: the 3-D rate loop 0.89x, the velocity gradient 0.47x of the time without it; in 2-D 0.83x and 0.33x)
FASTMATH = {"nnan", "ninf", "nsz", "arcp", "contract", "afn"}

"""biped9's compiled kernels: the C and C++ extensions, or their Python twins.

A few hot paths of the closed loop are small extensions, each beside a Python twin that does
the same operations in the same order and so gives the same bits (their tests compare the two):
the sliding-mode controller's arithmetic (`biped9.control.smc_kernel`), the contact filter's
products (`biped9.control.filter_kernel`), RK4's (`biped9.hybrid.integrator`), the walk's
divergence check per substep (`biped9.sim.simulator.divergence_py`), all in C, and the plant's
substep with its guards' dynamics and contact forces (`biped9.hybrid.substep`), in C++ around
Pinocchio's library. Their sums run in a fixed order, not through BLAS (whose kernels, and so
bits, are picked per CPU). They are built when
biped9 is installed (setup.py). The twins run instead when ``BIPED9_PURE_PYTHON=1`` is in the
environment at import, or when a build failed (no compiler), with a warning: the same results,
a slower walk.
"""

from __future__ import annotations

import importlib
import os
import warnings
from collections.abc import Iterable
from types import ModuleType

#: Whether ``BIPED9_PURE_PYTHON=1`` asked for the Python twins.
PURE_PYTHON = os.environ.get("BIPED9_PURE_PYTHON", "") == "1"


def dot_in_order(a: Iterable[float], b: Iterable[float]) -> float:
    """sum_k a_k b_k for k ascending from 0, one product added at a time, in Python floats.

    The fixed order of the kernels' sums (``dot`` in ``biped9/_buffers.h``), which their twins
    repeat to the bit: not numpy's dot, whose BLAS kernels, and so bits, are picked per CPU.

    Raises:
        ValueError: for sequences of different lengths.
    """
    acc = 0.0
    for a_k, b_k in zip(a, b, strict=True):
        acc += a_k * b_k
    return acc


def load(name: str) -> ModuleType | None:
    """The compiled extension ``name``, or None for its Python twin.

    Args:
        name: the extension's module, e.g. "biped9.hybrid._rk4_kernel".

    Returns:
        the module; None when `PURE_PYTHON`, or (with a RuntimeWarning that says why) when it
        cannot be imported: not built, or built for another Python.
    """
    if PURE_PYTHON:
        return None
    try:
        return importlib.import_module(name)
    except ImportError as error:
        warnings.warn(
            f"biped9's compiled kernel {name} cannot be imported ({error}: built without a C or "
            "C++ compiler, or a library it links to is missing); using its Python twin: the same "
            "results, a slower walk",
            RuntimeWarning,
            stacklevel=3,  # the module that loads it is imported by the user's import
        )
        return None

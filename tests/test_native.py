"""The compiled kernels are in use, and the Python twins walk a robot to the same bits."""

from __future__ import annotations

import importlib
import json
import os
import pathlib
import subprocess
import sys

import pytest

from biped9 import native
from biped9.control import filter_kernel, smc_kernel
from biped9.hybrid import integrator, substep
from biped9.sim import simulator


@pytest.mark.skipif(native.PURE_PYTHON, reason="BIPED9_PURE_PYTHON=1 asks for the twins")
def test_the_compiled_kernels_are_in_use() -> None:
    """A build of biped9 with C and C++ compilers uses them (the suite runs on one)."""
    from biped9.control import _filter_kernel, _smc_kernel  # type: ignore[attr-defined]
    from biped9.hybrid import _rk4_kernel, _substep  # type: ignore[attr-defined]
    from biped9.sim import _watch_kernel  # type: ignore[attr-defined]

    assert smc_kernel.NATIVE
    assert smc_kernel.torque_error is _smc_kernel.torque_error
    assert filter_kernel.NATIVE
    assert filter_kernel.wrench_map is _filter_kernel.wrench_map
    assert integrator._stage is _rk4_kernel.rk4_stage
    assert simulator._divergence is _watch_kernel.divergence
    assert substep._compiled.module is _substep


@pytest.mark.parametrize(
    ("name", "source"),
    [
        ("biped9.control._smc_kernel", "_smc_kernel.c"),
        ("biped9.control._filter_kernel", "_filter_kernel.c"),
        ("biped9.hybrid._rk4_kernel", "_rk4_kernel.c"),
        ("biped9.sim._watch_kernel", "_watch_kernel.c"),
        ("biped9.hybrid._substep", "_substep.cpp"),
    ],
)
def test_the_built_kernels_are_not_older_than_their_sources(name: str, source: str) -> None:
    """A C or C++ edit without a rebuild (``pip install -e .``) would run, and test, the old
    kernel."""
    built = pathlib.Path(importlib.import_module(name).__file__ or "")
    sources = [built.parent / source, built.parents[1] / "_buffers.h", *built.parent.glob("_*.h")]
    if not (built.parents[2] / ".git").exists():
        pytest.skip("an installed biped9, not a checkout built in place")
    newest = max(path.stat().st_mtime for path in sources)
    assert built.stat().st_mtime >= newest, f"rebuild {built.name}: pip install -e ."


@pytest.mark.slow
def test_a_pure_python_walk_is_the_same_walk() -> None:
    """BIPED9_PURE_PYTHON=1: the twins walk a box robot one step to the same bits."""
    script = (
        "import json\n"
        "from biped9.control import filter_kernel, smc_kernel\n"
        "from biped9.hybrid import integrator, substep\n"
        "from biped9.model import PAPER_ERRORS, UncertaintyModel, draw_parameters, "
        "nominal_parameters\n"
        "from biped9.sim.config import WalkConfig\n"
        "from biped9.sim.simulator import walk\n"
        "params = draw_parameters(nominal_parameters(), "
        "UncertaintyModel(PAPER_ERRORS, 'uniform', symmetric=True), 3)\n"
        "r = walk(WalkConfig(steps=1, true_params=params))\n"
        "from biped9.sim import simulator\n"
        "native = [smc_kernel.NATIVE, filter_kernel.NATIVE, integrator._native is not None, "
        "simulator._native is not None, substep._compiled.module is not None]\n"
        "print(json.dumps([native, r.metrics.status, r.trajectory.joints.tobytes().hex(), "
        "r.trajectory.torque.tobytes().hex()]))\n"
    )
    runs = []
    for pure in ("0", "1"):
        env = dict(os.environ, BIPED9_PURE_PYTHON=pure)
        done = subprocess.run(
            [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
        )
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    (compiled, status, *arrays), (twins, twin_status, *twin_arrays) = runs
    assert compiled == [True] * 5 and twins == [False] * 5
    assert status == twin_status == "ok"
    assert arrays == twin_arrays

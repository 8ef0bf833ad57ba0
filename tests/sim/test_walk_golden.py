"""The walk's results stay where they were: two walks against a record of them (1e-11 rad).

The record (`tests/data/walks_golden.npz`, made by ``scripts/check_same_results.py``, whose
docstring says when to remake it) holds the nominal robot's first two steps and the perturbed
robot's first step: every tick's world pose and torques, the events and the status. A change
meant to make the walk faster (issue 11) must leave them as they are.

The tolerance is far below issue 11's 1e-9 rad, and far above rounding (the walks agree
bitwise across the changes so far): RK4 is so accurate that integrating at 0.67 ms instead of
1 ms moves the perturbed walk by only 1.0e-10 rad and 6e-9 N m, which 1e-9 would let pass.
"""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = runpy.run_path(str(ROOT / "scripts" / "check_same_results.py"), run_name="not_main")
GOLDEN = ROOT / "tests" / "data" / "walks_golden.npz"

#: [rad] on the world pose, [N m] on the torques
ANGLE_TOL, TORQUE_TOL = 1e-11, 1e-9


@pytest.mark.parametrize("name", ["nominal", "perturbed"])
def test_the_walk_is_the_recorded_one(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    with np.load(GOLDEN, allow_pickle=False) as stored:
        before = {k.split("/", 1)[1]: stored[k] for k in stored.files if k.startswith(f"{name}/")}
    assert {"q_world", "torque", "event_t", "status"} <= before.keys()
    now = SCRIPT["record"](SCRIPT["cases"](steps=2)[name], keep=("q_world", "torque"))
    same = SCRIPT["compare"](name, before, now, ANGLE_TOL)
    report = capsys.readouterr().out
    assert same, report
    # events at the same instants, torques within rounding of the recorded ones
    np.testing.assert_allclose(now["event_t"], before["event_t"], rtol=0, atol=1e-11)
    np.testing.assert_allclose(now["torque"], before["torque"], rtol=0, atol=TORQUE_TOL)

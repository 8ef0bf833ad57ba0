"""The walk's results stay where they were: two walks against a record of them (5e-11 rad).

The record (`tests/data/walks_golden.npz`, made by ``scripts/check_same_results.py``, whose
docstring says when to remake it) holds the nominal robot's first two steps and the perturbed
robot's first step: every tick's world pose and torques, the events and the status. A change
meant to make the walk faster (issue 11) must leave them as they are.

The tolerances are far below issue 11's 1e-9 rad, and above the rounding of another machine.
The record was made on 2026-12-17. On the AMD EPYC VM of 2026-12-22 (numpy 2.4.6; its
OpenBLAS, which picks its kernels per CPU, is the likely cause) the same code walks the nominal
robot 3.4e-12 rad, 9e-13 s (an event's time) and 3.3e-9 N m away from it, and the perturbed
robot 0 rad and 1e-12 N m away. Integrating at 0.67 ms instead of 1 ms (``substeps=3``) moves
the nominal walk 1.17e-10 rad, 1.7e-11 s and 7.6e-8 N m, the perturbed one 1.0e-10 rad and
6.1e-9 N m. So 5e-11 rad, 1e-11 s and 3e-8 N m: 15x, 11x and 9x another machine's rounding,
and a change of the integration fails (the nominal walk on all three, the perturbed one on its
angles). A speed change is checked bitwise on one machine
(``python scripts/check_same_results.py --against <record of the code before> --tol 0``).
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

#: [rad] on the world pose, [s] on the events' times, [N m] on the torques
ANGLE_TOL, EVENT_TOL, TORQUE_TOL = 5e-11, 1e-11, 3e-8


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
    np.testing.assert_allclose(now["event_t"], before["event_t"], rtol=0, atol=EVENT_TOL)
    np.testing.assert_allclose(now["torque"], before["torque"], rtol=0, atol=TORQUE_TOL)

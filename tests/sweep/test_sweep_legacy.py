"""Sweeps stored by older versions of biped9 resume: a real one of d67464a (before the
``plant`` option) and a manifest of the version before the stability options."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest

from biped9.sweep import ForeignSweepError, SweepSpec, load_rows
from biped9.sweep.manifest import MANIFEST, fingerprint, fingerprints
from biped9.sweep.store import check_dir

#: `biped9 sweep --levels 0 --controllers pd --samples 1 --steps 1` run by biped9 at d67464a
STORED = Path(__file__).parents[1] / "data" / "sweep_d67464a"
SPEC = SweepSpec(levels=(0.0,), controllers=("pd",), samples=1, steps=1)


@pytest.fixture
def old_sweep(tmp_path: Path) -> Path:
    out = tmp_path / "old"
    shutil.copytree(STORED, out)
    return out


def test_a_sweep_stored_before_the_plant_option_resumes(old_sweep: Path) -> None:
    state = check_dir(old_sweep, SPEC.cases(), SPEC.to_dict())
    assert not state.pending and not state.damaged
    rows = load_rows(old_sweep)
    assert list(rows["case_id"]) == ["e0-pd-0000"] and rows["status"].iloc[0] == "ok"


def test_an_old_sweep_is_not_taken_for_a_sweep_of_a_newer_option(old_sweep: Path) -> None:
    """On MuJoCo, or with the stability analysis, the same grid is another sweep."""
    for other in (
        dataclasses.replace(SPEC, plant="mujoco"),
        dataclasses.replace(SPEC, stability=True),
    ):
        with pytest.raises(ForeignSweepError, match="holds a different sweep"):
            check_dir(old_sweep, other.cases(), other.to_dict())


def test_the_refusal_names_only_what_differs(old_sweep: Path) -> None:
    """A missing option of an old manifest is its legacy value, not a difference."""
    other = dataclasses.replace(SPEC, steps=2)
    with pytest.raises(ForeignSweepError) as refused:
        check_dir(old_sweep, other.cases(), other.to_dict())
    assert "steps 1 there, 2 here" in str(refused.value)
    assert "plant" not in str(refused.value)


def test_a_manifest_from_before_the_stability_options_resumes(tmp_path: Path) -> None:
    cases = SPEC.cases()
    before = fingerprint(cases, ("plant", "stability", "basin_directions"))
    assert before in fingerprints(cases) and before != fingerprint(cases)
    definition = {
        k: v
        for k, v in SPEC.to_dict().items()
        if k not in ("plant", "stability", "basin_directions")
    }
    manifest = {"format": "biped9-sweep-1", "definition": definition, "cases": 1}
    (tmp_path / MANIFEST).write_text(json.dumps({**manifest, "fingerprint": before}))
    assert check_dir(tmp_path, cases, SPEC.to_dict()).pending == tuple(cases)

"""Every public name of biped9.viz imports."""

from __future__ import annotations

import biped9.viz


def test_all_names_import() -> None:
    for name in biped9.viz.__all__:
        assert getattr(biped9.viz, name) is not None, name
    assert sorted(biped9.viz.__all__) == biped9.viz.__all__

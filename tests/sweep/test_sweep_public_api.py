from __future__ import annotations

import biped9.sweep


def test_every_name_in_all_imports() -> None:
    assert len(set(biped9.sweep.__all__)) == len(biped9.sweep.__all__)
    namespace: dict[str, object] = {}
    exec("from biped9.sweep import *", namespace)
    for name in biped9.sweep.__all__:
        assert namespace[name] is getattr(biped9.sweep, name) is not None

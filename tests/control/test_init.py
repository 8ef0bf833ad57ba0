from __future__ import annotations

import biped9.control


def test_every_name_in_all_imports() -> None:
    names = biped9.control.__all__
    assert len(set(names)) == len(names)
    for name in names:
        assert getattr(biped9.control, name) is not None, name
    namespace: dict[str, object] = {}
    exec("from biped9.control import *", namespace)
    assert set(names) <= set(namespace)

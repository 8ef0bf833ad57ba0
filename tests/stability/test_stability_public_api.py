from __future__ import annotations

import doctest

import biped9.stability


def test_every_name_in_all_imports() -> None:
    assert len(set(biped9.stability.__all__)) == len(biped9.stability.__all__)
    namespace: dict[str, object] = {}
    exec("from biped9.stability import *", namespace)
    for name in biped9.stability.__all__:
        assert namespace[name] is getattr(biped9.stability, name) is not None


def test_the_package_example_runs() -> None:
    failures, tried = doctest.testmod(biped9.stability)
    assert tried >= 3 and failures == 0

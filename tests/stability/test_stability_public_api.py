from __future__ import annotations

import doctest

import biped9.stability


def test_the_package_example_runs() -> None:
    failures, tried = doctest.testmod(biped9.stability)
    assert tried >= 3 and failures == 0

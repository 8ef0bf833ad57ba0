"""The multipliers' figure: every multiplier where it lies, the unit circle, a legend per set."""

from __future__ import annotations

import numpy as np

from biped9.plots.stability import multipliers_of, plot_multipliers


def test_each_set_of_multipliers_is_drawn_where_it_lies() -> None:
    named = {"a": np.array([0.5 + 0.25j, 0.5 - 0.25j]), "fell": np.zeros(0, dtype=complex)}
    ax = plot_multipliers(named)
    circle, *sets = ax.get_lines()[:3]
    np.testing.assert_allclose(np.hypot(*circle.get_data()), 1.0)
    np.testing.assert_allclose(sets[0].get_xdata(), [0.5, 0.5])
    np.testing.assert_allclose(sets[0].get_ydata(), [0.25, -0.25])
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert labels[1] == "a (max |lambda| 0.559)" and labels[2] == "fell (no fixed point)"


def test_a_json_report_gives_its_complex_multipliers() -> None:
    report = {"multipliers": [[0.5, 0.25], [0.5, -0.25]]}
    np.testing.assert_array_equal(multipliers_of(report), [0.5 + 0.25j, 0.5 - 0.25j])
    assert multipliers_of({"multipliers": []}).size == 0

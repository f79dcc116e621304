"""A sweep row's figures without the load tables: the tables' own worst figures, to the bit."""

from __future__ import annotations

from dataclasses import fields

import pytest

from envelope.check import DesignCriteria, design_figures
from envelope.errors import InputError
from envelope.loads import load_tables
from envelope.sizing import ascent_states, size_balloon
from envelope.worst import WorstFigures, worst_figures
from tests.shapes import ALTITUDES, APEX_FIT, BASE_FIT, N
from tests.shapes import stress_flight as flight

KW = dict(n_tendons=N, stations=101, base_fitting_radius=BASE_FIT, apex_fitting_radius=APEX_FIT)


def _same(figures, tables):
    assert len(figures) == len(tables)
    for f, t in zip(figures, tables, strict=True):
        for name in (x.name for x in fields(WorstFigures)):
            assert getattr(f, name) == getattr(t, name), name


@pytest.mark.parametrize("stiffness", [2.0e5, None])
def test_worst_figures_are_the_tables_own(stiffness):
    b, states, tables = flight(stiffness)
    found = worst_figures(b, states, **KW)
    _same(found, tables)
    assert found[-1].min_film_safety_factor is not None and found[-1].max_tape_load is not None
    if stiffness is None:
        assert found[0].stress_assumptions  # what was assumed, as the tables say
    criteria = DesignCriteria(tape_safety_factor=2.0, film_safety_factor=2.0)
    assert design_figures(b, found, criteria) == design_figures(b, tables, criteria)


def test_a_plain_film_has_only_the_tendon_figures():
    b = size_balloon(500.0, 0.0189, float_altitude=36000.0)
    states = ascent_states(b, ALTITUDES[:-1] + (36000.0,))
    found = worst_figures(b, states, n_tendons=40)
    _same(found, load_tables(b, states, n_tendons=40))
    assert all(f.max_film_stress_hoop is None and f.stress_assumptions == () for f in found)


def test_the_same_checks_as_the_tables():
    b, states, _ = flight()
    assert worst_figures(b, (), **KW) == ()
    with pytest.raises(InputError, match="n_tendons"):
        worst_figures(b, states, n_tendons=2)
    with pytest.raises(InputError, match="states\\[0\\]"):
        worst_figures(b, [object()], **KW)

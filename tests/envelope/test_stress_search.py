"""The worst-value search of several shapes at once gives each shape's own search, to the bit.

:meth:`StressModel.worst_shapes` (envelope/stress_search.py) searches all the
shapes of a flight together and :func:`envelope.shape.row_maxima` finds the
largest tension and radius of several shapes together; the load tables and a
sweep row are built from them. Each is compared here with a second
implementation written in the test: the search one shape and one figure at a
time with scalar brackets (docs/stress.md#worst-values-found-on-the-polynomials),
and the maximum of one row from its own derivative's roots. Equal means
equal: the products of ``balloon design`` must not change by a bit.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import BPoly, PPoly

from envelope.collocation import evaluate
from envelope.shape import row_maxima
from envelope.sizing import ascent_states
from envelope.stress import FIGURES, stress_model
from tests.shapes import ALTITUDES, APEX_FIT, BASE_FIT, N
from tests.shapes import stress_flight as flight

ZOOM = 31


def _search_alone(model, shape, stations, temperature, per_interval=8, rounds=2):
    """The search of docs/stress.md, one shape and one figure at a time (Python scalars)."""
    breaks = shape.mesh.breaks
    u = np.linspace(0.0, 1.0, per_interval + 1)[:-1]
    grid = np.unique(np.concatenate(((breaks[:-1, None] + np.diff(breaks)[:, None] * u).ravel(),
                                     [1.0], model.domain_ends)))
    at_stations = model.at(shape, stations, temperature)
    search = model.at(shape, grid, temperature)
    brackets = {}
    for name in FIGURES:
        v = search.figure(name)
        if v is None or not np.isfinite(v).any():
            continue
        i = int(np.nanargmax(v))
        brackets[name] = (float(v[i]), float(grid[i]), float(grid[max(i - 1, 0)]),
                          float(grid[min(i + 1, grid.size - 1)]))
    for _ in range(rounds):
        for name, (best, t_best, lo, hi) in list(brackets.items()):
            if not hi > lo:
                continue
            ts = np.linspace(lo, hi, ZOOM + 2)
            vs = np.concatenate(([-np.inf], model.at(shape, ts[1:-1], temperature).figure(name),
                                 [-np.inf]))
            m = int(np.argmax(np.where(np.isfinite(vs), vs, -np.inf)))
            if np.isfinite(vs[m]) and vs[m] > best:
                best, t_best = float(vs[m]), float(ts[m])
            w = (hi - lo) / (ZOOM + 1)
            brackets[name] = (best, t_best, max(lo, t_best - w), min(hi, t_best + w))
    out = dict.fromkeys(FIGURES)
    for name, (best, t_best, _, _) in brackets.items():
        v = at_stations.figure(name)
        if np.isfinite(v).any() and np.nanmax(v) > best:
            i = int(np.nanargmax(v))
            best, t_best = float(v[i]), float(stations[i])
        out[name] = (best, t_best * model.meridian_length)
    return at_stations, out


def _same(a, b) -> bool:
    return a is None and b is None or np.array_equal(a, b, equal_nan=True)


def test_shapes_searched_together_find_what_each_finds_alone():
    b, states, tables = flight()
    model = stress_model(b, N, base_fitting_radius=BASE_FIT, apex_fitting_radius=APEX_FIT)
    stations = np.linspace(0.0, 1.0, 101)
    shapes = [st.shape for st in states]
    temps = [t.film_temperature_K for t in tables]
    together = model.worst_shapes(shapes, stations, temps)
    assert len(together) == len(shapes)
    for (stress, worst), shape, temp in zip(together, shapes, temps, strict=True):
        ref_stress, ref_worst = _search_alone(model, shape, stations, temp)
        assert set(worst) == set(FIGURES)
        for name in FIGURES:
            got, want = worst[name], ref_worst[name]
            assert (got is None) == (want is None)
            if got is not None:
                assert (got.value, got.s) == want
        for key in ("s", "tension", "thickness", "ring_width", "phi", "normal_load",
                    "lobe_radius", "tape_load", "film_stress_meridional", "film_stress_hoop"):
            assert _same(getattr(stress, key), getattr(ref_stress, key)), key
        for key in ("s", "theta", "Q", "r", "z", "r_design"):
            assert np.array_equal(getattr(stress.sample, key), getattr(ref_stress.sample, key))
    # One shape alone through worst_shapes is worst().
    one = model.worst(shapes[2], stations, temps[2])
    assert one[1] == together[2][1]


def test_the_tables_hold_the_search_of_each_shape():
    b, states, tables = flight()
    model = stress_model(b, N, base_fitting_radius=BASE_FIT, apex_fitting_radius=APEX_FIT)
    for st, t in zip(states, tables, strict=True):
        _, worst = _search_alone(model, st.shape, np.linspace(0.0, 1.0, 101),
                                 t.film_temperature_K)
        assert (t.max_tape_load, t.s_at_max_tape_load) == worst["tape_load"]
        assert (t.max_film_stress_hoop, t.s_at_max_film_stress_hoop) == worst["film_stress_hoop"]
        assert ((t.max_film_stress_meridional, t.s_at_max_film_stress_meridional)
                == worst["film_stress_meridional"])


def _row_maximum_alone(shape, row):
    """The largest value of one state row from the roots of its own derivative."""
    one = BPoly(shape.polynomials.c[:, :, row], shape.polynomials.x)
    slope = PPoly.from_bernstein_basis(one.derivative())
    t = np.concatenate(([0.0, 1.0], slope.roots(extrapolate=False)))
    t = t[np.isfinite(t)]
    v = evaluate(shape.polynomials, np.vstack((shape.states, shape.design_radius[None, :])),
                 t)[row]
    i = int(np.argmax(v))
    return float(t[i]), float(v[i])


def test_row_maxima_of_several_shapes_are_each_shapes_own():
    b, _, _ = flight()
    # Fresh shapes (nothing cached), the design among them.
    shapes = [st.shape for st in ascent_states(b, ALTITUDES)]
    for row in (1, 2):
        got = row_maxima(shapes, row)
        assert got == [_row_maximum_alone(sh, row) for sh in shapes]
        assert [sh.row_maximum(row) for sh in shapes] == got  # kept on the shapes

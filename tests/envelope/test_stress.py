"""Tape and film stress as built (docs/stress.md, SPEC section 13).

Every expected value here is computed in the test from the table's own
geometry columns (Q, r, r_d, theta, pressure, thickness) by the formulas of
the SPEC, or taken from an analytic limit; never from the stress module.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from envelope.build import EnvelopeBuild
from envelope.check import DesignCriteria, design_figures
from envelope.errors import InputError
from envelope.film import FilmTable
from envelope.loads import load_table, load_tables
from envelope.lobe import lobe_radius
from envelope.sizing import ascent_states, size_balloon
from envelope.stress import film_share, film_stress_hoop, stress_model
from tests.shapes import (
    ALTITUDES,
    APEX_FIT,
    BASE_FIT,
    FILM,
    FILM_TABLE,
    STIFFNESS,
    STRENGTH,
    N,
)
from tests.shapes import stress_flight as flight

TAPE = 0.006                    # kg/m
RHO = 920.0                     # kg/m^3
EA, TABLE = STIFFNESS, FILM_TABLE
G = 9.80665


def _thickness(t, b):
    layers = np.where(t.s > b.meridian_length - 25.0, 3,
                      np.where(t.s > b.meridian_length - 45.0, 2, 1))
    return layers * FILM / RHO


def _outside(t, shape, b):
    """Where the gore is not trimmed at a fitting: its design radius reaches the fitting's."""
    r_d = N * t.gore_width / (2 * math.pi)
    below = t.s <= b.design.s_at_r_max * b.length_scale
    return np.where(below, r_d >= BASE_FIT, r_d >= APEX_FIT) & (r_d > 0) & (t.r > 0)


def test_tapes_and_film_share_the_whole_meridional_force():
    """N*F + c*t*sigma_m = T = 2*pi*Q*L at every station of every shape, to 1e-9."""
    b, states, tables = flight()
    for t, st in zip(tables, states, strict=True):
        ok = _outside(t, st.shape, b)
        ring = 2.0 * math.pi * t.Q
        c = N * t.gore_width  # arc-width gores: the film around the ring, as cut
        total = N * t.tape_load[ok] + c[ok] * _thickness(t, b)[ok] * t.film_stress_meridional[ok]
        np.testing.assert_allclose(total, ring[ok], rtol=1e-9)
        # Strain compatibility: the tape and the film stretch alike.
        np.testing.assert_allclose(t.tape_load[ok] / EA,
                                   t.film_stress_meridional[ok] / t.film_modulus, rtol=1e-9)
        assert np.isnan(t.film_stress_meridional[~ok]).all()
        assert np.isfinite(t.tape_load).all()


def test_without_tapes_the_film_carries_todays_figure():
    """No tapes: sigma_m = Q*L/(r*t) on the float shape (r = r_d), to 1e-12; no hoop stress."""
    b, states, tables = flight(tapes=False)
    t = tables[-1]
    assert t.tau == 1.0 and t.tape_load is None and t.tape_safety_factor is None
    ok = _outside(t, b.design, b)
    today = t.Q[ok] / (t.r[ok] * _thickness(t, b)[ok])
    np.testing.assert_allclose(t.film_stress_meridional[ok], today, rtol=1e-12)
    for t, st in zip(tables, states, strict=True):
        ok = _outside(t, st.shape, b)
        # Below float the film is the width it was cut to, 2*pi*r_d around the ring.
        r_d = N * t.gore_width / (2.0 * math.pi)
        np.testing.assert_allclose(t.film_stress_meridional[ok],
                                   t.Q[ok] / (r_d[ok] * _thickness(t, b)[ok]), rtol=1e-12)
        assert (t.film_stress_hoop[ok] == 0.0).all()


def test_infinitely_stiff_tapes_carry_todays_tape_load():
    """EA_t -> infinity: the tapes carry T/N (the tendon load), the film nothing meridionally."""
    b, states, tables = flight(stiffness=1e30)
    for t in tables:
        np.testing.assert_allclose(t.tape_load, t.tendon_load, rtol=1e-12)
        ok = np.isfinite(t.film_stress_meridional)
        assert np.all(t.film_stress_meridional[ok] < 1e-12 * np.nanmax(t.tendon_load))
    assert film_share(np.ones(2), np.ones(2), 1e9, N, math.inf).tolist() == [0.0, 0.0]
    assert film_share(np.ones(2), np.ones(2), 1e9, 0, EA).tolist() == [1.0, 1.0]


def test_the_share_follows_the_stiffnesses():
    """phi = E*t*c/(N*EA + E*t*c), from the table's columns."""
    b, states, tables = flight()
    t = tables[0]
    ok = np.isfinite(t.film_stress_meridional)
    film = t.film_modulus * _thickness(t, b) * N * t.gore_width
    phi = film / (N * EA + film)
    np.testing.assert_allclose(t.tape_load, (1 - phi) * 2 * math.pi * t.Q / N, rtol=1e-12)
    np.testing.assert_allclose(t.film_stress_meridional[ok],
                               phi[ok] * 2 * math.pi * t.Q[ok] / (N * t.gore_width[ok]
                                                                  * _thickness(t, b)[ok]),
                               rtol=1e-12)


def test_arc_width_stiff_film_lobe_is_the_surface():
    """Arc-width gore, inextensible film, float shape: R_n = r/cos(theta) to 1e-6."""
    b, _, _ = flight()
    d = b.design
    p = d.sample(np.linspace(0.05, 0.95, 181) * d.length)
    lam = b.length_scale
    r, theta = p.r * lam, p.theta
    width = 2.0 * math.pi * p.r_design * lam / N
    for modulus in (1e30, math.inf):
        got = lobe_radius(r, theta, width, N, np.full(r.shape, 10.0), modulus,
                          np.full(r.shape, FILM / RHO))
        np.testing.assert_allclose(got, r / np.cos(theta), rtol=1e-6)


def test_the_lobe_solves_its_own_geometry():
    """The returned R_n spans the chord and uses exactly the film it has (docs/stress.md)."""
    b, states, tables = flight()
    beta = math.pi / N
    rng = np.random.default_rng(7)
    r = rng.uniform(1.0, 60.0, 200)
    theta = rng.uniform(-1.5, 1.4, 200)
    width = 2 * beta * r * rng.uniform(1.0, 2.0, 200)  # up to twice the arc: some fold
    load = rng.uniform(0.0, 20.0, 200)
    E, t = 4e8, FILM / RHO
    rn = lobe_radius(r, theta, width, N, load, E, np.full(200, t))
    chord = 2 * r * math.sin(beta)
    surface = 2 * (r / np.cos(theta)) * np.arcsin(math.sin(beta) * np.cos(theta))
    free = surface + width * (1 + load * rn / (E * t)) - 2 * beta * r
    folded = free >= math.pi * chord / 2 * (1 - 1e-12)
    alpha = np.arcsin(np.clip(chord / (2 * rn), -1, 1))
    np.testing.assert_allclose((2 * rn * alpha)[~folded], free[~folded], rtol=1e-9)
    np.testing.assert_allclose(rn[folded], chord[folded] / 2, rtol=1e-12)
    assert folded.any() and (~folded).any()


@pytest.mark.parametrize(("table", "factor"), [
    (TABLE, 1.0),
    # A film 100x stiffer than polyethylene: the stretch no longer shapes the lobes and
    # the flat chord-width panel, which can only bulge by stretching, carries far more.
    (FilmTable(((190.0, 1.0e11, 4.0e7), (300.0, 2.0e10, 1.5e7))), 3.0),
])
def test_chord_width_gores_carry_more_hoop_stress(table, factor):
    """Chord-width panels hold less film than the arc: larger hoop stress at every station."""
    _, _, arc = flight(table=table)
    _, _, chord = flight(width="chord", table=table)
    t_a, t_c = arc[-1], chord[-1]  # the float shape
    ok = np.isfinite(t_a.film_stress_hoop) & (t_a.film_stress_hoop > 0)
    assert ok.sum() > 50
    assert np.all(t_c.film_stress_hoop[ok] > t_a.film_stress_hoop[ok])
    assert t_c.max_film_stress_hoop > factor * t_a.max_film_stress_hoop


def test_slack_film_carries_no_hoop_stress():
    """q <= 0 (below the zero-pressure level at launch): sigma_h = 0; q from the columns."""
    b, states, tables = flight()
    t = tables[0]  # launch
    ok = _outside(t, states[0].shape, b)
    th = np.radians(t.theta_deg)
    weight = G * (2 * math.pi * (N * t.gore_width / (2 * math.pi)) * _thickness(t, b) * RHO
                  + N * TAPE)
    q = t.pressure + weight * np.sin(th) / (2 * math.pi * np.where(t.r > 0, t.r, 1.0))
    slack = ok & (q <= 0)
    assert slack.sum() > 10
    assert (t.film_stress_hoop[slack] == 0.0).all()
    assert (t.film_stress_hoop[ok & (q > 0)] > 0.0).all()
    assert film_stress_hoop(np.array([-1.0, 0.0]), np.zeros(2), np.ones(2), np.ones(2)).tolist() \
        == [0.0, 0.0]


def _temperature_1976(z: float) -> float:
    """Kinetic temperature of the 1976 standard below 51 km, from its layer table."""
    h = 6_356_766.0 * z / (6_356_766.0 + z)  # geopotential height
    for base, top, t0, lapse in ((0, 11e3, 288.15, -6.5e-3), (11e3, 20e3, 216.65, 0.0),
                                 (20e3, 32e3, 216.65, 1e-3), (32e3, 47e3, 228.65, 2.8e-3),
                                 (47e3, 51e3, 270.65, 0.0)):
        if h <= top:
            return t0 + lapse * (h - base)
    raise AssertionError("above the layers of this check")


def test_film_temperature_is_the_air_temperature():
    _, _, tables = flight()
    for t, h in zip(tables, ALTITUDES, strict=True):
        assert t.film_temperature_K == pytest.approx(_temperature_1976(h), abs=0.01)
        assert (t.film_temperature == t.film_temperature_K).all()
        assert t.film_strength == pytest.approx(np.interp(t.film_temperature_K, (190, 300),
                                                          (4e7, 1.5e7)), rel=1e-12)


def test_a_flight_can_bring_its_own_film_temperature():
    b, states, _ = flight()
    kw = dict(n_tendons=N, stations=11, base_fitting_radius=BASE_FIT, apex_fitting_radius=APEX_FIT)
    given = {h: 250.0 for h in ALTITUDES}
    for source in (given, lambda h: 250.0):
        for t in load_tables(b, states, film_temperature=source, **kw):
            assert t.film_temperature_K == 250.0
    with pytest.raises(InputError, match="film_temperature has no value for altitude 9000 m"):
        load_tables(b, states, film_temperature={0.0: 250.0}, **kw)


def test_a_table_that_does_not_span_the_flight_names_the_range_it_needs():
    narrow = FilmTable(((230.0, 5e8, 3e7), (300.0, 2e8, 1.5e7)))
    build = EnvelopeBuild(film_table=narrow)
    b = size_balloon(2500.0, FILM, float_altitude=37200.0, build=build)
    states = ascent_states(b, (0.0, 12000.0, 37200.0))
    with pytest.raises(InputError) as err:
        load_tables(b, states, n_tendons=N, stations=11)
    assert err.value.key == "film_table"
    assert "film_table spans [230, 300] K" in str(err.value)
    assert "[216.65, 288.15] K" in str(err.value)


@pytest.mark.parametrize(("rows", "where"), [
    (((250.0, 1e9, 3e7), (240.0, 1e9, 3e7)), "film_table[1].temperature"),
    (((250.0, 1e9, 3e7), (250.0, 1e9, 3e7)), "film_table[1].temperature"),
    (((250.0, 0.0, 3e7),), "film_table[0].modulus"),
    (((250.0, 1e9, -3e7),), "film_table[0].strength"),
    (((-1.0, 1e9, 3e7),), "film_table[0].temperature"),
    (((250.0, float("nan"), 3e7),), "film_table[0].modulus"),
    (((250.0, 1e9),), "film_table[0]"),
    ((), "film_table"),
])
def test_bad_film_tables_name_the_row(rows, where):
    with pytest.raises(InputError) as err:
        FilmTable(rows)
    assert err.value.key == where
    assert str(err.value).startswith(where)


def test_one_row_is_a_constant_and_rows_interpolate_linearly():
    one = FilmTable(((250.0, 1e9, 3e7),))
    assert one.modulus(150.0) == one.modulus(350.0) == 1e9
    assert TABLE.strength(245.0) == pytest.approx(4e7 + (245 - 190) / 110 * (1.5e7 - 4e7))
    with pytest.raises(InputError, match="needs"):
        TABLE.modulus(180.0)


def test_without_stiffness_each_figure_is_conservative_and_says_so():
    b, states, stiff = flight()
    _, _, none = flight(stiffness=None)
    for a, c in zip(stiff, none, strict=True):
        np.testing.assert_allclose(c.tape_load, c.tendon_load, rtol=1e-15)  # tapes carry all
        ok = np.isfinite(c.film_stress_meridional)
        r_d = N * c.gore_width / (2 * math.pi)
        np.testing.assert_allclose(c.film_stress_meridional[ok],
                                   c.Q[ok] / (r_d[ok] * _thickness(c, b)[ok]), rtol=1e-12)
        assert np.all(c.film_stress_hoop[ok] >= a.film_stress_hoop[ok])
        assert np.all(c.tape_load >= a.tape_load)
        assert c.stress_assumptions and "no tape stiffness" in c.stress_assumptions[0]
        assert a.stress_assumptions == ()


def _fitting_ends(shape, lam):
    """t = s/l where the design radius meets a fitting radius (brentq on sign changes of a
    dense sample), each with a neighbour either side 1e-11 away: the ends of the film's
    domain, where the gores are trimmed."""
    u = np.linspace(0.0, 1.0, 20_001)
    r = shape.sample(u * shape.length).r * lam
    t_eq = shape.s_at_r_max / shape.length
    out = []
    for fit, side in ((BASE_FIT, u <= t_eq), (APEX_FIT, u > t_eq)):
        g = np.where(side, r - fit, np.nan)
        for i in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
            root = brentq(lambda x, f=fit: shape.sample(np.array([x * shape.length])).r[0]
                          * lam - f, u[i], u[i + 1], xtol=1e-15)
            out += [root - 1e-11, root, root + 1e-11]
    return np.array(out)


@pytest.mark.slow
def test_the_worst_film_safety_factor_is_where_dense_sampling_finds_it():
    """Over the whole flight: the search agrees with 400001 samples of every shape (and the
    ends of the film's domain at the fittings, found independently)."""
    b, states, tables = flight()
    model = stress_model(b, N, base_fitting_radius=BASE_FIT, apex_fitting_radius=APEX_FIT)
    best = (math.inf, None, None)
    for t, st in zip(tables, states, strict=True):
        u = np.sort(np.concatenate((np.linspace(0.0, 1.0, 400_001),
                                    _fitting_ends(b.design, b.length_scale))))
        at = model.at(st.shape, u, t.film_temperature_K)
        sf = t.film_strength / np.fmax(at.film_stress_meridional, at.film_stress_hoop)
        i = int(np.nanargmin(sf))
        # Never worse than the samples beyond rounding: the search steps 1e-12 of the
        # meridian into the domain at a fitting, the test's end points 1e-11 or less.
        assert t.min_film_safety_factor <= sf[i] * (1 + 1e-9)
        assert t.min_film_safety_factor == pytest.approx(sf[i], rel=1e-6)
        assert t.s_at_min_film_safety_factor == pytest.approx(u[i] * b.meridian_length,
                                                              abs=1e-3 * b.meridian_length)
        if sf[i] < best[0]:
            best = (sf[i], st.altitude, u[i] * b.meridian_length)
    fig = design_figures(b, tables)
    assert fig["min_film_safety_factor"] == pytest.approx(best[0], rel=1e-6)
    assert fig["min_film_safety_factor_altitude_m"] == best[1]
    assert fig["min_film_safety_factor_s_m"] == pytest.approx(best[2],
                                                              abs=1e-3 * b.meridian_length)


def test_the_largest_stresses_are_no_smaller_than_any_station():
    _, _, tables = flight()
    for t in tables:
        assert t.max_film_stress_meridional >= np.nanmax(t.film_stress_meridional)
        assert t.max_film_stress_hoop >= np.nanmax(t.film_stress_hoop)
        assert t.max_tape_load >= t.tape_load.max()
        assert t.min_tape_safety_factor == pytest.approx(STRENGTH / t.max_tape_load)
        np.testing.assert_allclose(t.tape_safety_factor * t.tape_load, STRENGTH, rtol=1e-14)
        ok = np.isfinite(t.film_stress_meridional)
        np.testing.assert_allclose(
            t.film_safety_factor[ok] * np.maximum(t.film_stress_meridional,
                                                  t.film_stress_hoop)[ok],
            t.film_strength, rtol=1e-14)


def test_design_check_passes_and_fails_on_the_worst_values():
    b, states, tables = flight()
    fig = design_figures(b, tables)
    tape = fig["min_tape_safety_factor"]
    assert tape == min(t.min_tape_safety_factor for t in tables)
    assert fig["max_film_stress_hoop_Pa"] == max(t.max_film_stress_hoop for t in tables)
    assert fig["max_film_stress_meridional_Pa"] == max(t.max_film_stress_meridional
                                                       for t in tables)
    assert fig["design_check"] == {} and fig["design_check_pass"] is True
    ok = design_figures(b, tables, DesignCriteria(tape_safety_factor=min(tape, 100.0) * 0.99,
                                                  film_safety_factor=1.0))
    assert ok["design_check_pass"] is True
    bad = design_figures(b, tables, DesignCriteria(tape_safety_factor=tape * 1.01,
                                                   film_safety_factor=1.0))
    assert bad["design_check_pass"] is False
    row = bad["design_check"]["tape_safety_factor"]
    assert row["pass"] is False and row["value"] == tape
    assert row["altitude_m"] == fig["min_tape_safety_factor_altitude_m"]
    assert row["s_m"] == fig["min_tape_safety_factor_s_m"]
    with pytest.raises(InputError, match="tape_safety_factor"):
        DesignCriteria(tape_safety_factor=0.5)


def test_a_stiffness_must_be_positive():
    """In the class's own words (the application names the mission key tapes.stiffness)."""
    with pytest.raises(InputError, match="tape_stiffness") as info:
        EnvelopeBuild(tape_linear_density=TAPE, n_tapes=N, tape_stiffness=0.0)
    assert info.value.key == "tape_stiffness"


def test_a_design_shape_without_altitude_needs_a_temperature():
    b = size_balloon(2500.0, FILM, specific_buoyancy=0.04916,
                     build=EnvelopeBuild(film_table=TABLE))
    with pytest.raises(InputError, match="film temperature needs an altitude"):
        load_table(b, n_tendons=N, stations=11)
    t = load_table(b, n_tendons=N, stations=11, film_temperature=220.0)
    assert t.film_temperature_K == 220.0

"""Load tables: tendon loads, pressure and gore width by station, in SI.

What they hold: docs/outputs.md#load-tables; the SI conversions: docs/dimensional.md.

One :class:`LoadTable` holds one shape (the design shape at float or an ascent
shape) sampled at evenly spaced stations of arc length from the base (s = 0)
to the apex (s = l), and its summary figures. With the payload weight ``L``,
``lambda = (L/b_d)**(1/3)`` and ``N`` tendons (one per gore seam):

- meridional tension per radian of azimuth ``Q*L`` (N/rad);
- load on each tendon ``2*pi*Q*L/N`` (N), assuming the tendons carry all of
  the meridional load;
- differential pressure ``tau*b_d*lambda*(z + a)`` (Pa, z nondimensional):
  zero at the zero-pressure level, negative below it (the published model);
- finished gore width ``2*pi*r_d/N`` (m): the arc width of the design gore at
  that arc length (the same for every shape of one balloon).

By the base boundary condition ``Q*cos(theta0) = 1/(2*pi)`` the vertical
force of all tendons at the base, ``N * load * cos(theta0)``, is the payload
weight; the table reports it as a check.

With an envelope build (caps, tapes, the film table; docs/model.md#caps-and-tapes) the
table adds by station the tape's own load, the film thickness, the film's meridional
and hoop stresses, its temperature and both safety factors (:mod:`envelope.stress`,
docs/stress.md), and their worst values along the shape.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .atmosphere import ALTITUDE_MAX, G0
from .errors import InputError
from .film import FilmTemperature, film_temperatures
from .load_result import BUILD_FIELDS, COLUMN_FIELDS, LoadTable
from .shape import Shape, ShapeSample, row_maxima
from .sizing import AscentState, SizedBalloon
from .stress import StationStress, StressModel, Worst, stress_model
from .validate import check_int, check_real


def _check_shape_of(balloon: SizedBalloon, shape: Shape) -> None:
    d = balloon.design
    if not isinstance(shape, Shape):
        raise InputError(f"shape must be a Shape, got {type(shape).__name__}")
    if not (math.isclose(shape.sigma, d.sigma, rel_tol=1e-12, abs_tol=1e-15)
            and math.isclose(shape.length, d.length, rel_tol=1e-12)):
        raise InputError(
            f"the shape (Sigma = {shape.sigma:.6g}, l = {shape.length:.6g}) is not a shape of "
            f"this balloon (Sigma = {d.sigma:.6g}, l = {d.length:.6g})")


def _max_on_polynomial(shape: Shape, s_table: np.ndarray, q_table: np.ndarray) -> tuple[
        float, float]:
    """Largest Q along the meridian and its arc length (nondimensional).

    The maximum on the solution polynomial (:meth:`Shape.row_maximum`) unless
    the table's best station is as high to the solve's tolerance: Q is flat
    toward the apex (``dQ/ds = Lam*r*cos(theta)`` vanishes with r), where the
    last interval's polynomial may rise above the stored apex value by the
    continuity residual a few millimetres before the apex.
    """
    t_best, q_best = shape.row_maximum(1)
    i = int(np.argmax(q_table))
    if q_best - float(q_table[i]) <= _SAME_MAXIMUM * abs(q_best):
        return float(q_table[i]), float(s_table[i])
    return q_best, t_best * shape.length


#: Relative difference below which the table's largest Q is the maximum: far
#: above rounding (the apex bump is 3e-16), far below any real rise between stations.
_SAME_MAXIMUM = 1e-12


def _build_fields(model: StressModel, stress: StationStress, worst: dict[str, Worst | None],
                  temperature: float | None, envelope_weight: float,
                  columns: bool = True) -> dict[str, Any]:
    """The LoadTable fields of the envelope as built, from the stations' stress and the worst
    (without ``columns``, its scalars only)."""
    b = model.build
    out: dict[str, Any] = {"film_thickness": stress.thickness, "envelope_weight": envelope_weight,
                           "stress_assumptions": model.assumptions}
    if columns:
        out |= model.fields(stress, temperature)
    top = worst["tape_load"]
    if stress.tape_load is not None and top is not None:
        out |= {"max_tape_load": top.value, "s_at_max_tape_load": top.s}
        if b.tape_strength is not None:
            out |= {"tape_strength": b.tape_strength,
                    "min_tape_safety_factor": b.tape_strength / top.value,
                    "s_at_min_tape_safety_factor": top.s}
    table = b.film_table
    if table is not None and temperature is not None:
        strength = model.film_strength(temperature)
        if columns:
            out["film_temperature"] = np.full(stress.s.size, temperature)
        out |= {"film_temperature_K": temperature, "film_modulus": model.film_modulus(temperature),
                "film_strength": strength}
        m, h = worst["film_stress_meridional"], worst["film_stress_hoop"]
        if m is not None and h is not None:
            big = m if m.value >= h.value else h
            out |= {"max_film_stress_meridional": m.value,
                    "s_at_max_film_stress_meridional": m.s,
                    "max_film_stress_hoop": h.value, "s_at_max_film_stress_hoop": h.s,
                    "min_film_safety_factor": strength / big.value,
                    "s_at_min_film_safety_factor": big.s}
    return out


def load_table(
    balloon: SizedBalloon,
    shape: Shape | None = None,
    *,
    n_tendons: int,
    stations: int = 101,
    altitude: float | None = None,
    base_fitting_radius: float = 0.0,
    apex_fitting_radius: float = 0.0,
    width: str = "arc",
    film_temperature: float | None = None,
    model: StressModel | None = None,
) -> LoadTable:
    """Tabulate the loads on one shape of ``balloon`` at evenly spaced stations.

    Parameters
    ----------
    balloon : SizedBalloon
        The sized balloon (gives L, lambda, b_d and the film weight).
    shape : Shape, optional
        The design shape (default) or an ascent shape of this balloon.
    n_tendons : int
        Number of tendons N, one per gore seam, >= 3.
    stations : int
        Number of stations from the base to the apex (both included), >= 3.
    altitude : float, optional
        Altitude of the shape, m, in [0, 86000]; recorded, and the film
        temperature's altitude (the float altitude when None).
    base_fitting_radius, apex_fitting_radius : float
        m, >= 0: the film stresses are given only where r reaches them (below
        and above the largest radius); with a build only.
    width : {"arc", "chord"}
        How the gores are cut (the film width between the tapes); with a build only.
    film_temperature : float, optional
        K; by default the 1976 atmosphere's air temperature at ``altitude``
        (:func:`envelope.film.film_temperatures`). Used with a film table only.
    model : StressModel, optional
        The balloon's stress model with these fittings and width, when the caller
        holds one already (:func:`load_tables` makes one for all its shapes).

    Returns
    -------
    LoadTable

    Raises
    ------
    InputError
        ``n_tendons`` or ``stations`` not a whole number >= 3, a bad altitude,
        a shape that does not belong to ``balloon``, or a film temperature the
        build's film table does not span (key ``film_table``).
    """
    n = check_int("n_tendons", n_tendons, 3)
    m = check_int("stations", stations, 3)
    if not isinstance(balloon, SizedBalloon):
        raise InputError(f"balloon must be a SizedBalloon, got {type(balloon).__name__}")
    altitude = _checked_altitude(altitude)
    fits = _checked_fits(base_fitting_radius, apex_fitting_radius)
    shape = balloon.design if shape is None else shape
    _check_shape_of(balloon, shape)
    t_stations = np.linspace(0.0, 1.0, m)
    # The gore width is that of the design gore (what is cut) at the same arc
    # length, from the design solution itself.
    if model is None:
        model = stress_model(balloon, n, width=width, base_fitting_radius=fits[0],
                             apex_fitting_radius=fits[1])
    if model is None:
        return _table(balloon, shape, n, t_stations, altitude)
    temperature = _film_temperature(model, balloon, altitude, film_temperature)
    searched = model.worst(shape, t_stations, temperature)
    return _table(balloon, shape, n, t_stations, altitude, model, temperature, searched)


def _checked_altitude(altitude: float | None) -> float | None:
    return None if altitude is None else check_real("altitude", altitude, 0.0, ALTITUDE_MAX,
                                                    unit="m")


def _checked_fits(base: float, apex: float) -> tuple[float, float]:
    return (check_real("base_fitting_radius", base, 0.0, math.inf, unit="m"),
            check_real("apex_fitting_radius", apex, 0.0, math.inf, unit="m"))


def _film_temperature(model: StressModel, balloon: SizedBalloon, altitude: float | None,
                      film_temperature: float | None) -> float | None:
    """The film's temperature on a shape at ``altitude`` (K; None without a film table),
    checked against the film table's span."""
    if not model.has_film:
        return None
    temperature = (film_temperatures([altitude], float_altitude=balloon.float_altitude)[0]
                   if film_temperature is None else
                   check_real("film_temperature", film_temperature, 0.0, math.inf,
                              low_open=True, unit="K"))
    assert model.build.film_table is not None  # has_film says so
    model.build.film_table.check_span([temperature])
    return temperature


def _stations(balloon: SizedBalloon, shape: Shape, t_stations: np.ndarray,
              model: StressModel | None, temperature: float | None,
              searched: tuple[StationStress, dict[str, Worst | None]] | None,
              columns: bool = True) -> tuple[ShapeSample, dict[str, Any]]:
    """The shape at the stations and the LoadTable fields of the envelope as built (empty
    without a build; without ``columns`` its scalars only)."""
    if model is None or searched is None:
        return shape.sample_normalised(t_stations), {}
    stress, worst = searched
    return stress.sample, _build_fields(model, stress, worst, temperature,
                                        balloon.envelope_mass * G0, columns)


def _table(balloon: SizedBalloon, shape: Shape, n: int, t_stations: np.ndarray,
           altitude: float | None, model: StressModel | None = None,
           temperature: float | None = None,
           searched: tuple[StationStress, dict[str, Worst | None]] | None = None) -> LoadTable:
    """The LoadTable of a checked shape; ``searched`` is the model's
    :meth:`~envelope.stress.StressModel.worst` of it at ``t_stations`` (with a build)."""
    si = balloon.scales
    p, build = _stations(balloon, shape, t_stations, model, temperature, searched)
    if model is not None and searched is not None:
        r_d = p.r_design  # the design solution's own radius (StressModel.at)
    else:
        r_d = p.r if shape is balloon.design else balloon.design.sample(p.s).r
    z = p.z.copy()
    z[0] = 0.0  # the base is the origin by the boundary condition (not 1e-22)
    per_tendon = si.per_tendon(n)
    q_max, s_max = _max_on_polynomial(shape, p.s, p.Q)
    z_max = float(shape.values_at(np.array([s_max]) / shape.length, design_radius=False)[3, 0])
    theta0 = shape.theta0
    load_base = per_tendon * shape.tension_base
    tau, a = float(shape.tau), float(shape.a)
    state = AscentState(altitude, shape, balloon)  # the SI figures of the shape
    design_area = si.area(shape.design_area)
    s_m = si.length(p.s)
    return LoadTable(
        altitude=altitude, sigma=float(shape.sigma), tau=tau, n_tendons=n,
        s=s_m, r=si.length(np.maximum(p.r, 0.0)), z=si.length(z),
        theta_deg=np.degrees(p.theta), Q=si.force(p.Q), tendon_load=si.tendon_load(p.Q, n),
        pressure=si.pressure(tau, z, a),
        gore_width=2.0 * math.pi * np.maximum(r_d, 0.0) * si.length_scale / n,
        payload_weight=si.weight, length_scale=si.length_scale,
        specific_buoyancy=si.specific_buoyancy, theta0_deg=math.degrees(theta0), a=a,
        zero_pressure_level=state.zero_pressure_level,
        length=si.length(shape.length), height=state.height, diameter=state.diameter,
        cross_section=state.cross_section, volume=state.volume, area=si.area(shape.area),
        design_area=design_area, gross_lift=tau * si.specific_buoyancy * state.volume,
        film_weight=balloon.areal_density * G0 * design_area, apex_pressure=state.apex_pressure,
        tendon_load_base=load_base, tendon_load_apex=per_tendon * shape.tension_apex,
        tendon_load_max=per_tendon * q_max, s_at_max=si.length(s_max),
        z_at_max=si.length(z_max), base_vertical_force=n * load_base * math.cos(theta0),
        **build,
    )


def load_tables(
    balloon: SizedBalloon,
    states: Sequence[AscentState],
    *,
    n_tendons: int,
    stations: int = 101,
    base_fitting_radius: float = 0.0,
    apex_fitting_radius: float = 0.0,
    width: str = "arc",
    film_temperature: FilmTemperature | None = None,
) -> tuple[LoadTable, ...]:
    """One :class:`LoadTable` per ascent state, in the order given.

    Parameters
    ----------
    balloon : SizedBalloon
        The balloon the states were solved for.
    states : sequence of AscentState
        From :func:`envelope.sizing.ascent_states`.
    n_tendons, stations : int
        As for :func:`load_table`.
    base_fitting_radius, apex_fitting_radius, width : float, float, str
        As for :func:`load_table`.
    film_temperature : callable or mapping, optional
        The flight's film temperature by altitude (m -> K), e.g. from a flight
        simulation; by default the 1976 atmosphere's air temperature.

    Raises
    ------
    InputError
        As for :func:`load_table`, or a state of another balloon; a film table
        that does not span the flight's film temperatures names ``film_table``
        and the range the flight needs.
    """
    checked = _searched(balloon, states, n_tendons, stations, base_fitting_radius,
                        apex_fitting_radius, width, film_temperature)
    if checked is None:
        return ()
    n, t_stations, model, shapes, altitudes, temps, searched = checked
    # The largest tension and radius of every shape together (the same values as one
    # shape at a time).
    row_maxima(shapes, 1)
    row_maxima(shapes, 2)
    return tuple(_table(balloon, sh, n, t_stations, h, model, temp, found)
                 for sh, h, temp, found in zip(shapes, altitudes, temps, searched,
                                               strict=True))


#: What :func:`_searched` gives: n_tendons, the stations (s/l), the stress model, the shapes,
#: their altitudes and film temperatures, and each shape's stress search (None without a build).
Searched = tuple[int, np.ndarray, StressModel | None, list[Shape], list[float | None],
                 list[float | None], list[tuple[StationStress, dict[str, Worst | None]] | None]]


def _searched(balloon: SizedBalloon, states: Sequence[AscentState], n_tendons: int,
              stations: int, base_fitting_radius: float, apex_fitting_radius: float,
              width: str, film_temperature: FilmTemperature | None) -> Searched | None:
    """The checks of :func:`load_tables` and the stress search of all the states' shapes
    (None for no states)."""
    n = check_int("n_tendons", n_tendons, 3)
    m = check_int("stations", stations, 3)
    for i, st in enumerate(states):
        if not isinstance(st, AscentState):
            raise InputError(f"states[{i}] must be an AscentState, got {type(st).__name__}")
        if st.balloon is not balloon and (st.balloon.weight != balloon.weight or
                                          st.balloon.specific_buoyancy
                                          != balloon.specific_buoyancy):
            raise InputError(f"states[{i}] (altitude {st.altitude:g} m) is of another balloon")
    temps: list[float | None] = [None] * len(states)
    table = balloon.build.film_table if balloon.build is not None else None
    if table is not None:
        flight = list(film_temperatures([st.altitude for st in states],
                                        float_altitude=balloon.float_altitude,
                                        given=film_temperature))
        table.check_span(flight, "flight's film temperature")
        temps = list(flight)
    model = stress_model(balloon, n, width=width, base_fitting_radius=base_fitting_radius,
                         apex_fitting_radius=apex_fitting_radius)
    if not states:
        return None
    # What load_table checks of each shape, before any is tabulated.
    _checked_fits(base_fitting_radius, apex_fitting_radius)
    t_stations = np.linspace(0.0, 1.0, m)
    shapes = [st.shape for st in states]
    altitudes: list[float | None] = []
    shape_temps: list[float | None] = []
    for st, temp in zip(states, temps, strict=True):
        altitudes.append(_checked_altitude(st.altitude))
        _check_shape_of(balloon, st.shape)
        shape_temps.append(None if model is None else
                           _film_temperature(model, balloon, altitudes[-1], temp))
    # All shapes together: one evaluation per step of the search for every shape (the
    # same values as one shape at a time).
    searched: list[tuple[StationStress, dict[str, Worst | None]] | None] = (
        [None] * len(shapes) if model is None else
        list(model.worst_shapes(shapes, t_stations, shape_temps)))
    return n, t_stations, model, shapes, altitudes, shape_temps, searched


__all__ = ["BUILD_FIELDS", "COLUMN_FIELDS", "LoadTable", "load_table", "load_tables"]

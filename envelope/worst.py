"""The worst figures of each shape of a flight: what a trade study keeps of its load tables.

A ``balloon sweep`` row reports, of the load tables (:func:`envelope.loads.load_tables`),
only the largest tendon load and the worst tape and film figures over the flight
(:func:`envelope.check.design_figures`). :func:`worst_figures` finds them by the
same code and the same search as the tables (so the same values, to the bit),
without what only a table holds: the stations' columns, the shape's diameter and
cross-section (the largest radius), volume and areas.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from .film import FilmTemperature
from .loads import _max_on_polynomial, _searched, _stations
from .shape import row_maxima
from .sizing import AscentState, SizedBalloon

#: The scalars of the envelope as built a WorstFigures keeps (LoadTable's names).
BUILD_WORST = ("max_tape_load", "s_at_max_tape_load", "min_tape_safety_factor",
               "s_at_min_tape_safety_factor", "max_film_stress_meridional",
               "s_at_max_film_stress_meridional", "max_film_stress_hoop",
               "s_at_max_film_stress_hoop", "min_film_safety_factor",
               "s_at_min_film_safety_factor")


@dataclass(frozen=True)
class WorstFigures:
    """One shape's worst figures along its meridian, SI: those of its LoadTable.

    Attributes
    ----------
    altitude : float or None
        m.
    tendon_load_max, s_at_max : float
        The largest load on each tendon (N) and its arc length (m).
    max_tape_load, s_at_max_tape_load : float or None
        With tapes: N, m.
    min_tape_safety_factor, s_at_min_tape_safety_factor : float or None
        With tapes and a tape strength: the factor, m.
    max_film_stress_meridional, s_at_max_film_stress_meridional : float or None
    max_film_stress_hoop, s_at_max_film_stress_hoop : float or None
    min_film_safety_factor, s_at_min_film_safety_factor : float or None
        With a film table: Pa and m, the factor and m.
    stress_assumptions : tuple of str
        What the stress figures assumed where data were missing.
    """

    altitude: float | None
    tendon_load_max: float
    s_at_max: float
    max_tape_load: float | None = None
    s_at_max_tape_load: float | None = None
    min_tape_safety_factor: float | None = None
    s_at_min_tape_safety_factor: float | None = None
    max_film_stress_meridional: float | None = None
    s_at_max_film_stress_meridional: float | None = None
    max_film_stress_hoop: float | None = None
    s_at_max_film_stress_hoop: float | None = None
    min_film_safety_factor: float | None = None
    s_at_min_film_safety_factor: float | None = None
    stress_assumptions: tuple[str, ...] = ()


def worst_figures(
    balloon: SizedBalloon,
    states: Sequence[AscentState],
    *,
    n_tendons: int,
    stations: int = 101,
    base_fitting_radius: float = 0.0,
    apex_fitting_radius: float = 0.0,
    width: str = "arc",
    film_temperature: FilmTemperature | None = None,
) -> tuple[WorstFigures, ...]:
    """The worst figures of each state's load table (:func:`envelope.loads.load_tables`,
    with the same arguments and checks), without the rest of the tables.

    Raises
    ------
    InputError
        As :func:`envelope.loads.load_tables`.
    """
    checked = _searched(balloon, states, n_tendons, stations, base_fitting_radius,
                        apex_fitting_radius, width, film_temperature)
    if checked is None:
        return ()
    n, t_stations, model, shapes, altitudes, temps, searched = checked
    row_maxima(shapes, 1)
    si = balloon.scales
    out = []
    for shape, h, temp, found in zip(shapes, altitudes, temps, searched, strict=True):
        p, build = _stations(balloon, shape, t_stations, model, temp, found, columns=False)
        q_max, s_max = _max_on_polynomial(shape, p.s, p.Q)
        out.append(WorstFigures(
            h, si.per_tendon(n) * q_max, si.length(s_max),
            **{k: build[k] for k in BUILD_WORST if k in build},
            stress_assumptions=build.get("stress_assumptions", ())))
    return tuple(out)


__all__ = ["BUILD_WORST", "WorstFigures", "worst_figures"]

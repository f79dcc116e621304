"""One mission designed, without writing a file: sizing, ascent, gores, loads, summary.

:func:`design_mission` is what ``balloon design`` (:func:`balloon.job.run_job`)
writes its files from and all a ``balloon sweep`` row needs, so a sweep row
equals the summary of a single job by construction (a row's worst figures are
found by the load tables' own code, without the tables). The checks that bound a
job (launch altitude, steps x gores) run here, before the ascent is solved.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, TypedDict, TypeVar

from balloon.mission import MISSION_KEYS, Mission
from balloon.mission_errors import mission_error, show
from envelope.build import EnvelopeBuild
from envelope.check import DesignCriteria, design_figures
from envelope.errors import InputError
from envelope.film import FilmTable, FilmTemperature
from envelope.limits import check_launch_altitude
from envelope.loads import LoadTable, load_tables
from envelope.planning import FreeLift, PerformanceChart, free_lift, performance_chart
from envelope.sizing import AscentState, SizedBalloon, ascent_states, size_balloon
from envelope.worst import WorstFigures, worst_figures
from gores import GorePattern, cut_gores
from gores.caps import cut_cap_pieces
from gores.marks import cut_tape
from gores.pattern import GoreSpan, gore_span

_T = TypeVar("_T")

#: Stations of the dense design meridian the gores are cut from.
GORE_STATIONS = 2001
#: Stations of the load tables.
LOAD_STATIONS = 101
#: Stations of the meridians revolved into meshes and USD frames (the size limit).
MESH_STATIONS = 81


#: Largest ascent steps x gores of one job. The USD stage holds a mesh of
#: MESH_STATIONS x gores points for every ascent step, and it dominates time,
#: memory and output: measured here, 500 steps x 54 gores took 31 s, 1.2 GB and
#: wrote 0.40 GB; 16 x 1000 took 24 s, 1.2 GB, 0.25 GB; 2000 x 54 took 93 s,
#: 3.8 GB, 1.56 GB (linear beyond). 30000 keeps a job near the first two.
JOB_SIZE_MAX = 30_000


def check_job_size(steps: int, gores: int, gore_key: str = "gores.count") -> None:
    """InputError naming ``ascent.steps`` and the gore key if steps x gores > JOB_SIZE_MAX."""
    if steps * gores > JOB_SIZE_MAX:
        raise InputError(
            f"ascent.steps = {steps} with {gores} gores ({gore_key}) is too large a job: "
            f"steps x gores = {steps * gores}; allowed: at most {JOB_SIZE_MAX} (the USD "
            f"animation holds one mesh of {MESH_STATIONS} x gores points per step), e.g. "
            f"ascent.steps <= {max(JOB_SIZE_MAX // gores, 2)} for {gores} gores",
            key="ascent.steps")


#: Most station marks along one gore. Each is a row of the cutting table and a few
#: outline vertices of every drawing: 3940 stations (the light example at 0.01 m
#: spacing) took 59 s, and 100 t at 0.01 m (43000 stations, 132k DXF vertices) ran
#: past 300 s. A shop marks a gore every metre or so; 5000 marks is far beyond use.
GORE_STATIONS_MAX = 5000


def check_station_count(meridian_length: float, spacing: float) -> None:
    """InputError naming ``gores.station_spacing`` if a gore would carry too many marks."""
    count = math.floor(meridian_length / spacing) + 1
    if count > GORE_STATIONS_MAX:
        raise InputError(
            f"gores.station_spacing = {spacing!r} m gives {count} station marks along a "
            f"{meridian_length:.4g} m gore; allowed: at most {GORE_STATIONS_MAX} marks, a "
            f"spacing of at least {meridian_length / (GORE_STATIONS_MAX - 1):.3g} m for this "
            "balloon", key="gores.station_spacing")


def seam_linear_density(mission: Mission, meridian_length: float) -> float:
    """kg/m of film sealed into one seam: both gores' allowances, and the cap pieces'.

    A seam holds two seam allowances of the gore film (``2*a*w_0`` per metre)
    and, where a cap lies, two of the cap film; the caps' share (``2*a*w_k*c_k``
    per seam) is spread along the whole seam, so the total is exact and only
    its place is approximate (docs/decisions.md#film-mass).
    """
    a = mission.gores.seam_allowance
    caps = sum(c.areal_density * min(c.length, meridian_length) for c in mission.caps)
    return 2.0 * a * (mission.envelope.areal_density + caps / meridian_length)


def envelope_build(mission: Mission, n_gores: int | None,
                   meridian_length: float | None = None) -> EnvelopeBuild:
    """The mission's caps, tapes, seam film and film properties; tapes and seam film only
    once the gore count (and, for the seams, the meridian length) is known."""
    env, tapes = mission.envelope, mission.tapes
    with_tapes = tapes is not None and n_gores is not None
    seams = (None if n_gores is None or meridian_length is None
             or mission.gores.seam_allowance == 0.0
             else seam_linear_density(mission, meridian_length))
    rows = tuple((r.temperature, r.modulus, r.strength) for r in env.film_table)
    return EnvelopeBuild(
        caps=tuple((c.length, c.areal_density) for c in mission.caps),
        tape_linear_density=tapes.linear_density if tapes is not None and with_tapes else None,
        tape_strength=tapes.strength if tapes is not None else None,
        n_tapes=n_gores, seam_linear_density=seams,
        film_density=env.film_density, film_table=FilmTable(rows) if rows else None,
        tape_stiffness=tapes.stiffness if tapes is not None else None)


def mission_criteria(mission: Mission) -> DesignCriteria:
    """The mission's required safety factors (none checked without ``[criteria]``)."""
    c = mission.criteria
    if c is None:
        return DesignCriteria()
    return DesignCriteria(c.tape_safety_factor, c.film_safety_factor)


def _size(mission: Mission, build: EnvelopeBuild) -> SizedBalloon:
    fl = mission.float
    return size_balloon(mission.payload.mass, mission.envelope.areal_density,
                        float_altitude=fl.altitude, gas=fl.gas, superheat=fl.superheat,
                        specific_buoyancy=fl.specific_buoyancy, build=build)


def size_mission(mission: Mission) -> SizedBalloon:
    """The sized design shape of a mission as built: caps, tapes and the seam film.

    The tapes' and the seam film's weight need the gore count, and the seam
    film the meridian length (the caps' share of it): size without them, then
    with them from that shape; a count chosen from the film width depends on
    the shape too, so cut and size again until it settles.
    """
    return size_as_built(mission, size_plain(mission))


def size_plain(mission: Mission) -> SizedBalloon:
    """The first sizing: caps, and tapes when the count is given; no seam film yet."""
    return _size(mission, envelope_build(mission, mission.gores.count))


def size_as_built(mission: Mission, balloon: SizedBalloon) -> SizedBalloon:
    """From :func:`size_plain`'s balloon, size again until the tapes' and seams' weight and
    the gore count settle (see :func:`size_mission`)."""
    n = mission.gores.count
    if mission.tapes is None and mission.gores.seam_allowance == 0.0 and n is not None:
        return balloon
    for _ in range(_COUNT_ROUNDS):
        m = n if n is not None else span_mission_gores(mission, balloon).count
        built, build = balloon.build, envelope_build(mission, m, balloon.meridian_length)
        assert built is not None  # a mission's balloon is always sized with its build
        if built.n_tapes == m and _settled(built.seam_linear_density, build.seam_linear_density):
            return balloon
        balloon = _size(mission, build)
    raise InputError(f"gores.film_width = {mission.gores.film_width:g} m: the gore count it "
                     "gives does not settle with the weight of the tapes and seams; give "
                     "gores.count", key="gores.film_width")


#: Rounds of sizing (and cutting, for the gore count from the film width) until the tapes'
#: and seams' weight settles: the seam film's cap share moves with the meridian length
#: by about 1e-3 a round, so three rounds reach 1e-9.
_COUNT_ROUNDS = 6


def _settled(was: float | None, now: float | None) -> bool:
    """The seam film's kg/m the shape was sized with is the one it gives (to 1e-10)."""
    if was is None or now is None:
        return was is now
    return abs(was - now) <= 1e-10 * now


@contextmanager
def mission_keys_named() -> Iterator[None]:
    """Re-raise an envelope/gores argument error naming the mission key instead."""
    try:
        yield
    except InputError as exc:
        mapped = mission_error(exc, MISSION_KEYS)
        if mapped is exc:
            raise
        raise mapped from None


@mission_keys_named()
def cut_mission_gores(mission: Mission, balloon: SizedBalloon) -> GorePattern:
    """The gore pattern of a mission's design shape."""
    g = mission.gores
    return cut_gores(
        balloon.meridian(stations=GORE_STATIONS), count=g.count, film_width=g.film_width,
        seam_allowance=g.seam_allowance, base_fitting_radius=g.base_fitting_radius,
        apex_fitting_radius=g.apex_fitting_radius, width=g.width,
        station_spacing=g.station_spacing, areal_density=mission.envelope.areal_density,
        apex_end_allowance=g.apex_end_allowance, base_end_allowance=g.base_end_allowance)


@mission_keys_named()
def span_mission_gores(mission: Mission, balloon: SizedBalloon) -> GoreSpan:
    """The gore count and length of a mission's design shape, without the outline.

    The same meridian and the same code (:func:`gores.pattern.gore_span`) as
    :func:`cut_mission_gores`: the count and length of its pattern, for what
    needs no more (a sweep row, the gore count the tapes' weight depends on).
    """
    g = mission.gores
    return gore_span(
        balloon.meridian(stations=GORE_STATIONS), count=g.count, film_width=g.film_width,
        seam_allowance=g.seam_allowance, base_fitting_radius=g.base_fitting_radius,
        apex_fitting_radius=g.apex_fitting_radius, width=g.width)


class FittingRadii(TypedDict):
    """The fitting radii, m, as keywords of the load tables and the film stress."""

    base_fitting_radius: float
    apex_fitting_radius: float


def fitting_radii(mission: Mission) -> FittingRadii:
    """The fitting radii as load-table keywords (film stress is reported outside them)."""
    g = mission.gores
    return FittingRadii(base_fitting_radius=g.base_fitting_radius,
                        apex_fitting_radius=g.apex_fitting_radius)


@dataclass(frozen=True)
class MissionDesign:
    """The sized balloon of a mission with its ascent, gores and loads: ``summary.json``.

    What :func:`run_job` writes its files from, and all a sweep row needs
    (``tables`` is empty for a sweep row: :func:`design_mission` with ``pattern=False``).
    """

    balloon: SizedBalloon = field(repr=False)
    lift: FreeLift
    states: tuple[AscentState, ...] = field(repr=False)
    gores: GorePattern | GoreSpan = field(repr=False)
    tables: tuple[LoadTable, ...] = field(repr=False)
    summary: Mapping[str, Any] = field(repr=False)  # read-only
    caps: tuple[GorePattern, ...] = field(default=(), repr=False)


@mission_keys_named()
def design_mission(mission: Mission, progress: Callable[[int], None] | None = None, *,
                   pattern: bool = True,
                   film_temperature: FilmTemperature | None = None) -> MissionDesign:
    """Size, solve the ascent, cut the gores and tabulate the loads of a mission (no files).

    With ``pattern=False`` (a sweep row) the gores are not cut: ``gores`` is
    their :class:`~gores.pattern.GoreSpan` (count and length, as the pattern's),
    no cap pieces are cut, and the summary leaves out the keys of the pattern's
    outline, film and cut lists; nor are the load tables made (``tables`` is
    empty): the summary's worst figures are found without them
    (:func:`envelope.worst.worst_figures`, the same values), and it leaves out
    ``max_cross_section_m2``, which needs each shape's largest radius.
    """
    if not isinstance(mission, Mission):
        raise InputError(f"mission = {show(mission)} is not a Mission; allowed: the result of "
                         "load_mission or parse_mission", key="mission")
    # Before the ascent is solved (and before the gores are cut to count them): it must be
    # able to start there (the solver's tau range counts from where the balloon becomes
    # full; distinct steps). Checked on the first sizing, then on the balloon as built.
    def checked_lift(b: SizedBalloon) -> FreeLift:
        lift = free_lift(b, mission.ascent.free_lift, mission.ascent.launch_altitude)
        check_launch_altitude(mission.ascent.launch_altitude, mission.float.altitude,
                              mission.ascent.steps, h_full=lift.full_altitude)
        return lift

    plain = size_plain(mission)
    checked_lift(plain)
    balloon = size_as_built(mission, plain)
    check_station_count(balloon.meridian_length, mission.gores.station_spacing)
    lift = checked_lift(balloon)
    gores = (cut_mission_gores if pattern else span_mission_gores)(mission, balloon)
    check_job_size(mission.ascent.steps, gores.count, "gores.film_width"
                   if mission.gores.count is None else "gores.count")
    states = ascent_states(balloon, mission.ascent_altitudes(), progress,
                           full_altitude=lift.full_altitude)
    try:
        # A sweep row reads only the worst figures of the tables: they are found as the
        # tables find them, without the rest of the tables.
        tabulate = load_tables if pattern else worst_figures
        found = tabulate(balloon, states, n_tendons=gores.count, stations=LOAD_STATIONS,
                         width=mission.gores.width, film_temperature=film_temperature,
                         **fitting_radii(mission))
    except InputError as exc:
        # A flight colder or warmer than the film table: name the mission key.
        if exc.key == "film_table":
            raise InputError(f"envelope.{exc}", key="envelope.film_table") from None
        raise
    caps = cut_mission_caps(mission, balloon, gores) if isinstance(gores, GorePattern) else ()
    summary = job_summary(mission, balloon, states, found, gores, lift, caps,
                          cross_section=pattern)
    tables = tuple(t for t in found if isinstance(t, LoadTable))
    return MissionDesign(balloon, lift, states, gores, tables,
                         MappingProxyType(summary), caps)


@mission_keys_named()
def mission_chart(mission: Mission, core: MissionDesign) -> PerformanceChart:
    """The performance chart of a designed mission (its envelope mass, launch, free lift)."""
    return performance_chart(core.balloon, envelope_mass=core.summary.get("envelope_mass_kg"),
                             launch_altitude=mission.ascent.launch_altitude,
                             free_lift=core.lift.free_lift)


@mission_keys_named()
def cut_mission_caps(mission: Mission, balloon: SizedBalloon,
                     gores: GorePattern) -> tuple[GorePattern, ...]:
    """The cap piece patterns of a mission's caps (empty without caps)."""
    if not mission.caps:
        return ()
    return cut_cap_pieces(balloon.meridian(stations=GORE_STATIONS), gores,
                          [(c.length, c.areal_density) for c in mission.caps])


def _pattern_keys(gores: GorePattern) -> dict[str, Any]:
    """The summary keys of the cut pattern's outline and film."""
    return {
        "gore_max_width_m": gores.max_finished_width,
        "gore_cut_width_m": gores.cut_width,
        "gore_film_area_m2": gores.total_cut_area,
        "gore_film_mass_kg": gores.film_mass,
        "gore_edge_length_m": gores.edge_length,
        "gore_cut_length_m": gores.cut_length,
        "film_roll_length_m": gores.roll_length,
        "film_waste_m2": gores.waste_area,
        "film_waste_fraction": gores.waste_fraction,
    }


def job_summary(mission: Mission, balloon: SizedBalloon, states: tuple[AscentState, ...],
                tables: Sequence[LoadTable | WorstFigures], gores: GorePattern | GoreSpan,
                lift: FreeLift | None = None, caps: tuple[GorePattern, ...] = (), *,
                cross_section: bool = True) -> dict[str, Any]:
    """The ``summary.json`` object (docs/outputs.md#summary-json keys first, SI units).

    ``tables`` are the load tables or their worst figures (all a sweep row reads);
    without ``cross_section`` the summary leaves out ``max_cross_section_m2``.
    """
    d = balloon.design
    n = gores.count
    float_state = states[-1]
    si = balloon.scales
    apex_total = si.ring_force(d.tension_apex)
    worst = max(tables, key=lambda t: t.tendon_load_max)
    out = {
        "mission": mission.name,
        "sigma": d.sigma,
        "lambda_m": balloon.length_scale,
        "volume_m3": balloon.volume,
        "surface_area_m2": balloon.area,
        "gore_length_m": gores.length,
        "diameter_m": balloon.diameter,
        "height_m": balloon.height,
        "apex_tension_N": apex_total,
        "apex_pressure_Pa": float_state.apex_pressure,
        "n_gores": n,
        "film_mass_kg": balloon.film_mass,
    }
    out.update({
        "payload_mass_kg": balloon.payload_mass,
        "areal_density_kg_m2": balloon.areal_density,
        "float_altitude_m": balloon.float_altitude,
        "gas": balloon.gas,
        "specific_buoyancy_N_m3": balloon.specific_buoyancy,
        "meridian_length_m": balloon.meridian_length,
        "theta0_deg": math.degrees(d.theta0),
        "gross_lift_N": balloon.gross_lift,
        "gas_mass_kg": balloon.gas_mass,
        **(_pattern_keys(gores) if isinstance(gores, GorePattern) else {}),
        "apex_tendon_load_N": si.tendon_load(d.tension_apex, n),
        "base_tendon_load_N": si.tendon_load(d.tension_base, n),
        "max_tendon_load_N": worst.tendon_load_max,
        "max_tendon_load_s_m": worst.s_at_max,
        "max_tendon_load_altitude_m": worst.altitude,
        **({"max_cross_section_m2": max(s.cross_section for s in states)}
           if cross_section else {}),
        "launch_altitude_m": states[0].altitude,
        "launch_tau": states[0].tau,
        "launch_volume_m3": states[0].volume,
        "ascent_steps": len(states),
    })
    # The envelope as built: masses, and the critical tape and film figures over
    # the float shape and every ascent altitude (the last state is the float shape).
    out.update(design_figures(balloon, tables, mission_criteria(mission)))
    if isinstance(gores, GorePattern):
        out.update(shop_summary(mission, gores, caps))
    if lift is not None:
        out.update(lift.summary())
    return out


def shop_summary(mission: Mission, gores: GorePattern,
                 caps: tuple[GorePattern, ...]) -> dict[str, Any]:
    """What the shop cuts (summary.json): revision, allowances, tapes and film as cut, kg/m.

    ``cut_mass_kg`` is the gore film, the cap film and the tapes as cut (all
    allowances in): what the balloon weighs as built, to set beside
    ``envelope_mass_kg``, what the lift balance carries.
    """
    tapes = mission.tapes
    tape = cut_tape(gores, (), tapes.shortening if tapes else 0.0)
    tape_mass = None if tapes is None else gores.count * tape.cut_length * tapes.linear_density
    cap_film = [c.film_mass for c in caps]
    gore_film = gores.film_mass
    total = None if gore_film is None else (gore_film + sum(m or 0.0 for m in cap_film)
                                            + (tape_mass or 0.0))
    return {
        "revision": mission.revision,
        "units": mission.units,
        "seam_allowance_m": gores.seam_allowance,
        "base_end_allowance_m": gores.base_end_allowance,
        "apex_end_allowance_m": gores.apex_end_allowance,
        "station_spacing_m": gores.station_spacing,
        "cap_film_cut_masses_kg": cap_film,
        "cap_roll_lengths_m": [c.roll_length for c in caps],
        "tape_cut_length_m": tape.cut_length,
        "tape_total_length_m": gores.count * tape.cut_length,
        "tape_cut_mass_kg": tape_mass,
        "cut_mass_kg": None if total is None else float(total),
    }

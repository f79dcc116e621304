"""The main job: a mission file in, every design product out (``balloon design``).

All products are computed and serialised in memory first; only then are the
files written, all or nothing (:func:`export.atomic.write_files`: folder
locked, every file staged in full, then a journalled commit of the renames).
A bad input or a failed solve therefore writes nothing (not even the output
folder), and a write that fails half-way leaves the folder as it was.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from envelope.build import EnvelopeBuild
from envelope.errors import BalloonError, InputError
from envelope.limits import check_launch_altitude
from envelope.loads import LoadTable, load_table, load_tables
from envelope.planning import FreeLift, free_lift, performance_chart
from envelope.sizing import AscentState, SizedBalloon, ascent_states, size_balloon
from envelope.stress import FilmStress, critical_figures
from gores import GorePattern, cut_gores
from gores.caps import cut_cap_pieces

from .atomic import write_files
from .cutlists import caps_csv_text, tapes_csv_text
from .cutting_table import cutting_table_text
from .drawing import DrawingInfo
from .dxf import dxf_text
from .flight import ascent_png, performance_csv, performance_png
from .html import job_report_html
from .mesh import display_meridian, revolve
from .meshfiles import glb_bytes, stl_bytes
from .mission import Mission
from .plots import gore_png, profiles_png, stress_png, tendon_load_png
from .report import report_markdown
from .svg import svg_text
from .tables import ascent_table_csv, load_table_csv, load_tables_json, load_tables_markdown
from .usd import usd_bytes

#: Stations of the dense design meridian the gores are cut from.
GORE_STATIONS = 2001
#: Stations of the meridians revolved into meshes and USD frames.
MESH_STATIONS = 81
#: Stations of the load tables.
LOAD_STATIONS = 101
#: Azimuthal segments of the smooth STL/GLB mesh (volume within 4e-4).
MESH_SEGMENTS = 128


@dataclass(frozen=True)
class JobResult:
    """What :func:`run_job` computed and wrote.

    Attributes
    ----------
    mission : Mission
    balloon : SizedBalloon
    states : tuple of AscentState
        The ascent from launch to float.
    gores : GorePattern
    summary : dict
        The content of ``summary.json``.
    files : tuple of Path
        Every file written, in writing order.
    seconds : float
        Wall time of the whole job.
    """

    mission: Mission
    balloon: SizedBalloon = field(repr=False)
    states: tuple[AscentState, ...] = field(repr=False)
    gores: GorePattern = field(repr=False)
    summary: dict = field(repr=False)
    files: tuple[Path, ...]
    seconds: float


def check_output(out_dir: str | os.PathLike[str]) -> Path:
    """Check, before any work, that ``out_dir`` is (or can be made) a writable folder.

    Nothing is created here: the folder is made only when the products are
    written, so a bad input leaves no trace.
    """
    out = Path(out_dir)
    if out.exists():
        if not out.is_dir():
            raise InputError(f"output folder {str(out)!r} exists and is not a folder")
        if not os.access(out, os.W_OK | os.X_OK):
            raise InputError(f"output folder {str(out)!r} is not writable")
        return out
    parent = out.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"output folder {str(out)!r} cannot be created: "
                         f"{str(parent)!r} is not a writable folder")
    return out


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


def envelope_build(mission: Mission, n_gores: int | None) -> EnvelopeBuild:
    """The mission's caps, tapes and film properties; tapes only once the gore count is known."""
    env, tapes = mission.envelope, mission.tapes
    with_tapes = tapes is not None and n_gores is not None
    return EnvelopeBuild(
        caps=tuple((c.length, c.areal_density) for c in mission.caps),
        tape_linear_density=tapes.linear_density if with_tapes else None,
        tape_strength=tapes.strength if tapes is not None else None,
        n_tapes=n_gores if with_tapes else None,
        film_density=env.film_density, film_strength=env.film_strength)


def _size(mission: Mission, build: EnvelopeBuild) -> SizedBalloon:
    fl = mission.float
    return size_balloon(mission.payload.mass, mission.envelope.areal_density,
                        float_altitude=fl.altitude, gas=fl.gas, superheat=fl.superheat,
                        specific_buoyancy=fl.specific_buoyancy, build=build)


def size_mission(mission: Mission) -> SizedBalloon:
    """The sized design shape of a mission, with its caps and tapes.

    The tapes' weight needs the gore count; chosen from the film width, that
    count depends on the shape: size, cut, and size again until it settles.
    """
    n = mission.gores.count
    balloon = _size(mission, envelope_build(mission, n))
    if mission.tapes is None or n is not None:
        return balloon
    for _ in range(_COUNT_ROUNDS):
        n = cut_mission_gores(mission, balloon).count
        if balloon.build.n_tapes == n:
            return balloon
        balloon = _size(mission, envelope_build(mission, n))
    raise InputError(f"gores.film_width = {mission.gores.film_width:g} m: the gore count it "
                     "gives does not settle with the tapes' weight; give gores.count",
                     key="gores.film_width")


#: Rounds of sizing and cutting for the gore count from the film width with tapes.
_COUNT_ROUNDS = 4


def cut_mission_gores(mission: Mission, balloon: SizedBalloon) -> GorePattern:
    """The gore pattern of a mission's design shape."""
    g = mission.gores
    try:
        return cut_gores(balloon.meridian(stations=GORE_STATIONS), count=g.count,
                         film_width=g.film_width, seam_allowance=g.seam_allowance,
                         base_fitting_radius=g.base_fitting_radius,
                         apex_fitting_radius=g.apex_fitting_radius, width=g.width,
                         station_spacing=g.station_spacing,
                         areal_density=mission.envelope.areal_density,
                         apex_end_allowance=g.apex_end_allowance,
                         base_end_allowance=g.base_end_allowance)
    except InputError as exc:
        # Name the value as the mission file does ([gores] section).
        if exc.key in type(g).model_fields:
            raise InputError(f"gores.{exc}", key=f"gores.{exc.key}") from None
        raise


def _fits(mission: Mission) -> dict[str, float]:
    g = mission.gores
    return dict(base_fitting_radius=g.base_fitting_radius,
                apex_fitting_radius=g.apex_fitting_radius)


@dataclass(frozen=True)
class MissionDesign:
    """The sized balloon of a mission with its ascent, gores and loads: ``summary.json``.

    What :func:`run_job` writes its files from, and all a sweep row needs.
    """

    balloon: SizedBalloon = field(repr=False)
    lift: FreeLift
    states: tuple[AscentState, ...] = field(repr=False)
    gores: GorePattern = field(repr=False)
    tables: tuple[LoadTable, ...] = field(repr=False)
    summary: dict = field(repr=False)


def design_mission(mission: Mission,
                   progress: Callable[[int], None] | None = None) -> MissionDesign:
    """Size, solve the ascent, cut the gores and tabulate the loads of a mission (no files)."""
    balloon = size_mission(mission)
    lift = free_lift(balloon, mission.ascent.free_lift, mission.ascent.launch_altitude)
    # Before the ascent is solved: it must be able to start there (the solver's tau range
    # counts from where the balloon becomes full; distinct steps).
    check_launch_altitude(mission.ascent.launch_altitude, mission.float.altitude,
                          mission.ascent.steps, h_full=lift.full_altitude)
    gores = cut_mission_gores(mission, balloon)
    check_job_size(mission.ascent.steps, gores.count, "gores.film_width"
                   if mission.gores.count is None else "gores.count")
    states = ascent_states(balloon, mission.ascent_altitudes(), progress,
                           full_altitude=lift.full_altitude)
    tables = load_tables(balloon, states, n_tendons=gores.count, stations=LOAD_STATIONS,
                         **_fits(mission))
    summary = job_summary(mission, balloon, states, tables, gores, lift)
    return MissionDesign(balloon, lift, states, gores, tables, summary)


def cut_mission_caps(mission: Mission, balloon: SizedBalloon,
                     gores: GorePattern) -> tuple[GorePattern, ...]:
    """The cap piece patterns of a mission's caps (empty without caps)."""
    if not mission.caps:
        return ()
    return cut_cap_pieces(balloon.meridian(stations=GORE_STATIONS), gores,
                          [(c.length, c.areal_density) for c in mission.caps])


def shop_products(mission: Mission, gores: GorePattern,
                  caps: tuple[GorePattern, ...]) -> dict[str, bytes]:
    """Drawings and cut lists: gore DXF/SVG, cutting table, tapes.csv, cap_k.dxf, caps.csv."""
    info = DrawingInfo(mission.name, mission.revision, mission.envelope.film_density)
    tapes = mission.tapes
    out = {
        "gore.dxf": dxf_text(gores, info).encode("utf-8"),
        "gore.svg": svg_text(gores, info).encode("utf-8"),
        "gore_cutting_table.csv": cutting_table_text(gores).encode("utf-8"),
        "tapes.csv": tapes_csv_text(gores, tapes and tapes.linear_density,
                                    tapes and tapes.strength).encode("utf-8"),
    }
    for k, piece in enumerate(caps, start=1):
        out[f"cap_{k}.dxf"] = dxf_text(piece, info).encode("utf-8")
    if caps:
        out["caps.csv"] = caps_csv_text(caps, [c.length for c in mission.caps]).encode("utf-8")
    return out


def run_job(
    mission: Mission,
    out_dir: str | os.PathLike[str],
    *,
    progress: Callable[[int], None] | None = None,
    html: bool = True,
    usda: bool = False,
) -> JobResult:
    """Size, solve, cut, mesh and write every product of a mission into ``out_dir``.

    Parameters
    ----------
    mission : Mission
    out_dir : path
        Output folder (created if missing).
    progress : callable, optional
        Called with the number of ascent shapes solved so far.
    html : bool, optional
        Also write ``report.html`` (the report as a web page with a 3D viewer).
    usda : bool, optional
        Also write ``balloon.usda``, the USD scene as text (``balloon.usdc``,
        the same scene as a crate, is always written).
    """
    start = time.perf_counter()
    out = check_output(out_dir)
    core = design_mission(mission, progress)
    balloon, states, gores, tables, summary = (core.balloon, core.states, core.gores,
                                               core.tables, core.summary)
    chart = performance_chart(balloon, envelope_mass=summary.get("envelope_mass_kg"),
                              launch_altitude=mission.ascent.launch_altitude,
                              free_lift=core.lift.free_lift)
    caps = cut_mission_caps(mission, balloon, gores)
    n = gores.count

    # Stations graded like the collocation mesh: dense at the apex, where the
    # gas bubble sits at low altitude, and at the base.
    stations = balloon.design.mesh.graded_stations(MESH_STATIONS)
    design_m = balloon.meridian(stations=stations)
    mesh = revolve(design_m, MESH_SEGMENTS)
    floor = 1e-3 * balloon.diameter / 2.0
    frames = [(s.altitude, display_meridian(balloon.meridian(s.shape, stations), floor))
              for s in states]
    fits = _fits(mission)
    design_table = load_table(balloon, n_tendons=n, stations=LOAD_STATIONS, **fits)
    family, labels = _family(states, core.lift.full_altitude)

    products: dict[str, bytes] = {
        "summary.json": _strict_json(summary),
        "report.md": b"",  # filled in last: it links every other file
        **({"report.html": b""} if html else {}),
        "loads_design.csv": load_table_csv(design_table).encode("utf-8"),
        "loads.json": load_tables_json(design_table, tables).encode("utf-8"),
        "loads.md": load_tables_markdown(design_table, tables,
                                         title=f"Load tables: {mission.name}").encode("utf-8"),
        "ascent.csv": ascent_table_csv(states).encode("utf-8"),
        **shop_products(mission, gores, caps),
        "balloon.stl": stl_bytes(mesh, mission.name),
        "balloon.glb": glb_bytes(mesh),
        **({"balloon.usda": b""} if usda else {}),  # with balloon.usdc, from one stage
        "balloon.usdc": b"",
        "profiles.png": profiles_png(family, labels),
        "tendon_load.png": tendon_load_png(family, balloon.scales, n, labels),
        "gore.png": gore_png(gores),
        "stress.png": stress_png([tables[-1], tables[0]], ["float", "launch"],
                                 [c.length for c in mission.caps]),
        "ascent.png": ascent_png(states, core.lift),
        "performance.csv": performance_csv(chart).encode("utf-8"),
        "performance.png": performance_png(chart, mission.name),
    }
    stress = [FilmStress(st.shape, balloon.build, balloon.areal_density, balloon.weight,
                         balloon.length_scale, **fits).stress(balloon.meridian(st.shape,
                                                                               stations).s)
              for st in (AscentState(None, balloon.design, balloon), *states)]
    text, products["balloon.usdc"] = usd_bytes(
        design_m, n, frames, usda=usda, segments=n, film_stress=stress,
        tape_strength=balloon.build.tape_strength, caps=[c.length for c in mission.caps])
    if text is not None:
        products["balloon.usda"] = text
    products["report.md"] = report_markdown(summary, states, tables, list(products),
                                            chart).encode("utf-8")
    if html:
        products["report.html"] = job_report_html(
            mission.name, products, frames, balloon, states, (design_table, *tables), gores,
            (family, labels), {"ascent.png": ascent_png(states, core.lift, fmt="svg"),
                               "performance.png": performance_png(chart, mission.name,
                                                                  fmt="svg")})
    files = tuple(write_files(out, products, create=True))
    return JobResult(mission, balloon, states, gores, summary, files,
                     time.perf_counter() - start)


def _strict_json(obj: dict) -> bytes:
    """``obj`` as indented JSON; BalloonError naming the key if a value is NaN or inf.

    Python's json writes NaN and Infinity, which are not JSON: a reader such as
    ``JSON.parse`` refuses the whole file. No product may hold them.
    """
    bad = [k for k, v in obj.items() if isinstance(v, float) and not math.isfinite(v)]
    if bad:
        raise BalloonError(f"summary.json would hold a non-finite {bad[0]} = {obj[bad[0]]!r}: "
                           "the mission is outside what the model can compute; nothing written")
    return (json.dumps(obj, indent=2, allow_nan=False) + "\n").encode("utf-8")


def _family(states: tuple[AscentState, ...], full_altitude: float,
            most: int = 9) -> tuple[list, list[str]]:
    """About ``most`` shapes of the ascent for the figures (float first), with labels."""
    # Float first, launch last, evenly between.
    idx = np.unique(np.round(np.linspace(len(states) - 1, 0, most)).astype(int))[::-1]
    picked = [states[i] for i in idx]
    labels = [f"{s.altitude / 1000:.1f} km, tau = {s.tau:.3g}" for s in picked]
    # Full (and venting) between h_full and float: only with free lift or superheat.
    labels = [lab + (" (full)" if s.altitude >= full_altitude and s is not states[-1] else "")
              for lab, s in zip(labels, picked, strict=True)]
    labels[0] = f"float {labels[0]}"
    return [s.shape for s in picked], labels


def job_summary(mission: Mission, balloon: SizedBalloon, states: tuple[AscentState, ...],
                tables: tuple[LoadTable, ...], gores: GorePattern,
                lift: FreeLift | None = None) -> dict:
    """The ``summary.json`` object (docs/outputs.md#summary-json keys first, SI units)."""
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
        "gore_max_width_m": gores.max_finished_width,
        "gore_cut_width_m": gores.cut_width,
        "gore_film_area_m2": gores.total_cut_area,
        "gore_film_mass_kg": gores.film_mass,
        "gore_edge_length_m": gores.edge_length,
        "gore_cut_length_m": gores.cut_length,
        "film_roll_length_m": gores.roll_length,
        "film_waste_m2": gores.waste_area,
        "film_waste_fraction": gores.waste_fraction,
        "apex_tendon_load_N": si.tendon_load(d.tension_apex, n),
        "base_tendon_load_N": si.tendon_load(d.tension_base, n),
        "max_tendon_load_N": worst.tendon_load_max,
        "max_tendon_load_s_m": worst.s_at_max,
        "max_tendon_load_altitude_m": worst.altitude,
        "max_cross_section_m2": max(s.cross_section for s in states),
        "launch_altitude_m": states[0].altitude,
        "launch_tau": states[0].tau,
        "launch_volume_m3": states[0].volume,
        "ascent_steps": len(states),
    })
    # The envelope as built: masses, and the critical tape and film figures over
    # the float shape and every ascent altitude (the last state is the float shape).
    out.update(critical_figures(balloon, tables))
    if lift is not None:
        out.update(lift.summary())
    return out

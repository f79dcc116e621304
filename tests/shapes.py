"""Exact meridians and solved balloons shared by the test modules (build once, read only).

``Shape``, ``sphere`` and ``lopsided``: synthetic meridians whose r(s) is known in
closed form (the gore, drawing and cut-list tests); ``PATTERNS``/``make``: gore
patterns cut from them; ``heavy_lift``, ``weightless`` and ``capped``: sized
balloons with their ascent (the load-table tests of envelope/ and export/).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.optimize import brentq

from envelope.build import EnvelopeBuild
from envelope.design import solve_design
from envelope.film import FilmTable
from envelope.loads import load_table, load_tables
from envelope.profile import Meridian
from envelope.sizing import AscentState, SizedBalloon, ascent_states, size_balloon
from gores import GorePattern, cut_gores
from gores.fe_mesh import gore_mesh

# -- synthetic meridians with an exact r(s) -------------------------------------------------------

Fn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Shape:
    """A meridian and its exact radius r(s) with two derivatives."""

    meridian: Meridian
    r: Fn
    dr: Fn
    d2r: Fn
    r_max: float


def sphere(radius: float = 10.0, n: int = 1001) -> Shape:
    """Sphere of radius R: s in [0, pi R], r = R sin(s/R)."""
    R = radius
    s = np.linspace(0.0, np.pi * R, n)
    r = R * np.sin(s / R)
    r[[0, -1]] = 0.0
    m = Meridian(s=s, r=r, z=R - R * np.cos(s / R), theta=np.pi / 2 - s / R,
                 tension=np.ones(n), pressure=np.zeros(n))
    return Shape(m, lambda t: R * np.sin(t / R), lambda t: np.cos(t / R),
                 lambda t: -np.sin(t / R) / R, R)


def lopsided(n: int = 1501) -> Shape:
    """Asymmetric r(s) = c sin(pi u)(1 + b u), u = s/l: widest above the middle."""
    c, b, ell = 1.2, 0.8, 10.0

    def r(t: np.ndarray) -> np.ndarray:
        u = t / ell
        return c * np.sin(np.pi * u) * (1 + b * u)

    def dr(t: np.ndarray) -> np.ndarray:
        u = t / ell
        return c / ell * (np.pi * np.cos(np.pi * u) * (1 + b * u) + b * np.sin(np.pi * u))

    def d2r(t: np.ndarray) -> np.ndarray:
        u = t / ell
        return c / ell**2 * (-np.pi**2 * np.sin(np.pi * u) * (1 + b * u)
                             + 2 * b * np.pi * np.cos(np.pi * u))

    s = np.linspace(0.0, ell, n)
    rr = r(s)
    rr[[0, -1]] = 0.0
    theta = np.arcsin(dr(s))
    z = cumulative_trapezoid(np.cos(theta), s, initial=0.0)
    m = Meridian(s=s, r=rr, z=z, theta=theta, tension=np.ones(n), pressure=np.zeros(n))
    s_top = brentq(lambda t: float(dr(np.asarray(t))), 0.5 * ell, 0.9 * ell, xtol=1e-15)
    return Shape(m, r, dr, d2r, float(r(np.asarray(s_top))))


SPHERE = sphere()
LOPSIDED = lopsided()
SHAPES = {"sphere": SPHERE, "lopsided": LOPSIDED}


def shoelace(poly: np.ndarray) -> float:
    x, y = poly.T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# -- gore patterns cut from them ------------------------------------------------------------------

PATTERNS = {
    "sphere": dict(meridian=SPHERE.meridian, count=12, seam_allowance=0.05,
                   base_fitting_radius=0.3, apex_fitting_radius=0.6, areal_density=0.02,
                   apex_end_allowance=0.2, base_end_allowance=0.1),
    "sphere-poles": dict(meridian=SPHERE.meridian, count=3, seam_allowance=0.2, width="chord"),
    "lopsided": dict(meridian=LOPSIDED.meridian, count=40, seam_allowance=0.004,
                     apex_fitting_radius=0.02, station_spacing=0.25),
    "narrow": dict(meridian=LOPSIDED.meridian, count=1000, seam_allowance=0.0,
                   station_spacing=0.5),
    "wide": dict(meridian=SPHERE.meridian, count=3, seam_allowance=0.5, station_spacing=5.0,
                 base_fitting_radius=0.5, apex_fitting_radius=1.0),
}


def make(name: str) -> GorePattern:
    kw = dict(PATTERNS[name])
    return cut_gores(kw.pop("meridian"), **kw)


# -- sized balloons and their ascent ---------------------------------------------------------------

#: Tendons and stations of the plain heavy-lift load tables.
N_TENDONS = 159
STATIONS = 101


@lru_cache(maxsize=1)
def heavy_lift() -> tuple[SizedBalloon, tuple[AscentState, ...]]:
    """The heavy-lift example (Sigma ~ 0.175) and 7 altitudes from launch to float."""
    b = size_balloon(2500, 0.0378, float_altitude=37200, specific_buoyancy=0.04916)
    return b, ascent_states(b, np.linspace(0.0, 37200.0, 7))


@lru_cache(maxsize=1)
def weightless() -> tuple[SizedBalloon, tuple[AscentState, ...]]:
    """A Sigma = 0 balloon (no film weight), built directly from ``solve_design(0)``."""
    b = SizedBalloon(payload_mass=800.0, areal_density=0.0, specific_buoyancy=0.05,
                     float_altitude=30000.0, gas="helium", superheat=0.0,
                     design=solve_design(0.0))
    return b, ascent_states(b, [0.0, 15000.0, 25000.0])


#: The capped heavy-lift balloon: tapes (one per gore), film, caps, strengths.
N = 159
FILM = 0.0189
CAPS = ((45.0, 0.0189), (25.0, 0.0189))
STRENGTH = 1800.0
STIFFNESS = 2.0e5
#: Illustrative film rows (K, Pa, Pa): stiffer and stronger cold.
FILM_TABLE = FilmTable(((190.0, 1.0e9, 4.0e7), (300.0, 2.0e8, 1.5e7)))
BASE_FIT, APEX_FIT = 0.3, 0.6


@lru_cache(maxsize=1)
def capped():
    """A heavy-lift balloon with two caps and tapes; its float table and 5 ascent tables."""
    build = EnvelopeBuild(caps=CAPS, tape_linear_density=0.006, tape_strength=STRENGTH,
                          n_tapes=N, film_table=FILM_TABLE, tape_stiffness=STIFFNESS)
    b = size_balloon(2500.0, FILM, float_altitude=37200.0, specific_buoyancy=0.04916,
                     build=build)
    states = ascent_states(b, np.linspace(0.0, 37200.0, 5))
    kw = dict(n_tendons=N, stations=101, base_fitting_radius=BASE_FIT,
              apex_fitting_radius=APEX_FIT)
    return b, states, load_table(b, **kw), load_tables(b, states, **kw)


#: The ascent of the stress tests: launch, the tropopause's cold, float.
ALTITUDES = (0.0, 9000.0, 13000.0, 20000.0, 30000.0, 37200.0)


@cache
def stress_flight(stiffness: float | None = STIFFNESS, tapes: bool = True, width: str = "arc",
                  table: FilmTable = FILM_TABLE):
    """The capped heavy-lift balloon (tapes optional): its tables along :data:`ALTITUDES`."""
    build = EnvelopeBuild(caps=CAPS, tape_linear_density=0.006 if tapes else None,
                          tape_strength=STRENGTH if tapes else None,
                          n_tapes=N if tapes else None, film_table=table,
                          tape_stiffness=stiffness if tapes else None)
    b = size_balloon(2500.0, FILM, float_altitude=37200.0, build=build)
    states = ascent_states(b, ALTITUDES)
    tables = load_tables(b, states, n_tendons=N, stations=101, base_fitting_radius=BASE_FIT,
                         apex_fitting_radius=APEX_FIT, width=width)
    return b, states, tables


#: The FE deck's balloon: capped.toml's payload and film, arc-width gores.
FE_PAYLOAD, FE_BUOYANCY = 2500.0, 0.04916


@lru_cache(maxsize=2)
def fe_balloon(tapes: bool) -> tuple[SizedBalloon, GorePattern]:
    """examples/capped.toml's balloon (two caps, 159 tapes of 6 g/m) or the same tapeless,
    and its gores."""
    build = EnvelopeBuild(caps=CAPS if tapes else (), n_tapes=N if tapes else None,
                          tape_linear_density=0.006 if tapes else None, film_density=920.0)
    balloon = size_balloon(FE_PAYLOAD, FILM, specific_buoyancy=FE_BUOYANCY, build=build)
    gores = cut_gores(balloon.meridian(stations=2001), count=N, seam_allowance=0.012,
                      base_fitting_radius=0.3, apex_fitting_radius=0.6, areal_density=FILM)
    return balloon, gores


def fe_mesh(bg: tuple[SizedBalloon, GorePattern], **kw):
    """The gore mesh of :func:`fe_balloon` at E = 0.3 GPa and (with tapes) EA = 20 kN."""
    balloon, gores = bg
    ea = 2.0e4 if balloon.build is not None and balloon.build.has_tapes else None
    return gore_mesh(balloon, gores, film_modulus=3.0e8, tape_stiffness=ea, **kw)


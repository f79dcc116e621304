"""The finite-element model of one gore of the float balloon, as arrays (docs/fea.md), SI.

The balloon has the symmetry of its N gores: every meridional plane through a
load tape and through a gore's centre line is a plane of reflection. Under the
axisymmetric float loads (pressure, weight, payload) one gore between two tape
planes is therefore the whole problem: its two seams lie in symmetry planes
(no displacement across them) and carry half of a tape each. The fittings
are rigid rings: under these loads a ring only moves along the axis.

:func:`gore_mesh` lays the gore on the design surface from the project's own
geometry: the float design shape of :mod:`envelope` (r, z at each arc length),
the gore pattern of :mod:`gores` (the trims at the fittings, the count, arc or
chord width) and the envelope build (caps, tapes, film density). Rows of
nodes run across the gore at arc lengths ``s`` between the trims; a row lies
on every cap edge, so that each element has one thickness; they are evenly
spaced between the edges (the narrow ends near the fittings get long, thin
elements: the comparison leaves them out).
Everything is SI: m, N, Pa, kg/m^3.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from envelope.build import POLYETHYLENE_DENSITY
from envelope.errors import InputError
from envelope.profile import readonly
from envelope.sizing import SizedBalloon
from envelope.validate import check_int, check_real
from gores.result import GorePattern

#: Default elements across one gore and along its meridian (the coarse deck: a ccx run of
#: about a minute on one loaded core; see docs/fea.md for the refinement).
ACROSS, ALONG = 4, 24
#: Largest number of elements of one deck (a ccx run of this size takes minutes).
MAX_ELEMENTS = 200_000
#: Default Poisson's ratio of polyethylene film.
FILM_POISSON = 0.4
#: Nominal cross-section of one load tape in the deck, m^2 (only EA and the weight per
#: length matter; the modulus is EA over this area).
TAPE_AREA = 1.0e-5


@dataclass(frozen=True)
class GoreMesh:
    """One gore between two tape planes, meshed on the design surface, SI units.

    Nodes are numbered row by row from the base: node ``i*(across+1) + j``
    (0-based) is row ``i`` (arc length ``row_s[i]``), column ``j`` (from the
    seam at azimuth ``-pi/N`` to the seam at ``+pi/N``).

    Attributes
    ----------
    n_gores : int
        N; the mesh is 1/N of the balloon.
    across : int
        Elements across the gore.
    width_mode : str
        ``"arc"`` (the gore lies on the surface of revolution) or ``"chord"``
        (flat across, between the two tape lines).
    row_s : ndarray, shape (rows,)
        Arc length of each row of nodes from the base pole, m.
    nodes : ndarray, shape (rows*(across+1), 3)
        Node coordinates x, y, z, m (z up from the base pole, the axis at x = y = 0).
    film : ndarray of int, shape (e, 4)
        Film quadrilaterals, 0-based node indices, ordered so that the right-hand
        normal points out of the balloon.
    thickness : ndarray, shape (e,)
        Film thickness of each element, caps included, m.
    pressure : ndarray, shape (e,)
        Differential pressure (gas minus air) at each element's centroid, Pa.
    tapes : ndarray of int, shape (2*(rows-1), 2)
        Tape segments along the two seams (first seam, then the second), 0-based nodes.
    film_modulus, film_poisson, film_density : float
        Pa, -, kg/m^3.
    tape_stiffness : float or None
        EA of one whole tape, N; None for a tapeless envelope.
    tape_linear_density : float
        kg/m of one whole tape (0 without tapes).
    payload_weight : float
        L, N (the whole payload; the gore carries L/N).
    base_plate_force, apex_plate_force : float
        Vertical force of the differential pressure on each fitting's disc
        (``p * pi * r_fit**2``, up for the apex), N, whole balloon.
    """

    n_gores: int
    across: int
    width_mode: str
    row_s: np.ndarray
    nodes: np.ndarray
    film: np.ndarray
    thickness: np.ndarray
    pressure: np.ndarray
    tapes: np.ndarray
    film_modulus: float
    film_poisson: float
    film_density: float
    tape_stiffness: float | None
    tape_linear_density: float
    payload_weight: float
    base_plate_force: float
    apex_plate_force: float

    def __post_init__(self) -> None:
        for name in ("row_s", "nodes", "thickness", "pressure"):
            object.__setattr__(self, name, readonly(getattr(self, name)))
        for name in ("film", "tapes"):
            a = np.array(getattr(self, name), dtype=np.int64)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @property
    def rows(self) -> int:
        return int(self.row_s.size)

    def row_nodes(self, i: int) -> np.ndarray:
        """0-based node indices of row ``i`` (a fitting ring for the first and last row)."""
        k = self.across + 1
        return np.arange(i * k, (i + 1) * k)

    def seam_nodes(self) -> np.ndarray:
        """0-based node indices of both seams (the symmetry planes), row by row."""
        k = self.across + 1
        i = np.arange(self.rows) * k
        return np.concatenate([i, i + self.across])

    @property
    def element_s(self) -> np.ndarray:
        """Arc length of each film element's centre, m."""
        i = self.film[:, 0] // (self.across + 1)
        out: np.ndarray = 0.5 * (self.row_s[i] + self.row_s[i + 1])
        return out

    @property
    def tape_s(self) -> np.ndarray:
        """Arc length of each tape segment's centre, m."""
        i = self.tapes[:, 0] // (self.across + 1)
        out: np.ndarray = 0.5 * (self.row_s[i] + self.row_s[i + 1])
        return out


def _graded_knots(s_lo: float, s_hi: float, h_max: float, radius: Callable[[float], float],
                  r_max: float, grading: float) -> list[float]:
    """Rows near the two fittings, spaced so that an element is at most ``grading``
    times as elongated as those of the widest band: ``h <= grading*h_max*r(s)/r_max``."""
    knots: list[float] = []
    for start, sign in ((s_lo, 1.0), (s_hi, -1.0)):
        s = start
        for _ in range(10_000):
            h = grading * h_max * radius(s) / r_max
            if h >= h_max:
                break
            s += sign * h
            if not s_lo < s < s_hi:
                break
            knots.append(s)
    return knots


def _rows(s_lo: float, s_hi: float, along: int, edges: list[float]) -> np.ndarray:
    """Row arc lengths: evenly spaced, at most (s_hi - s_lo)/along apart, with a row on
    every edge in ``edges`` (each stretch between edges divided evenly)."""
    h_max = (s_hi - s_lo) / along
    knots = [s_lo] + sorted(e for e in edges if s_lo < e < s_hi) + [s_hi]
    out = [np.array([s_lo])]
    for a, b in zip(knots[:-1], knots[1:], strict=True):
        n = max(1, math.ceil((b - a) / h_max - 1e-9))
        out.append(np.linspace(a, b, n + 1)[1:])
    s = np.concatenate(out)
    s[-1] = s_hi
    return s


def gore_mesh(balloon: SizedBalloon, gores: GorePattern, *, film_modulus: float,
              film_poisson: float = FILM_POISSON, tape_stiffness: float | None = None,
              across: int = ACROSS, along: int = ALONG,
              grading: float | None = None) -> GoreMesh:
    """Mesh one gore of a sized balloon's float shape.

    Parameters
    ----------
    balloon : SizedBalloon
        The float design shape, its payload and its build (caps, tapes, film
        density; polyethylene without a build).
    gores : GorePattern
        The gore pattern cut from that shape: count, width mode and the trims
        at the fittings (the mesh runs between them).
    film_modulus : float
        Young's modulus of the film, Pa (> 0).
    film_poisson : float
        Poisson's ratio of the film, in [0, 0.5).
    tape_stiffness : float, optional
        Axial stiffness EA of one load tape, N (> 0); needed when the build has tapes,
        refused without them.
    across : int
        Elements across one gore, even, in [2, 64].
    along : int
        Elements along the meridian (the longest is ``length/along`` long; the cap
        edges add rows), in [4, 2000].
    grading : float, optional
        Close the rows up near the fittings so that no element there is more than
        this many times as elongated as those of the widest band, in [1, 100]
        (about 20 more rows at 3 for capped.toml); None: evenly spaced rows.

    Returns
    -------
    GoreMesh

    Raises
    ------
    InputError
        For a value out of range, tapes without ``tape_stiffness`` or the reverse,
        or a mesh of more than MAX_ELEMENTS elements.
    """
    if not isinstance(balloon, SizedBalloon):
        raise InputError(f"balloon = {type(balloon).__name__} is not a SizedBalloon")
    if not isinstance(gores, GorePattern) or gores.name != "GORE":
        raise InputError("gores must be the GorePattern of the balloon's gores (not a cap piece)")
    e_f = check_real("film_modulus", film_modulus, 0.0, math.inf, low_open=True, unit="Pa")
    nu = check_real("film_poisson", film_poisson, 0.0, 0.5, high_open=True)
    across = check_int("across", across, 2, 64)
    if across % 2:
        raise InputError(f"across = {across} is odd; allowed: an even number in [2, 64]",
                         key="across")
    along = check_int("along", along, 4, 2000)
    if grading is not None:
        grading = check_real("grading", grading, 1.0, 100.0)
    build = balloon.build
    has_tapes = build is not None and build.has_tapes
    w_t = 0.0
    if build is not None and build.tape_linear_density is not None:
        w_t = build.tape_linear_density
    if build is not None and has_tapes and build.n_tapes != gores.count:
        raise InputError(f"gores has {gores.count} gores, the build {build.n_tapes} tapes: "
                         "one tape per seam needs as many", key="gores")
    if has_tapes:
        ea = check_real("tape_stiffness", tape_stiffness, 0.0, math.inf, low_open=True, unit="N")
    elif tape_stiffness is not None:
        raise InputError("tape_stiffness given for an envelope without tapes; give None",
                         key="tape_stiffness")
    else:
        ea = None
    n = gores.count
    length_m = balloon.meridian_length
    si_len = balloon.length_scale
    design = balloon.design

    half = math.pi / n
    edges = [length_m - c for c, _ in (build.caps if build is not None else ())]
    if grading is not None:
        def radius(s: float) -> float:
            return float(design.sample(np.array([s / si_len])).r[0] * si_len)

        h_max = (gores.s_apex - gores.s_base) / along
        edges += _graded_knots(gores.s_base, gores.s_apex, h_max, radius,
                               float(design.r_max * si_len), grading)
    row_s = _rows(gores.s_base, gores.s_apex, along, edges)
    rows = row_s.size
    n_el = (rows - 1) * across
    if n_el > MAX_ELEMENTS:
        graded = "" if grading is None else f", grading = {grading:g}"
        raise InputError(f"across = {across}, along = {along}{graded} give {n_el} elements; "
                         f"allowed at most {MAX_ELEMENTS}", key="along")
    p = design.sample(row_s / si_len)
    r, z = p.r * si_len, p.z * si_len
    u = np.linspace(0.0, 1.0, across + 1)
    if gores.width_mode == "arc":
        phi = -half + 2.0 * half * u
        x = r[:, None] * np.cos(phi)[None, :]
        y = r[:, None] * np.sin(phi)[None, :]
    else:  # flat across: straight between the two tape lines
        x = np.repeat((r * math.cos(half))[:, None], across + 1, axis=1)
        y = r[:, None] * (math.sin(half) * (2.0 * u - 1.0))[None, :]
    nodes = np.column_stack([x.ravel(), y.ravel(), np.repeat(z, across + 1)])
    k = across + 1
    i, j = np.meshgrid(np.arange(rows - 1), np.arange(across), indexing="ij")
    a = (i * k + j).ravel()
    # (i, j) -> (i, j+1) -> (i+1, j+1) -> (i+1, j): azimuth then meridian, normal outward.
    film = np.column_stack([a, a + 1, a + k + 1, a + k])
    z_c = nodes[film, 2].mean(axis=1)
    z0 = -design.a * si_len
    b = balloon.specific_buoyancy
    tau = design.tau
    pressure = tau * b * (z_c - z0)
    areal = balloon.areal_density
    rho_f = build.film_density if build is not None else POLYETHYLENE_DENSITY
    s_c = 0.5 * (row_s[i.ravel()] + row_s[i.ravel() + 1])
    if build is not None:
        thickness = build.thickness(areal, s_c, length_m)
    else:
        thickness = np.full(s_c.shape, areal / rho_f)
    seam = np.arange(rows - 1) * k
    tapes = np.concatenate([np.column_stack([seam, seam + k]),
                            np.column_stack([seam + across, seam + across + k])])
    plate = [tau * b * (zz - z0) * math.pi * rr**2 for zz, rr in
             ((z[0], gores.base_fitting_radius), (z[-1], gores.apex_fitting_radius))]
    return GoreMesh(
        n_gores=n, across=across, width_mode=gores.width_mode, row_s=row_s, nodes=nodes,
        film=film, thickness=thickness, pressure=pressure, tapes=tapes, film_modulus=e_f,
        film_poisson=nu, film_density=rho_f, tape_stiffness=ea,
        tape_linear_density=w_t if has_tapes else 0.0,
        payload_weight=balloon.weight, base_plate_force=-plate[0], apex_plate_force=plate[1])

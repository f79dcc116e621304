"""Flat gore cutting patterns from the design meridian (SPEC section 4).

``N`` identical gores span the design shape. A gore is laid out flat along the
meridian: its centreline is the x axis, ``x = s - s_base`` (arc length measured
from the base trim point, so the gore starts at ``x = 0``), and its long edges
are ``y = +/- h(s)`` with the finished half width

* ``h = pi * r(s) / N`` (``width="arc"``: N gores tile the surface exactly), or
* ``h = r(s) * sin(pi / N)`` (``width="chord"``: the gore spans the chord
  between neighbouring tendons, the N-gon side).

``r(s)`` is a :class:`scipy.interpolate.CubicSpline` (not-a-knot ends) through
the meridian's stations ``(s, r)``: it is C2, so the edge normal and curvature
are continuous, and on a dense meridian its error is ``O(ds^4)``. All the
geometry (trims, widths, normals, areas) is evaluated on that interpolant.

The gore is trimmed where ``r`` equals the fitting radius (the first crossing
from the base, the last from the apex; roots of the spline). The cut outline
offsets each finished long edge outward by the seam allowance along the edge
normal; the offset curve is clipped exactly at the two trim lines (no point of
it lies past a fitting, no spikes at the sharp ends) and the outline is closed
by straight segments square across the gore at the trims.

All quantities are SI: m, m^2, kg/m^2, kg.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from envelope.errors import InputError
from envelope.profile import Meridian, readonly
from envelope.validate import check_int, check_real

WIDTH_MODES = ("arc", "chord")
MAX_STATIONS = 1_000_000
#: Largest gore count: scientific balloons have up to a few hundred gores; a
#: count beyond this comes from a unit mistake (a roll width in m given in km).
MAX_GORES = 1000
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)


@dataclass(frozen=True)
class GorePattern:
    """One gore's flat cutting pattern and the totals for all ``count`` gores.

    Lengths in m, areas in m^2, mass in kg. Layout: ``x = s - s_base`` along
    the centreline, ``y`` across it; the gore is symmetric about ``y = 0``.
    ``station_x``, ``length``, ``cut_width``, the totals and the roll figures
    are properties derived from the other attributes.

    Attributes
    ----------
    count : int
        Number of identical gores N (>= 3).
    width_mode : str
        ``"arc"`` or ``"chord"`` (see the module docstring).
    seam_allowance : float
        Offset of each cut long edge from the finished edge, along its normal, m.
    base_fitting_radius, apex_fitting_radius : float
        Fitting radii the gore is trimmed at, m.
    s_base, s_apex : float
        Meridian arc lengths of the base and apex trims, m.
    r_max : float
        Largest radius of the meridian (of its interpolant), m.
    outline_x, outline_half_width : ndarray, shape (m,)
        Finished outline on a fine grid: ``x`` from 0 to ``length`` and the
        finished half width ``h`` there, m. The finished (seal) edges are
        ``(x, +h)`` and ``(x, -h)``.
    cut_outline : ndarray, shape (k, 2)
        Cut outline as a closed polygon ``(x, y)``, m, counter-clockwise,
        starting at the base trim on the lower edge; the closing segment (last
        vertex back to the first) is implied and not repeated. Every vertex
        has ``0 <= x <= length``.
    station_s, station_x : ndarray, shape (p,)
        Station marks: the base trim, every ``station_spacing`` metres of ``s``
        (multiples of the spacing measured from the base pole), the apex
        trim. ``station_x = station_s - s_base``.
    station_half_width : ndarray, shape (p,)
        Finished half width at each station, m.
    station_cut_half_width : ndarray, shape (p,)
        Half width of the cut outline measured on the station line (at the
        same ``x``), m: the cut edge points are ``(station_x, +/-value)``.
    length : float
        Gore length: meridian arc length between the fittings,
        ``s_apex - s_base``, m; also the cut length along the roll.
    max_finished_width : float
        Largest finished gore width, m.
    cut_width : float
        Full width of the cut outline, ``max_finished_width + 2*seam_allowance``, m.
    finished_area, cut_area : float
        Area of one finished gore and of one cut gore (the exact area inside
        the offset curve, not of the polygon), m^2.
    total_finished_area, total_cut_area : float
        The same for all N gores, m^2 (``total_finished_area`` is the envelope
        area between the fittings in arc mode).
    areal_density : float or None
        Film areal density given, kg/m^2.
    film_mass : float or None
        ``areal_density * total_cut_area``: film cut for all gores, kg.
    film_width : float or None
        Roll width the count was chosen for, m.
    roll_length : float or None
        Roll length used, ``count * length`` (gores laid end to end), m.
    roll_area : float or None
        ``film_width * roll_length``, m^2.
    waste_area, waste_fraction : float or None
        ``roll_area - total_cut_area`` (m^2) and its fraction of ``roll_area``.
    """

    count: int
    width_mode: str
    seam_allowance: float
    base_fitting_radius: float
    apex_fitting_radius: float
    s_base: float
    s_apex: float
    r_max: float
    outline_x: np.ndarray
    outline_half_width: np.ndarray
    cut_outline: np.ndarray
    station_s: np.ndarray
    station_half_width: np.ndarray
    station_cut_half_width: np.ndarray
    max_finished_width: float
    finished_area: float
    cut_area: float
    areal_density: float | None = None
    film_mass: float | None = None
    film_width: float | None = None
    roll_length: float | None = None

    def __post_init__(self) -> None:
        for name in ("outline_x", "outline_half_width", "cut_outline", "station_s",
                     "station_half_width", "station_cut_half_width"):
            object.__setattr__(self, name, readonly(getattr(self, name)))

    @property
    def trims(self) -> tuple[float, float]:
        """``(s_base, s_apex)``: meridian arc lengths of the trims, m."""
        return (self.s_base, self.s_apex)

    @property
    def station_x(self) -> np.ndarray:
        """``station_s - s_base``: the station marks along the centreline, m (read-only)."""
        return readonly(self.station_s - self.s_base)

    @property
    def length(self) -> float:
        """``s_apex - s_base``: gore length, m."""
        return self.s_apex - self.s_base

    @property
    def cut_width(self) -> float:
        """``max_finished_width + 2*seam_allowance``: full cut width, m."""
        return self.max_finished_width + 2.0 * self.seam_allowance

    @property
    def total_finished_area(self) -> float:
        """``count * finished_area``, m^2."""
        return self.count * self.finished_area

    @property
    def total_cut_area(self) -> float:
        """``count * cut_area``, m^2."""
        return self.count * self.cut_area

    @property
    def roll_area(self) -> float | None:
        """``film_width * roll_length``, m^2; None without a film width."""
        if self.film_width is None or self.roll_length is None:
            return None
        return self.film_width * self.roll_length

    @property
    def waste_area(self) -> float | None:
        """``roll_area - total_cut_area``, m^2; None without a film width."""
        roll_area = self.roll_area
        return None if roll_area is None else roll_area - self.total_cut_area

    @property
    def waste_fraction(self) -> float | None:
        """``waste_area / roll_area``; None without a film width."""
        roll_area = self.roll_area
        return None if roll_area is None else (roll_area - self.total_cut_area) / roll_area


class _Edge:
    """Finished edge ``y = k*r(t)`` and its outward normal offset by ``a``."""

    def __init__(self, spline: CubicSpline, k: float, a: float) -> None:
        self.r, self.dr, self.d2r = spline, spline.derivative(1), spline.derivative(2)
        self.k, self.a = k, a

    def h(self, t: np.ndarray) -> np.ndarray:
        return self.k * self.r(t)

    def offset(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Offset point ``(x, y)`` (x in s units) and ``dx/dt`` at parameters ``t``."""
        hp = self.k * self.dr(t)
        hpp = self.k * self.d2r(t)
        n = np.hypot(1.0, hp)
        x = t - self.a * hp / n
        y = self.k * self.r(t) + self.a / n
        return x, y, 1.0 - self.a * hpp / n**3

    def solve_x(self, target: np.ndarray, t_grid: np.ndarray, x_grid: np.ndarray) -> np.ndarray:
        """Parameters ``t`` whose offset point has ``x == target`` (x monotonic)."""
        t = np.interp(target, x_grid, t_grid)
        lo, hi = t_grid[0], t_grid[-1]
        for _ in range(8):
            x, _, dx = self.offset(t)
            t = np.clip(t - (x - target) / dx, lo, hi)
        x, _, _ = self.offset(t)
        scale = max(1.0, abs(hi))
        for i in np.flatnonzero(np.abs(x - target) > 1e-12 * scale):  # fall back, bracketed
            t[i] = brentq(lambda u, v=target[i]: float(self.offset(np.array(u))[0]) - v,
                          lo, hi, xtol=1e-15 * scale)
        return t


def _check_width_mode(width: object) -> str:
    if width not in WIDTH_MODES:
        raise InputError(f"width = {width!r} is not a width mode; allowed values {WIDTH_MODES}",
                         key="width")
    return str(width)


def _half_width_factor(count: int, width: str) -> float:
    """``h = factor * r``: ``pi/N`` (arc) or ``sin(pi/N)`` (chord)."""
    return math.pi / count if width == "arc" else math.sin(math.pi / count)


def _r_max(spline: CubicSpline, s: np.ndarray) -> tuple[float, float]:
    cand = np.concatenate([s[[0, -1]], spline.derivative().roots(extrapolate=False)])
    vals = spline(cand)
    i = int(np.argmax(vals))
    return float(vals[i]), float(cand[i])


def _trim(spline: CubicSpline, s: np.ndarray, radius: float, end: str) -> float:
    """First crossing ``r = radius`` from the base or last from the apex."""
    edge = s[0] if end == "base" else s[-1]
    if spline(edge) >= radius:
        return float(edge)
    roots = spline.solve(radius, extrapolate=False)
    roots = roots[np.isfinite(roots)]
    return float(roots.min() if end == "base" else roots.max())


def _choose_count(r_max: float, allowance: float, film_width: float, width: str) -> int:
    """Smallest N >= 3 with ``2*(factor(N)*r_max + allowance) <= film_width``."""
    room = film_width - 2.0 * allowance
    if room <= 0.0:
        raise InputError(
            f"film_width = {film_width!r} m leaves no room for two seam allowances of "
            f"{allowance!r} m; allowed range (2*seam_allowance, inf) = ({2 * allowance:g}, inf) m",
            key="film_width")
    def fits(m: int) -> bool:
        return 2.0 * (_half_width_factor(m, width) * r_max + allowance) <= film_width

    if not fits(MAX_GORES):
        narrowest = 2.0 * (_half_width_factor(MAX_GORES, width) * r_max + allowance)
        raise InputError(
            f"film_width = {film_width!r} m is out of range: the gores would have to number "
            f"more than {MAX_GORES}; allowed range [{narrowest:.6g}, inf) m for this balloon",
            key="film_width")
    if width == "arc":
        n = math.ceil(2.0 * math.pi * r_max / room)
    else:
        ratio = room / (2.0 * r_max)
        n = 3 if ratio >= math.sin(math.pi / 3) else math.ceil(math.pi / math.asin(ratio))
    n = min(max(3, n), MAX_GORES)

    while n > 3 and fits(n - 1):
        n -= 1
    while not fits(n):
        n += 1
    return n


def _fine_grid(points: list[np.ndarray], lo: float, hi: float) -> np.ndarray:
    """Sorted union of ``points`` in ``[lo, hi]``, near-duplicates removed, ends kept."""
    g = np.unique(np.concatenate(points))
    g = g[(g > lo) & (g < hi)]
    tol = 1e-9 * (hi - lo)
    keep = [lo]
    for v in g:
        if v - keep[-1] > tol and hi - v > tol:
            keep.append(float(v))
    keep.append(hi)
    return np.asarray(keep)


def _cut_integrand(edge: _Edge) -> Callable[[np.ndarray], np.ndarray]:
    """``y * dx/dt`` of the offset edge: its integral over ``t`` is the area under it."""
    def f(t: np.ndarray) -> np.ndarray:
        _, y, dx = edge.offset(t)
        return y * dx

    return f


def _gauss_integral(f: Callable[[np.ndarray], np.ndarray], nodes: np.ndarray) -> float:
    """Integral of ``f`` over ``[nodes[0], nodes[-1]]``, 6-point Gauss per interval."""
    a, b = nodes[:-1, None], nodes[1:, None]
    t = 0.5 * (a + b) + 0.5 * (b - a) * _GAUSS_X
    return float(np.sum(0.5 * (b - a) * _GAUSS_W * f(t)))


def cut_gores(
    meridian: Meridian,
    *,
    count: int | None = None,
    film_width: float | None = None,
    seam_allowance: float = 0.0,
    base_fitting_radius: float = 0.0,
    apex_fitting_radius: float = 0.0,
    width: str = "arc",
    station_spacing: float = 1.0,
    areal_density: float | None = None,
    outline_points: int = 1001,
) -> GorePattern:
    """Cut N identical gores from a design meridian.

    Parameters
    ----------
    meridian : Meridian
        Design meridian, SI, stations from the base pole to the apex pole.
    count : int, optional
        Number of gores, >= 3. Give exactly one of ``count`` and ``film_width``.
    film_width : float, optional
        Film roll width, m: N is the smallest count >= 3 whose cut width
        (finished width plus two seam allowances) fits the roll.
    seam_allowance : float
        Allowance on each long edge, m, >= 0, along the edge normal.
    base_fitting_radius, apex_fitting_radius : float
        Radii of the fittings the gore is trimmed at, m, in ``[0, r_max)``.
    width : {"arc", "chord"}
        Finished width ``2*pi*r/N`` or ``2*r*sin(pi/N)``.
    station_spacing : float
        Distance between station marks along the meridian, m, > 0.
    areal_density : float, optional
        Film areal density, kg/m^2, >= 0, for the film mass.
    outline_points : int
        Number of uniformly spaced outline samples (>= 11); the meridian's own
        stations, the station marks and the widest point are always added.

    Returns
    -------
    GorePattern

    Raises
    ------
    InputError
        For any value outside its range (the message names it and the range).
    """
    if not isinstance(meridian, Meridian):
        raise InputError(f"meridian = {type(meridian).__name__} is not a Meridian")
    width = _check_width_mode(width)
    a = check_real("seam_allowance", seam_allowance, 0.0, unit="m")
    spacing = check_real("station_spacing", station_spacing, 0.0, low_open=True, unit="m")
    n_out = check_int("outline_points", outline_points, 11)
    rho = None if areal_density is None else check_real(
        "areal_density", areal_density, 0.0, unit="kg/m^2")
    if (count is None) == (film_width is None):
        raise InputError("give exactly one of count (>= 3) and film_width (m, > 0)")
    s = meridian.s
    spline = CubicSpline(s, meridian.r)
    r_max, s_rmax = _r_max(spline, s)
    rb = check_real("base_fitting_radius", base_fitting_radius, 0.0, r_max,
                    high_open=True, unit="m")
    ra = check_real("apex_fitting_radius", apex_fitting_radius, 0.0, r_max,
                    high_open=True, unit="m")
    roll = None
    if film_width is not None:
        roll = check_real("film_width", film_width, 0.0, low_open=True, unit="m")
        n = _choose_count(r_max, a, roll, width)
    else:
        n = check_int("count", count, 3, MAX_GORES)
    k = _half_width_factor(n, width)

    s_base, s_apex = _trim(spline, s, rb, "base"), _trim(spline, s, ra, "apex")
    length = s_apex - s_base
    if not length > 0.0:
        raise InputError(f"fittings (base {rb:g} m, apex {ra:g} m) leave no gore between them")
    first = math.ceil(s_base / spacing)
    last = math.floor(s_apex / spacing)
    if last - first + 1 > MAX_STATIONS:
        raise InputError(f"station_spacing = {spacing!r} m gives more than {MAX_STATIONS} "
                         f"stations; allowed range [{length / MAX_STATIONS:g}, inf) m",
                         key="station_spacing")
    marks = spacing * np.arange(first, last + 1, dtype=float)
    station_s = _fine_grid([marks], s_base, s_apex)
    grid = _fine_grid([s, np.linspace(s_base, s_apex, n_out), marks, [s_rmax]], s_base, s_apex)

    edge = _Edge(spline, k, a)
    x_all, y_all, dx_all = edge.offset(grid)
    dense = _fine_grid([grid, 0.5 * (grid[1:] + grid[:-1])], s_base, s_apex)
    if np.any(edge.offset(dense)[2] <= 0.0):
        hpp = k * edge.d2r(dense)
        limit = float(np.min(np.hypot(1.0, k * edge.dr(dense))[hpp > 0] ** 3 / hpp[hpp > 0]))
        raise InputError(f"seam_allowance = {a!r} m folds the offset edge over where the "
                         f"edge curves inward; allowed range [0, {limit:g}) m",
                         key="seam_allowance")
    if x_all[-1] < s_base or x_all[0] > s_apex:
        raise InputError(f"seam_allowance = {a!r} m is too large for a gore {length:g} m long",
                         key="seam_allowance")
    t0 = s_base if x_all[0] >= s_base else float(edge.solve_x(np.array([s_base]), grid, x_all)[0])
    t1 = s_apex if x_all[-1] <= s_apex else float(edge.solve_x(np.array([s_apex]), grid, x_all)[0])
    st_t = edge.solve_x(np.clip(station_s, x_all[0], x_all[-1]), grid, x_all)
    t_cut = _fine_grid([grid, st_t], t0, t1)
    xc, yc, _ = edge.offset(t_cut)
    if t0 > s_base:  # clipped: the offset curve meets the base trim line here
        xc[0] = s_base
    if t1 < s_apex:
        xc[-1] = s_apex
    cut_area = 2.0 * _gauss_integral(_cut_integrand(edge), t_cut)
    if xc[0] > s_base:  # offset starts inside the trim: extend it square to the trim line
        xc, yc = np.r_[s_base, xc], np.r_[yc[0], yc]
        cut_area += 2.0 * yc[0] * (xc[1] - s_base)
    if xc[-1] < s_apex:
        xc, yc = np.r_[xc, s_apex], np.r_[yc, yc[-1]]
        cut_area += 2.0 * yc[-1] * (s_apex - xc[-2])
    _, st_cut_hw, _ = edge.offset(st_t)
    st_cut_hw = np.where(station_s < xc[0], yc[0], np.where(station_s > xc[-1], yc[-1], st_cut_hw))

    upper = np.column_stack([xc - s_base, yc])
    lower = np.column_stack([xc - s_base, -yc])
    poly = np.vstack([lower, upper[::-1]])
    keep = np.r_[True, np.any(np.diff(poly, axis=0) != 0.0, axis=1)]
    poly = poly[keep]
    if np.all(poly[-1] == poly[0]):
        poly = poly[:-1]

    finished_area = 2.0 * k * float(spline.integrate(s_base, s_apex))
    max_w = 2.0 * k * r_max
    return GorePattern(
        count=n, width_mode=width, seam_allowance=a, base_fitting_radius=rb,
        apex_fitting_radius=ra, s_base=s_base, s_apex=s_apex, r_max=r_max,
        outline_x=grid - s_base, outline_half_width=edge.h(grid), cut_outline=poly,
        station_s=station_s, station_half_width=edge.h(station_s),
        station_cut_half_width=st_cut_hw, max_finished_width=max_w,
        finished_area=finished_area, cut_area=cut_area, areal_density=rho,
        film_mass=None if rho is None else rho * n * cut_area,
        film_width=roll, roll_length=None if roll is None else n * length,
    )

"""The worst value of each stress figure along shapes, several shapes searched together.

The search of docs/stress.md#worst-values-found-on-the-polynomials, as
:meth:`envelope.stress.StressModel.worst` runs it for one shape and
:meth:`~envelope.stress.StressModel.worst_shapes` for the shapes of a flight:
one evaluation holds every shape's stations, ``per_interval`` points on each
of its collocation intervals (ends included: cap edges are interval ends) and
the points where the gores are trimmed at the fittings; each figure's best
point is then refined on the polynomials by ``rounds`` zooms of
:data:`ZOOM` points about it (each round one evaluation for all shapes and
figures), shrinking its bracket sixteenfold a round.

A shape's result does not depend on the shapes searched with it: its points
are those it would be searched at alone, and the figures at a point are
computed from that point alone (:meth:`~envelope.stress.StressModel.at_shapes`),
so the values are the same to the bit; only the number of numpy calls falls.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .shape import Shape

if TYPE_CHECKING:
    from .stress import StationStress, StressModel

#: Points of one zoom of the worst-value search (odd: the best point is among them).
ZOOM = 31

#: The figures searched for their worst (largest) value along a shape.
FIGURES = ("tape_load", "film_stress_meridional", "film_stress_hoop")


@dataclass(frozen=True)
class Worst:
    """The largest value of one figure along a shape and its arc length (m)."""

    value: float
    s: float


def _grid(model: StressModel, shape: Shape, per_interval: int) -> np.ndarray:
    """``per_interval`` points on each collocation interval, the apex and the trim points."""
    breaks = shape.mesh.breaks
    u = np.linspace(0.0, 1.0, per_interval + 1)[:-1]
    grid = np.concatenate(((breaks[:-1, None] + np.diff(breaks)[:, None] * u).ravel(),
                           [1.0], model.domain_ends))
    out: np.ndarray = np.unique(grid)
    return out


def _linspace_rows(lo: np.ndarray, hi: np.ndarray, num: int) -> np.ndarray:
    """``np.linspace(lo[i], hi[i], num)`` as the rows of one array, each row to the bit.

    (``np.linspace`` of arrays takes its zero-step branch for every row when one
    row's step is zero; this keeps each row's own branch.)
    """
    div = num - 1
    delta = hi - lo
    step = delta / div
    k = np.arange(num, dtype=float)
    y: np.ndarray = k[None, :] * step[:, None]
    zero = step == 0
    if zero.any():
        y[zero] = (k / div)[None, :] * delta[zero][:, None]
    y += lo[:, None]
    y[:, -1] = hi
    return y


def _first_max(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row of ``v``: whether it has a finite value, and ``np.nanargmax`` of the row."""
    has = np.isfinite(v).any(axis=1)
    return has, np.argmax(np.where(np.isnan(v), -np.inf, v), axis=1)


def worst_values(model: StressModel, shapes: Sequence[Shape], stations: np.ndarray,
                 temperatures: Sequence[float | None], per_interval: int = 8,
                 rounds: int = 2) -> list[tuple[StationStress, dict[str, Worst | None]]]:
    """Per shape: its figures at ``stations`` (t = s/l) and each figure's largest value.

    Parameters
    ----------
    model : StressModel
    shapes : sequence of Shape
        Shapes of the model's balloon.
    stations : ndarray
        Normalised arc positions s/l of the stations, the same on every shape.
    temperatures : sequence of float or None
        The film's temperature on each shape, K (None without a film table).
    per_interval, rounds : int
        Points per collocation interval of the first evaluation; zoom rounds.

    Returns
    -------
    list of (StationStress, dict)
        The stations' figures, and per figure of :data:`~envelope.stress.FIGURES`
        its :class:`Worst` (None where the figure is not defined
        anywhere on the shape or not computed).
    """
    stations = np.asarray(stations, dtype=float)
    n, ns = len(shapes), stations.size
    if n == 0:
        return []
    grids: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}
    mine, points = [], []
    for sh in shapes:
        key = sh.mesh.breaks.tobytes()
        if key not in grids:
            g = _grid(model, sh, per_interval)
            grids[key] = g, np.concatenate((stations, g))
        mine.append(grids[key][0])
        points.append(grids[key][1])  # one array for the shapes on one mesh: one evaluation
    both = model.at_shapes(shapes, points, temperatures)
    sizes = np.array([ns + g.size for g in mine])
    starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    at_stations = [both.take(slice(int(o), int(o) + ns)) for o in starts]

    # Each shape's grid as a row, padded with NaN (ignored as the NaNs of the film's
    # undefined points are).
    counts = np.array([g.size for g in mine])
    width = int(counts.max())
    valid = np.arange(width)[None, :] < counts[:, None]
    grid = np.full((n, width), np.nan)
    grid[valid] = np.concatenate(mine)
    where = np.where(valid, starts[:, None] + ns + np.arange(width)[None, :], 0)
    rows = np.arange(n)
    n_fig = len(FIGURES)
    has = np.zeros((n_fig, n), dtype=bool)
    best, t_best, lo, hi = (np.zeros((n_fig, n)) for _ in range(4))
    for f, name in enumerate(FIGURES):
        v = both.figure(name)
        if v is None:
            continue
        vals = np.where(valid, v[where], np.nan)
        has[f], i = _first_max(vals)
        # The neighbours bracket the peak even where undefined: the zooms
        # skip the points outside the film's domain.
        best[f], t_best[f] = vals[rows, i], grid[rows, i]
        lo[f] = grid[rows, np.maximum(i - 1, 0)]
        hi[f] = grid[rows, np.minimum(i + 1, counts - 1)]

    for _ in range(rounds):
        todo = has & (hi > lo)
        if not todo.any():
            break
        js, fs = np.nonzero(todo.T)  # by shape, then by figure
        pts = _linspace_rows(lo[fs, js], hi[fs, js], ZOOM + 2)
        order = np.unique(js)
        inner = pts[:, 1:-1]
        zoom = model.at_shapes([shapes[j] for j in order], [inner[js == j].ravel() for j in order],
                               [temperatures[j] for j in order])
        vs = np.full(pts.shape, -np.inf)
        for f, name in enumerate(FIGURES):
            pick = fs == f
            if pick.any():
                zv = zoom.figure(name)
                assert zv is not None  # f has a bracket: its figure is computed on every shape
                vs[pick, 1:-1] = zv.reshape(-1, ZOOM)[pick]
        m = np.argmax(np.where(np.isfinite(vs), vs, -np.inf), axis=1)
        pair = np.arange(m.size)
        top = vs[pair, m]
        b, tb = best[fs, js], t_best[fs, js]
        up = np.isfinite(top) & (top > b)
        b, tb = np.where(up, top, b), np.where(up, pts[pair, m], tb)
        w = (hi[fs, js] - lo[fs, js]) / (ZOOM + 1)
        best[fs, js], t_best[fs, js] = b, tb
        lo[fs, js], hi[fs, js] = np.maximum(lo[fs, js], tb - w), np.minimum(hi[fs, js], tb + w)

    out: list[dict[str, Worst | None]] = [dict.fromkeys(FIGURES) for _ in range(n)]
    at_rows = starts[:, None] + np.arange(ns)[None, :]
    for f, name in enumerate(FIGURES):
        if not has[f].any():
            continue
        v = both.figure(name)
        assert v is not None  # name has a bracket: its figure is computed
        on = v[at_rows]
        finite, i = _first_max(on)
        top = on[rows, i]
        # A station on the peak itself.
        up = finite & (top > best[f])
        b, tb = np.where(up, top, best[f]), np.where(up, stations[i], t_best[f])
        for j in np.flatnonzero(has[f]):
            out[j][name] = Worst(float(b[j]), float(tb[j]) * model.meridian_length)
    return list(zip(at_stations, out, strict=True))


__all__ = ["FIGURES", "ZOOM", "Worst", "worst_values"]

"""Collocation in phases: one phase per segment of the meridian between cap edges.

The weight per unit arc jumps at each cap edge ``s = l - c_k``
(docs/model.md#caps-and-tapes). A polynomial across the jump would cost the
collocation its order, so
every edge is an interval boundary: phase 0 runs from the base to the longest
cap's edge, length ``l - c_1``; phase ``p`` from edge ``p`` to edge ``p + 1``,
length ``c_p - c_{p+1}``; the last reaches the apex. The states are
continuous across an edge (it is one more node of the mesh). In the design
the length ``l`` is unknown, so the phase lengths are expressions of it and
the edges move with it; in the ascent ``l`` is the design's, and the edges sit
at the same material points.

Each phase keeps a fixed grading of its own (fractions of the phase); the
systems depend only on that layout, the phase lengths and weights being
parameters, so one compiled system serves every cap length and weight.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from .collocation import CollocationMesh
from .model import shape_rhs
from .system import MeshSpec, SystemSet
from .weight import WeightModel

#: Fewest intervals in any phase: a cap phase is a smooth piece like any other.
MIN_PHASE_INTERVALS = 2


@dataclass(frozen=True)
class PhaseLayout:
    """The grading of each phase: interval breaks as fractions of the phase, 0 to 1.

    Attributes
    ----------
    local : tuple of tuple of float
        One rising tuple per phase, base phase first, each from 0.0 to 1.0.
    degree : int
        Gauss-Legendre points per interval.
    """

    local: tuple[tuple[float, ...], ...]
    degree: int = 4

    @property
    def phases(self) -> int:
        return len(self.local)

    @property
    def counts(self) -> tuple[int, ...]:
        """Intervals in each phase."""
        return tuple(len(loc) - 1 for loc in self.local)

    @property
    def intervals(self) -> int:
        return sum(self.counts)

    def breaks(self, bounds: np.ndarray) -> np.ndarray:
        """Breaks of the whole mesh for phase boundaries ``bounds`` (P + 1 values, 0 to 1)."""
        parts = [bounds[0:1]]
        for p, loc in enumerate(self.local):
            lo, hi = bounds[p], bounds[p + 1]
            parts.append(lo + (hi - lo) * np.asarray(loc[1:]))
        out = np.concatenate(parts)
        out[0], out[-1] = 0.0, 1.0
        return out

    def structure(self) -> CollocationMesh:
        """A mesh with this layout on equal phases: its column layout is every layout's."""
        return self.mesh(np.linspace(0.0, 1.0, self.phases + 1))

    def mesh(self, bounds: np.ndarray) -> CollocationMesh:
        """The mesh of ``[0, 1]`` with the phases between ``bounds`` (cached)."""
        return _layout_mesh(self, tuple(float(b) for b in bounds))

    def refined(self, factor: int = 2) -> PhaseLayout:
        """Every interval split into ``factor`` equal ones."""
        out = []
        for loc in self.local:
            a = np.asarray(loc)
            fine = (a[:-1, None] + np.diff(a)[:, None] * np.arange(factor)[None, :] / factor)
            out.append(tuple(np.append(fine.ravel(), 1.0).tolist()))
        return PhaseLayout(tuple(out), self.degree)

    def systems(self) -> PhasedSystems:
        return _phased_systems(self)


def phase_bounds(weight: WeightModel, length: float) -> np.ndarray:
    """Phase boundaries in ``t = s/l``: 0, the cap edges ``1 - c_k/l`` rising, 1."""
    edges = [1.0 - c / length for c in weight.edges]
    return np.array([0.0, *edges, 1.0])


def layout_for(base: MeshSpec, bounds: np.ndarray) -> PhaseLayout:
    """Phases graded like ``base``: its breaks inside each phase, the edges added.

    A break of ``base`` closer to an edge than half its own interval is
    dropped (it would leave a sliver); a phase left with fewer than
    :data:`MIN_PHASE_INTERVALS` intervals is split evenly.
    """
    b = base.mesh().breaks
    h = np.diff(b)
    local = []
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        keep = []
        for i in range(1, b.size - 1):
            x = b[i]
            gap = 0.5 * min(h[i - 1], h[i])
            if lo + gap < x < hi - gap:
                keep.append(x)
        pts = np.array([lo, *keep, hi])
        if pts.size - 1 < MIN_PHASE_INTERVALS:
            pts = np.linspace(lo, hi, MIN_PHASE_INTERVALS + 1)
        loc = (pts - lo) / (hi - lo)
        loc[0], loc[-1] = 0.0, 1.0
        local.append(tuple(loc.tolist()))
    return PhaseLayout(tuple(local), base.degree)


@dataclass(frozen=True)
class PhasedMeshSpec:
    """A solved shape's mesh: a phase layout and where its phases lie on ``t = s/l``.

    It stands in for :class:`envelope.system.MeshSpec` in a :class:`Shape`.
    """

    layout: PhaseLayout
    bounds: tuple[float, ...]

    @property
    def intervals(self) -> int:
        return self.layout.intervals

    @property
    def degree(self) -> int:
        return self.layout.degree

    def mesh(self) -> CollocationMesh:
        return _concrete(self)

    def systems(self) -> PhasedSystems:
        return self.layout.systems()


def _concrete(spec: PhasedMeshSpec) -> CollocationMesh:
    return spec.layout.mesh(np.asarray(spec.bounds))


@lru_cache(maxsize=64)
def _layout_mesh(layout: PhaseLayout, bounds: tuple[float, ...]) -> CollocationMesh:
    # One mesh per layout and edges: the solvers ask for it at every solve.
    return CollocationMesh(layout.breaks(np.asarray(bounds)), layout.degree)


def weight_parameters(weight: WeightModel) -> np.ndarray:
    """The weight parameters of a phased system: kappa, the edges, the phase ratios."""
    return np.array([weight.kappa, *weight.edges, *weight.phase_ratios])


def _residual(layout: PhaseLayout, x: ca.SX, lengths: list[ca.SX], lam: ca.SX, tau: ca.SX,
              a: ca.SX, r_d: ca.SX, ratios: ca.SX, kappa: ca.SX) -> list[ca.SX]:
    """Collocation and continuity equations, each scaled by its interval's arc length."""
    mesh = layout.structure()
    d, d1 = mesh.degree, mesh.degree + 1
    deriv = ca.DM(mesh.deriv[:, 1:])
    end = ca.DM(mesh.end)
    g = list(mesh.gauss_columns())
    xg = x[:, g]
    ratio_row = ca.horzcat(*[ca.repmat(ratios[p], 1, d * n) for p, n in enumerate(layout.counts)])
    f = ca.vertcat(*shape_rhs(xg[0, :], xg[1, :], xg[2, :], xg[3, :], lam=lam, tau=tau, a=a,
                              r_d=r_d, xp=ca, ratio=ratio_row, kappa=kappa))
    res = []
    k = 0
    for p, loc in enumerate(layout.local):
        for frac in np.diff(loc):
            xk = x[:, k * d1:(k + 1) * d1]
            res.append(ca.vec(xk @ deriv - float(frac) * lengths[p] * f[:, k * d:(k + 1) * d]))
            res.append(xk @ end - x[:, (k + 1) * d1])
            k += 1
    return res


class PhasedSystems(SystemSet):
    """Design, ascent and arclength systems of a phase layout (as :class:`Systems`).

    Parameters end with the weight parameters ``[kappa, c_1..c_P, ratio_0..ratio_P]``
    (:func:`weight_parameters`): design ``[lam, *weight]``; ascent
    ``[lam, ln tau, l, r_d, *weight]``; arclength ``[lam, l, r_d, *weight, prev,
    tangent, step]``.
    """

    def __init__(self, layout: PhaseLayout) -> None:
        self.layout = layout
        self.mesh = layout.structure()

    def _weight_symbols(self) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        n_edges = self.layout.phases - 1
        wp = ca.SX.sym("weight", 1 + n_edges + self.layout.phases)
        return wp, wp[0], wp[1:1 + n_edges], wp[1 + n_edges:]

    def _lengths(self, length: ca.SX, edges: ca.SX) -> list[ca.SX]:
        n = self.layout.phases - 1
        if n == 0:
            return [length]
        out = [length - edges[0]]
        out += [edges[p] - edges[p + 1] for p in range(n - 1)]
        return out + [edges[n - 1]]

    def _extra(self) -> tuple[ca.SX, tuple[ca.SX, ca.SX, ca.SX]]:
        wp, kappa, edges, ratios = self._weight_symbols()
        return wp, (kappa, edges, ratios)

    def _equations(self, x: ca.SX, length: ca.SX, lam: ca.SX, tau: ca.SX, a: ca.SX,
                   r_d: ca.SX, extra: tuple[ca.SX, ca.SX, ca.SX]) -> list[ca.SX]:
        kappa, edges, ratios = extra
        return _residual(self.layout, x, self._lengths(length, edges), lam, tau, a, r_d,
                         ratios, kappa)


@lru_cache(maxsize=8)
def _phased_systems(layout: PhaseLayout) -> PhasedSystems:
    return PhasedSystems(layout)

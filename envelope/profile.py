"""A dimensional meridian: the hand-over value from the shape solvers to gores and export."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InputError


def readonly(a: object) -> np.ndarray:
    """Return a float64 copy of ``a`` that cannot be changed at all.

    The copy lives in an immutable ``bytes`` buffer: unlike an array merely
    flagged read-only, ``setflags(write=True)`` and ``resize`` raise
    ValueError on it and on every view of it, so a frozen result stays frozen.
    """
    arr = np.asarray(a, dtype=float)
    return np.frombuffer(np.ascontiguousarray(arr).tobytes(), dtype=float).reshape(arr.shape)


@dataclass(frozen=True)
class Meridian:
    """One meridian of an axisymmetric envelope, sampled at stations, in SI units.

    Stations run from the base fitting (index 0, ``s = 0``) to the apex
    (index -1, ``s = length``). Both poles lie exactly on the axis
    (``r[0] == r[-1] == 0``).

    Attributes
    ----------
    s : ndarray, shape (n,)
        Arc length from the base, m, strictly increasing.
    r : ndarray, shape (n,)
        Radius, m.
    z : ndarray, shape (n,)
        Height above the base, m.
    theta : ndarray, shape (n,)
        Angle of the tangent from the vertical axis, rad (positive outward at
        the base, 0 at the equator, -pi/2 at the apex).
    tension : ndarray, shape (n,)
        Total meridional tension per radian of azimuth, N/rad (``Q * L``);
        the load on each of N tendons is ``2*pi*tension/N``.
    pressure : ndarray, shape (n,)
        Differential pressure (gas minus air), Pa.
    """

    s: np.ndarray
    r: np.ndarray
    z: np.ndarray
    theta: np.ndarray
    tension: np.ndarray
    pressure: np.ndarray

    def __post_init__(self) -> None:
        names = ("s", "r", "z", "theta", "tension", "pressure")
        arrays = [readonly(getattr(self, n)) for n in names]
        n = arrays[0].shape
        for name, arr in zip(names, arrays, strict=True):
            if arr.ndim != 1 or arr.shape != n:
                raise InputError(f"Meridian.{name} must be 1-D of shape {n}, got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise InputError(f"Meridian.{name} holds non-finite values")
            object.__setattr__(self, name, arr)
        if n[0] < 3 or np.any(np.diff(arrays[0]) <= 0):
            raise InputError("Meridian.s must hold at least 3 strictly increasing stations")

    @property
    def length(self) -> float:
        """Meridian length, m."""
        return float(self.s[-1] - self.s[0])

    @property
    def n_stations(self) -> int:
        return int(self.s.shape[0])

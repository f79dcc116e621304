"""Analytic meridians for the export tests."""

from __future__ import annotations

import numpy as np
import pytest

from envelope.profile import Meridian


def sphere(radius: float = 2.0, n: int = 101, p0: float = 10.0) -> Meridian:
    """Sphere of ``radius`` m sampled at ``n`` equal arc steps; pressure ``p0 + 0.1 z`` Pa."""
    s = np.linspace(0.0, np.pi * radius, n)
    t = s / radius
    r = radius * np.sin(t)
    r[0] = r[-1] = 0.0
    z = radius - radius * np.cos(t)
    return Meridian(
        s=s, r=r, z=z, theta=np.pi / 2 - t, tension=np.full(n, 50.0), pressure=p0 + 0.1 * z
    )


def spheroid(a: float = 3.0, c: float = 1.5, n: int = 81) -> Meridian:
    """Oblate spheroid (radial semi-axis ``a``, vertical ``c``), unevenly sampled."""
    u = np.linspace(0.0, 1.0, n) ** 1.3 * np.pi
    r = a * np.sin(u)
    r[0] = r[-1] = 0.0
    z = c * (1.0 - np.cos(u))
    ds = np.hypot(np.diff(r), np.diff(z))
    s = np.concatenate([[0.0], np.cumsum(ds)])
    theta = np.arctan2(a * np.cos(u), c * np.sin(u))
    return Meridian(s=s, r=r, z=z, theta=theta, tension=1.0 + s, pressure=0.05 * z)


def polyline_volume_area(m: Meridian) -> tuple[float, float]:
    """Exact volume (m^3) and area (m^2) of revolution of the sampled polyline."""
    r, z = m.r, m.z
    r1, r2, dz = r[:-1], r[1:], np.diff(z)
    vol = np.pi / 3.0 * np.sum(dz * (r1 * r1 + r1 * r2 + r2 * r2))
    area = np.pi * np.sum((r1 + r2) * np.hypot(np.diff(r), dz))
    return float(vol), float(area)


@pytest.fixture
def sphere_meridian() -> Meridian:
    return sphere()


@pytest.fixture
def spheroid_meridian() -> Meridian:
    return spheroid()

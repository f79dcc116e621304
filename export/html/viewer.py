"""The 3D viewer of the HTML report: the ascent frames packed for the page, and its scripts.

The frames are the ones the USD scene animates (``(altitude, Meridian)``
pairs, see :mod:`export.usd`), revolved by the same functions
(:func:`envelope.mesh.mesh_vertices`, :func:`envelope.mesh.revolve_faces`), so
vertex ``v`` of every frame is the same material point and one index buffer
serves them all. What goes into the page (JSON in a
``<script type="application/json">``, arrays little-endian, zlib-deflated
and base64):

* ``positions``: float32, ``(frames, vertices, 3)``, m, Z up;
* ``index``: uint32 triangles; ``tendons``: uint32 line-segment pairs along
  the N tendon meridians (azimuths ``2*pi*g/N``);
* ``station``: uint16, the meridian station of each vertex;
* ``scalars``: per frame and station, float32: the tendon load
  (``2*pi*tension/N``, N) and the differential pressure (Pa). The page
  expands them to per-vertex colours itself (a few kB per frame instead of
  a colour per vertex).

three.js (vendored, ``export/vendor/three``) is loaded through an import map
whose entries are ``data:`` URLs of the unchanged module files: nothing is
fetched, and the page works from ``file://``.
"""

from __future__ import annotations

import base64
import json
import zlib
from collections.abc import Sequence
from importlib import resources
from typing import Any

import numpy as np

from envelope.errors import BalloonError, InputError
from envelope.mesh import mesh_vertices, revolve_faces
from envelope.profile import Meridian
from envelope.scales import tension_per_tendon

#: Most frames put in the page; a longer ascent is shown at evenly spaced
#: altitudes (launch and float always), keeping the page to a few MB.
MAX_FRAMES = 60

#: Import-map specifier -> vendored file (export/vendor/three).
MODULES = {
    "three": "three.module.min.js",
    "three/addons/controls/OrbitControls.js": "OrbitControls.js",
    "three/addons/math/Lut.js": "Lut.js",
}


def _b64(array: np.ndarray, dtype: str) -> str:
    """The array's bytes as ``dtype``, zlib-compressed, base64: what the page decodes."""
    a = np.ascontiguousarray(array, dtype=dtype)
    if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
        raise BalloonError("viewer data holds non-finite values")
    # Deflate takes the frames to about a third (rings share z, the collapsed
    # film one radius); the page inflates them with the browser's own
    # DecompressionStream("deflate"). Level 1: 3 % larger than level 9 on the
    # examples, at a sixth of its time (level 9 was a third of the page's).
    return base64.b64encode(zlib.compress(a.tobytes(), 1)).decode("ascii")


def shown_frames(count: int, most: int = MAX_FRAMES) -> list[int]:
    """Indices of the frames put in the page: all, or ``most`` evenly spaced with both ends."""
    if count <= most:
        return list(range(count))
    return [int(i) for i in np.unique(np.round(np.linspace(0, count - 1, most)).astype(int))]


def tendon_segments(n_stations: int, segments: int, n_gores: int) -> np.ndarray:
    """Vertex index pairs of the tendon polylines, pole to pole, one per gore seam.

    Tendon ``g`` runs through azimuth ``k = g*M/N`` of every ring, in the
    vertex order of :mod:`envelope.mesh` (base pole 0, ring ``i`` at
    ``1 + (i-1)*M``, apex pole last).
    """
    if segments % n_gores:
        raise InputError(f"segments = {segments} must be a multiple of n_gores = {n_gores}")
    apex = 1 + (n_stations - 2) * segments
    k = np.arange(n_gores) * (segments // n_gores)
    rings = 1 + np.arange(n_stations - 2)[None, :] * segments + k[:, None]
    path = np.concatenate([np.zeros((n_gores, 1), int), rings, np.full((n_gores, 1), apex)],
                          axis=1)
    return np.stack([path[:, :-1], path[:, 1:]], axis=-1).reshape(-1, 2)


def viewer_data(frames: Sequence[tuple[float, Meridian]], taus: Sequence[float],
                n_gores: int, segments: int) -> dict[str, Any]:
    """The JSON object the page's viewer reads (see the module docstring).

    Parameters
    ----------
    frames : sequence of (float, Meridian)
        Altitude (m) and display meridian of each ascent shape, launch to
        float, all with one station count: the frames of the USD scene.
    taus : sequence of float
        Volume ratio of each frame (for its label).
    n_gores : int
        Number of gores and tendons N.
    segments : int
        Azimuthal segments M of the revolved mesh, a multiple of N.
    """
    if not frames or len(taus) != len(frames):
        raise InputError(f"the viewer needs frames with one tau each, got {len(frames)} "
                         f"frames and {len(taus)} values of tau")
    keep = shown_frames(len(frames))
    meridians = [frames[i][1] for i in keep]
    n_st = meridians[0].n_stations
    if any(m.n_stations != n_st for m in meridians) or n_st > np.iinfo(np.uint16).max:
        raise InputError("viewer frames need one station count (at most 65535)")
    positions = np.stack([mesh_vertices(m, segments) for m in meridians])
    station = np.concatenate([[0], np.repeat(np.arange(1, n_st - 1), segments), [n_st - 1]])
    load = np.stack([tension_per_tendon(m.tension, n_gores) for m in meridians])
    pressure = np.stack([m.pressure for m in meridians])
    return {
        "nVertices": int(positions.shape[1]),
        "nStations": int(n_st),
        "nGores": int(n_gores),
        "totalFrames": len(frames),
        "frames": [{"altitude_m": round(float(frames[i][0]), 3),
                    "tau": float(f"{float(taus[i]):.6g}")} for i in keep],
        "positions": _b64(positions, "<f4"),
        "index": _b64(revolve_faces(n_st, segments), "<u4"),
        "tendons": _b64(tendon_segments(n_st, segments, n_gores), "<u4"),
        "station": _b64(station, "<u2"),
        "scalars": {
            # The load scale is one for the whole ascent (loads are comparable
            # between frames); the pressure spans orders of magnitude from launch
            # to float, so its scale follows each frame, zero in the middle.
            "load": {"label": "Tendon load", "unit": "N", "map": "viridis",
                     "ranges": [_range(load)] * len(keep), "values": _b64(load, "<f4")},
            "pressure": {"label": "Differential pressure", "unit": "Pa", "map": "cooltowarm",
                         "ranges": [_symmetric(p) for p in pressure],
                         "values": _b64(pressure, "<f4")},
        },
    }


def _range(values: np.ndarray) -> list[float]:
    lo, hi = float(values.min()), float(values.max())
    # One colour scale for the whole ascent; a constant field still needs a width.
    return [lo, hi if hi > lo else lo + 1.0]


def _symmetric(values: np.ndarray) -> list[float]:
    # Zero (the zero-pressure level) in the middle of the diverging scale.
    top = float(np.abs(values).max()) or 1.0
    return [-top, top]


def json_script(data: dict[str, Any]) -> str:
    """``data`` as JSON safe inside a ``<script>`` element (no ``</``), NaN refused."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/")


def _vendor(name: str) -> bytes:
    return (resources.files("export") / "vendor" / "three" / name).read_bytes()


def import_map() -> str:
    """The ``<script type="importmap">`` body: each vendored module as a data: URL."""
    imports = {spec: "data:text/javascript;base64," + base64.b64encode(_vendor(f)).decode()
               for spec, f in MODULES.items()}
    return json.dumps({"imports": imports}, indent=1)


def viewer_script() -> str:
    """The page's viewer module (``viewer.js`` beside this file)."""
    text = (resources.files("export.html") / "viewer.js").read_text(encoding="utf-8")
    if "</script" in text.lower():  # would end the inline <script> early
        raise BalloonError("viewer.js must not contain '</script'")
    return text


def three_licence() -> str:
    """The three.js licence text, quoted in the page."""
    return _vendor("LICENSE").decode("utf-8")

"""USD additions of the envelope as built: stress primvars and cap subsets.

The caps and tapes: docs/model.md#caps-and-tapes.

Used by :func:`export.usd.build_stage`; see its module docstring for the layout.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pxr import Sdf, Usd, UsdGeom, Vt

from envelope.profile import Meridian
from envelope.validate import check_real


def build_primvars(pv: UsdGeom.PrimvarsAPI, stress: np.ndarray | None,
                   safety: np.ndarray | None) -> dict[str, Usd.Attribute]:
    """The envelope's film stress and tape safety factor primvars, where given."""
    out = {}
    docs = {"film_stress": "Film meridional stress Q*L/(r*t), Pa; 0 inside the fittings",
            "tape_safety_factor": "Tape strength over the load per tape"}
    for name, values in (("film_stress", stress), ("tape_safety_factor", safety)):
        if values is not None:
            attr = pv.CreatePrimvar(name, Sdf.ValueTypeNames.FloatArray,
                                    UsdGeom.Tokens.vertex).GetAttr()
            attr.SetDocumentation(docs[name])
            out[name] = attr
    return out


def cap_subsets(mesh: UsdGeom.Mesh, station: np.ndarray, faces: np.ndarray, design: Meridian,
                caps: Sequence[float]) -> None:
    """One GeomSubset per cap: the faces whose mean station lies on it."""
    if not caps:
        return
    face_s = design.s[station][faces].mean(axis=1)
    for k, c in enumerate(caps):
        c = check_real(f"caps[{k}].length", c, 0.0, low_open=True, unit="m")
        on_cap = np.flatnonzero(face_s >= design.length - c).astype(np.int32)
        UsdGeom.Subset.CreateGeomSubset(mesh, f"cap_{k + 1}", UsdGeom.Tokens.face,
                                        Vt.IntArray.FromNumpy(on_cap), "cap",
                                        UsdGeom.Tokens.unrestricted)

"""DXF drawing of a gore cutting pattern (ezdxf), in millimetres.

One gore per file: all N gores are identical, so the drawing holds one gore
and its title block states the count to cut ("CUT N IDENTICAL GORES", or
"GORE i OF N" when a gore index is given); that is what a gore-cutting table
uses. Layout: the base trim at x = 0, the centreline on y = 0, x along the
meridian, in mm (coordinates are written in mm because many cutters ignore
``$INSUNITS``; it is set to 4 = mm, and ``$MEASUREMENT`` to 1 = metric).

Layers:

* ``CUT``: the cut outline, one closed LWPOLYLINE;
* ``SEAL``: the two finished (seal/seam) lines, open LWPOLYLINEs;
* ``STATIONS``: a LINE across the finished gore at every station;
* ``TEXT``: station labels (``s = 12.000 m``, s measured along the meridian
  from the base pole) and the title block.

The output is deterministic: ezdxf's fixed-metadata mode is switched on for
the write (fixed ``$TDCREATE``/``$TDUPDATE``, GUIDs and ezdxf marker), handles
are allocated in drawing order, so the same pattern gives the same bytes.
"""

from __future__ import annotations

import io
import os
from collections import OrderedDict
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import ezdxf
from ezdxf.document import Drawing
from ezdxf.enums import TextEntityAlignment

from envelope.errors import BalloonError, InputError
from envelope.validate import check_int, check_real
from export.atomic import write_text
from gores.pattern import GorePattern

MM = 1000.0  # mm per m
LAYERS = {"CUT": 1, "SEAL": 5, "STATIONS": 3, "TEXT": 7}  # name: ACI colour


def check_pattern(pattern: object) -> GorePattern:
    """Return ``pattern`` or raise :class:`InputError` if it is not a GorePattern."""
    if not isinstance(pattern, GorePattern):
        raise InputError(f"pattern = {type(pattern).__name__} is not a GorePattern")
    return pattern


def default_text_height(pattern: GorePattern) -> float:
    """Text height, mm: a quarter of the station spacing, at most 1/25 of the widest width."""
    st = pattern.station_x
    spacing = float(min(st[2] - st[1], pattern.length)) if st.size > 3 else pattern.length
    return max(1.0, min(0.25 * spacing, 0.04 * pattern.max_finished_width) * MM)


def title_lines(pattern: GorePattern, gore_index: int | None = None) -> list[str]:
    """Title block text: gore number/count, length, widths, allowance, fittings."""
    n = pattern.count
    head = f"GORE {gore_index} OF {n}" if gore_index is not None else (
        f"GORE PATTERN - CUT {n} IDENTICAL GORES")
    return [
        head,
        f"LENGTH {pattern.length:.3f} m (s {pattern.s_base:.3f} to {pattern.s_apex:.3f} m)",
        f"MAX FINISHED WIDTH {pattern.max_finished_width:.4f} m ({pattern.width_mode})",
        f"CUT WIDTH {pattern.cut_width:.4f} m",
        f"SEAM ALLOWANCE {pattern.seam_allowance * MM:.1f} mm EACH EDGE",
        f"FITTINGS: BASE R {pattern.base_fitting_radius:.3f} m, "
        f"APEX R {pattern.apex_fitting_radius:.3f} m",
        "UNITS mm",
    ]


def station_label(s: float) -> str:
    """Label of a station at meridian arc length ``s`` (m)."""
    return f"s = {s:.3f} m"


@contextmanager
def fixed_metadata() -> Iterator[None]:
    """Switch on ezdxf's fixed metadata (dates, GUIDs, ezdxf marker) for a block.

    ezdxf keeps this as a process-wide option; it is restored on exit. Not
    thread-safe against other threads writing DXF at the same moment.
    """
    old = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = old


def check_drawing_options(pattern: object, gore_index: int | None,
                          text_height: float | None) -> tuple[GorePattern, int | None, float]:
    """Check the drawing options shared by DXF and SVG; return them with defaults filled."""
    p = check_pattern(pattern)
    idx = None if gore_index is None else check_int("gore_index", gore_index, 1, p.count)
    th = default_text_height(p) if text_height is None else check_real(
        "text_height", text_height, 0.0, low_open=True, unit="mm")
    return p, idx, th


def gore_document(pattern: GorePattern, *, gore_index: int | None = None,
                  text_height: float | None = None) -> Drawing:
    """Build the ezdxf drawing of one gore.

    Parameters
    ----------
    pattern : GorePattern
        The gore pattern (SI).
    gore_index : int, optional
        1-based gore number for the label ``GORE i OF N``; by default the
        label asks for N identical gores.
    text_height : float, optional
        Height of the station labels and the title block, mm (> 0); default
        :func:`default_text_height`. Station labels run up the station line
        from the centreline; the title block sits below the centreline just
        past the widest station.

    Returns
    -------
    ezdxf.document.Drawing
    """
    p, idx, th = check_drawing_options(pattern, gore_index, text_height)
    with fixed_metadata():
        doc = ezdxf.new("R2010")
    doc.units = ezdxf.units.MM
    doc.header["$MEASUREMENT"] = 1
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    cut = p.cut_outline * MM
    msp.add_lwpolyline(cut.tolist(), format="xy", close=True, dxfattribs={"layer": "CUT"})
    x, h = p.outline_x * MM, p.outline_half_width * MM
    for sign in (1.0, -1.0):
        msp.add_lwpolyline(list(zip(x.tolist(), (sign * h).tolist(), strict=True)),
                           format="xy", dxfattribs={"layer": "SEAL"})
    for sx, s, hw in zip(p.station_x * MM, p.station_s, p.station_half_width * MM, strict=True):
        if hw > 0.0:
            msp.add_line((sx, -hw), (sx, hw), dxfattribs={"layer": "STATIONS"})
        label = msp.add_text(station_label(float(s)), height=th, rotation=90.0,
                             dxfattribs={"layer": "TEXT"})
        label.set_placement((sx - 0.25 * th, 0.3 * th), align=TextEntityAlignment.LEFT)
    x0 = float(x[int(h.argmax())]) + th
    for row, text in enumerate(title_lines(p, idx)):
        t = msp.add_text(text, height=th, dxfattribs={"layer": "TEXT"})
        t.set_placement((x0, -(2.0 + 1.3 * row) * th), align=TextEntityAlignment.LEFT)
    return doc


def dxf_text(pattern: GorePattern, *, gore_index: int | None = None,
             text_height: float | None = None) -> str:
    """Serialise the gore drawing to DXF text, deterministically (see module docstring).

    Raises
    ------
    InputError
        For a bad pattern, gore index or text height.
    BalloonError
        If ezdxf's audit of the drawing finds errors.
    """
    doc = gore_document(pattern, gore_index=gore_index, text_height=text_height)
    auditor = doc.audit()
    if auditor.has_errors:
        raise BalloonError(f"DXF audit found {len(auditor.errors)} errors in the gore drawing")
    # ezdxf adds a CLASS for each entity type in use, iterating over a set of
    # strings: the order would follow PYTHONHASHSEED. Add them now, in sorted
    # order; the write then finds them all present and keeps that order.
    doc.classes.add_required_classes(doc.dxfversion)
    doc.classes.classes = OrderedDict(sorted(doc.classes.classes.items()))
    stream = io.StringIO()
    with fixed_metadata():
        doc.write(stream)
    return stream.getvalue()


def write_dxf(pattern: GorePattern, path: str | os.PathLike[str], *,
              gore_index: int | None = None, text_height: float | None = None) -> Path:
    """Write the gore drawing to ``path`` atomically (text built first; nothing on error).

    Parameters
    ----------
    pattern : GorePattern
    path : path-like
        Output file (``.dxf``).
    gore_index, text_height
        See :func:`gore_document`.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    return write_text(path, dxf_text(pattern, gore_index=gore_index, text_height=text_height))

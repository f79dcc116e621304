"""SVG shop drawing of a gore (or cap piece), 1 user unit = 1 mm, for screens or lasers.

The same drawing as the DXF (:mod:`export.drawing` places every text): the
``viewBox`` is the drawing's extents plus a small margin. For a screen it
fits the window (``width`` and ``height`` 100 %: the whole piece on the
first screen; a 170 m gore at true scale would open on a blank corner) with one-pixel lines at any
zoom; for a laser (``laser=True``) ``width`` and ``height`` are the same
millimetres, so printing or cutting at 100 % gives the real piece, in pure
RGB colours with 0.025 mm hairlines, as laser drivers expect for cutting
rather than engraving. SVG's y axis points down, so y is negated. Groups
``CUT`` (closed polygon with the notches), ``SEAL`` (the two finished
edges), ``NOTCHES`` (screen only), ``STATIONS`` (lines across the finished
piece, ticks across the seal lines), ``TITLE`` and ``TEXT``. Built with
:mod:`xml.etree.ElementTree`; numbers are written with 3 decimals (1 um), so
the output is deterministic.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import replace
from html import escape  # not xml.sax.saxutils: it imports urllib, http and ssl (80 ms)

import numpy as np

from envelope.validate import check_real
from export.dxf import check_drawing, numbered_texts
from gores import GorePattern
from gores.drawing import MM, DrawingInfo, Text, layout, title_lines
from gores.edge import MIN_SEGMENT
from gores.marks import check_notch_depth, notch_lines, notched_outline, tick_segments

SVG_NS = "http://www.w3.org/2000/svg"
COLOURS = {"CUT": "#d00000", "SEAL": "#0033cc", "NOTCHES": "#cc00cc", "STATIONS": "#008800",
           "TITLE": "#000000", "TEXT": "#000000"}
#: Laser conventions: pure RGB, red cuts, blue scores (vector engrave), black rasters text.
LASER_COLOURS = {"CUT": "#ff0000", "SEAL": "#0000ff", "NOTCHES": "#ff0000", "STATIONS": "#0000ff",
                 "TITLE": "#000000", "TEXT": "#000000"}
#: Stroke width of every line on screen, px (non-scaling: it stays visible zoomed out).
SCREEN_STROKE = 1.0
#: Laser hairline, mm (0.001 in: what laser drivers take as "cut, do not engrave").
HAIRLINE = 0.025


def _f(v: float) -> str:
    """A coordinate in mm, 3 decimals, no negative zero."""
    text = f"{v:.3f}"
    return "0.000" if text == "-0.000" else text


def _points(xy: np.ndarray) -> str:
    """``x,-y`` of every point by :func:`_f`: a format call per number, then the negative
    zeros (whole numbers "-0.000": with 3 decimals no other number holds that text)."""
    a = np.asarray(xy, dtype=np.float64)
    fmt = "{:.3f}".format
    xs, ys = map(fmt, a[:, 0].tolist()), map(fmt, (-a[:, 1]).tolist())
    return " ".join([f"{x},{y}" for x, y in zip(xs, ys, strict=True)]).replace("-0.000", "0.000")


def svg_text(pattern: GorePattern, info: DrawingInfo | None = None, *,
             laser: bool = False, stroke_width: float = HAIRLINE) -> str:
    """Serialise one piece to SVG text (1 user unit = 1 mm).

    Two conventions. For people (default): the SVG fills the browser window's
    width and opens on the whole piece (``width="100%"``, the ``viewBox`` the
    drawing's extents), lines stay one pixel wide at any zoom
    (``vector-effect: non-scaling-stroke``). For lasers (``laser=True``): true
    scale (``width``/``height`` in mm, so 100 % is the real piece), pure RGB
    colours (:data:`LASER_COLOURS`) and ``stroke_width`` mm hairlines.

    Parameters
    ----------
    pattern : GorePattern
        The gore (or cap piece) pattern, SI.
    info : DrawingInfo, optional
        Mission, revision, film density, piece number, units, marks.
    laser : bool
        Laser conventions instead of the screen's.
    stroke_width : float
        Laser line width, mm, in ``(0, 0.25]`` (a hairline).

    Returns
    -------
    str
        The SVG document (UTF-8 XML declaration included).

    Raises
    ------
    InputError
        For a bad pattern, drawing information or stroke width.
    """
    p, info = check_drawing(pattern, info)
    sw = check_real("stroke_width", stroke_width, 0.0, 0.25, low_open=True, unit="mm")
    lay = layout(p, info)
    pad = 2.0
    x0, y0, x1, y1 = lay.extents
    w, h = x1 - x0 + 2 * pad, y1 - y0 + 2 * pad
    size = ({"width": f"{_f(w)}mm", "height": f"{_f(h)}mm"} if laser else
            {"width": "100%", "height": "100%"})
    root = ET.Element("svg", {
        "xmlns": SVG_NS, "version": "1.1", **size,
        "viewBox": f"{_f(x0 - pad)} {_f(-y1 - pad)} {_f(w)} {_f(h)}",
    })
    ET.SubElement(root, "title").text = title_lines(p, info)[0]
    ET.SubElement(root, "desc").text = (
        "1 user unit = 1 mm; " + ("true scale" if laser else "scaled to the window; the laser "
                                  "drawing and the DXF are true scale"))
    colours = LASER_COLOURS if laser else COLOURS
    line = ({"stroke-width": _f(sw)} if laser else
            {"stroke-width": f"{SCREEN_STROKE:g}", "vector-effect": "non-scaling-stroke"})

    def group(name: str) -> ET.Element:
        if name == "TEXT":
            return ET.SubElement(root, "g", {"id": name, "fill": colours[name],
                                             "font-family": "sans-serif"})
        return ET.SubElement(root, "g", {"id": name, "fill": "none", "stroke": colours[name],
                                         **line})

    outline, notched = notched_outline(p, lay.marks, info.notch_depth)
    ET.SubElement(group("CUT"), "polygon", {"points": _points(outline * MM)})
    seal = group("SEAL")
    x, hw = p.outline_x * MM, p.outline_half_width * MM
    for sign in (1.0, -1.0):
        ET.SubElement(seal, "polyline", {"points": _points(np.column_stack([x, sign * hw]))})
    if not laser:  # a laser would cut them twice: the notch is in the CUT outline
        notches = group("NOTCHES")
        for a, b in notch_lines(p, notched, check_notch_depth(p, info.notch_depth)) * MM:
            ET.SubElement(notches, "line", _line(a, b))
    stations = group("STATIONS")
    for m in lay.marks:
        s_hw = float(np.interp(m.x, p.outline_x, p.outline_half_width))
        if 2.0 * s_hw >= MIN_SEGMENT:
            ET.SubElement(stations, "line", _line((m.x, s_hw), (m.x, -s_hw), MM))
    for a, b in tick_segments(p, lay.marks) * MM:
        ET.SubElement(stations, "line", _line(a, b))
    fx0, fy0, fx1, fy1 = lay.frame
    ET.SubElement(group("TITLE"), "rect", {"x": _f(fx0), "y": _f(-fy1), "width": _f(fx1 - fx0),
                                           "height": _f(fy1 - fy0)})
    text = group("TEXT")
    t: Text
    for t in (*lay.stations, *([lay.piece_label] if lay.piece_label else []), *lay.end_names,
              *lay.title):
        ET.SubElement(text, "text", {"x": _f(t.x), "y": _f(-t.baseline),
                                     "font-size": _f(t.size)}).text = t.text
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _line(a: Sequence[float], b: Sequence[float], scale: float = 1.0) -> dict[str, str]:
    return {"x1": _f(a[0] * scale), "y1": _f(-a[1] * scale),
            "x2": _f(b[0] * scale), "y2": _f(-b[1] * scale)}


def piece_svg_texts(pattern: GorePattern, info: DrawingInfo | None = None, *,
                    laser: bool = False, stroke_width: float = HAIRLINE) -> list[str]:
    """One SVG per piece, numbered 1 to N (see :func:`export.dxf.piece_dxf_texts`)."""
    p, info = check_drawing(pattern, info)
    blank = replace(info, gore_index=None)
    texts = numbered_texts(svg_text(p, blank, laser=laser, stroke_width=stroke_width), p, blank,
                           encode=lambda v: escape(v, quote=False))
    if texts is None:
        texts = [svg_text(p, replace(info, gore_index=i), laser=laser, stroke_width=stroke_width)
                 for i in range(1, p.count + 1)]
    return texts


"""SVG drawing of a gore cutting pattern at true scale (1 user unit = 1 mm).

The document's ``width`` and ``height`` are the cut gore's true length and cut
width in millimetres (``"30515.521mm"``), and its ``viewBox`` spans the same
millimetres, so printing or plotting at 100 % gives the real gore. Layout as
in the DXF drawing (:mod:`export.dxf`): base trim at x = 0, centreline at
y = 0; SVG's y axis points down, so y is negated. Groups ``CUT`` (closed
polygon), ``SEAL`` (the two finished edges), ``STATIONS`` (lines across the
finished gore) and ``TEXT`` (station labels and the title block). Built with
:mod:`xml.etree.ElementTree`; numbers are written with 3 decimals (1 um), so
the output is deterministic.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from envelope.validate import check_real
from export.atomic import write_text
from export.dxf import MM, check_drawing_options, station_label, title_lines
from gores.pattern import GorePattern

SVG_NS = "http://www.w3.org/2000/svg"
COLOURS = {"CUT": "#d00000", "SEAL": "#0033cc", "STATIONS": "#008800", "TEXT": "#000000"}


def _f(v: float) -> str:
    """A coordinate in mm, 3 decimals, no negative zero."""
    text = f"{v:.3f}"
    return "0.000" if text == "-0.000" else text


def _points(xy: np.ndarray) -> str:
    return " ".join(f"{_f(x)},{_f(-y)}" for x, y in xy)


def svg_text(pattern: GorePattern, *, gore_index: int | None = None,
             text_height: float | None = None, stroke_width: float = 1.0) -> str:
    """Serialise one gore to SVG text at true scale.

    Parameters
    ----------
    pattern : GorePattern
        The gore pattern (SI).
    gore_index : int, optional
        1-based gore number for the label ``GORE i OF N``.
    text_height : float, optional
        Text height, mm (> 0); default :func:`export.dxf.default_text_height`.
    stroke_width : float
        Line width, mm (> 0).

    Returns
    -------
    str
        The SVG document (UTF-8 XML declaration included).

    Raises
    ------
    InputError
        For a bad pattern, gore index, text height or stroke width.
    """
    p, idx, th = check_drawing_options(pattern, gore_index, text_height)
    sw = check_real("stroke_width", stroke_width, 0.0, low_open=True, unit="mm")
    length, half = p.length * MM, 0.5 * p.cut_width * MM
    root = ET.Element("svg", {
        "xmlns": SVG_NS, "version": "1.1",
        "width": f"{_f(length)}mm", "height": f"{_f(2 * half)}mm",
        "viewBox": f"0 {_f(-half)} {_f(length)} {_f(2 * half)}",
    })
    ET.SubElement(root, "title").text = title_lines(p, idx)[0]

    def group(name: str, **extra: str) -> ET.Element:
        attrs = {"id": name, "fill": "none", "stroke": COLOURS[name], "stroke-width": _f(sw)}
        if name == "TEXT":
            attrs = {"id": name, "fill": COLOURS[name], "font-family": "sans-serif",
                     "font-size": _f(th)}
        attrs.update(extra)
        return ET.SubElement(root, "g", attrs)

    ET.SubElement(group("CUT"), "polygon", {"points": _points(p.cut_outline * MM)})
    seal = group("SEAL")
    x, h = p.outline_x * MM, p.outline_half_width * MM
    for sign in (1.0, -1.0):
        ET.SubElement(seal, "polyline", {"points": _points(np.column_stack([x, sign * h]))})
    stations = group("STATIONS")
    text = group("TEXT")
    for sx, s, hw in zip(p.station_x * MM, p.station_s, p.station_half_width * MM, strict=True):
        if hw > 0.0:
            ET.SubElement(stations, "line", {"x1": _f(sx), "y1": _f(hw),
                                             "x2": _f(sx), "y2": _f(-hw)})
        tx, ty = sx - 0.25 * th, -0.3 * th
        label = ET.SubElement(text, "text", {"x": _f(tx), "y": _f(ty),
                                             "transform": f"rotate(-90 {_f(tx)} {_f(ty)})"})
        label.text = station_label(float(s))
    x0 = float(x[int(h.argmax())]) + th
    for row, line in enumerate(title_lines(p, idx)):
        ET.SubElement(text, "text", {"x": _f(x0), "y": _f((2.0 + 1.3 * row) * th)}).text = line
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_svg(pattern: GorePattern, path: str | os.PathLike[str], *,
              gore_index: int | None = None, text_height: float | None = None,
              stroke_width: float = 1.0) -> Path:
    """Write the SVG of one gore to ``path`` atomically (see :func:`svg_text`)."""
    return write_text(path, svg_text(pattern, gore_index=gore_index,
                                     text_height=text_height, stroke_width=stroke_width))

"""DXF shop drawing of a gore (or cap piece) cutting pattern (ezdxf), in millimetres.

One piece per file: all N are identical, so the drawing holds one and its
title block states how many to cut. Layout (:mod:`export.drawing`): the base
end of the finished piece at x = 0, the centre line on y = 0, x along the
meridian, in mm (coordinates are written in mm because many cutters ignore
``$INSUNITS``; it is set to 4 = mm, and ``$MEASUREMENT`` to 1 = metric).
``$EXTMIN``/``$EXTMAX`` hold the drawing's extents, so zoom- and plot-extents
work in cutter software.

Layers:

* ``CUT``: the cut outline, one closed LWPOLYLINE (no segment under 0.1 mm);
* ``SEAL``: the two finished (seal/seam) lines, open LWPOLYLINEs;
* ``STATIONS``: a LINE across the finished piece at every station;
* ``TEXT``: station labels and the piece label inside the piece, the end
  names beyond the ends, the title block and its frame below the piece.

The output is deterministic without any testing switch of ezdxf: the clock
and random values ezdxf stamps into a drawing (``$TDCREATE``, ``$TDUPDATE``,
the GUIDs, ezdxf's own metadata) are set here to fixed values (2000-01-01 and
a name-based UUID of the drawing's title), the CLASSES section is sorted,
handles are allocated in drawing order, and ``$HANDSEED`` is the next handle.
"""

from __future__ import annotations

import io
import uuid
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import replace
from datetime import datetime
from typing import Any

import ezdxf
import numpy as np
from ezdxf.document import Drawing
from ezdxf.entities.lwpolyline import LWPolylinePoints
from ezdxf.enums import TextEntityAlignment
from ezdxf.lldxf.tagwriter import TagWriter
from ezdxf.lldxf.types import TAG_STRING_FORMAT
from ezdxf.tools.juliandate import juliandate

from envelope.errors import BalloonError, InputError
from envelope.validate import check_int
from gores import GorePattern
from gores.drawing import MM, DrawingInfo, Text, layout, piece_number, title_lines
from gores.edge import MIN_SEGMENT
from gores.marks import check_notch_depth, notch_lines, notched_outline, tick_segments
from gores.units import check_units, convert

#: Layers, name: (ACI colour, what, the AAMA/ASTM D6673 pattern layer it plays). Only CUT
#: is cut; everything closed on it is a piece, so it holds the outline and nothing else.
LAYERS = {
    "CUT": (1, "cut outline, one closed polyline with the V notches in it", 1),
    "SEAL": (5, "finished (seal/seam) lines, open polylines", 14),
    "NOTCHES": (6, "one short line per notch, cut edge to notch tip (for notch tools)", 4),
    "STATIONS": (3, "station lines across the piece and ticks across the seal lines", 8),
    "TEXT": (7, "labels, end names, title block text", 15),
    "TITLE": (8, "title block frame, four lines (not closed)", 8),
}
DXF_VERSIONS = {"R12": "AC1009", "R2000": "AC1015"}
DXF_UNITS = ("mm", "in")
#: The fixed creation and update date written into every drawing.
FIXED_DATE = datetime(2000, 1, 1)
_GUID_NAMESPACE = uuid.UUID("6f1c2a5e-3b1d-5c0e-9a43-b411f00d0001")


def plain(text: str) -> str:
    """``text`` as plain DXF text that ezdxf and GDAL both read back unchanged.

    A caret starts a control code in DXF text (``^2`` reads as a control
    character): it is written ``^ ``, which readers decode to a caret. ``%%``
    starts a special-character code (``%%d`` reads as a degree sign) and has
    no escape that both readers honour, so a space breaks it: ``% %d``. Other
    control characters become spaces.
    """
    out = "".join(" " if ord(c) < 32 or ord(c) == 127 else c for c in text)
    while "%%" in out:
        out = out.replace("%%", "% %")
    return out.replace("^", "^ ")


def check_pattern(pattern: object) -> GorePattern:
    """Return ``pattern`` or raise :class:`InputError` if it is not a GorePattern."""
    if not isinstance(pattern, GorePattern):
        raise InputError(f"pattern = {type(pattern).__name__} is not a GorePattern")
    return pattern


def check_drawing(pattern: object, info: DrawingInfo | None) -> tuple[GorePattern, DrawingInfo]:
    """Check a pattern and its drawing information; fill in the defaults."""
    p = check_pattern(pattern)
    info = DrawingInfo() if info is None else info
    if not isinstance(info, DrawingInfo):
        raise InputError(f"info = {type(info).__name__} is not a DrawingInfo")
    if info.gore_index is not None:
        check_int("gore_index", info.gore_index, 1, p.count)
    check_units(info.units)
    check_notch_depth(p, info.notch_depth)
    return p, info


def _text(msp: Any, t: Text, scale: float) -> None:
    e = msp.add_text(plain(t.text), height=t.size * scale, dxfattribs={"layer": "TEXT"})
    e.set_placement((t.x * scale, t.baseline * scale), align=TextEntityAlignment.LEFT)


class _TextTag:
    """Tags already written as DXF text: what a tag writer writes of them (``dxfstr``)."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def dxfstr(self) -> str:
        return self.text


class _BulkPoints(LWPolylinePoints):  # type: ignore[misc]  # ezdxf is untyped here
    """An LWPOLYLINE's vertices exported as one text: ``10``/``20`` tags of every point
    (ezdxf's own tags, written as ezdxf writes them: ``%3d\n%s\n`` of each float) in
    one string format, instead of two tag objects and a DXFVertex per point. Widths and
    bulges, which ezdxf writes between the points, are not used here (all 0: ezdxf
    skips them); with any, ezdxf's own export is used."""

    __slots__ = ()

    def dxftags(self) -> Iterator[Any]:
        values = self.values
        if values[:, 2:].any():
            yield from super().dxftags()
            return
        flat = values[:, :2].ravel().tolist()  # Python floats: "%s" is their repr
        yield _TextTag((TAG_STRING_FORMAT * 2 % (10, "%s", 20, "%s")) * len(values)
                       % tuple(flat))


def _polyline(msp: Any, points: np.ndarray, layer: str, closed: bool, r12: bool) -> None:
    """One polyline from all its points in one call (LWPOLYLINE, or POLYLINE in R12)."""
    if r12:
        msp.add_polyline2d(points.tolist(), close=closed, dxfattribs={"layer": layer})
    else:
        e = msp.add_lwpolyline([], format="xy", close=closed, dxfattribs={"layer": layer})
        # The vertex array at once, as ezdxf stores it (x, y, start width, end width,
        # bulge; the widths and bulge 0, as format="xy" appends them): ezdxf appends one
        # point at a time by concatenation, quadratic in the points (a gore has thousands).
        xy = np.asarray(points, dtype=np.float64)
        e.lwpoints = _BulkPoints()
        e.lwpoints.set(np.column_stack([xy, np.zeros((len(xy), 3))]))


def gore_document(pattern: GorePattern, info: DrawingInfo | None = None, *,
                  dxf_version: str = "R2000", dxf_units: str = "mm") -> Drawing:
    """Build the ezdxf drawing of one piece.

    Parameters
    ----------
    pattern : GorePattern
        The gore (or cap piece) pattern, SI.
    info : DrawingInfo, optional
        Mission, revision, film density, piece number, units, marked edges,
        notch depth for the title block and the marks.
    dxf_version : {"R2000", "R12"}
        AC1015 with LWPOLYLINEs (default), or AC1009 with POLYLINEs.
    dxf_units : {"mm", "in"}
        Drawing unit: millimetres (``$INSUNITS = 4``, default) or inches
        (``$INSUNITS = 1``, R2000 only: R12 has no ``$INSUNITS``).

    Returns
    -------
    ezdxf.document.Drawing
    """
    p, info = check_drawing(pattern, info)
    if dxf_version not in DXF_VERSIONS:
        raise InputError(f"dxf_version = {dxf_version!r} is not a DXF version; allowed values "
                         f"{tuple(DXF_VERSIONS)}", key="dxf_version")
    if dxf_units not in DXF_UNITS:
        raise InputError(f"dxf_units = {dxf_units!r} is not a drawing unit; allowed values "
                         f"{DXF_UNITS}", key="dxf_units")
    r12 = dxf_version == "R12"
    if r12 and dxf_units != "mm":
        raise InputError("dxf_units = 'in' needs dxf_version = 'R2000': R12 has no $INSUNITS "
                         "and a cutter would read the inches as millimetres", key="dxf_units")
    scale = 1.0 if dxf_units == "mm" else 1.0 / convert(1.0, "inch", "mm")  # drawing units/mm
    lay = layout(p, info)
    doc = ezdxf.new(dxf_version)
    if not r12:
        doc.units = ezdxf.units.MM if dxf_units == "mm" else ezdxf.units.IN
    doc.header["$MEASUREMENT"] = 1 if dxf_units == "mm" else 0
    for name, (colour, _, _) in LAYERS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    k = MM * scale  # drawing units per m
    outline, notched = notched_outline(p, lay.marks, info.notch_depth)
    _polyline(msp, outline * k, "CUT", True, r12)
    x, h = p.outline_x * k, p.outline_half_width * k
    for sign in (1.0, -1.0):
        _polyline(msp, np.column_stack([x, sign * h]), "SEAL", False, r12)
    for a, b in notch_lines(p, notched, check_notch_depth(p, info.notch_depth)):
        msp.add_line(tuple(a * k), tuple(b * k), dxfattribs={"layer": "NOTCHES"})
    for m in lay.marks:
        hw = float(np.interp(m.x, p.outline_x, p.outline_half_width))
        if 2.0 * hw >= MIN_SEGMENT:
            msp.add_line((m.x * k, -hw * k), (m.x * k, hw * k), dxfattribs={"layer": "STATIONS"})
    for a, b in tick_segments(p, lay.marks):
        msp.add_line(tuple(a * k), tuple(b * k), dxfattribs={"layer": "STATIONS"})
    for t in (*lay.stations, *([lay.piece_label] if lay.piece_label else []), *lay.end_names,
              *lay.title):
        _text(msp, t, scale)
    x0, y0, x1, y1 = (v * scale for v in lay.frame)
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for i in range(4):
        msp.add_line(corners[i], corners[(i + 1) % 4], dxfattribs={"layer": "TITLE"})
    _set_extents(doc, tuple(v * scale for v in lay.extents))
    return doc


def _set_extents(doc: Drawing, extents: tuple[float, ...]) -> None:
    x0, y0, x1, y1 = extents
    msp = doc.modelspace()
    if doc.dxfversion != "AC1009":
        msp.dxf.extmin, msp.dxf.extmax = (x0, y0, 0.0), (x1, y1, 0.0)
        msp.dxf.limmin, msp.dxf.limmax = (x0, y0), (x1, y1)
    doc.header["$LIMMIN"], doc.header["$LIMMAX"] = (x0, y0), (x1, y1)
    doc.header["$EXTMIN"], doc.header["$EXTMAX"] = (x0, y0, 0.0), (x1, y1, 0.0)


def _fix_metadata(doc: Drawing, key: str) -> None:
    """Replace the clock time and random GUIDs ezdxf stamped by fixed values."""
    date = juliandate(FIXED_DATE)
    for var in ("$TDCREATE", "$TDUCREATE", "$TDUPDATE", "$TDUUPDATE"):
        if var in doc.header or doc.dxfversion != "AC1009":
            doc.header[var] = date
    if doc.dxfversion != "AC1009":
        guid = guid_of(key)
        doc.header["$FINGERPRINTGUID"] = guid
        doc.header["$VERSIONGUID"] = guid
    meta = doc.ezdxf_metadata()
    for name in ("CREATED_BY_EZDXF", "WRITTEN_BY_EZDXF"):
        meta[name] = f"ezdxf {ezdxf.__version__}"
    doc.header["$HANDSEED"] = str(doc.entitydb.handles)


def guid_of(key: str) -> str:
    """The name-based GUID of a drawing titled ``key``."""
    return "{" + str(uuid.uuid5(_GUID_NAMESPACE, key)).upper() + "}"


def drawing_text(doc: Drawing, key: str) -> str:
    """Serialise ``doc`` to DXF text deterministically (see the module docstring).

    The steps of ``Drawing.write`` are taken one by one so that the values it
    stamps from the clock can be replaced before the sections are exported.
    ``key`` names the drawing (its GUIDs are derived from it).
    """
    auditor = doc.audit()
    if auditor.has_errors:
        raise BalloonError(f"DXF audit found {len(auditor.errors)} errors in the drawing")
    doc.commit_pending_changes()
    # ezdxf adds a CLASS for each entity type in use, iterating over a set of
    # strings (its order follows PYTHONHASHSEED): add them now, sorted.
    doc.classes.add_required_classes(doc.dxfversion)
    doc.classes.classes = OrderedDict(sorted(doc.classes.classes.items()))
    doc.update_all()
    _fix_metadata(doc, key)
    stream = io.StringIO()
    doc.export_sections(TagWriter(stream, write_handles=True, dxfversion=doc.dxfversion))
    return stream.getvalue()


def dxf_text(pattern: GorePattern, info: DrawingInfo | None = None, *,
             dxf_version: str = "R2000", dxf_units: str = "mm") -> str:
    """The DXF drawing of one piece as text (see :func:`gore_document`).

    Raises
    ------
    InputError
        For a bad pattern, drawing information, version or unit.
    BalloonError
        If ezdxf's audit of the drawing finds errors.
    """
    doc = gore_document(pattern, info, dxf_version=dxf_version, dxf_units=dxf_units)
    return drawing_text(doc, "\n".join(title_lines(pattern, info or DrawingInfo())))


def numbered_texts(template: str, pattern: GorePattern, info: DrawingInfo | None,
                   encode: Callable[[str], str] = plain) -> list[str] | None:
    """Piece ``1..N`` drawings from the blank-numbered ``template`` (``GORE ___ OF N``).

    The number has the blank's width (zero-padded), so the layout is the
    blank's and only the number's text changes: each piece costs a string
    substitution instead of a new drawing. None when the blank cannot be
    substituted safely (the mission name holds it): build each one instead.
    """
    info = info or DrawingInfo()
    blank = encode(piece_number(pattern, None))
    if template.count(blank) != 2 or blank in encode(info.mission):  # the label and the title
        return None
    parts = template.split(blank)
    old_guid = guid_of("\n".join(title_lines(pattern, replace(info, gore_index=None))))
    out = []
    for i in range(1, pattern.count + 1):
        numbered = replace(info, gore_index=i)
        text = encode(piece_number(pattern, i)).join(parts)
        guid = guid_of("\n".join(title_lines(pattern, numbered)))
        out.append(text.replace(old_guid, guid))
    return out


def piece_dxf_texts(pattern: GorePattern, info: DrawingInfo | None = None, *,
                    dxf_version: str = "R2000", dxf_units: str = "mm") -> list[str]:
    """One DXF drawing per piece, ``GORE 001 OF N`` to ``GORE N OF N`` (see :func:`dxf_text`).

    Built once with the blank number and substituted (:func:`numbered_texts`);
    byte-identical to building each with its ``gore_index``.
    """
    p, info = check_drawing(pattern, info)
    blank = replace(info, gore_index=None)
    texts = numbered_texts(dxf_text(p, blank, dxf_version=dxf_version, dxf_units=dxf_units),
                           p, blank)
    if texts is None:
        texts = [dxf_text(p, replace(info, gore_index=i), dxf_version=dxf_version,
                          dxf_units=dxf_units) for i in range(1, p.count + 1)]
    return texts


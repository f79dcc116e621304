"""DXF gore drawings: audit, units, layers, true size in mm, texts placed, extents, determinism."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys

import ezdxf
import numpy as np
import pytest

from envelope.errors import InputError
from export.dxf import dxf_text
from gores import cut_gores
from gores.drawing import DrawingInfo
from tests.export.shop_checks import check_dxf
from tests.helpers import written
from tests.shapes import PATTERNS, SPHERE, make


@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_dxf_is_a_shop_drawing_in_mm(tmp_path, name):
    p = make(name)
    path = written(tmp_path / "gore.dxf",
                   dxf_text(p, DrawingInfo("test mission", "B", 920.0, 2)))
    places = check_dxf(path, p)
    doc = ezdxf.readfile(path)
    assert doc.header["$INSUNITS"] == 4
    assert doc.header["$MEASUREMENT"] == 1
    assert {"CUT", "SEAL", "NOTCHES", "STATIONS", "TEXT", "TITLE"} <= {
        layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    seal = msp.query("LWPOLYLINE[layer=='SEAL']")
    assert len(seal) == 2 and not any(e.closed for e in seal)
    ys = sorted(float(np.max(np.abs([v[1] for v in e.get_points("xy")]))) for e in seal)
    assert ys == pytest.approx([p.max_finished_width * 500.0] * 2, rel=1e-12)
    wide = 2 * p.station_half_width >= 1e-4
    across = [line for line in msp.query("LINE[layer=='STATIONS']")
              if line.dxf.start.y == -line.dxf.end.y]  # station lines, not the seal ticks
    xs = sorted(line.dxf.start.x for line in across)
    np.testing.assert_allclose(xs, 1000.0 * p.station_x[wide], atol=1e-9)
    # the title block is outside the gore and carries the mission, revision and count
    title = places["outside"]
    assert f"test mission - GORE {2:0{len(str(p.count))}d} OF {p.count} - REVISION B" in title
    assert any(t.startswith(f"FINISHED LENGTH {p.length:.3f} m") for t in title)
    assert any(t.startswith("SEAM ALLOWANCE") for t in title)
    assert any(t.startswith(f"STATIONS EVERY {p.station_spacing:.3f} m") for t in title)
    # station labels inside read the distance from the base end: 0.000 first
    inside = places["inside"]
    labels = [float(t) for t in inside if t.replace(".", "").isdigit()]
    assert labels and set(labels) <= {round(float(x), 3) for x in p.station_x}
    assert len(msp) == len(msp.query("*[layer=='CUT' | layer=='SEAL' | layer=='STATIONS' "
                                     "| layer=='TEXT' | layer=='NOTCHES' | layer=='TITLE']"))


def test_station_labels_fit_the_wide_middle_and_leave_out_the_narrow_ends():
    p = make("sphere")
    path_text = dxf_text(p)
    doc = ezdxf.read(io.StringIO(path_text))
    labels = {t.dxf.text for t in doc.modelspace().query("TEXT")}
    every = [f"{x:.3f}" for x in p.station_x]
    assert "0.000" in labels and f"{p.length:.3f}" in labels and "15.000" in labels
    assert set(every) <= labels  # 1 m spacing on a 5 m wide gore: all fit
    narrow = make("narrow")  # 1000 gores: about 10 mm wide at most, pointed ends
    doc = ezdxf.read(io.StringIO(dxf_text(narrow)))
    texts = {t.dxf.text for t in doc.modelspace().query("TEXT")}
    marks = [f"{x:.3f}" for x in narrow.station_x]
    assert marks[0] not in texts and marks[-1] not in texts  # no room at the ends: left out
    assert "6.500" in texts  # the widest part has room for 2.5 mm text


def test_two_writes_give_identical_bytes_with_no_ezdxf_testing_switch(tmp_path):
    p = make("lopsided")
    a = written(tmp_path / "a.dxf", dxf_text(p)).read_bytes()
    b = written(tmp_path / "b.dxf", dxf_text(p)).read_bytes()
    assert a == b
    assert ezdxf.options.write_fixed_meta_data_for_testing is False
    # the file's own header values (ezdxf's reader stamps a new $TDCREATE on load)
    text = a.decode("utf-8")
    for var in ("$TDCREATE", "$TDUPDATE"):
        assert re.search(rf"\n{re.escape(var)}\n 40\n2451545\.0\n", text)  # 2000-01-01 12:00
    guid = re.search(r"\n\$VERSIONGUID\n  2\n(\{[0-9A-F-]{36}\})\n", text).group(1)
    assert guid != "{00000000-0000-0000-0000-000000000000}"


_WRITE = """
import sys
from gores import cut_gores
from export.dxf import dxf_text
from tests.shapes import LOPSIDED
p = cut_gores(LOPSIDED.meridian, count=40, seam_allowance=0.004, station_spacing=0.25)
sys.stdout.write(dxf_text(p))
"""


@pytest.mark.slow
def test_dxf_does_not_depend_on_the_hash_seed_or_the_clock():
    # Seeds 0 and 4 order ezdxf's set of entity types differently (the CLASSES
    # section followed it before it was sorted); the processes also run at
    # different times, so any clock value in the file would differ.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    outs = []
    for seed in ("0", "4"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        proc = subprocess.run([sys.executable, "-c", _WRITE], capture_output=True, text=True,
                              env=env, cwd=root, timeout=300)
        assert proc.returncode == 0, proc.stderr
        outs.append(proc.stdout)
    assert outs[0] == outs[1] and len(outs[0]) > 10000


@pytest.mark.parametrize(("info", "word"), [
    (DrawingInfo(gore_index=0), "gore_index"),
    (DrawingInfo(gore_index=13), "gore_index"),
    ("rev 2", "DrawingInfo"),
])
def test_bad_options_raise(info, word):
    with pytest.raises(InputError, match=word):
        dxf_text(make("sphere"), info)


def test_not_a_pattern_raises_and_writes_nothing(tmp_path):
    with pytest.raises(InputError, match="not a GorePattern"):
        dxf_text(SPHERE.meridian)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="count"):
        dxf_text(cut_gores(SPHERE.meridian, count=2))


def test_polyline_vertices_in_one_text_are_ezdxfs_own_export():
    """The LWPOLYLINEs' vertices written as one text (export.dxf._BulkPoints) are the
    bytes of ezdxf's per-point export of the same drawing; a bulge falls back to it."""
    from ezdxf.entities.lwpolyline import LWPolylinePoints

    from export.dxf import _BulkPoints, drawing_text, gore_document

    p = make("lopsided")
    doc = gore_document(p, DrawingInfo("test mission", "B", 920.0, 2))
    polylines = doc.modelspace().query("LWPOLYLINE")
    assert polylines and all(isinstance(e.lwpoints, _BulkPoints) for e in polylines)
    bulk = drawing_text(doc, "key")
    for e in polylines:
        plain = LWPolylinePoints()
        plain.set(e.lwpoints.values)
        e.lwpoints = plain
    assert drawing_text(doc, "key") == bulk
    bulged = _BulkPoints()
    bulged.set([[0.0, 0.0, 0.0, 0.0, 0.5], [1.25, -3e-7, 0.0, 0.0, 0.0]])
    reference = LWPolylinePoints()
    reference.set(bulged.values)
    assert ([t.dxfstr() for t in bulged.dxftags()]
            == [t.dxfstr() for t in reference.dxftags()])
